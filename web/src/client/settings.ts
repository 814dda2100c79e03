// The stage-1 settings a person can set on the page: their ranges (sim-core's
// `EvolveSettings::validate`), the defaults (the paper's), and reading them from
// the form and from the URL (`?seed=1&population=100&generations=100&steps=500
// &phase_shift=1&workers=2`, which the benchmark uses). Pure, tested in tests/web.
import type { EvolveSettings } from '../shared/protocol';
import { GENERATIONS_RANGE, MAX_STEPS, POPULATION_RANGE } from '../shared/core-types';

/**
 * The page's run: sized for a lesson, at most 2 minutes in 1 worker on a
 * 2-core laptop (README, "Evolving in the page"; BENCHMARKS.md, "The page's
 * default runs"). The paper's budget is one click away (PAPER_SETTINGS).
 */
export const DEFAULT_SETTINGS: EvolveSettings = { seed: 1, population: 30, generations: 30, steps: 500, phase_shift: false };

/** The paper's run: population 100 for 100 generations of 500 steps (the command line's defaults). */
export const PAPER_SETTINGS: EvolveSettings = { seed: 1, population: 100, generations: 100, steps: 500, phase_shift: false };

type Whole = 'seed' | 'population' | 'generations' | 'steps';

/** Inclusive ranges, as the core checks them (the seed: what a JS number holds exactly). */
export const RANGES: Record<Whole, readonly [number, number]> = {
  seed: [0, Number.MAX_SAFE_INTEGER],
  population: POPULATION_RANGE,
  generations: GENERATIONS_RANGE,
  steps: [1, MAX_STEPS],
};

/** Evaluation workers the page will start at most, whatever is asked. */
export const MAX_PAGE_WORKERS = 16;

/** A whole number in `range` from text; throws `<name>: <why>` in one line. */
export function parseWhole(text: string, name: string, range: readonly [number, number]): number {
  const t = text.trim();
  const [min, max] = range;
  if (!/^\+?[0-9]+$/.test(t)) throw new Error(`${name}: ${JSON.stringify(text)} is not a whole number`);
  const n = Number(t);
  if (!Number.isSafeInteger(n) || n < min || n > max) throw new Error(`${name}: ${t} is out of range [${min}, ${max}]`);
  return n;
}

function parseSwitch(text: string, name: string): boolean {
  const t = text.trim().toLowerCase();
  if (t === '' || t === '1' || t === 'true' || t === 'on' || t === 'yes') return true;
  if (t === '0' || t === 'false' || t === 'off' || t === 'no') return false;
  throw new Error(`${name}: ${JSON.stringify(text)} is not 1 or 0`);
}

/** The settings the form's fields hold; throws on the first bad one, naming it. */
export function settingsFromFields(fields: Record<Whole, string> & { phase_shift: boolean }): EvolveSettings {
  return {
    seed: parseWhole(fields.seed, 'seed', RANGES.seed),
    population: parseWhole(fields.population, 'population', RANGES.population),
    generations: parseWhole(fields.generations, 'generations', RANGES.generations),
    steps: parseWhole(fields.steps, 'steps', RANGES.steps),
    phase_shift: fields.phase_shift,
  };
}

export interface QuerySettings {
  /** `base` with what the query sets. */
  settings: EvolveSettings;
  /** `workers=N`: how many evaluation workers to start, or null for the default. */
  workers: number | null;
  /** One line per bad parameter (it is ignored). */
  errors: string[];
}

/** Reads the query string; bad values are reported and left out. */
export function settingsFromQuery(search: string, base: EvolveSettings = DEFAULT_SETTINGS): QuerySettings {
  const q = new URLSearchParams(search);
  const settings = { ...base };
  const errors: string[] = [];
  let workers: number | null = null;
  for (const name of ['seed', 'population', 'generations', 'steps'] as const) {
    const v = q.get(name);
    if (v === null) continue;
    try {
      settings[name] = parseWhole(v, name, RANGES[name]);
    } catch (e) {
      errors.push(`URL ${(e as Error).message}`);
    }
  }
  const phase = q.get('phase_shift') ?? q.get('phase-shift');
  if (phase !== null) {
    try {
      settings.phase_shift = parseSwitch(phase, 'phase_shift');
    } catch (e) {
      errors.push(`URL ${(e as Error).message}`);
    }
  }
  const w = q.get('workers');
  if (w !== null) {
    try {
      workers = parseWhole(w, 'workers', [1, MAX_PAGE_WORKERS]);
    } catch (e) {
      errors.push(`URL ${(e as Error).message}`);
    }
  }
  return { settings, workers, errors };
}

/**
 * How many evaluation workers: the override, else one per logical core less
 * one, left for the page (its drawing and its answers to clicks); at least 1.
 * On a 2-core Chromebook that is 1 worker: a run takes longer (BENCHMARKS.md
 * has the figures) and the page stays responsive.
 */
export function workerCount(override: number | null, hardwareConcurrency: number | undefined): number {
  const cores = Number.isFinite(hardwareConcurrency) ? Math.floor(hardwareConcurrency ?? 1) : 1;
  const n = override ?? cores - 1;
  return Math.max(1, Math.min(MAX_PAGE_WORKERS, n));
}
