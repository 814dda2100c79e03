// The share-link codec (web/src/client/share.ts): round trips, and refusals of
// broken and hostile links, each in one line and in bounded time.
import { readFileSync } from 'node:fs';
import { deflateRawSync, inflateRawSync } from 'node:zlib';
import { describe, expect, it } from 'vitest';
import {
  CHUNK,
  MAX_HASH_CHARS,
  MAX_INFLATED_BYTES,
  decodeShare,
  encodeShare,
  fromBase64Url,
  isShareHash,
  packText,
  toBase64Url,
  unpackText,
} from '../../web/src/client/share';

const read = (p: string) => readFileSync(new URL(`../../public/${p}`, import.meta.url), 'utf8');
const REFERENCE = read('creatures/reference.json');
const FOLLOWER = read('creatures/s-curve-follower.json');
const S_CURVE = read('paths/s-curve.json');

/** Raw deflate by Node's zlib, as base64url: links made by another implementation (and bombs). */
const rawPack = (bytes: Uint8Array) => toBase64Url(new Uint8Array(deflateRawSync(bytes, { level: 9 })));

/** One line, starting with "share link:". */
function refusal(hash: string): string {
  let message = '';
  try {
    decodeShare(hash);
  } catch (e) {
    message = (e as Error).message;
  }
  expect(message, `decodeShare(${hash.slice(0, 40)}...) should throw`).toMatch(/^share link: /);
  expect(message).not.toMatch(/\n/);
  return message;
}

describe('base64url', () => {
  it('round-trips every length and byte value', () => {
    for (let n = 0; n < 40; n++) {
      const bytes = Uint8Array.from({ length: n }, (_, i) => (i * 37 + n * 11) & 0xff);
      const text = toBase64Url(bytes);
      expect(text).toMatch(/^[A-Za-z0-9_-]*$/);
      expect(text).toBe(Buffer.from(bytes).toString('base64url'));
      expect([...fromBase64Url(text, 'x')]).toEqual([...bytes]);
    }
  });

  it('names the first bad character', () => {
    expect(() => fromBase64Url('abc$def', 'g')).toThrow('g is not base64url (character "$" at 3)');
    expect(() => fromBase64Url('ab+/', 'g')).toThrow(/character "\+"/);
    expect(() => fromBase64Url('abcde', 'g')).toThrow(/length 5/);
  });
});

