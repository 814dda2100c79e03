// Stage 1 (evolving bodies) as a stage of the run coordinator (run-coordinator.ts):
// its run is an `Evolution`, one work item is a genome, and a batch
// (`eval-batch`) carries the run's evaluation settings and the generation's
// cull threshold. A failure pauses the run; continuing it retries.
import {
  assertNever,
  type DragForm,
  type EvalBatchMessage,
  type EvalItem,
  type EvalResult,
  type EvolvePhase,
  type FromEvolveCoordinator,
  type ToEvolveCoordinator,
} from '../shared/protocol';
import { RunCoordinator, type CoordinatorDeps, type GaLike, type Stage } from './run-coordinator';

/** What the coordinator needs of a stage-1 run (web/src/wasm.ts's `Evolution`). */
export interface EvolutionLike extends GaLike {
  ask(): EvalItem[];
  cullThreshold(): number | undefined;
  population(): number;
  settingsJson(): string;
  championEvaluationJson(): string | null;
}

/** What a run's settings fix for every batch: `steps`, `dt`, and the `drag_form` (other than the default), physics and heading window, if given. */
type EvalSettings = Pick<EvalBatchMessage, 'steps' | 'dt' | 'drag' | 'physics' | 'heading'>;

export interface EvolveTypes {
  ga: EvolutionLike;
  create: (settingsJson: string) => EvolutionLike;
  item: EvalItem;
  fixed: EvalSettings;
  /** The fixed settings and this generation's cull threshold. */
  plan: EvalSettings & { cull: number | null };
  toCoordinator: ToEvolveCoordinator;
  fromCoordinator: FromEvolveCoordinator;
  batch: EvalBatchMessage;
  phase: EvolvePhase;
}

export type EvolveDeps = CoordinatorDeps<EvolveTypes>;

/** The evaluation settings of a settings JSON (`Evolution.settings_json()`). */
export function evalSettings(settingsJson: string): EvalSettings {
  const s = JSON.parse(settingsJson) as { steps?: unknown; dt?: unknown; drag_form?: unknown; physics?: unknown; heading_window?: unknown };
  if (typeof s.steps !== 'number' || typeof s.dt !== 'number') throw new Error('settings: no steps or dt');
  return {
    steps: s.steps,
    dt: s.dt,
    ...(s.drag_form === 'printed' ? { drag: 'printed' as DragForm } : {}),
    ...(s.physics !== undefined ? { physics: JSON.stringify(s.physics) } : {}),
    ...(typeof s.heading_window === 'number' ? { heading: s.heading_window } : {}),
  };
}

/** `[{"index": i, "evaluation": <the evaluation JSON as the worker sent it>}]`, floats untouched. */
export function resultsJson(results: readonly EvalResult[]): string {
  return `[${results.map((r) => `{"index":${r.index},"evaluation":${r.evaluation}}`).join(',')}]`;
}

export const evolveStage: Stage<EvolveTypes> = {
  command(msg) {
    switch (msg.type) {
      case 'evolve-start':
        return { kind: 'begin', during: 'start', workers: msg.workers, watch: msg.watch === true, make: (d) => d.create(JSON.stringify(msg.settings)) };
      case 'evolve-resume':
        return { kind: 'begin', during: 'resume', workers: msg.workers, watch: msg.watch === true, make: (d) => d.restore(msg.state) };
      case 'evolve-watch':
        return { kind: 'watch', watch: msg.watch };
      case 'evolve-watched':
        return { kind: 'watched', generation: msg.generation };
      case 'evolve-pause':
        return { kind: 'pause' };
      case 'evolve-continue':
        return { kind: 'continue' };
      case 'pool-fault':
        return { kind: 'fault', worker: msg.worker, fault: msg.fault };
      default:
        return assertNever(msg);
    }
  },
  failure: 'pause',
  readyProgress: true,
  phase: (phase) => (phase === 'halted' ? 'paused' : phase),
  open: (ga) => evalSettings(ga.settingsJson()),
  items: (ga) => ga.ask(),
  plan: (ga, fixed) => ({ ...fixed, cull: ga.cullThreshold() ?? null }),
  steps: (plan) => plan.steps,
  batch: (_ga, { steps, dt, cull, drag, physics, heading }, batch, items) => ({
    type: 'eval-batch',
    batch,
    steps,
    dt,
    cull,
    ...(drag ? { drag } : {}),
    ...(physics !== undefined ? { physics } : {}),
    ...(heading !== undefined ? { heading } : {}),
    items,
  }),
  resultsJson,
  progress: (progress, phase) => ({ type: 'evolve-progress', ...progress, phase }),
  snapshot: (snapshot, ga) => ({
    type: 'evolve-snapshot',
    ...snapshot,
    population: ga.population(),
    settings: ga.settingsJson(),
    championEvaluation: ga.championEvaluationJson(),
  }),
  error: (during, message, workers) => ({ type: 'evolve-error', during, message, workers }),
  words: {
    begin: (_during, text) => text,
    halted: '; the run is paused',
    noneLeft: '; the run is paused (continue it to try new workers)',
    told: 'an evaluation could not be told',
    handedOut: 'a genome could not be handed out',
  },
};

/** Stage 1's coordinator: the run coordinator over `evolveStage`. */
export class EvolveCoordinator extends RunCoordinator<EvolveTypes> {
  constructor(deps: EvolveDeps) {
    super(evolveStage, deps);
  }
}
