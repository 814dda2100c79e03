// The gallery's data, apart from the DOM: the shipped manifest (public/gallery.json)
// and what a creature's provenance says about how it was made. Pure, tested in
// tests/web/gallery-model.test.ts.

export const GALLERY_FORMAT = 'evoswim-gallery';
export const GALLERY_VERSION = 1;

/** One shipped creature. */
export interface GalleryItem {
  /** Stable name, also `?creature=<id>` in the URL. */
  id: string;
  /** The genome file, relative to the site (e.g. `creatures/swimmer-seed8.json`). */
  file: string;
  name: string;
  /** A swimmer swims straight; a follower swims its `path` with its brain on. */
  kind: 'swimmer' | 'follower';
  /** A follower's path file, relative to the site (e.g. `paths/s-curve.json`). */
  path: string | null;
  about: string;
  /** The command that made it (the file's own provenance wins when it has one). */
  madeBy: string;
}

export interface Gallery {
  /** The item shown on load. */
  defaultId: string;
  items: GalleryItem[];
}

const ID = /^[a-z0-9][a-z0-9-]{0,63}$/;
/** A relative file under the site: no scheme, no `..`, no leading slash. */
const FILE = /^(?:[a-z0-9_-]+\/)*[a-z0-9_.-]+\.json$/i;

function str(o: Record<string, unknown>, key: string, at: string): string {
  const v = o[key];
  if (typeof v !== 'string' || v.trim() === '') throw new Error(`gallery.json: ${at}.${key} is not a non-empty string`);
  return v;
}

/** Reads public/gallery.json; throws one line naming the field. */
export function parseGallery(text: string): Gallery {
  let v: unknown;
  try {
    v = JSON.parse(text);
  } catch (e) {
    throw new Error(`gallery.json: not valid JSON (${e instanceof Error ? e.message : String(e)})`);
  }
  if (typeof v !== 'object' || v === null || Array.isArray(v)) throw new Error('gallery.json: not a JSON object');
  const o = v as Record<string, unknown>;
  if (o['format'] !== GALLERY_FORMAT) throw new Error(`gallery.json: format is ${JSON.stringify(o['format'])}, not "${GALLERY_FORMAT}"`);
  if (o['version'] !== GALLERY_VERSION) throw new Error(`gallery.json: version ${JSON.stringify(o['version'])} is not supported (this page reads ${GALLERY_VERSION})`);
  const list = o['items'];
  if (!Array.isArray(list) || list.length === 0 || list.length > 100) throw new Error('gallery.json: items is not a list of 1 to 100 creatures');
  const seen = new Set<string>();
  const items = list.map((raw, i): GalleryItem => {
    const at = `items[${i}]`;
    if (typeof raw !== 'object' || raw === null) throw new Error(`gallery.json: ${at} is not an object`);
    const r = raw as Record<string, unknown>;
    const id = str(r, 'id', at);
    if (!ID.test(id)) throw new Error(`gallery.json: ${at}.id ${JSON.stringify(id)} is not lower-case letters, digits and dashes`);
    if (seen.has(id)) throw new Error(`gallery.json: ${at}.id ${JSON.stringify(id)} is used twice`);
    seen.add(id);
    const file = str(r, 'file', at);
    if (!FILE.test(file) || file.includes('..')) throw new Error(`gallery.json: ${at}.file ${JSON.stringify(file)} is not a relative .json file`);
    const kind = r['kind'];
    if (kind !== 'swimmer' && kind !== 'follower') throw new Error(`gallery.json: ${at}.kind is ${JSON.stringify(kind)}, not "swimmer" or "follower"`);
    let path: string | null = null;
    if (kind === 'follower') {
      path = str(r, 'path', at);
      if (!FILE.test(path) || path.includes('..')) throw new Error(`gallery.json: ${at}.path ${JSON.stringify(path)} is not a relative .json file`);
    }
    return { id, file, name: str(r, 'name', at), kind, path, about: str(r, 'about', at), madeBy: str(r, 'made_by', at) };
  });
  const defaultId = typeof o['default'] === 'string' ? o['default'] : (items[0]?.id ?? '');
  if (!seen.has(defaultId)) throw new Error(`gallery.json: default ${JSON.stringify(defaultId)} is not one of the items`);
  return { defaultId, items };
}

/** How a creature was made, from its provenance (falling back on the manifest). */
export interface Origin {
  /** The seed of the run that made it (a follower's: the training seed). */
  seed: number | null;
  /** The command that made it. */
  madeBy: string;
  /** e.g. "evolved (stage 1)", "trained (stage 2)", "random". */
  how: string;
}

function record(v: unknown): Record<string, unknown> | null {
  return typeof v === 'object' && v !== null && !Array.isArray(v) ? (v as Record<string, unknown>) : null;
}

function seedOf(p: Record<string, unknown> | null): number | null {
  if (!p) return null;
  const s = p['seed'];
  if (typeof s === 'number' && Number.isSafeInteger(s)) return s;
  const settings = record(p['settings']);
  const t = settings?.['seed'];
  return typeof t === 'number' && Number.isSafeInteger(t) ? t : null;
}

function howFrom(command: string): string {
  if (/^evoswim train\b/.test(command)) return 'trained (stage 2)';
  if (/^evoswim evolve\b/.test(command)) return 'evolved (stage 1)';
  if (/^evoswim random\b/.test(command)) return 'random';
  if (/stage 2/.test(command)) return 'trained in the page (stage 2)';
  if (/stage 1/.test(command)) return 'evolved in the page (stage 1)';
  return 'made by';
}

/**
 * What a genome's `provenance` says of how it was made: the stage-2 record when
 * there is one (a follower), else the top level; the manifest's command when the
 * file has none.
 */
export function originOf(provenance: unknown, fallbackMadeBy: string | null): Origin {
  const p = record(provenance);
  const stage2 = record(p?.['stage2']);
  const rec = stage2 ?? p;
  const made = rec?.['made_by'];
  const madeBy = typeof made === 'string' && made.trim() !== '' ? made : (fallbackMadeBy ?? '');
  const seed = stage2 ? seedOf(stage2) : seedOf(p);
  return { seed, madeBy, how: madeBy ? howFrom(madeBy) : 'unknown origin' };
}

/** The provenance of genome JSON text, or null (not JSON, or none). */
export function provenanceOf(genomeJson: string): unknown {
  try {
    return record(JSON.parse(genomeJson))?.['provenance'] ?? null;
  } catch {
    return null;
  }
}
