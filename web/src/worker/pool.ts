// The pool of evaluation workers that both coordinators drive (stage 1's
// coordinator.ts and stage 2's trainer.ts): which workers are ready or dead,
// which batches each holds, handing a generation's schedule out to them
// (`schedule.ts`), and telling a batch's results back. What a batch message
// holds and what telling means is the caller's.
import type { EvalResult } from '../shared/protocol';
import { DEPTH, type GenerationSchedule, batchSize } from './schedule';

interface PoolWorker {
  ready: boolean;
  dead: boolean;
  /** Batches out with this worker (of any run). */
  batches: Set<number>;
}

/** A batch out with a worker: of which run and generation, and which indices. */
export interface Batch {
  worker: number;
  run: number;
  generation: number;
  indices: number[];
}

export class EvalPool {
  #pool: PoolWorker[] = [];
  #batches = new Map<number, Batch>();
  #nextBatch = 1;

  /** Workers made for the pool, failed or not. */
  get size(): number {
    return this.#pool.length;
  }

  /** Workers of the pool that have not failed. */
  get workers(): number {
    return this.#pool.filter((w) => !w.dead).length;
  }

  /** Whether worker `worker` is of the pool and has not failed. */
  alive(worker: number): boolean {
    const w = this.#pool[worker];
    return !!w && !w.dead;
  }

  /** Worker `worker` can work. */
  setReady(worker: number): void {
    const w = this.#pool[worker];
    if (w) w.ready = true;
  }

  /** Makes a pool of `count` workers through `spawn`, unless there is one of that many, all alive. */
  ensure(count: number, spawn: (count: number) => void): void {
    if (this.#pool.length === count && this.workers === count) return;
    // A new pool: batches out with the old one will never come back.
    this.#batches.clear();
    this.#pool = Array.from({ length: count }, () => ({ ready: false, dead: false, batches: new Set<number>() }));
    spawn(count);
  }

  /** Marks worker `worker` failed; returns the batches it held (no longer out). */
  fail(worker: number): Batch[] {
    const w = this.#pool[worker];
    if (!w || w.dead) return [];
    w.dead = true;
    w.ready = false;
    const held: Batch[] = [];
    for (const id of w.batches) {
      const batch = this.#batches.get(id);
      if (!batch) continue;
      this.#batches.delete(id);
      held.push(batch);
    }
    w.batches.clear();
    return held;
  }

  /**
   * Hands out `schedule`'s waiting work to every ready worker with room, each
   * batch recorded as of `run` and `generation` and then given to `send`.
   */
  pump<T extends { index: number }>(
    schedule: GenerationSchedule<T>,
    run: number,
    generation: () => number,
    send: (worker: number, batch: number, taken: T[]) => void,
  ): void {
    const ready = this.#pool.filter((w) => w.ready && !w.dead).length;
    if (ready === 0) return;
    for (let k = 0; k < this.#pool.length; k++) {
      const w = this.#pool[k];
      if (!w || !w.ready || w.dead) continue;
      while (w.batches.size < DEPTH && schedule.waiting > 0) {
        const taken = schedule.take(batchSize(schedule.waiting, ready));
        const id = this.#nextBatch++;
        this.#batches.set(id, { worker: k, run, generation: generation(), indices: taken.map((i) => i.index) });
        w.batches.add(id);
        send(k, id, taken);
      }
    }
  }

  /** Takes batch `id` back from its worker `worker` (null if it is not out with it). */
  take(worker: number, id: number): Batch | null {
    const batch = this.#batches.get(id);
    if (!batch || batch.worker !== worker) return null;
    this.#batches.delete(id);
    this.#pool[worker]?.batches.delete(id);
    return batch;
  }
}

/**
 * Tells `schedule` the results of `batch` that are its own (the first of each
 * index) through `tell`, and settles them; any of the batch that did not come
 * back waits again. Returns what `tell` did (whether the generation ended). If
 * `tell` throws, the whole batch waits again and the error is thrown on.
 */
export function tellBatch<T extends { index: number }>(
  schedule: GenerationSchedule<T>,
  batch: Batch,
  results: readonly EvalResult[],
  tell: (accepted: EvalResult[]) => boolean,
): boolean {
  const mine = new Set(batch.indices);
  const told = new Map<number, EvalResult>();
  for (const r of results) if (mine.has(r.index) && !told.has(r.index)) told.set(r.index, r);
  const accepted = [...told.values()];
  let ended: boolean;
  try {
    ended = accepted.length > 0 && tell(accepted);
  } catch (e) {
    schedule.giveBack(batch.indices);
    throw e;
  }
  schedule.settle(accepted.map((r) => r.index));
  schedule.giveBack(batch.indices.filter((i) => !told.has(i)));
  return ended;
}
