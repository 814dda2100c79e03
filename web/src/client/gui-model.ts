// The settings panel's values (gui.ts draws them with lil-gui): the paper's
// defaults, what of them goes into a run's settings JSON, and reading them back
// from the URL and from localStorage. Pure, tested in tests/web/gui-model.test.ts;
// tests/wasm/gui-model.test.ts checks the defaults against sim-core's and that the
// core accepts what this module sends.
//
// Field names are sim-core's (`EvolveSettings`, `GenerationRanges`,
// `MutationRates`, `TrainSettings`), so the JSON goes to the core unchanged and a
// downloaded file works with `evoswim evolve --settings FILE`. The types, the
// paper's values and the caps come from the core (shared/core-types.ts,
// generated from the Rust by `npm run types`), not from a copy.
import {
  EVOLVE_DEFAULTS,
  MAX_HEADING_WINDOW,
  MUSCLE_STRESS_RANGE,
  MUSCLE_TIME_RANGE,
  RANGE_CAPS as CORE_RANGE_CAPS,
  TRAIN_DEFAULTS,
  type GenerationRanges,
  type MutationRates,
} from '../shared/core-types';
import type { DragForm } from '../shared/protocol';

export type { DragForm };

/**
 * How the page integrates the body (sim-core `Integrator`): 'adaptive', the
 * converged default (error-controlled steps under each 0.05 s), or 'paper', one
 * first-order step of 0.05 s as the paper's ODE took (kept so a class can see the
 * difference: the same creature swims differently, because that step is not the
 * water's).
 */
export type PhysicsChoice = 'adaptive' | 'paper';

/** sim-core `GenerationRanges`: each `[min, max]`. */
export type Ranges = GenerationRanges;

/** sim-core `MutationRates`. */
export type Mutation = MutationRates;

/** Everything the settings panel holds (the seed lives in the stage-1 form). */
export interface GuiSettings {
  elite_fraction: number;
  copy_rate: number;
  crossover_rate: number;
  graft_rate: number;
  random_rate: number;
  fitter_probability: number;
  mutation: Mutation;
  ranges: Ranges;
  drag_form: DragForm;
  physics: PhysicsChoice;
  /** sim-core `Muscle`: peak stress (Pa) and time constant (s). */
  muscle_stress: number;
  muscle_time: number;
  /** Equation 10's heading window (s; 0: the previous step, as printed). */
  heading_window: number;
  k1: number;
  k2: number;
  k3: number;
}

/** f32 pi as sim-core writes it (Table 1's angle ranges end there). */
export const PI_F32 = CORE_RANGE_CAPS.theta[1];

/** A fresh `[min, max]` (the panel edits its own). */
function pair([lo, hi]: readonly [number, number]): [number, number] {
  return [lo, hi];
}

/** The integrator of the core's default physics, as the panel's choice. */
function physicsChoice(integrator: string): PhysicsChoice {
  if (integrator === 'adaptive' || integrator === 'paper') return integrator;
  throw new Error(`sim-core's default integrator ${JSON.stringify(integrator)} is not one the panel offers`);
}

/**
 * The paper's values: Table 1 (ranges, k1 k2 k3), section 8 (elites 20%,
 * copy 30% with the fitter at 90%, crossover 30%, grafting 30%, random 10%);
 * where the paper is silent, sim-core's defaults (mutation rates, DOF per joint,
 * scale factors) and the consistent drag form. All read from sim-core's
 * `EvolveSettings::default()` and `TrainSettings::default()`.
 */
