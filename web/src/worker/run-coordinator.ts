// The coordinator of a run of either stage, apart from the worker scope so that
// tests drive it with fake pools (tests/web/coordinator.test.ts,
// tests/wasm/evolve.test.ts, tests/wasm/train.test.ts).
//
// It holds the stage's one genetic algorithm (ask/tell: stage 1's `Evolution`,
// stage 2's `Training`) and a pool of evaluation workers (eval.worker.ts).
// Each generation's work items are handed out in small batches to whichever
// worker has room (`schedule.ts`); their results are told back by index as
// they come, in any order, as the exact text the workers sent; the page hears
// of every batch (progress) and of every generation, halt and end (a snapshot,
// with the state to save). Only batches of the generation under way count, a
// lost worker's batches wait again, and a failed batch is the worker's fault
// the first time and the individuals' the second. The result is a function of
// the settings only: how many workers there are, and which of them evaluates
// what, changes nothing.
//
// What differs between the stages is a `Stage` (evolve-stage.ts,
// train-stage.ts): how a run is made, what one work item is and what a batch
// message holds, the messages' names and fields, and what a failure does.
import {
  assertNever,
  errorText,
  type EvalFaultMessage,
  type EvalResult,
  type EvolveErrorSource,
  type FromEvaluator,
  type PoolFault,
  type RunProgress,
  type RunSnapshot,
  type ToEvaluator,
} from '../shared/protocol';
import { EvalPool, tellBatch, type Batch } from './pool';
import { GenerationSchedule } from './schedule';
import { WatchGate } from './watch-gate';

/** What the coordinator needs of a stage's genetic algorithm (web/src/wasm.ts's `Evolution`, `Training`). */
export interface GaLike {
  /** Tells results (`Stage.resultsJson`); true when that ended the generation. */
  tellJson(resultsJson: string): boolean;
  generation(): number;
  generations(): number;
  isDone(): boolean;
  stateJson(): string;
  historyJson(): string;
  championGenomeJson(): string | null;
  free(): void;
}

/** The types a stage fills in. */
export interface StageTypes {
  ga: GaLike;
  /** `CoordinatorDeps.create`: a new run from the page's start message. */
  create: (...args: never[]) => GaLike;
  /** One work item of a generation. */
  item: { index: number };
  /** What the stage reads of a run once, when it starts. */
  fixed: unknown;
  /** What holds for one generation (sent with each of its batches). */
  plan: unknown;
  /** Page → coordinator. */
  toCoordinator: { type: string };
  /** Coordinator → page. */
  fromCoordinator: { type: string };
  /** Coordinator → pool worker: a batch to evaluate. */
  batch: ToEvaluator;
  /** The names of the phases in the stage's messages. */
  phase: string;
}

export interface CoordinatorDeps<T extends StageTypes> {
  /** A new run; throws an Error with a one-line message. */
  create: T['create'];
  /** A run from a saved state; throws an Error with a one-line message. */
  restore(stateJson: string): T['ga'];
  /** To the page. */
  post(msg: T['fromCoordinator']): void;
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
  send(worker: number, msg: T['batch'] | EvalFaultMessage): void;
}

/** A page message, as the coordinator acts on it (`Stage.command`). */
export type Command<T extends StageTypes> =
  | { kind: 'begin'; during: 'start' | 'resume'; workers: number; watch: boolean; make: (deps: CoordinatorDeps<T>) => T['ga'] }
  /** Watch mode on or off; `watched`: the page showed generation `generation`'s champion. */
  | { kind: 'watch'; watch: boolean }
  | { kind: 'watched'; generation: number }
  /** Stage 1: hand out no more work (the run halts once the pool is idle); go on. */
  | { kind: 'pause' }
  | { kind: 'continue' }
  /** Stage 2: end the run (the results in flight are still told). */
  | { kind: 'stop' }
  | { kind: 'fault'; worker: number; fault: PoolFault };

/**
 * Where a run stands, in the coordinator's words: `running`; `pausing` (no new
 * work handed out, results in flight still taken); `halted` (stage 1's
 * `paused`, stage 2's `stopped`); `done`.
 */
export type Phase = 'running' | 'pausing' | 'halted' | 'done';

