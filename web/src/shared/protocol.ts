// Every message between the threads of the page, in one discriminated union on
// `type`:
//   page <-> simulation worker (sim.worker.ts): `load`, `load-random`, `follow`,
//     `frame` / `loaded`, `poses`, `error`;
//   page <-> evolution coordinator (evolve.worker.ts): `evolve-*`;
//   page <-> training coordinator (train.worker.ts): `train-*`;
//   either coordinator <-> evaluation pool (eval.worker.ts): `eval-*` (stage 2's
//     batches are `eval-brains`).
// Each side handles its half with a switch whose default calls `assertNever`, so
// a new message kind that one side forgets fails to compile.

// The settings types are generated from sim-core's (core-types.ts, `npm run types`).
import type { DragForm, EvolveSettings as CoreEvolveSettings, PhysicsSettings, TrainSettings as CoreTrainSettings } from './core-types';

/** Which hemisphere torque of equations 6 to 8 (sim-core `DragForm`): l^3, or l^2 as printed. */
export type { DragForm };

/**
 * Every field optional, all the way down (a `[min, max]` pair stays whole): the
 * settings the page sends, where a field left out takes the core's default
 * (sim-core's `#[serde(default)]`).
 */
export type DeepPartial<T> = T extends readonly unknown[] ? T : T extends object ? { [K in keyof T]?: DeepPartial<T[K]> } : T;

/** Centre of mass, metres. */
export type Vec3 = [number, number, number];

/** Page → worker: develop this genome (JSON text) in a fresh world stepping `dt` seconds. */
export interface LoadMessage {
  type: 'load';
  genome: string;
  dt: number;
  /** The water's hemisphere torque (equations 6 to 8); absent: 'consistent'. */
  drag?: DragForm;
  /** The physics (`PhysicsSettings` JSON text); absent: the default. */
  physics?: string;
  /** Equation 10's heading window (s); absent: the default. */
  heading?: number;
}

/** Page → worker: develop the random creature of this seed (the page's fallback). */
export interface LoadRandomMessage {
  type: 'load-random';
  seed: number;
  dt: number;
  drag?: DragForm;
  physics?: string;
  heading?: number;
}

/**
 * Page → worker: set this genome (with its brain, if it has one) on this path
 * (path JSON) and follow it (wasm `Follower`, the core's own dt).
 */
export interface FollowMessage {
  type: 'follow';
  genome: string;
  path: string;
  drag?: DragForm;
  physics?: string;
}

/** Page → worker: advance `steps` fixed steps, then reply with `poses`. */
export interface FrameMessage {
  type: 'frame';
  steps: number;
  /** Also send the simulation's introspection (`PosesMessage.overlay`): the page shows drag arrows, joint axes or the signal plot. */
  overlay?: boolean;
}

/** Worker → page: the creature is built. `shapes` holds `[radius, length]` per part. */
export interface LoadedMessage {
  type: 'loaded';
  genome: string;
  shapes: Float32Array;
  centralBody: number;
  bodyParts: number;
  poses: Float32Array;
  com: Vec3;
  /** Following a path: the current target point `[x, y, z]` (transferred); null when swimming straight. */
  target: Float32Array | null;
}

/**
 * Worker → page: the state after a `frame`. `poses` holds 7 floats per part
 * (x, y, z, qx, qy, qz, qw) and is transferred, not copied. Once the run has
 * blown up, `blewUp` is true and `poses`/`com` are the last finite ones.
 */
export interface PosesMessage {
  type: 'poses';
  poses: Float32Array;
  com: Vec3;
  time: number;
  steps: number;
  fitness: number;
  distance: number;
  blewUp: boolean;
  /** Following a path: the current target point (Figure 7), transferred; null when swimming straight. */
  target: Float32Array | null;
  /**
   * The centre of mass at every step that is a multiple of 10 passed in this
   * frame, 3 floats each (Figure 13's dots), transferred; swimming straight too.
   */
  trail: Float32Array | null;
  /** Following a path: how far along it (0 to 1) and the mean distance to it (m). */
  follow: { progress: number; meanDmin: number } | null;
  /**
   * Asked for by `FrameMessage.overlay`: what each step of this frame applied, as
   * sim-core's `inspect` packs it (drag per part, joint anchor, axis, target and
   * actual angle per DOF, the brain's outputs), one buffer per step one after the
   * other (the state as it is when no step was taken); decoded by
   * `shared/overlay.ts`'s `readOverlays`; transferred.
   */
  overlay?: Float32Array;
  /**
   * Figure 12's strobe: the poses (7 floats a part) at every step that is a
   * multiple of 30 passed in this frame, with that step before each (1 + 7 P
   * floats a snapshot), transferred. Absent when none was passed.
   */
  strobe?: Float32Array;
}