export const PAPER: Readonly<GuiSettings> = Object.freeze({
  elite_fraction: EVOLVE_DEFAULTS.elite_fraction,
  copy_rate: EVOLVE_DEFAULTS.copy_rate,
  crossover_rate: EVOLVE_DEFAULTS.crossover_rate,
  graft_rate: EVOLVE_DEFAULTS.graft_rate,
  random_rate: EVOLVE_DEFAULTS.random_rate,
  fitter_probability: EVOLVE_DEFAULTS.fitter_probability,
  mutation: Object.freeze({ ...EVOLVE_DEFAULTS.mutation }) as Mutation,
  ranges: Object.freeze(
    Object.fromEntries(Object.entries(EVOLVE_DEFAULTS.ranges).map(([k, v]) => [k, pair(v)])),
  ) as Ranges,
  drag_form: EVOLVE_DEFAULTS.drag_form,
  physics: physicsChoice(EVOLVE_DEFAULTS.physics.integrator),
  muscle_stress: EVOLVE_DEFAULTS.physics.muscle.stress,
  muscle_time: EVOLVE_DEFAULTS.physics.muscle.time_constant,
  heading_window: EVOLVE_DEFAULTS.heading_window,
  k1: TRAIN_DEFAULTS.k1,
  k2: TRAIN_DEFAULTS.k2,
  k3: TRAIN_DEFAULTS.k3,
}) as GuiSettings;

/** The panel's bounds of the physics numbers (the core's: sim-core `mass::MUSCLE_*_RANGE`, `fitness::MAX_HEADING_WINDOW`). */
export const PHYSICS_CAPS = {
  muscle_stress: { cap: pair(MUSCLE_STRESS_RANGE), step: 1e4 },
  muscle_time: { cap: pair(MUSCLE_TIME_RANGE), step: 0.005 },
  heading_window: { cap: [0, MAX_HEADING_WINDOW] as [number, number], step: 0.5 },
} as const;
export const PHYSICS_KEYS = ['muscle_stress', 'muscle_time', 'heading_window'] as const;

/** sim-core `PhysicsSettings` of these values, as the core reads it. */
export function physicsSettings(s: Readonly<GuiSettings>) {
  return { integrator: s.physics, muscle: { stress: s.muscle_stress, time_constant: s.muscle_time } };
}

/** The flags `evoswim swim` needs to run the creature shown in this water ('' for the defaults). */
export function swimFlags(s: Readonly<GuiSettings>): string {
  let f = '';
  if (s.drag_form === 'printed') f += ' --printed';
  if (s.physics === 'paper') f += ' --physics paper';
  if (!sameNumber(s.muscle_stress, PAPER.muscle_stress)) f += ` --muscle-stress ${s.muscle_stress}`;
  if (!sameNumber(s.muscle_time, PAPER.muscle_time)) f += ` --muscle-time ${s.muscle_time}`;
  if (!sameNumber(s.heading_window, PAPER.heading_window)) f += ` --heading-window ${s.heading_window}`;
  return f;
}

/** The water of the creature shown: the drag form, the physics (`PhysicsSettings` JSON text) and the heading window. */
export function water(s: Readonly<GuiSettings>): { drag: DragForm; physics: string; heading: number } {
  return { drag: s.drag_form, physics: JSON.stringify(physicsSettings(s)), heading: s.heading_window };
}

export const RATE_KEYS = ['elite_fraction', 'copy_rate', 'crossover_rate', 'graft_rate', 'random_rate', 'fitter_probability'] as const;
export const BREEDING_KEYS = ['copy_rate', 'crossover_rate', 'graft_rate', 'random_rate'] as const;
export const MUTATION_KEYS = Object.keys(PAPER.mutation) as (keyof Mutation)[];
export const RANGE_KEYS = Object.keys(PAPER.ranges) as (keyof Ranges)[];
export const K_KEYS = ['k1', 'k2', 'k3'] as const;

/**
 * The hard caps of each range (sim-core `GenerationRanges::CAPS`, which every
 * genome is validated against), the step of its controls and whether it counts
 * things.
 */
export const RANGE_CAPS: Record<keyof Ranges, { cap: [number, number]; step: number; whole: boolean; unit: string }> = {
  body_parts: { cap: pair(CORE_RANGE_CAPS.body_parts), step: 1, whole: true, unit: '' },
  length: { cap: pair(CORE_RANGE_CAPS.length), step: 0.01, whole: false, unit: 'm' },
  radius: { cap: pair(CORE_RANGE_CAPS.radius), step: 0.01, whole: false, unit: 'm' },
  theta: { cap: pair(CORE_RANGE_CAPS.theta), step: 0.01, whole: false, unit: 'rad' },
  phi: { cap: pair(CORE_RANGE_CAPS.phi), step: 0.01, whole: false, unit: 'rad' },
  delta: { cap: pair(CORE_RANGE_CAPS.delta), step: 0.01, whole: false, unit: 'rad' },
  cycle_duration: { cap: pair(CORE_RANGE_CAPS.cycle_duration), step: 0.01, whole: false, unit: 's' },
  control_points: { cap: pair(CORE_RANGE_CAPS.control_points), step: 1, whole: true, unit: '' },
  dofs: { cap: pair(CORE_RANGE_CAPS.dofs), step: 1, whole: true, unit: '' },
  scale: { cap: pair(CORE_RANGE_CAPS.scale), step: 0.01, whole: false, unit: '×' },
};