/** What a stage is to the coordinator. */
export interface Stage<T extends StageTypes> {
  /** What page message `msg` asks for. */
  command(msg: T['toCoordinator']): Command<T>;
  /**
   * What a failure does to a run: `pause` (stage 1: continuing retries; a
   * generation that cannot be set up, or losing the last worker of a run not
   * under way, is only reported) or `stop` (stage 2: every failure ends the
   * run, and says so).
   */
  failure: 'pause' | 'stop';
  /** Whether a worker that gets ready is reported (a progress message). */
  readyProgress: boolean;
  /** The stage's name for `phase`. */
  phase(phase: Phase): T['phase'];
  /** What stays fixed for the run, read once it is made; throws an Error with a one-line message (it does not start). */
  open(ga: T['ga']): T['fixed'];
  /** The generation's work items (`ask()`). */
  items(ga: T['ga']): T['item'][];
  /** What holds for the generation just asked. */
  plan(ga: T['ga'], fixed: T['fixed']): T['plan'];
  /** Steps per item (the watchdog's measure of work). */
  steps(plan: T['plan']): number;
  /** Batch `batch` of `items` for a pool worker; may throw (the run halts). */
  batch(ga: T['ga'], plan: T['plan'], batch: number, items: T['item'][]): T['batch'];
  /** `results` as `tellJson` takes them, floats untouched. */
  resultsJson(results: readonly EvalResult[]): string;
  progress(progress: RunProgress, phase: T['phase']): T['fromCoordinator'];
  snapshot(snapshot: RunSnapshot<T['phase']>, ga: T['ga']): T['fromCoordinator'];
  error(during: EvolveErrorSource, message: string, workers: number): T['fromCoordinator'];
  /** How the stage words its errors. */
  words: {
    /** A run that could not be made (`text`: why). */
    begin(during: 'start' | 'resume', text: string): string;
    /** Ends the message of a failure that halted the run. */
    halted: string;
    /** Ends the message of losing the last worker. */
    noneLeft: string;
    /** Begins the message of results that could not be told. */
    told: string;
    /** Begins the message of work that could not be handed out. */
    handedOut: string;
  };
}

/** Pool sizes the coordinator accepts. */
export const MAX_WORKERS = 32;

/** The pool size to use for a requested count: a whole number in [1, MAX_WORKERS]. */
export function poolSize(requested: number): number {
  if (!Number.isFinite(requested)) return 1;
  return Math.max(1, Math.min(MAX_WORKERS, Math.floor(requested)));
}

interface Run<T extends StageTypes> {
  ga: T['ga'];
  fixed: T['fixed'];
  phase: Phase;
  /** The generation under way: its schedule and plan (null when done, or when it could not be set up). */
  now: { schedule: GenerationSchedule<T['item']>; plan: T['plan'] } | null;
  /** Watch mode's hold between generations. */
  gate: WatchGate;
}

export class RunCoordinator<T extends StageTypes> {
  readonly #stage: Stage<T>;
  readonly #deps: CoordinatorDeps<T>;
  readonly #pool: EvalPool;
  #runs = 0;
  #run: Run<T> | null = null;

  constructor(stage: Stage<T>, deps: CoordinatorDeps<T>) {
    this.#stage = stage;
    this.#deps = deps;
    this.#pool = new EvalPool(deps.now);
  }

  /** Workers of the pool that have not failed. */
  get workers(): number {
    return this.#pool.workers;
  }

  get phase(): T['phase'] | 'idle' {
    return this.#run ? this.#stage.phase(this.#run.phase) : 'idle';
  }

  /** Whether a run is held in watch mode, waiting for the page to show the last generation's champion. */
  get held(): boolean {
    return this.#run?.gate.held ?? false;
  }

