// One generation's work list, apart from any worker: which individuals wait,
// which are out with a worker, which are done. Pure, so the scheduling rules are
// tested without threads (tests/web/schedule.test.ts).
import type { EvalItem } from '../shared/protocol';

/** At most this many individuals in one batch. */
export const MAX_BATCH = 4;
/** Batches a worker may hold at once: the next is there when it finishes one. */
export const DEPTH = 2;

/**
 * How many individuals to hand out at once: about a quarter of each worker's
 * fair share of what waits, between 1 and `MAX_BATCH`, so batches shrink toward
 * the end of a generation and a fast worker takes more of them.
 */
export function batchSize(waiting: number, workers: number): number {
  if (waiting <= 0) return 0;
  const share = Math.floor(waiting / (Math.max(1, workers) * DEPTH * 2));
  return Math.max(1, Math.min(MAX_BATCH, share));
}

/** Works for any item with an index: stage 1's genomes, stage 2's brains (`{index}` only). */
export class GenerationSchedule<T extends { index: number } = EvalItem> {
  readonly total: number;
  /** Waiting, in the order they are handed out (lowest index first; given-back ones first). */
  #waiting: T[];
  readonly #out = new Map<number, T>();
  readonly #done = new Set<number>();
  /** Individuals whose evaluation failed once (a second failure is the individual's, not the worker's). */
  readonly #failed = new Set<number>();

  constructor(items: readonly T[]) {
    const seen = new Set<number>();
    for (const item of items) {
      if (!Number.isInteger(item.index) || item.index < 0) throw new Error(`schedule: index ${item.index} is not a whole number >= 0`);
      if (seen.has(item.index)) throw new Error(`schedule: index ${item.index} is listed twice`);
      seen.add(item.index);
    }
    this.#waiting = [...items];
    this.total = items.length;
  }

  /** Individuals not yet handed out. */
  get waiting(): number {
    return this.#waiting.length;
  }

  /** Individuals out with a worker. */
  get outstanding(): number {
    return this.#out.size;
  }

  /** Individuals whose result came back. */
  get done(): number {
    return this.#done.size;
  }

  /** Every result is back. */
  get finished(): boolean {
    return this.#done.size === this.total;
  }

  /** Hands out up to `n` waiting individuals (fewer when fewer wait; none for n <= 0). */
  take(n: number): T[] {
    const count = Math.max(0, Math.min(Math.floor(n), this.#waiting.length));
    const taken = this.#waiting.slice(0, count);
    this.#waiting = this.#waiting.slice(count);
    for (const item of taken) this.#out.set(item.index, item);
    return taken;
  }

  /**
   * Marks results as back; returns the indices accepted, in the order given.
   * A result for an index that is not out (unknown, already back, or listed
   * twice) is ignored: a result counts once.
   */
  settle(indices: readonly number[]): number[] {
    const accepted: number[] = [];
    for (const i of indices) {
      if (!this.#out.has(i)) continue;
      this.#out.delete(i);
      this.#done.add(i);
      accepted.push(i);
    }
    return accepted;
  }

  /**
   * Records that evaluating `indices` failed; true when none of them had
   * failed before (so the fault may be the worker's, and they are retried).
   */
  firstFailure(indices: readonly number[]): boolean {
    const first = indices.every((i) => !this.#failed.has(i));
    for (const i of indices) this.#failed.add(i);
    return first;
  }

  /** Puts individuals that are out back at the front of the queue (a worker failed). */
  giveBack(indices: readonly number[]): void {
    const back: T[] = [];
    for (const i of indices) {
      const item = this.#out.get(i);
      if (!item) continue;
      this.#out.delete(i);
      back.push(item);
    }
    this.#waiting = [...back, ...this.#waiting];
  }
}
