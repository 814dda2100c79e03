// Share links: a genome (and, while following, the path) carried in the URL's
// hash, `#g=<genome>&p=<path>`, each deflated and written in base64url. The hash
// never reaches a server, so static hosting sees nothing of it and no length
// limit of a server applies. Pure (no DOM), tested in tests/web/share.test.ts.
//
// Why fflate rather than lz-string: its raw deflate is the standard format (any
// zlib inflates a link's payload, for checking by hand), it compresses the float
// text of a genome better, and its streaming `Inflate` lets us feed the input in
// small chunks and stop as soon as the output passes a cap, so a decompression
// bomb costs at most one chunk's expansion. lz-string's decoder has no such
// bound: its output can grow quadratically with the link and it only returns
// once it has built all of it.
import { Inflate, deflateSync } from 'fflate';

/** A link's payload (the hash after `#`) is refused beyond this many characters. */
export const MAX_HASH_CHARS = 2 * 1024 * 1024;
/** A decompressed genome or path is refused beyond this many bytes (as a genome file is). */
export const MAX_INFLATED_BYTES = 1024 * 1024;
/** Compressed bytes fed to the inflater at a time: deflate expands at most ~1032:1, so one chunk yields at most ~1 MiB. */
export const CHUNK = 1024;

/** What a link carries: genome JSON text and, when it was following one, path JSON text. */
export interface SharePayload {
  genome: string;
  path: string | null;
}

const B64 = 'ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_';
const B64_INDEX = new Int16Array(128).fill(-1);
for (let i = 0; i < B64.length; i++) B64_INDEX[B64.charCodeAt(i)] = i;

/** Bytes as base64url without padding. */
export function toBase64Url(bytes: Uint8Array): string {
  let out = '';
  let i = 0;
  for (; i + 2 < bytes.length; i += 3) {
    const n = ((bytes[i] ?? 0) << 16) | ((bytes[i + 1] ?? 0) << 8) | (bytes[i + 2] ?? 0);
    out += `${B64[n >> 18]}${B64[(n >> 12) & 63]}${B64[(n >> 6) & 63]}${B64[n & 63]}`;
  }
  const rest = bytes.length - i;
  if (rest === 1) {
    const n = (bytes[i] ?? 0) << 16;
    out += (B64[n >> 18] ?? '') + (B64[(n >> 12) & 63] ?? '');
  } else if (rest === 2) {
    const n = ((bytes[i] ?? 0) << 16) | ((bytes[i + 1] ?? 0) << 8);
    out += (B64[n >> 18] ?? '') + (B64[(n >> 12) & 63] ?? '') + (B64[(n >> 6) & 63] ?? '');
  }
  return out;
}

/** base64url (padding allowed and ignored) as bytes; throws naming the first bad character. */
export function fromBase64Url(text: string, what: string): Uint8Array {
  const t = text.replace(/=+$/, '');
  if (t.length % 4 === 1) throw new Error(`${what} is not base64url (its length ${t.length} cannot be)`);
  const out = new Uint8Array(Math.floor((t.length * 3) / 4));
  let o = 0;
  let acc = 0;
  let bits = 0;
  for (let i = 0; i < t.length; i++) {
    const c = t.charCodeAt(i);
    const v = c < 128 ? (B64_INDEX[c] ?? -1) : -1;
    if (v < 0) throw new Error(`${what} is not base64url (character ${JSON.stringify(t[i])} at ${i})`);
    acc = (acc << 6) | v;
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out[o++] = (acc >> bits) & 0xff;
    }
  }
  return out.subarray(0, o);
}

/** Raw deflate of UTF-8 text, as base64url. */
export function packText(text: string): string {
  return toBase64Url(deflateSync(new TextEncoder().encode(text), { level: 9 }));
}

/**
 * Inflates base64url raw deflate back to text, refusing more than `cap` bytes
 * of output (checked after every chunk of input, so the work is bounded by the
 * cap), a truncated or corrupt stream, and bytes that are not UTF-8.
 */
export function unpackText(packed: string, what: string, cap = MAX_INFLATED_BYTES, stats?: { inflated: number }): string {
  const bytes = fromBase64Url(packed, what);
  if (bytes.length === 0) throw new Error(`${what} is empty`);
  const parts: Uint8Array[] = [];
  let total = 0;
  let ended = false;
  const inflater = new Inflate((chunk, final) => {
    total += chunk.length;
    if (stats) stats.inflated = total;
    if (total > cap) throw new Error(`${what} inflates to more than ${cap} bytes`);
    parts.push(chunk);
    if (final) ended = true;
  });
  try {
    for (let i = 0; i < bytes.length; i += CHUNK) {
      const end = Math.min(bytes.length, i + CHUNK);
      inflater.push(bytes.subarray(i, end), end === bytes.length);
    }
  } catch (e) {
    const m = e instanceof Error ? e.message : String(e);
    if (m.startsWith(what)) throw e;
    throw new Error(`${what} does not inflate (${m})`);
  }
  if (!ended) throw new Error(`${what} does not inflate (the stream is cut short)`);
  const all = new Uint8Array(total);
  let at = 0;
  for (const p of parts) {
    all.set(p, at);
    at += p.length;
  }
  try {
    return new TextDecoder('utf-8', { fatal: true }).decode(all);
  } catch {
    throw new Error(`${what} is not UTF-8 text`);
  }
}

/** The hash (without `#`) of a link to this creature; the genome is minified first. */
export function encodeShare(payload: SharePayload): string {
  const genome = JSON.stringify(JSON.parse(payload.genome));
  let hash = `g=${packText(genome)}`;
  if (payload.path !== null) hash += `&p=${packText(JSON.stringify(JSON.parse(payload.path)))}`;
  return hash;
}

/** Whether a location hash looks like a share link (it has a `g=`), whatever else is in it. */
export function isShareHash(hash: string): boolean {
  const h = hash.startsWith('#') ? hash.slice(1) : hash;
  return h.split('&').some((kv) => kv.startsWith('g='));
}

/**
 * Reads a share link's hash (with or without `#`): the genome's and the path's
 * JSON text, each checked to be JSON. Throws one line starting "share link:".
 * Does not check them against the schemas (the page does that next).
 */
export function decodeShare(hash: string): SharePayload {
  const h = hash.startsWith('#') ? hash.slice(1) : hash;
  if (h.length > MAX_HASH_CHARS) throw new Error(`share link: ${h.length} characters is too long (at most ${MAX_HASH_CHARS})`);
  let g: string | null = null;
  let p: string | null = null;
  for (const kv of h.split('&')) {
    if (kv.startsWith('g=')) {
      if (g !== null) throw new Error('share link: it has two genomes (g=)');
      g = kv.slice(2);
    } else if (kv.startsWith('p=')) {
      if (p !== null) throw new Error('share link: it has two paths (p=)');
      p = kv.slice(2);
    }
  }
  if (g === null) throw new Error('share link: it carries no genome (g=)');
  const genome = unpackText(g, 'share link: the genome (g)');
  const path = p === null ? null : unpackText(p, 'share link: the path (p)');
  mustBeJson(genome, 'share link: the genome (g)');
  if (path !== null) mustBeJson(path, 'share link: the path (p)');
  return { genome, path };
}

function mustBeJson(text: string, what: string): void {
  try {
    JSON.parse(text);
  } catch (e) {
    throw new Error(`${what} is not JSON (${e instanceof Error ? e.message : String(e)})`);
  }
}