  /** A message from the page. */
  fromPage(msg: T['toCoordinator']): void {
    const c = this.#stage.command(msg);
    switch (c.kind) {
      case 'begin':
        this.#begin(c.during, c.workers, c.watch, () => c.make(this.#deps));
        return;
      case 'watch':
        if (this.#run?.gate.set(c.watch)) this.#released();
        return;
      case 'watched':
        if (this.#run?.gate.watched(c.generation)) this.#released();
        return;
      case 'pause':
        this.#pause();
        return;
      case 'continue':
        this.#continue();
        return;
      case 'stop': {
        const run = this.#run;
        if (!run || run.phase !== 'running') return;
        run.phase = 'halted';
        this.#snapshot();
        return;
      }
      case 'fault':
        if (this.#pool.alive(c.worker)) this.#deps.send(c.worker, { type: 'eval-fault', fault: c.fault });
        return;
      default:
        assertNever(c);
    }
  }

  /** Page message `msg` could not be handled (`message` says why; `loaded`: the simulation had loaded). */
  pageFailed(msg: T['toCoordinator'], message: string, loaded: boolean): void {
    let during: EvolveErrorSource = 'evaluate';
    try {
      const c = this.#stage.command(msg);
      if (c.kind === 'begin') during = c.during;
    } catch {
      // A message of no known type: an evaluation's error.
    }
    this.#deps.post(this.#stage.error(during, message, loaded ? this.workers : 0));
  }

  /** A message from pool worker `worker`. */
  fromEvaluator(worker: number, msg: FromEvaluator): void {
    if (!this.#pool.alive(worker)) return;
    switch (msg.type) {
      case 'eval-ready':
        this.#pool.setReady(worker);
        if (this.#stage.readyProgress) this.#progress();
        this.#pump();
        return;
      case 'eval-results': {
        this.#pool.noteMemory(worker, msg.memory);
        const taken = this.#take(worker, msg.batch);
        if (taken) this.#results(taken.batch, msg.results, taken.schedule);
        else this.#pump(); // a stale batch: its worker has room again
        return;
      }
      case 'eval-error':
        if (msg.batch === null) this.workerFailed(worker, msg.message);
        else this.#batchFailed(worker, msg.batch, msg.message);
        return;
      default:
        assertNever(msg);
    }
  }

  /**
   * Pool worker `worker` is gone (it could not load, crashed or hung): its work
   * waits again, and a new worker takes its place if it had been working.
   */
  workerFailed(worker: number, message: string): void {
    const lost = this.#pool.lose(worker, message);
    if (!lost) return;
    for (const batch of lost.held) this.#scheduleOf(batch)?.giveBack(batch.indices);
    if (lost.replaced) this.#deps.respawn(worker);
    this.#lost(lost.report, lost.left);
  }

  /** The watchdog (called about once a second): a worker whose batch is long overdue is hung. */
  tick(): void {
    for (const worker of this.#pool.overdue()) this.workerFailed(worker, 'it stopped answering (hung)');
  }

  /** Frees the run. */
  close(): void {
    this.#run?.ga.free();
    this.#run = null;
  }

  /** The schedule of the generation under way, if `batch` is of it (else it is stale). */
  #scheduleOf(batch: Batch): GenerationSchedule<T['item']> | null {
    const run = this.#run;
    if (!run?.now || batch.run !== this.#runs || batch.generation !== run.ga.generation()) return null;
    return run.now.schedule;
  }

  /** Takes batch `id` back from its worker; with the schedule if it belongs to the generation under way. */
  #take(worker: number, id: number): { batch: Batch; schedule: GenerationSchedule<T['item']> } | null {
    const batch = this.#pool.take(worker, id);
    const schedule = batch && this.#scheduleOf(batch);
    return batch && schedule ? { batch, schedule } : null;
  }

  /**
   * A batch failed in its worker. The first time, the worker is suspect (a
   * wasm trap can leave its instance broken): it is replaced and the batch is
   * redone elsewhere. A second failure of the same individuals is theirs.
   */
  #batchFailed(worker: number, id: number, message: string): void {
    const taken = this.#take(worker, id);
    if (!taken) {
      this.#pump();
      return;
    }
    taken.schedule.giveBack(taken.batch.indices);
    if (taken.schedule.firstFailure(taken.batch.indices)) {
      this.workerFailed(worker, `evaluation failed (${message})`);
      return;
    }
    this.#stop('evaluate', `evaluation failed: ${message}`);
  }

  /** A worker was lost; with none left the run halts (stage 1: continuing tries new workers). */
  #lost(report: string, left: number): void {
    const run = this.#run;
    if (left === 0 && (this.#stage.failure === 'stop' || (run && (run.phase === 'running' || run.phase === 'pausing')))) {
      this.#stop('worker', report, this.#stage.words.noneLeft);
      return;
    }
    this.#error('worker', report);
    this.#pump();
  }

  /** A run held in watch mode may go on. */
  #released(): void {
    if (this.#run?.phase !== 'running') return;
    this.#progress();
    this.#pump();
  }

  #begin(during: 'start' | 'resume', workers: number, watch: boolean, make: () => T['ga']): void {
    let ga: T['ga'];
    let fixed: T['fixed'];
    try {
      ga = make();
    } catch (e) {
      this.#error(during, this.#stage.words.begin(during, errorText(e)));
      return;
    }
    try {
      fixed = this.#stage.open(ga);
    } catch (e) {
      ga.free();
      this.#error(during, this.#stage.words.begin(during, errorText(e)));
      return;
    }
    this.close();
    this.#runs++;
    this.#run = { ga, fixed, phase: 'running', now: null, gate: new WatchGate(watch, ga.generation()) };
    this.#ensurePool(poolSize(workers));
    if (ga.isDone()) {
      this.#run.phase = 'done';
    } else if (!this.#nextGeneration(false)) {
      return;
    }
    this.#snapshot();
    this.#pump();
  }

  #ensurePool(count: number): void {
    this.#pool.ensure(count, (n) => this.#deps.spawn(n));
  }

  /**
   * Sets up the current generation (one with nothing to evaluate is told at
   * once). False when that failed: the run halts, and a stage that pauses
   * sends a snapshot only if `snapshot` (its caller sends none).
   */
  #nextGeneration(snapshot: boolean): boolean {
    const run = this.#run;
    if (!run) return false;
    try {
      for (;;) {
        if (run.ga.isDone()) {
          run.phase = 'done';
          run.now = null;
          return true;
        }
        const schedule = new GenerationSchedule(this.#stage.items(run.ga));
        run.now = { schedule, plan: this.#stage.plan(run.ga, run.fixed) };
        if (schedule.total > 0) return true;
        run.ga.tellJson('[]');
      }
    } catch (e) {
      run.now = null;
      if (this.#stage.failure === 'stop') {
        this.#stop('evaluate', errorText(e));
      } else {
        run.phase = 'halted';
        this.#error('evaluate', errorText(e));
        if (snapshot) this.#snapshot();
      }
      return false;
    }
  }

  #pause(): void {
    const run = this.#run;
    if (!run || run.phase !== 'running') return;
    if ((run.now?.schedule.outstanding ?? 0) > 0) {
      run.phase = 'pausing';
      this.#progress();
    } else {
      run.phase = 'halted';
      this.#snapshot();
    }
  }

  #continue(): void {
    const run = this.#run;
    if (!run || (run.phase !== 'halted' && run.phase !== 'pausing')) return;
    if (run.now === null && !this.#nextGeneration(false)) return;
    // Every worker failed: try a new pool of the same size.
    if (this.workers === 0) this.#ensurePool(Math.max(1, this.#pool.size));
    run.phase = run.ga.isDone() ? 'done' : 'running';
    if (run.phase === 'done') this.#snapshot();
    else this.#progress();
    this.#pump();
  }

  /** Hands out work to every ready worker with room. */
  #pump(): void {
    const run = this.#run;
    const now = run?.now;
    if (!run || run.phase !== 'running' || !now || run.gate.held) return;
    try {
      this.#pool.pump(
        now.schedule,
        this.#runs,
        () => run.ga.generation(),
        (k, id, items) => this.#deps.send(k, this.#stage.batch(run.ga, now.plan, id, items)),
        this.#stage.steps(now.plan),
      );
    } catch (e) {
      this.#stop('evaluate', `${this.#stage.words.handedOut}: ${errorText(e)}`);
    }
  }

