// Genome files in and out of the page, apart from the DOM: the JSON Schema check
// (public/schema/genome.schema.json, compiled by Ajv when the page is built, by
// web/build/schema-validators.ts, so the page needs no eval), the version check, and the genome written on export with the page's
// provenance. The wasm validator (the simulation worker's load) checks the rest,
// e.g. that every edge names an existing node. Pure, tested in
// tests/web/genome-file.test.ts.
import type { ErrorObject } from 'ajv';
import * as validators from 'virtual:schema-validators';

/** A genome file is refused beyond this size, before it is read. */
export const MAX_GENOME_BYTES = 1024 * 1024;
export const GENOME_FORMAT = 'evoswim-genome';
/** The genome versions this page reads. */
export const SUPPORTED_VERSIONS: readonly number[] = [1];

/** An Ajv error in one line: the JSON pointer of the value, then what is wrong with it. */
export function describeAjvError(e: ErrorObject): string {
  const at = e.instancePath === '' ? '(the top level)' : e.instancePath;
  let message = e.message ?? 'is invalid';
  const p = e.params as Record<string, unknown>;
  // Ajv counts Infinity (JSON's 1e999) as no number at all; say what it is.
  if (e.keyword === 'type' && typeof e.data === 'number' && !Number.isFinite(e.data)) message = 'must be a finite number (it is too large to be one)';
  if (e.keyword === 'additionalProperties' && typeof p['additionalProperty'] === 'string') message += ` (${JSON.stringify(p['additionalProperty'])})`;
  if (e.keyword === 'const' && 'allowedValue' in p) message += ` ${JSON.stringify(p['allowedValue'])}`;
  if (e.keyword === 'enum' && Array.isArray(p['allowedValues'])) message += ` ${JSON.stringify(p['allowedValues'])}`;
  return `${at} ${message}`;
}

/** Size in MiB for a message. */
function mib(bytes: number): string {
  return `${(bytes / (1024 * 1024)).toFixed(bytes < 10 * 1024 * 1024 ? 2 : 0)} MiB`;
}

/** Refuses a file larger than MAX_GENOME_BYTES before it is read; throws `<name>: ...`. */
export function checkFileSize(name: string, bytes: number): void {
  if (bytes > MAX_GENOME_BYTES) throw new Error(`${name}: ${mib(bytes)} is too big for a genome (at most ${mib(MAX_GENOME_BYTES)})`);
}

/**
 * Checks genome JSON text against the format, the supported versions and the
 * schema; returns the parsed genome. Throws one line, `<name>: <what is wrong>`.
 */
export function checkGenomeText(text: string, name: string): Record<string, unknown> {
  if (text.length > MAX_GENOME_BYTES) throw new Error(`${name}: ${mib(text.length)} is too big for a genome (at most ${mib(MAX_GENOME_BYTES)})`);
  let value: unknown;
  try {
    value = JSON.parse(text);
  } catch (e) {
    throw new Error(`${name}: not valid JSON (${e instanceof Error ? e.message : String(e)})`);
  }
  if (typeof value !== 'object' || value === null || Array.isArray(value)) throw new Error(`${name}: not a genome (expected a JSON object)`);
  const o = value as Record<string, unknown>;
  if (o['format'] !== GENOME_FORMAT) throw new Error(`${name}: format is ${JSON.stringify(o['format']) ?? 'missing'}, not "${GENOME_FORMAT}"`);
  const v = o['version'];
  if (typeof v !== 'number' || !SUPPORTED_VERSIONS.includes(v)) {
    const which = SUPPORTED_VERSIONS.length === 1 ? `version ${SUPPORTED_VERSIONS[0]}` : `versions ${SUPPORTED_VERSIONS.join(', ')}`;
    throw new Error(`${name}: version ${JSON.stringify(v) ?? 'missing'} is not supported; this page reads genome ${which}`);
  }
  const validate = validators.genome;
  if (!validate(value)) {
    const first = validate.errors?.[0];
    throw new Error(`${name}: ${first ? describeAjvError(first) : 'does not match the genome schema'}`);
  }
  return o;
}