/** Worker → page: a load (or the wasm module) failed; `message` is one line. */
export interface ErrorMessage {
  type: 'error';
  message: string;
}

// ---------------------------------------------------------------------------
// Stage 1 evolution: page <-> coordinator <-> evaluation pool.

/**
 * The stage-1 settings the page sends (sim-core `EvolveSettings`, generated in
 * `core-types.ts`): the run's size always, the rest as the settings panel sets
 * it (web/src/client/gui-model.ts) or not at all (the core's defaults). Sent as JSON
 * to `new Evolution(...)`, so the field names are the Rust ones.
 */
export type EvolveSettings = Pick<CoreEvolveSettings, 'seed' | 'population' | 'generations' | 'steps' | 'phase_shift'> &
  DeepPartial<CoreEvolveSettings>;

/** sim-core `PhysicsSettings` as the page sends it (missing fields: the core's defaults). */
export type PhysicsSettingsJson = DeepPartial<PhysicsSettings>;

/** Page → coordinator: start a new run with a pool of `workers` evaluation workers. */
export interface EvolveStartMessage {
  type: 'evolve-start';
  settings: EvolveSettings;
  workers: number;
  /** Watch mode: hold after each generation until the page says its champion was shown (`evolve-watched`). */
  watch?: boolean;
}

/** Page → coordinator: go on with a run saved by `state_json()` (from IndexedDB). */
export interface EvolveResumeMessage {
  type: 'evolve-resume';
  state: string;
  workers: number;
  watch?: boolean;
}

/** Page → coordinator: watch mode on or off for the run under way (off lets a held run go on). */
export interface EvolveWatchMessage {
  type: 'evolve-watch';
  watch: boolean;
}

/**
 * Page → coordinator (watch mode): the champion after generation `generation`
 * (0-based, the one just completed) has been shown for a full swim cycle, so
 * the next generation may be evaluated. Only pacing: the results never change.
 */
export interface EvolveWatchedMessage {
  type: 'evolve-watched';
  generation: number;
}

/** Page → coordinator: hand out no more work; answer `evolve-snapshot` (phase `paused`) once the pool is idle. */
export interface EvolvePauseMessage {
  type: 'evolve-pause';
}

/** Page → coordinator: go on after a pause. */
export interface EvolveContinueMessage {
  type: 'evolve-continue';
}

/**
 * Where a run stands: `running`; `pausing` (no new work handed out, results in
 * flight still taken); `paused` (the pool is idle, `state` is complete); `done`.
 */
export type EvolvePhase = 'running' | 'pausing' | 'paused' | 'done';

/**
 * What both stages' snapshots hold (`evolve-snapshot`, `train-snapshot`): the
 * whole picture, sent when a run starts or resumes, after every generation,
 * when it halts and when it ends. `state` is what the page saves (a reload
 * resumes from it); `history` the run's `history_json()`; `champion` the best
 * genome so far (stage 2's: with the best brain).
 */
export interface RunSnapshot<Phase extends string> {
  /** Counts the runs this coordinator has started: messages of an older run are stale. */
  run: number;
  phase: Phase;
  /** The generation being evaluated, 0-based: also how many are complete. */
  generation: number;
  generations: number;
  /** Evaluations finished, and to do, in the current generation (elites are not run again). */
  evaluated: number;
  toEvaluate: number;
  /** Evaluation workers ready. */
  workers: number;
  history: string;
  champion: string | null;
  state: string;
  memory?: MemoryFigures;
}

