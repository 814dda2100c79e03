// The pace of this machine, measured in a worker: a few evaluations of the run
// the page is about to start, timed. Each evaluation is the one the pool's
// workers make (eval.worker.ts): stage 1's `evaluate_json` of the first
// individuals of `new Evolution(settings)`, stage 2's `evaluate_brain` of the
// first brains of `new Training(settings, genome, path)`, after an untimed
// warm-up (the engine compiles the module's hot code as it first runs it). The simulation takes
// its fixed steps as always; the wall clock only times them, for the page's
// estimate of how long a run will take (client/estimate.ts). Apart from the
// worker scope so that tests give it fakes (tests/web/pace.test.ts).
import { errorText, type FromPace, type PaceMeasureMessage } from '../shared/protocol';
import type { EvaluateBrainFn, EvaluateFn } from './evaluator';
import { evalSettings } from './evolve-stage';

/** What the measurement needs of the wasm module (web/src/wasm.ts). */
export interface PaceDeps {
  /** `Evolution.create(settings).ask()`'s genomes and the settings JSON it runs with (the Evolution freed). */
  individuals(settingsJson: string): { genomes: string[]; settingsJson: string };
  evaluate: EvaluateFn;
  /** `Training.create(...)`: the context and the first brains' weights (the Training freed). */
  brains(settingsJson: string, genome: string, path: string): { context: string; weights: Float32Array[] };
  evaluateBrain: EvaluateBrainFn;
  /** Milliseconds, monotonic (performance.now()). */
  now(): number;
}

/** Individuals made for the measurement: the first ones warm the engine up, the rest are timed. */
export const PACE_INDIVIDUALS = 24;
/** Evaluations timed at least. */
export const PACE_MIN_EVALUATIONS = 3;
/** Untimed evaluations run first for at least this long: the engine compiles the module's hot code as it runs. */
export const PACE_WARM_UP_MS = 250;
/** Once this much wall time is spent timing (and the minimum done), the measurement ends. */
export const PACE_BUDGET_MS = 800;

/**
 * Runs `one(i)` for i = 0, 1, ... below `count`: untimed for PACE_WARM_UP_MS
 * (at least once, and leaving PACE_MIN_EVALUATIONS), then each timed, until
 * PACE_BUDGET_MS is spent. The pace is the timed evaluations' wall time over
 * their steps (their mean): what a generation of them costs. A run's later
 * generations cost more a step than these first random ones (BENCHMARKS.md,
 * "The page's default runs"), which the last run's pace, kept, then tells.
 */
function timed(count: number, steps: number, now: () => number, one: (i: number) => void): { secondsPerStep: number; evaluations: number } {
  let i = 0;
  const warm = now();
  do one(i++);
  while (i < count - PACE_MIN_EVALUATIONS && now() - warm < PACE_WARM_UP_MS);
  let n = 0;
  const start = now();
  while (i < count && (n < PACE_MIN_EVALUATIONS || now() - start < PACE_BUDGET_MS)) {
    one(i++);
    n++;
  }
  if (n === 0) throw new Error('nothing was timed');
  return { secondsPerStep: (now() - start) / 1000 / (n * steps), evaluations: n };
}

/** Answers one `pace-measure`. */
export function measurePace(deps: PaceDeps, msg: PaceMeasureMessage): FromPace {
  try {
    const steps = Math.max(1, Math.floor(msg.steps));
    const base = JSON.parse(msg.settings) as Record<string, unknown>;
    const settings = JSON.stringify({ ...base, population: PACE_INDIVIDUALS, generations: 1, steps });
    if (msg.stage === 'evolve') {
      const { genomes, settingsJson } = deps.individuals(settings);
      const e = evalSettings(settingsJson);
      const evaluate = (genome: string, n: number) => deps.evaluate(genome, n, e.dt, null, e.drag, e.physics, e.heading);
      if (genomes.length === 0) throw new Error('no individuals to time');
      const r = timed(genomes.length, steps, deps.now, (i) => evaluate(genomes[i]!, steps));
      return { type: 'pace-measured', id: msg.id, ...r };
    }
    if (msg.genome === undefined || msg.path === undefined) throw new Error('stage 2 needs a creature and a path');
    const { context, weights } = deps.brains(settings, msg.genome, msg.path);
    if (weights.length === 0) throw new Error('no brains to time');
    const r = timed(weights.length, steps, deps.now, (i) => deps.evaluateBrain(context, weights[i]!));
    return { type: 'pace-measured', id: msg.id, ...r };
  } catch (e) {
    return { type: 'pace-error', id: msg.id, message: errorText(e) };
  }
}