describe('share links', () => {
  it('round-trip a genome, minified, with no path', () => {
    const hash = encodeShare({ genome: REFERENCE, path: null });
    expect(hash).toMatch(/^g=[A-Za-z0-9_-]+$/);
    expect(isShareHash(`#${hash}`)).toBe(true);
    const back = decodeShare(`#${hash}`);
    expect(back.path).toBeNull();
    expect(JSON.parse(back.genome)).toEqual(JSON.parse(REFERENCE));
    expect(back.genome).toBe(JSON.stringify(JSON.parse(REFERENCE)));
  });

  it('round-trip a follower and its path, and compress it well', () => {
    const hash = encodeShare({ genome: FOLLOWER, path: S_CURVE });
    expect(hash).toMatch(/^g=[A-Za-z0-9_-]+&p=[A-Za-z0-9_-]+$/);
    const back = decodeShare(hash);
    expect(JSON.parse(back.genome)).toEqual(JSON.parse(FOLLOWER));
    expect(JSON.parse(back.path ?? 'null')).toEqual(JSON.parse(S_CURVE));
    // Base64 of deflate: well under the minified JSON's own length.
    expect(hash.length).toBeLessThan(0.75 * JSON.stringify(JSON.parse(FOLLOWER)).length);
  });

  it('is standard raw deflate: Node inflates what the page writes, and the page reads what Node writes', () => {
    const packed = packText(REFERENCE);
    expect(inflateRawSync(Buffer.from(packed, 'base64url')).toString('utf8')).toBe(REFERENCE);
    expect(unpackText(rawPack(Buffer.from(S_CURVE)), 'p')).toBe(S_CURVE);
  });

  it('refuse a link without a genome, or with two', () => {
    expect(isShareHash('#p=abc')).toBe(false);
    expect(refusal('#p=abcd')).toBe('share link: it carries no genome (g=)');
    const g = packText(REFERENCE);
    expect(refusal(`#g=${g}&g=${g}`)).toMatch(/two genomes/);
  });

  it('refuse bad base64', () => {
    expect(refusal('#g=not*base64')).toMatch(/^share link: the genome \(g\) is not base64url \(character "\*" at 3\)$/);
    expect(refusal('#g=')).toMatch(/is empty/);
  });

  it('refuse a stream that is cut short or is not deflate', () => {
    const g = packText(REFERENCE);
    expect(refusal(`#g=${g.slice(0, Math.floor(g.length / 2))}`)).toMatch(/^share link: the genome \(g\) does not inflate/);
    expect(refusal(`#g=${toBase64Url(Uint8Array.from({ length: 300 }, (_, i) => (i * 97 + 13) & 0xff))}`)).toMatch(/does not inflate|not UTF-8|not JSON/);
  });

  it('refuse text that is not UTF-8 or not JSON', () => {
    expect(refusal(`#g=${rawPack(Uint8Array.from([0xff, 0xfe, 0x00, 0x80]))}`)).toBe('share link: the genome (g) is not UTF-8 text');
    expect(refusal(`#g=${packText('{"format": "evoswim-genome", "nodes": [')}`)).toMatch(/^share link: the genome \(g\) is not JSON \(/);
    expect(refusal(`#g=${packText(REFERENCE)}&p=${packText('[1, 2')}`)).toMatch(/^share link: the path \(p\) is not JSON/);
  });

  it('refuse a decompression bomb at the cap, having inflated no more than one chunk past it', () => {
    // 64 MiB of spaces deflate to about 64 KiB: a thousandfold bomb.
    const bomb = new Uint8Array(64 * 1024 * 1024).fill(0x20);
    const packed = rawPack(bomb);
    expect(packed.length).toBeLessThan(200_000);
    const t0 = performance.now();
    const message = refusal(`#g=${packed}`);
    const ms = performance.now() - t0;
    expect(message).toBe(`share link: the genome (g) inflates to more than ${MAX_INFLATED_BYTES} bytes`);
    expect(ms).toBeLessThan(1000);
    const stats = { inflated: 0 };
    expect(() => unpackText(packed, 'g', MAX_INFLATED_BYTES, stats)).toThrow(/inflates to more than/);
    // Deflate expands at most 1032:1, so one chunk of input past the cap is the most that was built.
    expect(stats.inflated).toBeGreaterThan(MAX_INFLATED_BYTES);
    expect(stats.inflated).toBeLessThanOrEqual(MAX_INFLATED_BYTES + 1032 * CHUNK);
    expect(stats.inflated).toBeLessThan(bomb.length / 16);
  });

  it('accept a payload just under the cap and refuse one just over', () => {
    const under = new Uint8Array(MAX_INFLATED_BYTES).fill(0x20);
    expect(unpackText(rawPack(under), 'g').length).toBe(MAX_INFLATED_BYTES);
    const over = new Uint8Array(MAX_INFLATED_BYTES + 1).fill(0x20);
    expect(() => unpackText(rawPack(over), 'g')).toThrow(/inflates to more than/);
  });

  it('refuse an overlong link before decoding it', () => {
    const t0 = performance.now();
    expect(refusal(`#g=${'A'.repeat(MAX_HASH_CHARS + 1)}`)).toMatch(/is too long/);
    expect(performance.now() - t0).toBeLessThan(200);
  });

  it('keep huge arrays within the cap (the schema refuses the rest)', () => {
    // A million-node genome is far beyond 1 MiB of JSON: refused at the cap, never parsed.
    const huge = `{"format":"evoswim-genome","version":1,"nodes":[${'{},'.repeat(1_000_000)}{}]}`;
    expect(refusal(`#g=${packText(huge)}`)).toMatch(/inflates to more than/);
  });
});