  #results(batch: Batch, results: readonly EvalResult[], schedule: GenerationSchedule<T['item']>): void {
    const run = this.#run;
    if (!run) return;
    let ended: boolean;
    try {
      ended = tellBatch(schedule, batch, results, (accepted) => run.ga.tellJson(this.#stage.resultsJson(accepted)));
    } catch (e) {
      this.#stop('evaluate', `${this.#stage.words.told}: ${errorText(e)}`);
      return;
    }
    if (ended) {
      if (!schedule.finished) {
        this.#stop('evaluate', 'the generation ended before every result was back');
        return;
      }
      const pausing = run.phase === 'pausing';
      run.gate.ended(run.ga.generation() - 1);
      if (!this.#nextGeneration(true)) return;
      if (pausing && run.phase !== 'done') run.phase = 'halted';
      this.#snapshot();
    } else if (run.phase === 'pausing' && schedule.outstanding === 0) {
      run.phase = 'halted';
      this.#snapshot();
    } else {
      this.#progress();
    }
    this.#pump();
  }

  /** Halts the run after a failure and says why (`ends`: how the message ends). */
  #stop(during: EvolveErrorSource, message: string, ends = this.#stage.words.halted): void {
    const run = this.#run;
    if (run && (run.phase === 'running' || run.phase === 'pausing')) run.phase = 'halted';
    this.#error(during, `${message}${ends}`);
    if (run) this.#snapshot();
  }

  #error(during: EvolveErrorSource, message: string): void {
    this.#deps.post(this.#stage.error(during, message, this.workers));
  }

  #progress(): void {
    const run = this.#run;
    if (!run) return;
    const progress: RunProgress = {
      run: this.#runs,
      generation: run.ga.generation(),
      evaluated: run.now?.schedule.done ?? 0,
      toEvaluate: run.now?.schedule.total ?? 0,
      workers: this.workers,
    };
    this.#deps.post(this.#stage.progress(progress, this.#stage.phase(run.phase)));
  }

  #snapshot(): void {
    const run = this.#run;
    if (!run) return;
    const ga = run.ga;
    const snapshot: RunSnapshot<T['phase']> = {
      run: this.#runs,
      phase: this.#stage.phase(run.phase),
      generation: ga.generation(),
      generations: ga.generations(),
      evaluated: run.now?.schedule.done ?? 0,
      toEvaluate: run.now?.schedule.total ?? 0,
      workers: this.workers,
      history: ga.historyJson(),
      champion: ga.championGenomeJson(),
      state: ga.stateJson(),
      memory: { coordinator: this.#deps.memory?.() ?? 0, workers: this.#pool.memory() },
    };
    this.#deps.post(this.#stage.snapshot(snapshot, ga));
  }
}
