// Stage 2 through the page's training coordinator (web/src/worker/train-stage.ts)
// over the real wasm package and fake pools that call `evaluate_brain` directly:
// the history and champion are the same with 1 or 3 workers, whatever order
// the reports come back in, and equal the native CLI's (`evoswim train`).
import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import type { EvalBrainsMessage, FromTrainCoordinator, TrainSettings, TrainSnapshotMessage } from '../../web/src/shared/protocol';
import { cachedBrainEvaluation, evaluateBrains, type BrainEvaluatorLike, type EvaluateBrainFn } from '../../web/src/worker/evaluator';
import { TrainCoordinator } from '../../web/src/worker/train-stage';
import { BrainEvaluator, Training, evaluateBrain, type TrainStats } from '../../web/src/wasm';
import { rng } from '../web/fake-pool';
import { NATIVE, ROOT, initWasm } from './helpers';

const CREATURE = join(ROOT, 'public/creatures/swimmer-seed2.json');
const PATH = join(ROOT, 'public/paths/s-curve.json');
// Seed 16: the champion is a trained brain, not the all-zero brain of generation 0 (with the
// shipped swimmer-seed2, and d_min and v_t on the branch at the reached arc, 2026-12-18; most
// seeds of so small a run keep the zero brain: of seeds 13 to 40, 16, 18, 20, 24, 28, ... do not).
const SMALL: TrainSettings = { seed: 16, population: 6, generations: 3, steps: 100 };

let dir: string;
const trainers: TrainCoordinator[] = [];

beforeAll(() => {
  initWasm();
  dir = mkdtempSync(join(tmpdir(), 'evoswim-train-'));
});

afterAll(() => {
  for (const t of trainers) t.close();
  rmSync(dir, { recursive: true, force: true });
});

interface Outcome {
  history: TrainStats[];
  champion: string | null;
  snapshots: TrainSnapshotMessage[];
  batches: number[];
}

/** What goes wrong on the way: worker `worker` dies or hangs once `after` batches have been answered; or the page reloads. */
type Fault = { kind: 'crash' | 'hang'; worker: number; after: number } | { kind: 'reload'; after: number };

/** A whole run with `workers` fake workers, answering batches in an order drawn from `order`. */
function train(settings: TrainSettings, workers: number, order: number, evaluate: EvaluateBrainFn = evaluateBrain, fault?: Fault): Outcome {
  const posts: FromTrainCoordinator[] = [];
  let inFlight: { worker: number; msg: EvalBrainsMessage }[] = [];
  let size = 0;
  let clock = 0;
  const respawned: number[] = [];
  /** Replaced workers, to report ready once the coordinator's call is over. */
  const starting: number[] = [];
  const make = () =>
    new TrainCoordinator({
      create: (s, g, p) => Training.create(s, g, p),
      restore: (state) => Training.restore(state),
      post: (m) => posts.push(m),
      spawn: (n) => {
        size = n;
        inFlight = [];
      },
      respawn: (worker) => {
        respawned.push(worker);
        starting.push(worker);
        inFlight = inFlight.filter((f) => f.worker !== worker);
      },
      now: () => clock,
      send: (worker, msg) => {
        if (worker < 0 || worker >= size) throw new Error(`sent to worker ${worker} of ${size}`);
        if (msg.type === 'eval-brains') inFlight.push({ worker, msg });
      },
    });
  let trainer = make();
  trainers.push(trainer);
  trainer.fromPage({ type: 'train-start', settings, genome: readFileSync(CREATURE, 'utf8'), path: readFileSync(PATH, 'utf8'), workers });
  for (let i = 0; i < size; i++) trainer.fromEvaluator(i, { type: 'eval-ready' });
  const random = rng(order);
  const batches = new Array<number>(size).fill(0);
  let answered = 0;
  const started = () => {
    for (let w = starting.shift(); w !== undefined; w = starting.shift()) trainer.fromEvaluator(w, { type: 'eval-ready' });
  };
  while (inFlight.length > 0 || starting.length > 0) {
    started();
    if (inFlight.length === 0) break;
    if (fault && answered === fault.after) {
      if (fault.kind === 'reload') {
        // The tab is gone: all that is left is the last snapshot's state.
        const saved = posts.filter((m): m is TrainSnapshotMessage => m.type === 'train-snapshot').at(-1);
        if (!saved) throw new Error('no snapshot to resume from');
        trainer.close();
        trainer = make();
        trainers.push(trainer);
        inFlight = [];
        trainer.fromPage({ type: 'train-resume', state: saved.state, workers });
        for (let i = 0; i < size; i++) trainer.fromEvaluator(i, { type: 'eval-ready' });
      } else if (fault.kind === 'crash') {
        trainer.workerFailed(fault.worker, 'injected crash');
      } else {
        // Its batches never come back; the watchdog finds it.
        inFlight = inFlight.filter((f) => f.worker !== fault.worker);
        while (respawned.length === 0 && clock < 3_600_000) {
          clock += 1000;
          trainer.tick();
        }
      }
      answered++;
      continue;
    }
    const [f] = inFlight.splice(Math.floor(random() * inFlight.length), 1);
    if (!f) break;
    batches[f.worker] = (batches[f.worker] ?? 0) + 1;
    const reply = evaluateBrains(evaluate, f.msg);
    if (reply.type === 'eval-results' && random() < 0.5) reply.results.reverse();
    clock += 5;
    trainer.fromEvaluator(f.worker, reply);
    answered++;
  }
  const errors = posts.filter((m) => m.type === 'train-error').map((m) => m.message);
  const snapshots = posts.filter((m): m is TrainSnapshotMessage => m.type === 'train-snapshot');
  const last = snapshots.at(-1);
  const faults = fault && fault.kind !== 'reload' ? 1 : 0;
  if (errors.length > faults || last?.phase !== 'done') throw new Error(`the run did not finish (${last?.phase}): ${errors.join('; ')}`);
  if (faults && respawned.length !== 1) throw new Error(`expected one worker replaced, got ${JSON.stringify(respawned)}: ${errors.join('; ')}`);
  return { history: JSON.parse(last.history) as TrainStats[], champion: last.champion, snapshots, batches };
}

