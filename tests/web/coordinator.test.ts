// The coordinator's scheduling over a fake Evolution: who gets what, in what
// sizes, what happens to late, duplicate, stale and failed results, and pause.
import { describe, expect, it } from 'vitest';
import type { EvalItem, EvolveSettings } from '../../web/src/shared/protocol';
import { type EvolutionLike, resultsJson } from '../../web/src/worker/evolve-stage';
import { poolSize } from '../../web/src/worker/run-coordinator';
import { HANG_FACTOR, MAX_REPLACEMENTS, MIN_HANG_MS } from '../../web/src/worker/pool';
import { DEPTH, MAX_BATCH } from '../../web/src/worker/schedule';
import { FakePool, rng } from './fake-pool';

/**
 * A stand-in for `Evolution`: `population` individuals a generation, the first
 * `elites` of every generation after the first already evaluated. Records what
 * it was told and refuses an index told twice in a generation.
 */
class FakeEvolution implements EvolutionLike {
  gen = 0;
  told = new Map<number, number>();
  tells: number[][] = [];
  history: { generation: number; best: number }[] = [];
  freed = false;
  constructor(
    readonly settings: { population: number; generations: number; elites: number; steps: number },
    state?: string,
  ) {
    if (state) {
      const s = JSON.parse(state) as { gen: number; told: [number, number][] };
      this.gen = s.gen;
      this.told = new Map(s.told);
    } else {
      this.#newGeneration();
    }
  }
  #newGeneration(): void {
    this.told = new Map();
    if (this.gen > 0) for (let i = 0; i < this.settings.elites; i++) this.told.set(i, 0);
  }
  ask(): EvalItem[] {
    if (this.isDone()) return [];
    const out: EvalItem[] = [];
    for (let i = 0; i < this.settings.population; i++) if (!this.told.has(i)) out.push({ index: i, genome: `g${this.gen}-${i}` });
    return out;
  }
  tellJson(json: string): boolean {
    const results = JSON.parse(json) as { index: number; evaluation: { fitness: number } }[];
    this.tells.push(results.map((r) => r.index));
    for (const r of results) {
      if (this.told.has(r.index)) throw new Error(`index ${r.index} told twice`);
      this.told.set(r.index, r.evaluation.fitness);
    }
    if (this.told.size < this.settings.population) return false;
    this.history.push({ generation: this.gen, best: Math.max(...this.told.values()) });
    this.gen++;
    if (!this.isDone()) this.#newGeneration();
    return true;
  }
  cullThreshold(): number | undefined {
    return this.gen > 0 ? 0.5 : undefined;
  }
  generation(): number {
    return this.gen;
  }
  generations(): number {
    return this.settings.generations;
  }
  population(): number {
    return this.settings.population;
  }
  isDone(): boolean {
    return this.gen >= this.settings.generations;
  }
  stateJson(): string {
    return JSON.stringify({ gen: this.gen, told: [...this.told] });
  }
  settingsJson(): string {
    return JSON.stringify({ ...this.settings, dt: 0.05 });
  }
  historyJson(): string {
    return JSON.stringify(this.history);
  }
  championGenomeJson(): string | null {
    return this.history.length ? `champion after ${this.history.length}` : null;
  }
  championEvaluationJson(): string | null {
    return null;
  }
  free(): void {
    this.freed = true;
  }
}

/** The fitness of a fake genome `g<gen>-<i>`: its index. */
function fakeEvaluate(genome: string, _steps: number, _dt: number, _cull: number | null): string {
  return JSON.stringify({ fitness: Number(genome.split('-')[1]), distance: 0, steps: 1, outcome: 'complete' });
}

function setup(population = 10, generations = 3, elites = 2) {
  const made: FakeEvolution[] = [];
  const p = new FakePool({
    create: (s) => {
      const settings = JSON.parse(s) as EvolveSettings;
      if (settings.population < 2) throw new Error('population: 1 is out of range [2, 10000]');
      const e = new FakeEvolution({ population: settings.population, generations: settings.generations, elites, steps: settings.steps });
      made.push(e);
      return e;
    },
    restore: (s) => {
      const e = new FakeEvolution({ population, generations, elites, steps: 20 }, s);
      made.push(e);
      return e;
    },
  });
  const settings: EvolveSettings = { seed: 1, population, generations, steps: 20, phase_shift: false };
  return { p, made, settings };
}