/** Checks path JSON text against public/schema/path.schema.json; throws `<name>: ...`. */
export function checkPathText(text: string, name: string): void {
  let value: unknown;
  try {
    value = JSON.parse(text);
  } catch (e) {
    throw new Error(`${name}: not valid JSON (${e instanceof Error ? e.message : String(e)})`);
  }
  const validate = validators.path;
  if (!validate(value)) {
    const first = validate.errors?.[0];
    throw new Error(`${name}: ${first ? describeAjvError(first) : 'does not match the path schema'}`);
  }
}

/** A number for a file: finite, or null (JSON has no NaN; a blown-up run must not write one). */
export function finiteOrNull(x: number | null | undefined): number | null {
  return typeof x === 'number' && Number.isFinite(x) ? x : null;
}

/** What the page measured of the creature shown, recorded in an exported genome's provenance. */
export interface Measured {
  /** 'swim': straight swimming, as `evoswim swim`; 'follow': on a path, as `evoswim follow`. */
  mode: 'swim' | 'follow';
  steps: number;
  dt: number;
  distance: number;
  fitness: number;
  blewUp: boolean;
  /** The water's hemisphere torque the run used (the settings panel's); absent: the default, 'consistent'. */
  drag?: 'consistent' | 'printed';
  /** `evoswim swim` flags for the physics and water it was measured in (settings panel), '' for the defaults. */
  flags?: string;
  /** Following: the path's name, how far along (0 to 1) and the mean distance to it. */
  path?: string | null;
  progress?: number;
  meanDmin?: number;
}

/** Where the creature shown came from, for the provenance (e.g. "gallery: swimmer-seed8"). */
export interface ExportContext {
  source: string;
  measured: Measured;
  /** ISO time of the export. */
  when: string;
}

/**
 * The genome JSON to download: the genome as shown, its provenance kept (made_by,
 * seed, settings...) and a `page` record added: where it came from and what the
 * page measured (steps, dt, distance, fitness, blew_up) so `evoswim swim
 * --creature FILE --steps N` can check it. No NaN or Infinity is written.
 */
export function exportGenome(genomeJson: string, ctx: ExportContext): string {
  const g = JSON.parse(genomeJson) as Record<string, unknown>;
  const old = g['provenance'];
  const provenance: Record<string, unknown> = typeof old === 'object' && old !== null && !Array.isArray(old) ? { ...(old as Record<string, unknown>) } : {};
  const m = ctx.measured;
  const measured: Record<string, unknown> = {
    mode: m.mode,
    steps: m.steps,
    dt: m.dt,
    distance: finiteOrNull(m.distance),
    fitness: finiteOrNull(m.fitness),
    blew_up: m.blewUp || !Number.isFinite(m.distance) || !Number.isFinite(m.fitness),
  };
  if (m.drag) measured['drag'] = m.drag;
  if (m.mode === 'follow') {
    measured['path'] = m.path ?? null;
    measured['progress'] = finiteOrNull(m.progress);
    measured['mean_dmin'] = finiteOrNull(m.meanDmin);
  }
  const check =
    m.mode === 'swim'
      ? `evoswim swim --creature FILE --steps ${m.steps} --dt ${m.dt}${m.flags ?? (m.drag === 'printed' ? ' --printed' : '')}`
      : `evoswim follow --creature FILE --path ${m.path ?? 'PATH'} --steps ${m.steps}`;
  provenance['page'] = { exported_by: 'evoswim page', exported_at: ctx.when, source: ctx.source, measured, check_with: check };
  g['provenance'] = provenance;
  return `${JSON.stringify(g, null, 2)}\n`;
}

/** The genome with its provenance removed, as canonical JSON: two genomes are the same creature when these match. */
export function withoutProvenance(genomeJson: string): string {
  const g = JSON.parse(genomeJson) as Record<string, unknown>;
  delete g['provenance'];
  return JSON.stringify(g);
}

/** A file name for a download: letters, digits, dashes. */
export function fileSlug(name: string): string {
  const s = name
    .toLowerCase()
    .replace(/\.json$/, '')
    .replace(/[^a-z0-9]+/g, '-')
    .replace(/^-+|-+$/g, '')
    .slice(0, 60);
  return s || 'creature';
}
