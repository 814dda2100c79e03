// What stage 1's coordinator (coordinator.ts) and stage 2's trainer
// (trainer.ts) do alike with their pool of evaluation workers: answer the
// workers' messages, take a batch back only if it belongs to the generation
// under way, put a lost worker's batches back in the queue, and treat a failed
// batch as the worker's fault the first time and as the individuals' the second
// time. What a batch holds, what telling its results means and what a failure
// does to the run is the caller's (`GenerationOwner`).
import { assertNever, type EvalResult, type FromEvaluator, type PoolFault } from '../shared/protocol';
import { EvalPool, type Batch } from './pool';
import type { GenerationSchedule } from './schedule';

/** The generation under way: only batches of this run and generation count. */
export interface Current<T extends { index: number }> {
  run: number;
  generation: number;
  schedule: GenerationSchedule<T>;
}

export interface GenerationOwner<T extends { index: number }> {
  /** The generation under way, or null when no run has one. */
  current(): Current<T> | null;
  /** Ends pool worker `worker` and starts a new one in its slot. */
  respawn(worker: number): void;
  /** To pool worker `worker`: a fault to inject (tests). */
  fault(worker: number, fault: PoolFault): void;
  /** A worker has room: hand out work. */
  pump(): void;
  /** A worker is ready to work (before `pump`). */
  ready(): void;
  /** The results of `batch`, of the generation under way. */
  results(batch: Batch, results: readonly EvalResult[], schedule: GenerationSchedule<T>): void;
  /** A worker was lost (`report`, one line): `left` workers are still alive. */
  lost(report: string, left: number): void;
  /** The same individuals failed a second time, in another worker: theirs, not the worker's. */
  failed(message: string): void;
}

export class GenerationWork<T extends { index: number }> {
  readonly pool: EvalPool;
  readonly #owner: GenerationOwner<T>;

  constructor(owner: GenerationOwner<T>, now?: () => number) {
    this.pool = new EvalPool(now);
    this.#owner = owner;
  }

  /** Injects `fault` in pool worker `worker`, if it is alive (the `pool-fault` message). */
  fault(worker: number, fault: PoolFault): void {
    if (this.pool.alive(worker)) this.#owner.fault(worker, fault);
  }

  /** A message from pool worker `worker`. */
  fromEvaluator(worker: number, msg: FromEvaluator): void {
    if (!this.pool.alive(worker)) return;
    switch (msg.type) {
      case 'eval-ready':
        this.pool.setReady(worker);
        this.#owner.ready();
        this.#owner.pump();
        return;
      case 'eval-results': {
        this.pool.noteMemory(worker, msg.memory);
        const batch = this.#take(worker, msg.batch);
        if (batch) this.#owner.results(batch.batch, msg.results, batch.schedule);
        else this.#owner.pump(); // a stale batch: its worker has room again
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
    const lost = this.pool.lose(worker, message);
    if (!lost) return;
    for (const batch of lost.held) this.#giveBack(batch);
    if (lost.replaced) this.#owner.respawn(worker);
    this.#owner.lost(lost.report, lost.left);
  }

  /** The watchdog (called about once a second): a worker whose batch is long overdue is hung. */
  tick(): void {
    for (const worker of this.pool.overdue()) this.workerFailed(worker, 'it stopped answering (hung)');
  }

  /** Takes batch `id` back from its worker; with the schedule if it belongs to the generation under way. */
  #take(worker: number, id: number): { batch: Batch; schedule: GenerationSchedule<T> } | null {
    const batch = this.pool.take(worker, id);
    if (!batch) return null;
    const now = this.#owner.current();
    if (!now || batch.run !== now.run || batch.generation !== now.generation) return null;
    return { batch, schedule: now.schedule };
  }

  /** Batch `batch`, no longer out, waits again if it belongs to the generation under way. */
  #giveBack(batch: Batch): void {
    const now = this.#owner.current();
    if (now && batch.run === now.run && batch.generation === now.generation) now.schedule.giveBack(batch.indices);
  }

  /**
   * A batch failed in its worker. The first time, the worker is suspect (a
   * wasm trap can leave its instance broken): it is replaced and the batch is
   * redone elsewhere. A second failure of the same individuals is theirs.
   */
  #batchFailed(worker: number, id: number, message: string): void {
    const taken = this.#take(worker, id);
    if (!taken) {
      this.#owner.pump();
      return;
    }
    taken.schedule.giveBack(taken.batch.indices);
    if (taken.schedule.firstFailure(taken.batch.indices)) {
      this.workerFailed(worker, `evaluation failed (${message})`);
      return;
    }
    this.#owner.failed(`evaluation failed: ${message}`);
  }
}
