// The pool of evaluation workers that the run coordinator drives in either
// stage (run-coordinator.ts): which workers are ready, replaced or dead, which
// batches each holds, handing a generation's schedule out to them
// (`schedule.ts`), telling a batch's results back, and a watchdog that finds a
// worker that hangs. What a batch message holds and what telling means is the
// caller's.
//
// Nothing is lost when a worker fails: its batches wait again and go to the
// next worker with room, and a worker that had been working is replaced by a
// new one in its place. Because every result is a function of its individual
// alone, redone work gives the very result the lost worker would have.
import type { EvalResult } from '../shared/protocol';
import { DEPTH, type GenerationSchedule, batchSize } from './schedule';

/**
 * A worker is taken as hung when its current batch has been out this many
 * times longer than the slowest batch seen so far (per individual and step)
 * would take, and at least `MIN_HANG_MS`. A false alarm costs only the redone
 * work; results do not change.
 */
export const HANG_FACTOR = 20;
/** Never sooner than this (ms): a loaded machine must not look hung. */
export const MIN_HANG_MS = 5_000;
/** Before any batch came back, a batch may take this long (ms). */
export const FIRST_HANG_MS = 60_000;
/** A worker slot is replaced at most this many times; then it stays dead. */
export const MAX_REPLACEMENTS = 3;

interface PoolWorker {
  ready: boolean;
  dead: boolean;
  /** It has been ready once: it can load, so a new one in its place can too. */
  worked: boolean;
  replacements: number;
  /** Batches out with this worker (of any run), oldest first. */
  batches: Set<number>;
  /** When it began its oldest batch out (it works through them in order). */
  busySince: number;
}

/** A batch out with a worker: of which run and generation, and which indices. */
export interface Batch {
  worker: number;
  run: number;
  generation: number;
  indices: number[];
  /** Individuals × steps: what the watchdog expects the time to scale with. */
  work: number;
}

/** What `lose` did with a failed worker. */
export interface Lost {
  /** Its batches, no longer out. */
  held: Batch[];
  /** A new worker takes its place (spawn one in slot `worker`); else it is dead. */
  replaced: boolean;
  /** Workers not dead after the loss. */
  left: number;
  /** The one-line report for the page, naming the worker and `message`. */
  report: string;
}

export class EvalPool {
  #pool: PoolWorker[] = [];
  #batches = new Map<number, Batch>();
  #nextBatch = 1;
  readonly #now: () => number;
  /** The slowest batch seen, in ms per unit of work (0: none seen yet). */
  #slowest = 0;
  /** Wasm memory bytes each worker last reported. */
  #memory: number[] = [];

  /** `now`: a monotonic clock in ms (tests pass their own). */
  constructor(now: () => number = () => performance.now()) {
    this.#now = now;
  }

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
    if (!w || w.dead) return;
    w.ready = true;
    w.worked = true;
  }

  /** Makes a pool of `count` workers through `spawn`, unless there is one of that many, all alive. */
  ensure(count: number, spawn: (count: number) => void): void {
    if (this.#pool.length === count && this.workers === count) return;
    // A new pool: batches out with the old one will never come back.
    this.#batches.clear();
    this.#memory = [];
    this.#pool = Array.from({ length: count }, () => ({
      ready: false,
      dead: false,
      worked: false,
      replacements: 0,
      batches: new Set<number>(),
      busySince: 0,
    }));
    spawn(count);
  }

  /**
   * Worker `worker` failed (it crashed, hung or could not load; `message` says
   * how). Its batches are no longer out. It is replaced when it had been
   * working and has not been replaced `MAX_REPLACEMENTS` times; otherwise it
   * is dead. `null` when it was dead already.
   */
  lose(worker: number, message: string): Lost | null {
    const w = this.#pool[worker];
    if (!w || w.dead) return null;
    const held: Batch[] = [];
    for (const id of w.batches) {
      const batch = this.#batches.get(id);
      if (!batch) continue;
      this.#batches.delete(id);
      held.push(batch);
    }
    w.batches.clear();
    w.ready = false;
    const replaced = w.worked && w.replacements < MAX_REPLACEMENTS;
    if (replaced) w.replacements++;
    else w.dead = true;
    const left = this.workers;
    const failed = `Evaluation worker ${worker + 1} of ${this.size} failed: ${message}`;
    const report = replaced ? `${failed}; a new one took its place and its work is redone` : `${failed}; ${left} left`;
    return { held, replaced, left, report };
  }

  /** Worker `worker` reports `bytes` of wasm memory. */
  noteMemory(worker: number, bytes: number | undefined): void {
    if (typeof bytes === 'number' && Number.isFinite(bytes) && worker >= 0 && worker < this.#pool.length) this.#memory[worker] = bytes;
  }

  /** Wasm memory bytes per worker slot (0 for one that has not answered). */
  memory(): number[] {
    return this.#pool.map((_, k) => this.#memory[k] ?? 0);
  }

  /** Workers whose oldest batch has been out so long that they must be hung. */
  overdue(): number[] {
    const now = this.#now();
    const hung: number[] = [];
    this.#pool.forEach((w, k) => {
      if (w.dead || w.batches.size === 0) return;
      const [first] = w.batches;
      const batch = first === undefined ? undefined : this.#batches.get(first);
      if (batch && now - w.busySince > this.deadline(batch.work)) hung.push(k);
    });
    return hung;
  }

  /** How long (ms) a batch of `work` may take before its worker is taken as hung. */
  deadline(work: number): number {
    if (this.#slowest === 0) return FIRST_HANG_MS;
    return Math.max(MIN_HANG_MS, HANG_FACTOR * this.#slowest * Math.max(1, work));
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
    /** Steps per individual (the watchdog's measure of work). */
    steps = 1,
  ): void {
    const ready = this.#pool.filter((w) => w.ready && !w.dead).length;
    if (ready === 0) return;
    for (let k = 0; k < this.#pool.length; k++) {
      const w = this.#pool[k];
      if (!w || !w.ready || w.dead) continue;
      while (w.batches.size < DEPTH && schedule.waiting > 0) {
        const taken = schedule.take(batchSize(schedule.waiting, ready));
        const id = this.#nextBatch++;
        this.#batches.set(id, { worker: k, run, generation: generation(), indices: taken.map((i) => i.index), work: taken.length * Math.max(1, steps) });
        if (w.batches.size === 0) w.busySince = this.#now();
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
    const w = this.#pool[worker];
    if (w) {
      const now = this.#now();
      // It worked on this batch since `busySince` (the batches before it are back).
      this.#slowest = Math.max(this.#slowest, (now - w.busySince) / Math.max(1, batch.work));
      w.batches.delete(id);
      w.busySince = now;
    }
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
