// The stage-2 training coordinator's logic, apart from the worker scope so that
// tests drive it with fake pools (tests/wasm/train.test.ts).
//
// It holds the one `Training` (ask/tell) and a pool of evaluation workers
// (eval.worker.ts, the same as stage 1's). Each generation's brains are handed
// out in small batches (`schedule.ts`) with the generation's context
// (`Training.context_json()`, fetched again after every generation because its
// checktime changes); the reports are told back by index, in any order, as the
// exact text the workers sent. The result is a function of the settings only.
import {
  assertNever,
  errorText,
  type EvalBrainsMessage,
  type EvalResult,
  type FromEvaluator,
  type FromTrainer,
  type TrainPhase,
  type ToTrainer,
} from '../shared/protocol';
import { poolSize } from './coordinator';
import { EvalPool, tellBatch, type Batch } from './pool';
import { GenerationSchedule } from './schedule';

/** What the coordinator needs of a run (web/src/wasm.ts's `Training`). */
export interface TrainingLike {
  ask(): number[];
  weights(index: number): Float32Array;
  contextJson(): string;
  tellJson(resultsJson: string): boolean;
  generation(): number;
  generations(): number;
  isDone(): boolean;
  historyJson(): string;
  championGenomeJson(): string | null;
  free(): void;
}

export interface TrainerDeps {
  /** A new run; throws an Error with a one-line message (bad settings, genome or path). */
  create(settingsJson: string, genome: string, path: string): TrainingLike;
  /** To the page. */
  post(msg: FromTrainer): void;
  /** Makes a pool of `count` workers (0 to count - 1), ending any pool before; each answers `eval-ready` once it can work. */
  spawn(count: number): void;
  /** To pool worker `worker`. */
  send(worker: number, msg: EvalBrainsMessage): void;
}

interface Run {
  training: TrainingLike;
  phase: TrainPhase;
  schedule: GenerationSchedule<{ index: number }> | null;
  context: string;
}

/** `[{"index": i, "report": <the report JSON as the worker sent it>}]`, floats untouched. */
export function reportsJson(results: readonly EvalResult[]): string {
  return `[${results.map((r) => `{"index":${r.index},"report":${r.evaluation}}`).join(',')}]`;
}

export class Trainer {
  readonly #deps: TrainerDeps;
  readonly #pool = new EvalPool();
  #runs = 0;
  #run: Run | null = null;

  constructor(deps: TrainerDeps) {
    this.#deps = deps;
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
        this.#start(JSON.stringify(msg.settings), msg.genome, msg.path, msg.workers);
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
    if (!this.#pool.alive(worker)) return;
    switch (msg.type) {
      case 'eval-ready':
        this.#pool.setReady(worker);
        this.#pump();
        return;
      case 'eval-results':
        this.#results(worker, msg.batch, msg.results);
        return;
      case 'eval-error':
        if (msg.batch === null) this.workerFailed(worker, msg.message);
        else this.#batchFailed(worker, msg.batch, msg.message);
        return;
      default:
        assertNever(msg);
    }
  }

  workerFailed(worker: number, message: string): void {
    if (!this.#pool.alive(worker)) return;
    for (const batch of this.#pool.fail(worker)) this.#giveBack(batch);
    const left = this.workers;
    const text = `Evaluation worker ${worker + 1} of ${this.#pool.size} failed: ${message}; ${left} left`;
    if (left === 0) {
      this.#stop(text);
      return;
    }
    this.#error(text);
    this.#pump();
  }

  close(): void {
    this.#run?.training.free();
    this.#run = null;
  }

  #start(settings: string, genome: string, path: string, workers: number): void {
    let training: TrainingLike;
    try {
      training = this.#deps.create(settings, genome, path);
    } catch (e) {
      this.#error(`Could not start training: ${errorText(e)}`);
      return;
    }
    this.close();
    this.#runs++;
    this.#run = { training, phase: 'running', schedule: null, context: '' };
    this.#pool.ensure(poolSize(workers), (n) => this.#deps.spawn(n));
    if (!this.#nextGeneration()) return;
    this.#snapshot();
    this.#pump();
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
    if (!run || run.phase !== 'running' || !run.schedule) return;
    this.#pool.pump(
      run.schedule,
      this.#runs,
      () => run.training.generation(),
      (k, id, taken) => {
        const items = taken.map(({ index }) => ({ index, weights: run.training.weights(index) }));
        this.#deps.send(k, { type: 'eval-brains', batch: id, context: run.context, items });
      },
    );
  }

  #takeBatch(worker: number, id: number): Batch | null {
    const batch = this.#pool.take(worker, id);
    if (!batch) return null;
    const run = this.#run;
    if (!run || batch.run !== this.#runs || !run.schedule || batch.generation !== run.training.generation()) return null;
    return batch;
  }

  #giveBack(batch: Batch): void {
    const run = this.#run;
    if (run?.schedule && batch.run === this.#runs && batch.generation === run.training.generation()) run.schedule.giveBack(batch.indices);
  }

  #results(worker: number, id: number, results: readonly EvalResult[]): void {
    const batch = this.#takeBatch(worker, id);
    const run = this.#run;
    if (!batch || !run?.schedule) {
      this.#pump();
      return;
    }
    const schedule = run.schedule;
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
      if (!this.#nextGeneration()) return;
      this.#snapshot();
    } else {
      this.#progress();
    }
    this.#pump();
  }

  #batchFailed(worker: number, id: number, message: string): void {
    const batch = this.#takeBatch(worker, id);
    if (!batch) {
      this.#pump();
      return;
    }
    this.#run?.schedule?.giveBack(batch.indices);
    this.#stop(`evaluation failed: ${message}`);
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
    });
  }
}
