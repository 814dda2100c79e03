// The stage-2 training coordinator's logic, apart from the worker scope so that
// tests drive it with fake pools (tests/wasm/train.test.ts).
//
// It holds the one `Training` (ask/tell) and a pool of evaluation workers
// (eval.worker.ts, the same as stage 1's). Each generation's brains are handed
// out in small batches (`schedule.ts`) with the generation's context
// (`Training.context_json()`, fetched again after every generation because its
// checktime changes); the reports are told back by index, in any order, as the
// exact text the workers sent. The result is a function of the settings only.
// The pool's messages and failures are handled as in stage 1 (generation-work.ts).
import {
  assertNever,
  errorText,
  type EvalBrainsMessage,
  type EvalFaultMessage,
  type EvalResult,
  type FromEvaluator,
  type FromTrainer,
  type TrainPhase,
  type ToTrainer,
} from '../shared/protocol';
import { poolSize } from './coordinator';
import { GenerationWork, type Current } from './generation-work';
import { EvalPool, tellBatch, type Batch } from './pool';
import { GenerationSchedule } from './schedule';
import { WatchGate } from './watch-gate';

/** What the coordinator needs of a run (web/src/wasm.ts's `Training`). */
export interface TrainingLike {
  ask(): number[];
  /** Throws an Error with a one-line message for an index outside the population. */
  weights(index: number): Float32Array;
  contextJson(): string;
  tellJson(resultsJson: string): boolean;
  generation(): number;
  generations(): number;
  isDone(): boolean;
  historyJson(): string;
  championGenomeJson(): string | null;
  stateJson(): string;
  free(): void;
}

export interface TrainerDeps {
  /** A new run; throws an Error with a one-line message (bad settings, genome or path). */
  create(settingsJson: string, genome: string, path: string): TrainingLike;
  /** A run from a saved state; throws an Error with a one-line message. */
  restore(stateJson: string): TrainingLike;
  /** To the page. */
  post(msg: FromTrainer): void;
  /** Makes a pool of `count` workers (0 to count - 1), ending any pool before; each answers `eval-ready` once it can work. */
  spawn(count: number): void;
  /** Ends pool worker `worker` (crashed or hung) and starts a new one in its place, which answers `eval-ready`. */
  respawn(worker: number): void;
  /** The watchdog's clock in ms (tests pass their own; by default `performance.now`). */
  now?: () => number;
  /** Bytes of the coordinator's own wasm memory (reported in snapshots). */
  memory?: () => number;
  /** To pool worker `worker`. */
  send(worker: number, msg: EvalBrainsMessage | EvalFaultMessage): void;
}

interface Run {
  training: TrainingLike;
  phase: TrainPhase;
  schedule: GenerationSchedule<{ index: number }> | null;
  context: string;
  /** Steps per evaluation in this generation's context. */
  steps: number;
  /** Watch mode's hold between generations. */
  gate: WatchGate;
}

/** `[{"index": i, "report": <the report JSON as the worker sent it>}]`, floats untouched. */
export function reportsJson(results: readonly EvalResult[]): string {
  return `[${results.map((r) => `{"index":${r.index},"report":${r.evaluation}}`).join(',')}]`;
}

export class Trainer {
  readonly #deps: TrainerDeps;
  readonly #work: GenerationWork<{ index: number }>;
  readonly #pool: EvalPool;
  #runs = 0;
  #run: Run | null = null;

