// The evolution coordinator's logic, apart from the worker scope so that tests
// drive it with fake pools (tests/web/coordinator.test.ts, tests/wasm/evolve.test.ts).
//
// It holds the one `Evolution` (ask/tell) and a pool of evaluation workers. Each
// generation's individuals are handed out in small batches to whichever worker
// has room (`schedule.ts`), results are told back by index as they come, in any
// order, and the page hears of every batch (`evolve-progress`) and of every
// generation, pause and end (`evolve-snapshot`, with the state to save). The
// result is a function of the settings only: how many workers there are, and
// which of them evaluates what, changes nothing. What it does with the pool's
// messages and failures it shares with stage 2's trainer (generation-work.ts).
import {
  assertNever,
  errorText,
  type EvalBatchMessage,
  type EvalFaultMessage,
  type EvalItem,
  type EvalResult,
  type DragForm,
  type EvolveErrorSource,
  type EvolvePhase,
  type EvolveSnapshotMessage,
  type FromCoordinator,
  type FromEvaluator,
  type ToCoordinator,
} from '../shared/protocol';
import { GenerationWork, type Current } from './generation-work';
import { EvalPool, tellBatch, type Batch } from './pool';
import { GenerationSchedule } from './schedule';
import { WatchGate } from './watch-gate';

/** What the coordinator needs of a run (web/src/wasm.ts's `Evolution`). */
export interface EvolutionLike {
  ask(): EvalItem[];
  tellJson(resultsJson: string): boolean;
  cullThreshold(): number | undefined;
  generation(): number;
  generations(): number;
  population(): number;
  isDone(): boolean;
  stateJson(): string;
  settingsJson(): string;
  historyJson(): string;
  championGenomeJson(): string | null;
  championEvaluationJson(): string | null;
  free(): void;
}

export interface CoordinatorDeps {
  /** A new run from settings JSON; throws an Error with a one-line message. */
  create(settingsJson: string): EvolutionLike;
  /** A run from a saved state; throws an Error with a one-line message. */
  restore(stateJson: string): EvolutionLike;
  /** To the page. */
  post(msg: FromCoordinator): void;
  /**
   * Makes a pool of `count` workers, numbered 0 to count - 1, ending any pool
   * before. Each answers through `fromEvaluator`: `eval-ready` once it can work.
   */
  spawn(count: number): void;
  /** Ends pool worker `worker` (crashed or hung) and starts a new one in its place, which answers `eval-ready`. */
  respawn(worker: number): void;
  /** The watchdog's clock in ms (tests pass their own; by default `performance.now`). */
  now?: () => number;
  /** Bytes of the coordinator's own wasm memory (reported in snapshots). */
  memory?: () => number;
  /** To pool worker `worker`. */
  send(worker: number, msg: EvalBatchMessage | EvalFaultMessage): void;
}

/** Pool sizes the coordinator accepts. */
export const MAX_WORKERS = 32;

interface Run {
  evolution: EvolutionLike;
  steps: number;
  dt: number;
  /** The run's `drag_form` when it is not the default ('consistent'). */
  drag?: DragForm;
  /** The run's physics (`PhysicsSettings` JSON text) and heading window, if given. */
  physics?: string;
  heading?: number;
  phase: EvolvePhase;
  schedule: GenerationSchedule | null;
  cull: number | null;
  /** Watch mode's hold between generations. */
  gate: WatchGate;
}

/** The pool size to use for a requested count: a whole number in [1, MAX_WORKERS]. */
export function poolSize(requested: number): number {
  if (!Number.isFinite(requested)) return 1;
  return Math.max(1, Math.min(MAX_WORKERS, Math.floor(requested)));
}

/** `steps`, `dt`, a `drag_form` other than the default, the physics and the heading window of a settings JSON (`Evolution.settings_json()`). */
function evalSettings(settingsJson: string): { steps: number; dt: number; drag?: DragForm; physics?: string; heading?: number } {
  const s = JSON.parse(settingsJson) as { steps?: unknown; dt?: unknown; drag_form?: unknown; physics?: unknown; heading_window?: unknown };
  if (typeof s.steps !== 'number' || typeof s.dt !== 'number') throw new Error('settings: no steps or dt');
  return {
    steps: s.steps,
    dt: s.dt,
    ...(s.drag_form === 'printed' ? { drag: 'printed' as const } : {}),
    ...(s.physics !== undefined ? { physics: JSON.stringify(s.physics) } : {}),
    ...(typeof s.heading_window === 'number' ? { heading: s.heading_window } : {}),
  };
}

/** `[{"index": i, "evaluation": <the evaluation JSON as the worker sent it>}]`, floats untouched. */
export function resultsJson(results: readonly EvalResult[]): string {
  return `[${results.map((r) => `{"index":${r.index},"evaluation":${r.evaluation}}`).join(',')}]`;
}

