// A fake pool of evaluation "workers" for driving the coordinator in Node: the
// batches it sends wait in a list, and the test answers them in an order drawn
// from a seeded generator (so results arrive out of order, across workers, and
// reversed within a batch), with the real evaluator logic over a given evaluate.
import type { EvalBatchMessage, FromEvolveCoordinator, FromEvaluator, PoolFault, ToEvolveCoordinator } from '../../web/src/shared/protocol';
import { EvolveCoordinator, type EvolutionLike } from '../../web/src/worker/evolve-stage';
import { evaluateBatch, type EvaluateFn } from '../../web/src/worker/evaluator';

/** A small deterministic generator (mulberry32) for the order of answers. */
export function rng(seed: number): () => number {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 2 ** 32;
  };
}

export interface InFlight {
  worker: number;
  msg: EvalBatchMessage;
  /** How many messages the page had had when this batch was sent (the last snapshot before it is its generation's). */
  posted: number;
}

export class FakePool {
  readonly coordinator: EvolveCoordinator;
  /** Every message to the page, in order. */
  readonly posts: FromEvolveCoordinator[] = [];
  /** Batches sent and not yet answered. */
  inFlight: InFlight[] = [];
  /** Every batch ever sent, in order. */
  readonly sent: InFlight[] = [];
  /** The pool sizes asked for, in order. */
  readonly spawned: number[] = [];
  /** The workers replaced, in order. */
  readonly respawned: number[] = [];
  /** Faults sent to workers, in order. */
  readonly faults: { worker: number; fault: PoolFault }[] = [];
  size = 0;
  /** The watchdog's clock (ms), moved by the test. */
  clock = 0;

  constructor(make: { create(settings: string): EvolutionLike; restore(state: string): EvolutionLike }) {
    this.coordinator = new EvolveCoordinator({
      create: make.create,
      restore: make.restore,
      post: (msg) => this.posts.push(msg),
      spawn: (count) => {
        this.spawned.push(count);
        this.size = count;
        this.inFlight = []; // the old pool's work is gone with it
      },
      respawn: (worker) => {
        this.respawned.push(worker);
        this.inFlight = this.inFlight.filter((f) => f.worker !== worker); // the old worker's work is gone with it
      },
      now: () => this.clock,
      send: (worker, msg) => {
        if (worker < 0 || worker >= this.size) throw new Error(`sent to worker ${worker} of ${this.size}`);
        if (msg.type === 'eval-fault') {
          this.faults.push({ worker, fault: msg.fault });
          return;
        }
        const f = { worker, msg, posted: this.posts.length };
        this.inFlight.push(f);
        this.sent.push(f);
      },
    });
  }

  page(msg: ToEvolveCoordinator): void {
    this.coordinator.fromPage(msg);
  }

  /** Every worker reports it is ready. */
  readyAll(): void {
    for (let i = 0; i < this.size; i++) this.coordinator.fromEvaluator(i, { type: 'eval-ready' });
  }

  /** Removes and returns one batch in flight, chosen by `random` (null when none). */
  pick(random: () => number): InFlight | null {
    if (this.inFlight.length === 0) return null;
    const k = Math.floor(random() * this.inFlight.length);
    const [f] = this.inFlight.splice(k, 1);
    return f ?? null;
  }

  /** Answers one batch in flight with `evaluate` (results reversed half the time). False when none was out. */
  answer(random: () => number, evaluate: EvaluateFn): boolean {
    const f = this.pick(random);
    if (!f) return false;
    const reply: FromEvaluator = evaluateBatch(evaluate, f.msg);
    if (reply.type === 'eval-results' && random() < 0.5) reply.results.reverse();
    this.coordinator.fromEvaluator(f.worker, reply);
    return true;
  }

  /** Answers batches until the run is done, paused or stuck; returns how many were answered. */
  drain(random: () => number, evaluate: EvaluateFn, limit = 1_000_000): number {
    let n = 0;
    while (n < limit && this.answer(random, evaluate)) n++;
    return n;
  }

  /** The last message of a type. */
  last<T extends FromEvolveCoordinator['type']>(type: T): Extract<FromEvolveCoordinator, { type: T }> | undefined {
    for (let i = this.posts.length - 1; i >= 0; i--) {
      const m = this.posts[i];
      if (m?.type === type) return m as Extract<FromEvolveCoordinator, { type: T }>;
    }
    return undefined;
  }

  errors(): string[] {
    return this.posts.flatMap((m) => (m.type === 'evolve-error' ? [m.message] : []));
  }
}