  constructor(deps: TrainerDeps) {
    this.#deps = deps;
    this.#work = new GenerationWork<{ index: number }>(
      {
        current: () => this.#current(),
        respawn: (worker) => deps.respawn(worker),
        fault: (worker, fault) => deps.send(worker, { type: 'eval-fault', fault }),
        pump: () => this.#pump(),
        ready: () => {},
        results: (batch, results, schedule) => this.#results(batch, results, schedule),
        lost: (report, left) => this.#lost(report, left),
        failed: (message) => this.#stop(message),
      },
      deps.now,
    );
    this.#pool = this.#work.pool;
  }

  get workers(): number {
    return this.#pool.workers;
  }

  get phase(): TrainPhase | 'idle' {
    return this.#run?.phase ?? 'idle';
  }

  fromPage(msg: ToTrainer): void {
    switch (msg.type) {
      case 'train-start':
        this.#start(msg.workers, msg.watch === true, () => this.#deps.create(JSON.stringify(msg.settings), msg.genome, msg.path), 'Could not start training');
        return;
      case 'train-resume':
        this.#start(msg.workers, msg.watch === true, () => this.#deps.restore(msg.state), 'Could not resume the saved training');
        return;
      case 'train-watch':
        if (this.#run?.gate.set(msg.watch)) this.#released();
        return;
      case 'train-watched':
        if (this.#run?.gate.watched(msg.generation)) this.#released();
        return;
      case 'pool-fault':
        this.#work.fault(msg.worker, msg.fault);
        return;
      case 'train-stop': {
        const run = this.#run;
        if (!run || run.phase !== 'running') return;
        run.phase = 'stopped';
        this.#snapshot();
        return;
      }
      default:
        assertNever(msg);
    }
  }

  fromEvaluator(worker: number, msg: FromEvaluator): void {
    this.#work.fromEvaluator(worker, msg);
  }

  /** Pool worker `worker` is gone: see `GenerationWork.workerFailed`. */
  workerFailed(worker: number, message: string): void {
    this.#work.workerFailed(worker, message);
  }

  /** The watchdog (called about once a second): a worker whose batch is long overdue is hung. */
  tick(): void {
    this.#work.tick();
  }

  /** A worker was lost; with none left training stops. */
  #lost(report: string, left: number): void {
    if (left === 0) {
      this.#stop(report);
      return;
    }
    this.#error(report);
    this.#pump();
  }

  close(): void {
    this.#run?.training.free();
    this.#run = null;
  }

  /** Whether a run is held in watch mode, waiting for the page to show the last generation's best brain. */
  get held(): boolean {
    return this.#run?.gate.held ?? false;
  }

  #released(): void {
    if (this.#run?.phase !== 'running') return;
    this.#progress();
    this.#pump();
  }

  #start(workers: number, watch: boolean, make: () => TrainingLike, failure: string): void {
    let training: TrainingLike;
    try {
      training = make();
    } catch (e) {
      this.#error(`${failure}: ${errorText(e)}`);
      return;
    }
    this.close();
    this.#runs++;
    this.#run = { training, phase: training.isDone() ? 'done' : 'running', schedule: null, context: '', steps: 1, gate: new WatchGate(watch, training.generation()) };
    this.#pool.ensure(poolSize(workers), (n) => this.#deps.spawn(n));
    if (!this.#nextGeneration()) return;
    this.#snapshot();
    this.#pump();
  }

  /** Steps a brain is evaluated for (the watchdog's measure of work); 1 when the context cannot say. */
  #steps(context: string): number {
    try {
      const steps = (JSON.parse(context) as { settings?: { steps?: unknown } }).settings?.steps;
      return typeof steps === 'number' && steps > 0 ? steps : 1;
    } catch {
      return 1;
    }
  }

  /** Sets up the current generation (one with nothing to evaluate is told at once); false if it failed. */
  #nextGeneration(): boolean {
    const run = this.#run;
    if (!run) return false;
    try {
      for (;;) {
        if (run.training.isDone()) {
          run.phase = 'done';
          run.schedule = null;
          return true;
        }
        run.schedule = new GenerationSchedule(run.training.ask().map((index) => ({ index })));
        run.context = run.training.contextJson();
        run.steps = this.#steps(run.context);
        if (run.schedule.total > 0) return true;
        run.training.tellJson('[]');
      }
    } catch (e) {
      run.schedule = null;
      this.#stop(errorText(e));
      return false;
    }
  }

  #pump(): void {
    const run = this.#run;
    if (!run || run.phase !== 'running' || !run.schedule || run.gate.held) return;
    try {
      this.#pool.pump(
        run.schedule,
        this.#runs,
        () => run.training.generation(),
        (k, id, taken) => {
          const items = taken.map(({ index }) => ({ index, weights: run.training.weights(index) }));
          this.#deps.send(k, { type: 'eval-brains', batch: id, context: run.context, items });
        },
        run.steps,
      );
    } catch (e) {
      this.#stop(`a brain could not be handed out: ${errorText(e)}`);
    }
  }

  /** The generation under way, for `GenerationWork`. */
  #current(): Current<{ index: number }> | null {
    const run = this.#run;
    return run?.schedule ? { run: this.#runs, generation: run.training.generation(), schedule: run.schedule } : null;
  }

  #results(batch: Batch, results: readonly EvalResult[], schedule: GenerationSchedule<{ index: number }>): void {
    const run = this.#run;
    if (!run) return;
    let ended: boolean;
    try {
      ended = tellBatch(schedule, batch, results, (accepted) => run.training.tellJson(reportsJson(accepted)));
    } catch (e) {
      this.#stop(`a report could not be told: ${errorText(e)}`);
      return;
    }
    if (ended) {
      if (!schedule.finished) {
        this.#stop('the generation ended before every result was back');
        return;
      }
      run.gate.ended(run.training.generation() - 1);
      if (!this.#nextGeneration()) return;
      this.#snapshot();
    } else {
      this.#progress();
    }
    this.#pump();
  }

  /** Stops the run after a failure and says why. */
  #stop(message: string): void {
    const run = this.#run;
    if (run && run.phase === 'running') run.phase = 'stopped';
    this.#error(`${message}; training stopped`);
    if (run) this.#snapshot();
  }

  #error(message: string): void {
    this.#deps.post({ type: 'train-error', message, workers: this.workers });
  }

  #progress(): void {
    const run = this.#run;
    if (!run) return;
    this.#deps.post({
      type: 'train-progress',
      run: this.#runs,
      generation: run.training.generation(),
      evaluated: run.schedule?.done ?? 0,
      toEvaluate: run.schedule?.total ?? 0,
      workers: this.workers,
    });
  }

  #snapshot(): void {
    const run = this.#run;
    if (!run) return;
    const t = run.training;
    this.#deps.post({
      type: 'train-snapshot',
      run: this.#runs,
      phase: run.phase,
      generation: t.generation(),
      generations: t.generations(),
      evaluated: run.schedule?.done ?? 0,
      toEvaluate: run.schedule?.total ?? 0,
      workers: this.workers,
      history: t.historyJson(),
      champion: t.championGenomeJson(),
      state: t.stateJson(),
      memory: { coordinator: this.#deps.memory?.() ?? 0, workers: this.#pool.memory() },
    });
  }
}