/** What both stages' progress messages hold (`evolve-progress`, `train-progress`): sent for every batch back. */
export interface RunProgress {
  run: number;
  generation: number;
  evaluated: number;
  toEvaluate: number;
  workers: number;
}

/** Coordinator → page: a stage-1 snapshot; `state` is `Evolution.state_json()`, with the run's settings and its champion's evaluation. */
export interface EvolveSnapshotMessage extends RunSnapshot<EvolvePhase> {
  type: 'evolve-snapshot';
  population: number;
  settings: string;
  championEvaluation: string | null;
}

/** Coordinator → page: evaluations came back (sent for every batch). */
export interface EvolveProgressMessage extends RunProgress {
  type: 'evolve-progress';
  phase: EvolvePhase;
}

/** What failed: starting or resuming a run, an evaluation, or a worker of the pool. */
export type EvolveErrorSource = 'start' | 'resume' | 'evaluate' | 'worker';

/** Coordinator → page: something failed; `message` is one line. The coordinator keeps working. */
export interface EvolveErrorMessage {
  type: 'evolve-error';
  during: EvolveErrorSource;
  message: string;
  /** Evaluation workers still usable. */
  workers: number;
}

/** One individual to evaluate: its index in the population and its genome JSON. */
export interface EvalItem {
  index: number;
  genome: string;
}

/** One individual's evaluation, as the exact JSON text `evaluate_json` returned. */
export interface EvalResult {
  index: number;
  evaluation: string;
}

/** Coordinator → pool worker: evaluate these individuals (`evaluate_json(genome, steps, dt, cull)`). */
export interface EvalBatchMessage {
  type: 'eval-batch';
  batch: number;
  steps: number;
  dt: number;
  cull: number | null;
  /** The run's `drag_form`; absent: 'consistent'. */
  drag?: DragForm;
  /** The run's physics (`PhysicsSettings` JSON text); absent: the default. */
  physics?: string;
  /** Equation 10's heading window (s); absent: the default. */
  heading?: number;
  items: EvalItem[];
}

/** Pool worker → coordinator: the wasm module is loaded; work may come. */
export interface EvalReadyMessage {
  type: 'eval-ready';
}

/** Pool worker → coordinator: a batch is done, in the order it came. */
export interface EvalResultsMessage {
  type: 'eval-results';
  batch: number;
  results: EvalResult[];
  /** Bytes of the worker's wasm memory after the batch (the memory soak reads it). */
  memory?: number;
}

/** Bytes of wasm memory: the coordinator's instance and each pool worker's (0 until it answered). */
export interface MemoryFigures {
  coordinator: number;
  workers: number[];
}

/**
 * Pool worker → coordinator: a batch failed (`batch` set), or the worker could
 * not start (`batch` null: it takes no more work).
 */
export interface EvalErrorMessage {
  type: 'eval-error';
  batch: number | null;
  message: string;
}

// ---------------------------------------------------------------------------
// Stage 2 training: page <-> training coordinator <-> evaluation pool.

/**
 * The stage-2 settings the page sends (sim-core `TrainSettings`, generated in
 * `core-types.ts`): the run's size always; equation 11's k1, k2, k3, the drag
 * form and the physics from the settings panel; the rest the core's defaults.
 */
export type TrainSettings = Pick<CoreTrainSettings, 'seed' | 'population' | 'generations' | 'steps'> & DeepPartial<CoreTrainSettings>;

/** Page → training coordinator: train `genome`'s brain on `path` (both JSON) with a pool of `workers`. */
export interface TrainStartMessage {
  type: 'train-start';
  settings: TrainSettings;
  genome: string;
  path: string;
  workers: number;
  /** Watch mode, as stage 1's (`train-watched`). */
  watch?: boolean;
}

/** Page → training coordinator: end the run (the pool's results in flight are dropped). */
export interface TrainStopMessage {
  type: 'train-stop';
}

/** Page → training coordinator: go on with a run from its saved `state` (`Training.state_json()`). */
export interface TrainResumeMessage {
  type: 'train-resume';
  state: string;
  workers: number;
  watch?: boolean;
}

