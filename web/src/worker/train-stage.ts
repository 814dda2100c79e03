// Stage 2 (training a brain to follow a path) as a stage of the run coordinator
// (run-coordinator.ts): its run is a `Training`, one work item is a brain (by
// index; its weights are read as it is handed out), and a batch
// (`eval-brains`) carries the generation's context (`Training.context_json()`,
// read again every generation because its checktime changes). A failure stops
// the run.
import {
  assertNever,
  type EvalBrainsMessage,
  type EvalResult,
  type FromTrainCoordinator,
  type TrainPhase,
  type ToTrainCoordinator,
} from '../shared/protocol';
import { RunCoordinator, type CoordinatorDeps, type GaLike, type Stage } from './run-coordinator';

/** What the coordinator needs of a stage-2 run (web/src/wasm.ts's `Training`). */
export interface TrainingLike extends GaLike {
  ask(): number[];
  /** Throws an Error with a one-line message for an index outside the population. */
  weights(index: number): Float32Array;
  contextJson(): string;
}

export interface TrainTypes {
  ga: TrainingLike;
  /** A new run from settings JSON, a genome and a path (JSON); throws (bad settings, genome or path). */
  create: (settingsJson: string, genome: string, path: string) => TrainingLike;
  item: { index: number };
  fixed: undefined;
  /** The generation's context and the steps a brain is evaluated for in it. */
  plan: { context: string; steps: number };
  toCoordinator: ToTrainCoordinator;
  fromCoordinator: FromTrainCoordinator;
  batch: EvalBrainsMessage;
  phase: TrainPhase;
}

export type TrainDeps = CoordinatorDeps<TrainTypes>;

/** Steps a brain is evaluated for in `context` (the watchdog's measure of work); 1 when the context cannot say. */
function contextSteps(context: string): number {
  try {
    const steps = (JSON.parse(context) as { settings?: { steps?: unknown } }).settings?.steps;
    return typeof steps === 'number' && steps > 0 ? steps : 1;
  } catch {
    return 1;
  }
}

/** `[{"index": i, "report": <the report JSON as the worker sent it>}]`, floats untouched. */
export function reportsJson(results: readonly EvalResult[]): string {
  return `[${results.map((r) => `{"index":${r.index},"report":${r.evaluation}}`).join(',')}]`;
}

export const trainStage: Stage<TrainTypes> = {
  command(msg) {
    switch (msg.type) {
      case 'train-start':
        return { kind: 'begin', during: 'start', workers: msg.workers, watch: msg.watch === true, make: (d) => d.create(JSON.stringify(msg.settings), msg.genome, msg.path) };
      case 'train-resume':
        return { kind: 'begin', during: 'resume', workers: msg.workers, watch: msg.watch === true, make: (d) => d.restore(msg.state) };
      case 'train-watch':
        return { kind: 'watch', watch: msg.watch };
      case 'train-watched':
        return { kind: 'watched', generation: msg.generation };
      case 'train-stop':
        return { kind: 'stop' };
      case 'pool-fault':
        return { kind: 'fault', worker: msg.worker, fault: msg.fault };
      default:
        return assertNever(msg);
    }
  },
  failure: 'stop',
  readyProgress: false,
  phase: (phase) => (phase === 'running' || phase === 'done' ? phase : 'stopped'),
  open: () => undefined,
  items: (ga) => ga.ask().map((index) => ({ index })),
  plan: (ga) => {
    const context = ga.contextJson();
    return { context, steps: contextSteps(context) };
  },
  steps: (plan) => plan.steps,
  batch: (ga, { context }, batch, taken) => ({
    type: 'eval-brains',
    batch,
    context,
    items: taken.map(({ index }) => ({ index, weights: ga.weights(index) })),
  }),
  resultsJson: reportsJson,
  progress: (progress) => ({ type: 'train-progress', ...progress }),
  snapshot: (snapshot) => ({ type: 'train-snapshot', ...snapshot }),
  error: (_during, message, workers) => ({ type: 'train-error', message, workers }),
  words: {
    begin: (during, text) => `${during === 'resume' ? 'Could not resume the saved training' : 'Could not start training'}: ${text}`,
    halted: '; training stopped',
    noneLeft: '; training stopped',
    told: 'a report could not be told',
    handedOut: 'a brain could not be handed out',
  },
};

/** Stage 2's coordinator: the run coordinator over `trainStage`. */
export class TrainCoordinator extends RunCoordinator<TrainTypes> {
  constructor(deps: TrainDeps) {
    super(trainStage, deps);
  }
}