function brainWeights(genome: string | null): number[] {
  if (genome === null) throw new Error('no champion');
  const g = JSON.parse(genome) as { brain?: { weights?: number[] } };
  if (!g.brain?.weights) throw new Error('the champion has no brain');
  return g.brain.weights;
}

describe('stage 2 training through the coordinator', () => {
  it('gives the same history and champion with 1 and 3 workers, in any order', () => {
    // A run this small often keeps the zero brain as its champion; which seeds
    // do not moves with every change of the physics or the fitness, so take the
    // first seed from SMALL's whose champion is a trained brain (there must be one).
    let settings = SMALL;
    let one = train(settings, 1, 1);
    while (!brainWeights(one.champion).some((w) => w !== 0) && settings.seed < SMALL.seed + 30) {
      settings = { ...settings, seed: settings.seed + 1 };
      one = train(settings, 1, 1);
    }
    const three = train(settings, 3, 2);
    expect(one.history).toHaveLength(SMALL.generations);
    expect(one.history.map((h) => h.generation)).toEqual([0, 1, 2]);
    for (const h of one.history) expect(h.survivors + h.heading_failures + h.blew_up).toBeLessThanOrEqual(SMALL.population);
    expect(three.history).toEqual(one.history);
    expect(three.champion).toBe(one.champion);
    // Three workers did share the work.
    expect(three.batches.filter((n) => n > 0).length).toBeGreaterThan(1);
    // A snapshot at the start and after every generation.
    expect(one.snapshots.map((s) => s.generation)).toEqual([0, 1, 2, 3]);
    expect(brainWeights(one.champion).some((w) => w !== 0)).toBe(true);
  });

  it('a different seed gives a different run (the test can fail)', () => {
    const a = train(SMALL, 2, 3);
    const b = train({ ...SMALL, seed: SMALL.seed + 1 }, 2, 3);
    expect(b.history.map((h) => h.mean)).not.toEqual(a.history.map((h) => h.mean));
  });

  it('equals the native `evoswim train` with the same settings', () => {
    if (!existsSync(NATIVE)) throw new Error(`${NATIVE} is missing: run \`cargo build --release\``);
    const out = join(dir, 'trained.json');
    const args = ['train', '--creature', CREATURE, '--path', PATH, '--seed', String(SMALL.seed), '--population', String(SMALL.population)];
    args.push('--generations', String(SMALL.generations), '--steps', String(SMALL.steps), '--threads', '2', '--quiet', '--out', out);
    const native = JSON.parse(execFileSync(NATIVE, args, { encoding: 'utf8' })) as { history: TrainStats[]; best_fitness: number };
    const page = train(SMALL, 3, 5);
    expect(page.history).toEqual(native.history);
    expect(Math.min(...page.history.map((h) => h.best))).toBe(native.best_fitness);
    expect(brainWeights(page.champion)).toEqual(brainWeights(readFileSync(out, 'utf8')));
  });

  it('finishes as without the fault when a worker dies or hangs mid-generation, or the page reloads', () => {
    const clean = train(SMALL, 2, 4);
    for (const fault of [
      { kind: 'crash', worker: 1, after: 3 },
      { kind: 'hang', worker: 0, after: 5 },
      { kind: 'reload', after: 4 },
    ] as const) {
      const faulty = train(SMALL, 2, 4, evaluateBrain, fault);
      expect(faulty.history, fault.kind).toEqual(clean.history);
      expect(faulty.champion, fault.kind).toBe(clean.champion);
    }
  });

  it('stops with one line when an evaluation fails', () => {
    expect(() =>
      train(SMALL, 2, 1, () => {
        throw new Error('boom\nline 2');
      }),
    ).toThrow(/evaluation failed: boom line 2; training stopped/);
  });

  it('evaluates a generation\'s brains through one evaluator, to evaluate_brain\'s bytes', () => {
    // The pool workers build each generation's context once (BrainEvaluator), not for every brain.
    const made: string[] = [];
    let freed = 0;
    const cached = cachedBrainEvaluation((context): BrainEvaluatorLike => {
      made.push(context);
      const e = BrainEvaluator.create(context);
      return {
        evaluate: (w) => e.evaluate(w),
        free: () => {
          freed++;
          e.free();
        },
      };
    });
    const t = Training.create(JSON.stringify({ ...SMALL, generations: 2 }), readFileSync(CREATURE, 'utf8'), readFileSync(PATH, 'utf8'));
    try {
      const contexts: string[] = [];
      while (!t.isDone()) {
        const context = t.contextJson();
        contexts.push(context);
        const told = t.ask().map((index) => {
          const w = t.weights(index);
          const report = cached(context, w);
          expect(report).toBe(evaluateBrain(context, w));
          return `{"index":${index},"report":${report}}`;
        });
        t.tellJson(`[${told.join(',')}]`);
      }
      // Two generations, two contexts (the checktime changes), one evaluator each; the first freed.
      expect(contexts[1]).not.toBe(contexts[0]);
      expect(made).toEqual(contexts);
      expect(freed).toBe(1);
      // A context the core refuses is one line, and the next good one works again.
      expect(() => cached('{"creature": 1}', new Float32Array(3))).toThrow(/creature/);
      const [, last = ''] = contexts;
      const w = t.weights(0);
      expect(cached(last, w)).toBe(evaluateBrain(last, w));
      expect(() => cached(last, new Float32Array(1))).toThrow(/^weights: do not fit the creature$/);
    } finally {
      t.free();
    }
    // The whole coordinator's run is the same with the cached evaluation.
    expect(train(SMALL, 2, 3, cachedBrainEvaluation((c) => BrainEvaluator.create(c))).history).toEqual(train(SMALL, 1, 1).history);
  });

  it('refuses the weights of an index outside the population with one line', () => {
    // Before, a bad index gave an empty vector: a brain of no weights, handed out as if real.
    const t = Training.create(JSON.stringify(SMALL), readFileSync(CREATURE, 'utf8'), readFileSync(PATH, 'utf8'));
    try {
      expect(t.weights(SMALL.population - 1).length).toBeGreaterThan(0);
      expect(() => t.weights(SMALL.population)).toThrow(/^index: 6 is not in the population of 6$/);
    } finally {
      t.free();
    }
  });

  it('stops with one line when a brain cannot be handed out', () => {
    const posts: FromTrainCoordinator[] = [];
    const sent: EvalBrainsMessage[] = [];
    const made: Training[] = [];
    const trainer = new TrainCoordinator({
      // A run that asks for the weights one past each index it hands out.
      create: (s, g, p) => {
        const t = Training.create(s, g, p);
        made.push(t);
        return {
          ask: () => t.ask(),
          weights: (index) => t.weights(index + SMALL.population),
          contextJson: () => t.contextJson(),
          tellJson: (json) => t.tellJson(json),
          generation: () => t.generation(),
          generations: () => t.generations(),
          isDone: () => t.isDone(),
          historyJson: () => t.historyJson(),
          championGenomeJson: () => t.championGenomeJson(),
          stateJson: () => t.stateJson(),
          free: () => t.free(),
        };
      },
      restore: () => {
        throw new Error('not in this test');
      },
      post: (m) => posts.push(m),
      spawn: () => {},
      respawn: () => {},
      send: (_worker, msg) => {
        if (msg.type === 'eval-brains') sent.push(msg);
      },
    });
    trainers.push(trainer);
    trainer.fromPage({ type: 'train-start', settings: SMALL, genome: readFileSync(CREATURE, 'utf8'), path: readFileSync(PATH, 'utf8'), workers: 1 });
    trainer.fromEvaluator(0, { type: 'eval-ready' });
    expect(made).toHaveLength(1);
    expect(sent).toEqual([]);
    const errors = posts.filter((m) => m.type === 'train-error').map((m) => m.message);
    expect(errors).toHaveLength(1);
    expect(errors[0]).toMatch(/^a brain could not be handed out: index: \d+ is not in the population of 6; training stopped$/);
    expect(trainer.phase).toBe('stopped');
  });
});