/** Page → training coordinator: watch mode on or off for the run under way. */
export interface TrainWatchMessage {
  type: 'train-watch';
  watch: boolean;
}

/** Page → training coordinator (watch mode): the best brain after generation `generation` has been shown; go on. */
export interface TrainWatchedMessage {
  type: 'train-watched';
  generation: number;
}

/** Where a training run stands. */
export type TrainPhase = 'running' | 'stopped' | 'done';

/** Training coordinator → page: a stage-2 snapshot; `state` is `Training.state_json()`. */
export interface TrainSnapshotMessage extends RunSnapshot<TrainPhase> {
  type: 'train-snapshot';
}

/** Training coordinator → page: evaluations came back. */
export interface TrainProgressMessage extends RunProgress {
  type: 'train-progress';
}

/** Training coordinator → page: something failed (one line); the run is stopped. */
export interface TrainErrorMessage {
  type: 'train-error';
  message: string;
  workers: number;
}

/** One brain to evaluate: its index in the population and its weights. */
export interface BrainItem {
  index: number;
  weights: Float32Array;
}

/** Training coordinator → pool worker: `evaluate_brain(context, weights)` for each item; answered by `eval-results`. */
export interface EvalBrainsMessage {
  type: 'eval-brains';
  batch: number;
  /** `Training.context_json()` of the generation. */
  context: string;
  items: BrainItem[];
}

/** A fault a test injects into a pool worker: it dies, or hangs, on its next batch. */
export type PoolFault = 'crash' | 'hang';

/**
 * Page → either coordinator (a test's hook): pool worker `worker` will fail on
 * its next batch, as a real crash or hang would, so the recovery can be seen.
 */
export interface PoolFaultMessage {
  type: 'pool-fault';
  worker: number;
  fault: PoolFault;
}

/** Coordinator → pool worker: fail (`fault`) on the next batch instead of answering it. */
export interface EvalFaultMessage {
  type: 'eval-fault';
  fault: PoolFault;
}

// ---------------------------------------------------------------------------
// The pace of this machine: page <-> a short-lived pace worker (pace.worker.ts).

/**
 * Page → pace worker: time a few evaluations of a run with these settings
 * (stage 1: the first individuals of `new Evolution(settings)`; stage 2: the
 * first brains of `new Training(settings, genome, path)`), each for `steps`
 * fixed steps. The wall clock only times them: it never enters the simulation.
 */
export interface PaceMeasureMessage {
  type: 'pace-measure';
  /** Echoed in the answer. */
  id: number;
  stage: 'evolve' | 'train';
  /** The run's settings JSON (the page's, with the settings panel's). */
  settings: string;
  /** Stage 2: the creature (genome JSON) and the path (path JSON). */
  genome?: string;
  path?: string;
  /** Fixed steps each timed evaluation simulates. */
  steps: number;
}

/** Pace worker → page: wall seconds one evaluation worker took per simulated step of an individual, over `evaluations` evaluations. */
export interface PaceMeasuredMessage {
  type: 'pace-measured';
  id: number;
  secondsPerStep: number;
  evaluations: number;
}

/** Pace worker → page: the measurement failed (one line). */
export interface PaceErrorMessage {
  type: 'pace-error';
  id: number;
  message: string;
}

export type Message =
  | LoadMessage
  | LoadRandomMessage
  | FollowMessage
  | FrameMessage
  | LoadedMessage
  | PosesMessage
  | ErrorMessage
  | EvolveStartMessage
  | EvolveResumeMessage
  | EvolvePauseMessage
  | EvolveContinueMessage
  | EvolveWatchMessage
  | EvolveWatchedMessage
  | EvolveSnapshotMessage
  | EvolveProgressMessage
  | EvolveErrorMessage
  | TrainStartMessage
  | TrainStopMessage
  | TrainResumeMessage
  | TrainWatchMessage
  | TrainWatchedMessage
  | TrainSnapshotMessage
  | TrainProgressMessage
  | TrainErrorMessage
  | EvalBatchMessage
  | EvalBrainsMessage
  | EvalReadyMessage
  | EvalResultsMessage
  | EvalErrorMessage
  | PoolFaultMessage
  | EvalFaultMessage
  | PaceMeasureMessage
  | PaceMeasuredMessage
  | PaceErrorMessage;