/** The largest k the panel offers (the core takes up to `K_MAX`, 100). */
export const K_PANEL_MAX = 10;

/** A deep copy (the panel edits its own). */
export function copySettings(s: Readonly<GuiSettings>): GuiSettings {
  const ranges = {} as Ranges;
  for (const k of RANGE_KEYS) ranges[k] = [s.ranges[k][0], s.ranges[k][1]];
  return { ...s, mutation: { ...s.mutation }, ranges };
}

/** The part of sim-core `EvolveSettings` the panel sets (merged over the form's seed, population...). */
export function evolveExtras(s: Readonly<GuiSettings>) {
  const c = copySettings(s);
  return {
    elite_fraction: c.elite_fraction,
    copy_rate: c.copy_rate,
    crossover_rate: c.crossover_rate,
    graft_rate: c.graft_rate,
    random_rate: c.random_rate,
    fitter_probability: c.fitter_probability,
    mutation: c.mutation,
    ranges: c.ranges,
    drag_form: c.drag_form,
    physics: physicsSettings(c),
    heading_window: c.heading_window,
  };
}

/** The part of sim-core `TrainSettings` the panel sets. */
export function trainExtras(s: Readonly<GuiSettings>) {
  return { k1: s.k1, k2: s.k2, k3: s.k3, drag_form: s.drag_form, physics: physicsSettings(s) };
}

/** The breeding rates as shares of their sum (sim-core normalises them so), or null when they add to 0. */
export function breedingShares(s: Readonly<GuiSettings>): Record<(typeof BREEDING_KEYS)[number], number> | null {
  const sum = BREEDING_KEYS.reduce((a, k) => a + s[k], 0);
  if (!(sum > 0)) return null;
  return { copy_rate: s.copy_rate / sum, crossover_rate: s.crossover_rate / sum, graft_rate: s.graft_rate / sum, random_rate: s.random_rate / sum };
}

function sameNumber(a: number, b: number): boolean {
  return a === b || Math.abs(a - b) <= 1e-7 * Math.max(1, Math.abs(a), Math.abs(b));
}

/** True when every value is the paper's. */
export function isPaper(s: Readonly<GuiSettings>): boolean {
  return Object.keys(queryParams(s)).length === 0;
}

/** The URL query parameters of the values that differ from the paper's (`ranges.radius=0.1,0.2`, `mutation.step=0.2`, `k1=0.5`, `drag_form=printed`). */
export function queryParams(s: Readonly<GuiSettings>): Record<string, string> {
  const out: Record<string, string> = {};
  for (const k of [...RATE_KEYS, ...K_KEYS, ...PHYSICS_KEYS]) if (!sameNumber(s[k], PAPER[k])) out[k] = String(s[k]);
  if (s.physics !== PAPER.physics) out.physics = s.physics;
  for (const k of MUTATION_KEYS) if (!sameNumber(s.mutation[k], PAPER.mutation[k])) out[`mutation.${k}`] = String(s.mutation[k]);
  for (const k of RANGE_KEYS) {
    const [lo, hi] = s.ranges[k];
    if (!sameNumber(lo, PAPER.ranges[k][0]) || !sameNumber(hi, PAPER.ranges[k][1])) out[`ranges.${k}`] = `${lo},${hi}`;
  }
  if (s.drag_form !== PAPER.drag_form) out.drag_form = s.drag_form;
  return out;
}