export class Coordinator {
  readonly #deps: CoordinatorDeps;
  readonly #work: GenerationWork<EvalItem>;
  readonly #pool: EvalPool;
  #runs = 0;
  #run: Run | null = null;

  constructor(deps: CoordinatorDeps) {
    this.#deps = deps;
    this.#work = new GenerationWork<EvalItem>(
      {
        current: () => this.#current(),
        respawn: (worker) => deps.respawn(worker),
        fault: (worker, fault) => deps.send(worker, { type: 'eval-fault', fault }),
        pump: () => this.#pump(),
        ready: () => this.#progress(),
        results: (batch, results, schedule) => this.#results(batch, results, schedule),
        lost: (report, left) => this.#lost(report, left),
        failed: (message) => this.#stop('evaluate', message),
      },
      deps.now,
    );
    this.#pool = this.#work.pool;
  }

  /** Workers of the pool that have not failed. */
  get workers(): number {
    return this.#pool.workers;
  }

  get phase(): EvolvePhase | 'idle' {
    return this.#run?.phase ?? 'idle';
  }

  /** A message from the page. */
  fromPage(msg: ToCoordinator): void {
    switch (msg.type) {
      case 'evolve-start':
        this.#begin('start', msg.workers, msg.watch === true, () => this.#deps.create(JSON.stringify(msg.settings)));
        return;
      case 'evolve-resume':
        this.#begin('resume', msg.workers, msg.watch === true, () => this.#deps.restore(msg.state));
        return;
      case 'evolve-watch':
        if (this.#run?.gate.set(msg.watch)) this.#released();
        return;
      case 'evolve-watched':
        if (this.#run?.gate.watched(msg.generation)) this.#released();
        return;
      case 'evolve-pause':
        this.#pause();
        return;
      case 'evolve-continue':
        this.#continue();
        return;
      case 'pool-fault':
        this.#work.fault(msg.worker, msg.fault);
        return;
      default:
        assertNever(msg);
    }
  }

  /** A message from pool worker `worker`. */
  fromEvaluator(worker: number, msg: FromEvaluator): void {
    this.#work.fromEvaluator(worker, msg);
  }

  /** Pool worker `worker` is gone (it could not load, crashed or hung): see `GenerationWork.workerFailed`. */
  workerFailed(worker: number, message: string): void {
    this.#work.workerFailed(worker, message);
  }

  /** The watchdog (called about once a second): a worker whose batch is long overdue is hung. */
  tick(): void {
    this.#work.tick();
  }

  /** A worker was lost; with none left the run pauses (continuing tries new workers). */
  #lost(report: string, left: number): void {
    const run = this.#run;
    if (left === 0 && run && (run.phase === 'running' || run.phase === 'pausing')) {
      run.phase = 'paused';
      this.#error('worker', `${report}; the run is paused (continue it to try new workers)`);
      this.#snapshot();
      return;
    }
    this.#error('worker', report);
    this.#pump();
  }

  /** Frees the run. */
  close(): void {
    this.#run?.evolution.free();
    this.#run = null;
  }

  /** Whether a run is held in watch mode, waiting for the page to show the last generation's champion. */
  get held(): boolean {
    return this.#run?.gate.held ?? false;
  }

  /** A run held in watch mode may go on. */
  #released(): void {
    const run = this.#run;
    if (!run || run.phase !== 'running') return;
    this.#progress();
    this.#pump();
  }

  #begin(during: EvolveErrorSource, workers: number, watch: boolean, make: () => EvolutionLike): void {
    let evolution: EvolutionLike;
    let settings: ReturnType<typeof evalSettings>;
    try {
      evolution = make();
    } catch (e) {
      this.#error(during, errorText(e));
      return;
    }
    try {
      settings = evalSettings(evolution.settingsJson());
    } catch (e) {
      evolution.free();
      this.#error(during, errorText(e));
      return;
    }
    this.close();
    this.#runs++;
    this.#run = { evolution, ...settings, phase: 'running', schedule: null, cull: null, gate: new WatchGate(watch, evolution.generation()) };
    this.#ensurePool(poolSize(workers));
    if (evolution.isDone()) {
      this.#run.phase = 'done';
    } else if (!this.#nextGeneration()) {
      return;
    }
    this.#snapshot();
    this.#pump();
  }

  #ensurePool(count: number): void {
    this.#pool.ensure(count, (n) => this.#deps.spawn(n));
  }

  /**
   * Sets up the current generation's schedule (a generation with nothing to
   * evaluate is told at once). False when the run failed on the way.
   */
  #nextGeneration(): boolean {
    const run = this.#run;
    if (!run) return false;
    try {
      for (;;) {
        if (run.evolution.isDone()) {
          run.phase = 'done';
          run.schedule = null;
          return true;
        }
        const schedule = new GenerationSchedule(run.evolution.ask());
        run.schedule = schedule;
        run.cull = run.evolution.cullThreshold() ?? null;
        if (schedule.total > 0) return true;
        run.evolution.tellJson('[]');
      }
    } catch (e) {
      run.phase = 'paused';
      run.schedule = null;
      this.#error('evaluate', errorText(e));
      return false;
    }
  }

  #pause(): void {
    const run = this.#run;
    if (!run || run.phase !== 'running') return;
    if ((run.schedule?.outstanding ?? 0) > 0) {
      run.phase = 'pausing';
      this.#progress();
    } else {
      run.phase = 'paused';
      this.#snapshot();
    }
  }

  #continue(): void {
    const run = this.#run;
    if (!run || (run.phase !== 'paused' && run.phase !== 'pausing')) return;
    if (run.schedule === null && !this.#nextGeneration()) return;
    // Every worker failed: try a new pool of the same size.
    if (this.workers === 0) this.#ensurePool(Math.max(1, this.#pool.size));
    run.phase = run.evolution.isDone() ? 'done' : 'running';
    if (run.phase === 'done') this.#snapshot();
    else this.#progress();
    this.#pump();
  }

  /** Hands out work to every ready worker with room. */
  #pump(): void {
    const run = this.#run;
    if (!run || run.phase !== 'running' || !run.schedule || run.gate.held) return;
    this.#pool.pump(
      run.schedule,
      this.#runs,
      () => run.evolution.generation(),
      (k, id, items) => this.#deps.send(k, { type: 'eval-batch', batch: id, steps: run.steps, dt: run.dt, cull: run.cull, ...(run.drag ? { drag: run.drag } : {}), ...(run.physics !== undefined ? { physics: run.physics } : {}), ...(run.heading !== undefined ? { heading: run.heading } : {}), items }),
      run.steps,
    );
  }

  /** The generation under way, for `GenerationWork`. */
  #current(): Current<EvalItem> | null {
    const run = this.#run;
    return run?.schedule ? { run: this.#runs, generation: run.evolution.generation(), schedule: run.schedule } : null;
  }

  #results(batch: Batch, results: readonly EvalResult[], schedule: GenerationSchedule): void {
    const run = this.#run;
    if (!run) return;
    let ended: boolean;
    try {
      ended = tellBatch(schedule, batch, results, (accepted) => run.evolution.tellJson(resultsJson(accepted)));
    } catch (e) {
      this.#stop('evaluate', `an evaluation could not be told: ${errorText(e)}`);
      return;
    }
    if (ended) {
      if (!schedule.finished) {
        this.#stop('evaluate', 'the generation ended before every result was back');
        return;
      }
      const pausing = run.phase === 'pausing';
      run.gate.ended(run.evolution.generation() - 1);
      if (!this.#nextGeneration()) {
        this.#snapshot();
        return;
      }
      if (pausing && run.phase !== 'done') run.phase = 'paused';
      this.#snapshot();
    } else if (run.phase === 'pausing' && schedule.outstanding === 0) {
      run.phase = 'paused';
      this.#snapshot();
    } else {
      this.#progress();
    }
    this.#pump();
  }

  /** Pauses the run after a failure and says why (continuing retries). */
  #stop(during: EvolveErrorSource, message: string): void {
    const run = this.#run;
    if (run && (run.phase === 'running' || run.phase === 'pausing')) run.phase = 'paused';
    this.#error(during, `${message}; the run is paused`);
    if (run) this.#snapshot();
  }

  #error(during: EvolveErrorSource, message: string): void {
    this.#deps.post({ type: 'evolve-error', during, message, workers: this.workers });
  }

  #progress(): void {
    const run = this.#run;
    if (!run) return;
    this.#deps.post({
      type: 'evolve-progress',
      run: this.#runs,
      phase: run.phase,
      generation: run.evolution.generation(),
      evaluated: run.schedule?.done ?? 0,
      toEvaluate: run.schedule?.total ?? 0,
      workers: this.workers,
    });
  }

  #snapshot(): void {
    const run = this.#run;
    if (!run) return;
    const e = run.evolution;
    const msg: EvolveSnapshotMessage = {
      type: 'evolve-snapshot',
      run: this.#runs,
      phase: run.phase,
      generation: e.generation(),
      generations: e.generations(),
      population: e.population(),
      evaluated: run.schedule?.done ?? 0,
      toEvaluate: run.schedule?.total ?? 0,
      workers: this.workers,
      settings: e.settingsJson(),
      state: e.stateJson(),
      history: e.historyJson(),
      champion: e.championGenomeJson(),
      championEvaluation: e.championEvaluationJson(),
      memory: { coordinator: this.#deps.memory?.() ?? 0, workers: this.#pool.memory() },
    };
    this.#deps.post(msg);
  }
}