/** What the page sends the simulation worker. */
export type ToWorker = Extract<Message, { type: 'load' | 'load-random' | 'follow' | 'frame' }>;
/** What the simulation worker sends. */
export type FromWorker = Extract<Message, { type: 'loaded' | 'poses' | 'error' }>;
/** What the page sends the coordinator. */
export type ToEvolveCoordinator = Extract<Message, { type: 'evolve-start' | 'evolve-resume' | 'evolve-pause' | 'evolve-continue' | 'evolve-watch' | 'evolve-watched' | 'pool-fault' }>;
/** What the coordinator sends the page. */
export type FromEvolveCoordinator = Extract<Message, { type: 'evolve-snapshot' | 'evolve-progress' | 'evolve-error' }>;
/** What the page sends the training coordinator. */
export type ToTrainCoordinator = Extract<Message, { type: 'train-start' | 'train-stop' | 'train-resume' | 'train-watch' | 'train-watched' | 'pool-fault' }>;
/** What the training coordinator sends the page. */
export type FromTrainCoordinator = Extract<Message, { type: 'train-snapshot' | 'train-progress' | 'train-error' }>;
/** What a coordinator sends a pool worker. */
export type ToEvaluator = Extract<Message, { type: 'eval-batch' | 'eval-brains' | 'eval-fault' }>;
/** What a pool worker sends the coordinator. */
export type FromEvaluator = Extract<Message, { type: 'eval-ready' | 'eval-results' | 'eval-error' }>;
/** What the page sends the pace worker. */
export type ToPace = Extract<Message, { type: 'pace-measure' }>;
/** What the pace worker sends the page. */
export type FromPace = Extract<Message, { type: 'pace-measured' | 'pace-error' }>;

/** The default of an exhaustive switch: unreachable by the types, loud if reached at run time. */
export function assertNever(value: never): never {
  const type = (value as { type?: unknown } | null)?.type;
  throw new Error(`unknown message type ${JSON.stringify(type)}`);
}

/** The buffers to transfer with a message (its typed arrays are not copied). */
export function transferables(msg: Message): ArrayBuffer[] {
  switch (msg.type) {
    case 'loaded':
      return distinct([msg.shapes.buffer, msg.poses.buffer, ...(msg.target ? [msg.target.buffer] : [])]);
    case 'poses':
      return distinct([
        msg.poses.buffer,
        ...(msg.target ? [msg.target.buffer] : []),
        ...(msg.trail ? [msg.trail.buffer] : []),
        ...(msg.overlay ? [msg.overlay.buffer] : []),
        ...(msg.strobe ? [msg.strobe.buffer] : []),
      ]);
    case 'load':
    case 'load-random':
    case 'follow':
    case 'train-start':
    case 'train-stop':
    case 'train-resume':
    case 'train-watch':
    case 'train-watched':
    case 'train-snapshot':
    case 'train-progress':
    case 'train-error':
    case 'eval-brains':
    case 'frame':
    case 'error':
    case 'evolve-start':
    case 'evolve-resume':
    case 'evolve-pause':
    case 'evolve-continue':
    case 'evolve-watch':
    case 'evolve-watched':
    case 'evolve-snapshot':
    case 'evolve-progress':
    case 'evolve-error':
    case 'eval-batch':
    case 'eval-ready':
    case 'eval-results':
    case 'eval-error':
    case 'pool-fault':
    case 'eval-fault':
    case 'pace-measure':
    case 'pace-measured':
    case 'pace-error':
      return [];
    default:
      return assertNever(msg);
  }
}

function distinct(buffers: ArrayBufferLike[]): ArrayBuffer[] {
  return [...new Set(buffers)] as ArrayBuffer[];
}

/** A one-line message from anything thrown (wasm throws `Error`s; be safe with the rest). */
export function errorText(e: unknown): string {
  const text = e instanceof Error ? e.message : String(e);
  return text.replace(/\s*[\r\n]+\s*/g, ' ').trim() || 'unknown error';
}