function parseNumber(text: string, name: string): number {
  const t = text.trim();
  const x = t === '' ? NaN : Number(t);
  if (!Number.isFinite(x)) throw new Error(`${name}: ${JSON.stringify(text)} is not a number`);
  return x;
}

function parsePair(text: string, name: string): [number, number] {
  const parts = text.split(',');
  if (parts.length !== 2) throw new Error(`${name}: ${JSON.stringify(text)} is not two numbers MIN,MAX`);
  return [parseNumber(parts[0] ?? '', name), parseNumber(parts[1] ?? '', name)];
}

function parsePhysics(text: string, name: string): PhysicsChoice {
  const t = text.trim().toLowerCase();
  if (t === 'adaptive' || t === 'paper') return t;
  throw new Error(`${name}: ${JSON.stringify(text)} is neither adaptive nor paper`);
}

function parseDrag(text: string, name: string): DragForm {
  const t = text.trim().toLowerCase();
  if (t === 'consistent' || t === 'printed') return t;
  throw new Error(`${name}: ${JSON.stringify(text)} is neither consistent nor printed`);
}

/**
 * `base` with what the URL query sets (the names of `queryParams`); bad values
 * are reported, one line each, and left out. Whether the values make sense
 * together (min below max, within the caps) is the core's to say.
 */
export function settingsFromQuery(search: string, base: Readonly<GuiSettings> = PAPER): { settings: GuiSettings; errors: string[] } {
  const q = new URLSearchParams(search);
  const s = copySettings(base);
  const errors: string[] = [];
  const take = (name: string, set: (v: string) => void) => {
    const v = q.get(name);
    if (v === null) return;
    try {
      set(v);
    } catch (e) {
      errors.push(`URL ${(e as Error).message}`);
    }
  };
  for (const k of [...RATE_KEYS, ...K_KEYS, ...PHYSICS_KEYS]) take(k, (v) => (s[k] = parseNumber(v, k)));
  take('physics', (v) => (s.physics = parsePhysics(v, 'physics')));
  for (const k of MUTATION_KEYS) take(`mutation.${k}`, (v) => (s.mutation[k] = parseNumber(v, `mutation.${k}`)));
  for (const k of RANGE_KEYS) take(`ranges.${k}`, (v) => (s.ranges[k] = parsePair(v, `ranges.${k}`)));
  take('drag_form', (v) => (s.drag_form = parseDrag(v, 'drag_form')));
  return { settings: s, errors };
}

/** The localStorage key of the panel's values. */
export const STORAGE_KEY = 'evoswim.settings';
const STORAGE_VERSION = 1;

/** The text to store. */
export function storedText(s: Readonly<GuiSettings>): string {
  return JSON.stringify({ version: STORAGE_VERSION, settings: s });
}

/** Values read back from storage: each field that is there and well formed, the paper's for the rest. */
export function settingsFromStored(text: string | null): GuiSettings {
  const s = copySettings(PAPER);
  if (text === null) return s;
  let v: unknown;
  try {
    v = JSON.parse(text);
  } catch {
    return s;
  }
  const o = (v as { version?: unknown; settings?: unknown } | null) ?? {};
  if (o.version !== STORAGE_VERSION || typeof o.settings !== 'object' || o.settings === null) return s;
  const got = o.settings as Record<string, unknown>;
  const num = (x: unknown): x is number => typeof x === 'number' && Number.isFinite(x);
  for (const k of [...RATE_KEYS, ...K_KEYS, ...PHYSICS_KEYS]) if (num(got[k])) s[k] = got[k];
  if (got.physics === 'adaptive' || got.physics === 'paper') s.physics = got.physics;
  const m = (got.mutation ?? {}) as Record<string, unknown>;
  for (const k of MUTATION_KEYS) if (num(m[k])) s.mutation[k] = m[k];
  const r = (got.ranges ?? {}) as Record<string, unknown>;
  for (const k of RANGE_KEYS) {
    const p = r[k];
    if (Array.isArray(p) && p.length === 2 && num(p[0]) && num(p[1])) s.ranges[k] = [p[0], p[1]];
  }
  if (got.drag_form === 'consistent' || got.drag_form === 'printed') s.drag_form = got.drag_form;
  return s;
}