describe('the coordinator', () => {
  it('hands work only to ready workers, at most DEPTH batches each, each at most MAX_BATCH', () => {
    const { p, settings } = setup(40);
    p.page({ type: 'evolve-start', settings, workers: 3 });
    expect(p.spawned).toEqual([3]);
    expect(p.sent).toEqual([]); // nobody is ready
    p.coordinator.fromEvaluator(1, { type: 'eval-ready' });
    expect(p.inFlight.map((f) => f.worker)).toEqual(Array(DEPTH).fill(1));
    p.readyAll();
    const perWorker = [0, 1, 2].map((w) => p.inFlight.filter((f) => f.worker === w).length);
    expect(perWorker).toEqual([DEPTH, DEPTH, DEPTH]);
    for (const f of p.inFlight) {
      expect(f.msg.items.length).toBeGreaterThan(0);
      expect(f.msg.items.length).toBeLessThanOrEqual(MAX_BATCH);
      expect(f.msg.steps).toBe(20);
      expect(f.msg.dt).toBe(0.05);
      expect(f.msg.cull).toBeNull(); // generation 0 has no cull
    }
    // No individual is out twice.
    const out = p.inFlight.flatMap((f) => f.msg.items.map((i) => i.index));
    expect(new Set(out).size).toBe(out.length);
  });

  it('a fast worker takes more: whoever answers gets the next batch', () => {
    const { p, settings } = setup(40, 1);
    p.page({ type: 'evolve-start', settings, workers: 2 });
    p.readyAll();
    // Worker 0 answers everything it gets; worker 1 never answers.
    for (;;) {
      const f = p.inFlight.find((x) => x.worker === 0);
      if (!f) break;
      p.inFlight.splice(p.inFlight.indexOf(f), 1);
      p.coordinator.fromEvaluator(0, { type: 'eval-results', batch: f.msg.batch, results: f.msg.items.map((i) => ({ index: i.index, evaluation: fakeEvaluate(i.genome, 0, 0, null) })) });
    }
    const slow = p.inFlight.filter((f) => f.worker === 1).flatMap((f) => f.msg.items).length;
    const fast = p.sent.filter((f) => f.worker === 0).flatMap((f) => f.msg.items).length;
    expect(fast + slow).toBe(40);
    expect(fast).toBeGreaterThan(3 * slow);
  });

  it('takes results out of order, tells each index once and ends each generation once', () => {
    const { p, made, settings } = setup(10, 3, 2);
    p.page({ type: 'evolve-start', settings, workers: 3 });
    p.readyAll();
    p.drain(rng(4), fakeEvaluate);
    const e = made[0];
    expect(e?.history.map((h) => h.generation)).toEqual([0, 1, 2]);
    expect(e?.history.every((h) => h.best === 9)).toBe(true);
    // Every index told once per generation: 10, then 8 and 8 (the elites are not asked).
    const told = e?.tells.flat() ?? [];
    expect(told).toHaveLength(10 + 8 + 8);
    const snaps = p.posts.filter((m) => m.type === 'evolve-snapshot');
    expect(snaps.map((s) => [s.phase, s.generation])).toEqual([
      ['running', 0],
      ['running', 1],
      ['running', 2],
      ['done', 3],
    ]);
    // From generation 1 on, every batch carries that generation's cull threshold.
    expect(p.sent.filter((f) => f.msg.items[0]?.genome.startsWith('g1-')).every((f) => f.msg.cull === 0.5)).toBe(true);
    // Progress for every batch, counting up within a generation.
    const progress = p.posts.filter((m) => m.type === 'evolve-progress' && m.generation === 1);
    expect(progress.length).toBeGreaterThan(0);
    expect(p.errors()).toEqual([]);
  });

  it('ignores duplicate, foreign and unknown results, and hands out again what a batch left out', () => {
    const { p, made, settings } = setup(6, 1, 0);
    p.page({ type: 'evolve-start', settings, workers: 1 });
    p.readyAll();
    const [a, b] = p.inFlight.splice(0, 2);
    if (!a || !b) throw new Error('two batches expected');
    const r = (i: number) => ({ index: i, evaluation: fakeEvaluate(`g0-${i}`, 0, 0, null) });
    const [first, ...rest] = a.msg.items.map((i) => i.index);
    if (first === undefined) throw new Error('an empty batch');
    const foreign = b.msg.items[0]?.index ?? -1;
    // Batch a answers its first item twice, an item of batch b, and index 99; the rest of a is missing.
    p.coordinator.fromEvaluator(0, { type: 'eval-results', batch: a.msg.batch, results: [r(first), r(first), r(foreign), r(99)] });
    expect(made[0]?.tells).toEqual([[first]]);
    // An unknown batch number, or the same batch again, changes nothing.
    p.coordinator.fromEvaluator(0, { type: 'eval-results', batch: 12345, results: [r(foreign)] });
    p.coordinator.fromEvaluator(0, { type: 'eval-results', batch: a.msg.batch, results: [r(foreign)] });
    expect(made[0]?.tells).toEqual([[first]]);
    // What batch a left out is handed out again.
    const again = p.inFlight.flatMap((f) => f.msg.items.map((i) => i.index));
    for (const i of rest) expect(again).toContain(i);
    p.inFlight.push(b);
    p.drain(rng(2), fakeEvaluate);
    expect(p.last('evolve-snapshot')?.phase).toBe('done');
    expect(made[0]?.tells.flat().sort()).toEqual([0, 1, 2, 3, 4, 5]);
  });

  it('drops results of an earlier run after a new start, and frees the worker for the new one', () => {
    const { p, made, settings } = setup(8, 2);
    p.page({ type: 'evolve-start', settings, workers: 2 });
    p.readyAll();
    const old = [...p.inFlight];
    p.inFlight = [];
    p.page({ type: 'evolve-start', settings: { ...settings, seed: 2 }, workers: 2 });
    expect(p.spawned).toEqual([2]); // the same pool goes on
    expect(made[0]?.freed).toBe(true);
    // The workers' slots are full of the old run's batches: nothing new yet.
    expect(p.inFlight).toEqual([]);
    for (const f of old) {
      const reply = { type: 'eval-results' as const, batch: f.msg.batch, results: f.msg.items.map((i) => ({ index: i.index, evaluation: fakeEvaluate(i.genome, 0, 0, null) })) };
      p.coordinator.fromEvaluator(f.worker, reply);
    }
    expect(made[1]?.tells).toEqual([]);
    expect(p.inFlight.length).toBeGreaterThan(0);
    p.drain(rng(3), fakeEvaluate);
    expect(p.last('evolve-snapshot')?.phase).toBe('done');
    expect(made[1]?.history).toHaveLength(2);
  });

  it('a new pool size makes a new pool', () => {
    const { p, settings } = setup();
    p.page({ type: 'evolve-start', settings, workers: 2 });
    p.page({ type: 'evolve-start', settings, workers: 3 });
    p.page({ type: 'evolve-start', settings, workers: 3 });
    expect(p.spawned).toEqual([2, 3]);
    expect([0, 1, 2.7, 99, Number.NaN].map(poolSize)).toEqual([1, 1, 2, 32, 1]);
  });

  it('a worker that could not load leaves its share to the others, and says so in one line', () => {
    const { p, settings } = setup(12, 1, 0);
    p.page({ type: 'evolve-start', settings, workers: 2 });
    p.coordinator.fromEvaluator(0, { type: 'eval-ready' });
    p.coordinator.fromEvaluator(1, { type: 'eval-error', batch: null, message: 'could not load the simulation: 404' });
    expect(p.errors()).toEqual(['Evaluation worker 2 of 2 failed: could not load the simulation: 404; 1 left']);
    expect(p.coordinator.workers).toBe(1);
    expect(p.respawned).toEqual([]); // it never worked: a new one would not load either
    p.drain(rng(5), fakeEvaluate);
    expect(p.last('evolve-snapshot')?.phase).toBe('done');
    expect(p.sent.every((f) => f.worker === 0)).toBe(true);
    // A dead worker's later messages are ignored.
    p.coordinator.fromEvaluator(1, { type: 'eval-ready' });
    expect(p.coordinator.workers).toBe(1);
  });

  it('replaces a worker that dies mid-evaluation, redoes its work, and ends as a run without the fault', () => {
    const clean = setup(12, 3, 2);
    clean.p.page({ type: 'evolve-start', settings: clean.settings, workers: 2 });
    clean.p.readyAll();
    clean.p.drain(rng(5), fakeEvaluate);

    const { p, made, settings } = setup(12, 3, 2);
    p.page({ type: 'evolve-start', settings, workers: 2 });
    p.readyAll();
    p.answer(rng(1), fakeEvaluate);
    const lost = p.inFlight.filter((f) => f.worker === 1).flatMap((f) => f.msg.items.map((i) => i.index));
    expect(lost.length).toBeGreaterThan(0);
    p.coordinator.workerFailed(1, 'injected crash'); // its error event
    expect(p.respawned).toEqual([1]);
    expect(p.errors()).toEqual(['Evaluation worker 2 of 2 failed: injected crash; a new one took its place and its work is redone']);
    expect(p.coordinator.workers).toBe(2);
    // The lost work is handed out again (to worker 0, with room, or the new worker 1 once ready).
    p.coordinator.fromEvaluator(1, { type: 'eval-ready' });
    const resent = p.inFlight.flatMap((f) => f.msg.items.map((i) => i.index));
    expect(resent).toEqual(expect.arrayContaining(lost));
    p.drain(rng(5), fakeEvaluate);
    expect(p.last('evolve-snapshot')?.phase).toBe('done');
    expect(p.last('evolve-snapshot')?.history).toBe(clean.p.last('evolve-snapshot')?.history);
    // Every individual of every generation was told exactly once.
    expect(made[0]?.history.length).toBe(3);
  });

  it('finds a hung worker by its overdue batch, replaces it and finishes the same', () => {
    const clean = setup(12, 2, 2);
    clean.p.page({ type: 'evolve-start', settings: clean.settings, workers: 2 });
    clean.p.readyAll();
    clean.p.drain(rng(5), fakeEvaluate);

    const { p, settings } = setup(12, 2, 2);
    p.page({ type: 'evolve-start', settings, workers: 2 });
    p.readyAll();
    const random = rng(2);
    // Worker 1 hangs: its batches never come back. Worker 0 answers one batch per 10 ms.
    const hung = p.inFlight.filter((f) => f.worker === 1);
    p.inFlight = p.inFlight.filter((f) => f.worker !== 1);
    for (let i = 0; i < 3; i++) {
      p.clock += 10;
      p.answer(random, fakeEvaluate);
    }
    p.drain(random, fakeEvaluate); // worker 0 does all it can; the generation waits for worker 1's batches
    expect(p.last('evolve-snapshot')?.generation).toBe(0);
    p.coordinator.tick();
    expect(p.respawned).toEqual([]); // not yet: at least MIN_HANG_MS
    p.clock += MIN_HANG_MS - 40;
    p.coordinator.tick();
    expect(p.respawned).toEqual([]);
    p.clock += HANG_FACTOR * 10 * 20 * MAX_BATCH;
    p.coordinator.tick();
    expect(p.respawned).toEqual([1]);
    expect(p.errors().at(-1)).toMatch(/^Evaluation worker 2 of 2 failed: it stopped answering \(hung\); a new one took its place/);
    // A late answer of the hung worker's batch (it was replaced) is dropped.
    const late = hung[0];
    if (late) p.coordinator.fromEvaluator(1, { type: 'eval-results', batch: late.msg.batch, results: [{ index: late.msg.items[0]?.index ?? 0, evaluation: '{"fitness":1e9}' }] });
    p.coordinator.fromEvaluator(1, { type: 'eval-ready' });
    p.drain(random, fakeEvaluate);
    expect(p.last('evolve-snapshot')?.phase).toBe('done');
    expect(p.last('evolve-snapshot')?.history).toBe(clean.p.last('evolve-snapshot')?.history);
  });

  it('a slot replaced MAX_REPLACEMENTS times stays dead', () => {
    const { p, settings } = setup(12, 1, 0);
    p.page({ type: 'evolve-start', settings, workers: 2 });
    p.readyAll();
    for (let k = 0; k < MAX_REPLACEMENTS; k++) {
      p.coordinator.workerFailed(1, 'crash');
      p.coordinator.fromEvaluator(1, { type: 'eval-ready' });
    }
    expect(p.respawned).toEqual(Array.from({ length: MAX_REPLACEMENTS }, () => 1));
    p.coordinator.workerFailed(1, 'crash');
    expect(p.coordinator.workers).toBe(1);
    expect(p.errors().at(-1)).toBe('Evaluation worker 2 of 2 failed: crash; 1 left');
    p.drain(rng(3), fakeEvaluate);
    expect(p.last('evolve-snapshot')?.phase).toBe('done');
  });

  it('passes a test’s fault to the worker named', () => {
    const { p, settings } = setup(12, 1, 0);
    p.page({ type: 'evolve-start', settings, workers: 2 });
    p.page({ type: 'pool-fault', worker: 1, fault: 'hang' });
    p.page({ type: 'pool-fault', worker: 7, fault: 'crash' }); // no such worker: ignored
    expect(p.faults).toEqual([{ worker: 1, fault: 'hang' }]);
  });

  it('pauses the run when no worker is left', () => {
    const { p, settings } = setup(12, 1, 0);
    p.page({ type: 'evolve-start', settings, workers: 1 });
    p.coordinator.workerFailed(0, 'it could not start');
    expect(p.errors().at(-1)).toMatch(/^Evaluation worker 1 of 1 failed: it could not start; 0 left; the run is paused/);
    expect(p.last('evolve-snapshot')?.phase).toBe('paused');
    // Continuing tries a new pool of the same size, and the run goes on.
    p.page({ type: 'evolve-continue' });
    expect(p.spawned).toEqual([1, 1]);
    p.readyAll();
    p.drain(rng(1), fakeEvaluate);
    expect(p.last('evolve-snapshot')?.phase).toBe('done');
    // So does a new run after a failure.
    p.coordinator.workerFailed(0, 'gone');
    expect(p.respawned).toEqual([0]); // it had worked: a new one takes its place
    p.page({ type: 'evolve-start', settings, workers: 1 });
    expect(p.spawned).toEqual([1, 1]);
  });

  it('redoes a failed evaluation once in a new worker, pauses when it fails again, and continuing retries it', () => {
    const { p, made, settings } = setup(6, 1, 0);
    p.page({ type: 'evolve-start', settings, workers: 1 });
    p.readyAll();
    let fail = true;
    const flaky = (g: string, s: number, dt: number, c: number | null) => {
      if (fail) throw new Error('genome: bad\nline 2');
      return fakeEvaluate(g, s, dt, c);
    };
    p.answer(rng(1), flaky);
    // The first failure may be the worker's (a wasm trap): a new worker redoes it.
    expect(p.respawned).toEqual([0]);
    expect(p.errors()).toEqual(['Evaluation worker 1 of 1 failed: evaluation failed (genome: bad line 2); a new one took its place and its work is redone']);
    expect(p.last('evolve-snapshot')?.phase).toBe('running');
    p.coordinator.fromEvaluator(0, { type: 'eval-ready' });
    p.answer(rng(1), flaky);
    expect(p.errors().at(-1)).toBe('evaluation failed: genome: bad line 2; the run is paused');
    expect(p.last('evolve-snapshot')?.phase).toBe('paused');
    p.drain(rng(1), fakeEvaluate); // the other batch in flight still counts
    const before = p.sent.length;
    fail = false;
    p.page({ type: 'evolve-continue' });
    expect(p.sent.length).toBeGreaterThan(before);
    p.drain(rng(1), flaky);
    expect(p.last('evolve-snapshot')?.phase).toBe('done');
    expect(made[0]?.tells.flat().sort()).toEqual([0, 1, 2, 3, 4, 5]);
  });

  it('sends nothing new while pausing, reports paused once the pool is idle, and continues', () => {
    const { p, settings } = setup(30, 2, 0);
    p.page({ type: 'evolve-start', settings, workers: 2 });
    p.readyAll();
    p.answer(rng(1), fakeEvaluate);
    p.page({ type: 'evolve-pause' });
    expect(p.coordinator.phase).toBe('pausing');
    const sent = p.sent.length;
    p.drain(rng(2), fakeEvaluate);
    expect(p.sent.length).toBe(sent);
    const paused = p.last('evolve-snapshot');
    expect(paused?.phase).toBe('paused');
    expect(paused?.evaluated).toBeLessThan(30);
    // Pausing again, or a second pause message, changes nothing.
    p.page({ type: 'evolve-pause' });
    expect(p.coordinator.phase).toBe('paused');
    p.page({ type: 'evolve-continue' });
    expect(p.coordinator.phase).toBe('running');
    p.drain(rng(3), fakeEvaluate);
    expect(p.last('evolve-snapshot')?.phase).toBe('done');
  });

  it('pauses at once when nothing is out', () => {
    const { p, settings } = setup(6, 1, 0);
    p.page({ type: 'evolve-start', settings, workers: 1 }); // no worker ready: nothing out
    p.page({ type: 'evolve-pause' });
    expect(p.last('evolve-snapshot')?.phase).toBe('paused');
    p.readyAll();
    expect(p.sent).toEqual([]); // still paused
  });

  it('tells a generation with nothing to evaluate at once', () => {
    const { p, made, settings } = setup(4, 3, 4); // every individual after generation 0 is an elite
    p.page({ type: 'evolve-start', settings, workers: 1 });
    p.readyAll();
    p.drain(rng(1), fakeEvaluate);
    expect(p.last('evolve-snapshot')?.phase).toBe('done');
    expect(made[0]?.tells.slice(-2)).toEqual([[], []]);
  });

  it('resumes a saved state', () => {
    const { p, made } = setup(6, 2, 0);
    p.page({ type: 'evolve-resume', state: JSON.stringify({ gen: 1, told: [[0, 1], [1, 1]] }), workers: 1 });
    expect(p.last('evolve-snapshot')).toMatchObject({ phase: 'running', generation: 1, toEvaluate: 4, evaluated: 0 });
    p.readyAll();
    p.drain(rng(1), fakeEvaluate);
    expect(made[0]?.tells.flat().sort()).toEqual([2, 3, 4, 5]);
  });

  it('reports a run that cannot start in one line and keeps the current one', () => {
    const { p, made, settings } = setup(6, 1, 0);
    p.page({ type: 'evolve-start', settings, workers: 1 });
    p.page({ type: 'evolve-start', settings: { ...settings, population: 1 }, workers: 1 });
    expect(p.errors()).toEqual(['population: 1 is out of range [2, 10000]']);
    expect(made[0]?.freed).toBe(false);
    p.readyAll();
    p.drain(rng(1), fakeEvaluate);
    expect(p.last('evolve-snapshot')?.phase).toBe('done');
  });

  it('in watch mode holds after each generation until the page has shown its champion, and ends as an unwatched run', () => {
    const watched = setup(10, 3, 2);
    const w = watched.p;
    w.page({ type: 'evolve-start', settings: watched.settings, workers: 2, watch: true });
    w.readyAll();
    w.drain(rng(5), fakeEvaluate);
    // Generation 0 is done: nothing more goes out until the page says it was shown.
    expect(w.coordinator.held).toBe(true);
    expect(w.last('evolve-snapshot')?.generation).toBe(1);
    expect(w.inFlight).toEqual([]);
    const sent = w.sent.length;
    w.page({ type: 'evolve-watched', generation: 0 });
    expect(w.coordinator.held).toBe(false);
    expect(w.sent.length).toBeGreaterThan(sent);
    w.drain(rng(5), fakeEvaluate);
    expect(w.coordinator.held).toBe(true);
    // Pausing while held pauses at once; what the page watched meanwhile still counts.
    w.page({ type: 'evolve-pause' });
    expect(w.last('evolve-snapshot')?.phase).toBe('paused');
    w.page({ type: 'evolve-watched', generation: 1 });
    expect(w.inFlight).toEqual([]);
    w.page({ type: 'evolve-continue' });
    w.drain(rng(5), fakeEvaluate);
    // The last generation needs no watching to end; watch off lets a held run go on.
    expect(w.last('evolve-snapshot')?.phase).toBe('done');
    const plain = setup(10, 3, 2);
    plain.p.page({ type: 'evolve-start', settings: plain.settings, workers: 2 });
    plain.p.readyAll();
    plain.p.drain(rng(5), fakeEvaluate);
    expect(plain.p.last('evolve-snapshot')?.phase).toBe('done');
    expect(watched.made[0]?.history).toEqual(plain.made[0]?.history);
    expect(watched.made[0]?.tells.flat().sort()).toEqual(plain.made[0]?.tells.flat().sort());
  });

  it('lets a held run go on when watch mode is turned off', () => {
    const { p, settings } = setup(8, 3, 0);
    p.page({ type: 'evolve-start', settings, workers: 1, watch: true });
    p.readyAll();
    p.drain(rng(2), fakeEvaluate);
    expect(p.coordinator.held).toBe(true);
    p.page({ type: 'evolve-watch', watch: false });
    expect(p.coordinator.held).toBe(false);
    p.drain(rng(2), fakeEvaluate);
    expect(p.last('evolve-snapshot')?.phase).toBe('done');
  });

  it('writes results JSON with the evaluation text untouched', () => {
    const text = '{"fitness":0.1234567890123456789,"distance":1e-7,"steps":3,"outcome":"complete"}';
    expect(resultsJson([{ index: 4, evaluation: text }])).toBe(`[{"index":4,"evaluation":${text}}]`);
    expect(resultsJson([])).toBe('[]');
  });
});
