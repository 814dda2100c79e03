// Stage 1 through the page's coordinator over the real wasm package: the result
// is a function of the settings only. The number of workers, the order results
// come back in, a pause and a resume from the saved state change nothing, and
// the history and champion equal the native CLI's (`evoswim evolve`).
import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import type { EvolveSettings, EvolveSnapshotMessage } from '../../web/src/shared/protocol';
import { Evolution, evaluateJson, type GenerationStats } from '../../web/src/wasm';
import { FakePool, rng } from '../web/fake-pool';
import { NATIVE, ROOT, initWasm } from './helpers';

const make = { create: (s: string) => Evolution.create(s), restore: (s: string) => Evolution.restore(s) };
const SMALL: EvolveSettings = { seed: 3, population: 12, generations: 3, steps: 80, phase_shift: false };

let dir: string;
const pools: FakePool[] = [];

beforeAll(() => {
  initWasm();
  dir = mkdtempSync(join(tmpdir(), 'evoswim-evolve-'));
});

afterAll(() => {
  for (const p of pools) p.coordinator.close();
  rmSync(dir, { recursive: true, force: true });
});

function pool(): FakePool {
  const p = new FakePool(make);
  pools.push(p);
  return p;
}

interface Outcome {
  history: string;
  champion: string | null;
  snapshots: EvolveSnapshotMessage[];
}

function finish(p: FakePool): Outcome {
  const done = p.last('evolve-snapshot');
  expect(p.errors()).toEqual([]);
  if (done?.phase !== 'done') throw new Error(`the run did not finish: ${JSON.stringify(done?.phase)}`);
  return {
    history: done.history,
    champion: done.champion,
    snapshots: p.posts.filter((m): m is EvolveSnapshotMessage => m.type === 'evolve-snapshot'),
  };
}

/** A whole run with `workers` fake workers answering in an order drawn from `order`. */
function evolve(settings: EvolveSettings, workers: number, order: number): Outcome {
  const p = pool();
  p.page({ type: 'evolve-start', settings, workers });
  expect(p.spawned).toEqual([workers]);
  p.readyAll();
  p.drain(rng(order), evaluateJson);
  return finish(p);
}

function native(settings: EvolveSettings, threads: number) {
  if (!existsSync(NATIVE)) throw new Error(`${NATIVE} is missing: run \`cargo build --release\``);
  const out = join(dir, `native-${settings.seed}-${threads}-${settings.phase_shift}.json`);
  const args = ['evolve', '--seed', String(settings.seed), '--population', String(settings.population)];
  args.push('--generations', String(settings.generations), '--steps', String(settings.steps), '--threads', String(threads));
  args.push('--out', out, '--quiet');
  if (settings.phase_shift) args.push('--phase-shift');
  const stdout = execFileSync(NATIVE, args, { cwd: ROOT, encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'] });
  const result = JSON.parse(stdout) as { best_fitness: number; history: GenerationStats[] };
  return { result, genome: readFileSync(out, 'utf8') };
}

/** A genome's body and brain, without where it came from. */
function body(genome: string | null): unknown {
  if (genome === null) throw new Error('no champion');
  const g = JSON.parse(genome) as Record<string, unknown>;
  expect(g.provenance).toBeDefined();
  delete g.provenance;
  return g;
}

describe('stage 1 through the coordinator, over wasm', () => {
  let one: Outcome;

  beforeAll(() => {
    one = evolve(SMALL, 1, 1);
  });

  it('records every generation, and a champion', () => {
    const history = JSON.parse(one.history) as GenerationStats[];
    expect(history.map((h) => h.generation)).toEqual([0, 1, 2]);
    for (const h of history) {
      expect(Number.isFinite(h.best)).toBe(true);
      expect(h.complete + h.culled + h.blew_up).toBe(SMALL.population);
    }
    expect(history[0]?.evaluated).toBe(SMALL.population);
    expect(one.champion).toContain('"evoswim-genome"');
    // A snapshot at the start, after each generation (the last one is `done`).
    expect(one.snapshots.map((s) => [s.phase, s.generation])).toEqual([
      ['running', 0],
      ['running', 1],
      ['running', 2],
      ['done', 3],
    ]);
  });

  it('gives the same history and champion, byte for byte, with 3 workers in another order', () => {
    for (const order of [2, 3]) {
      const three = evolve(SMALL, 3, order);
      expect(three.history).toBe(one.history);
      expect(three.champion).toBe(one.champion);
    }
  });

  it('equals the native CLI: the same history, and the same champion but for provenance', () => {
    const n = native(SMALL, 2);
    expect(JSON.parse(one.history)).toEqual(n.result.history);
    expect(body(one.champion)).toEqual(body(n.genome));
    const champion = JSON.parse(one.champion ?? 'null') as { provenance: { fitness: number } };
    expect(champion.provenance.fitness).toBe(n.result.best_fitness);
  });

  it('hands every evaluation of a generation that generation’s cull threshold', () => {
    const p = pool();
    p.page({ type: 'evolve-start', settings: { ...SMALL, generations: 4 }, workers: 2 });
    p.readyAll();
    p.drain(rng(8), evaluateJson);
    expect(p.last('evolve-snapshot')?.phase).toBe('done');
    let numbers = 0;
    for (const f of p.sent) {
      const snap = p.posts
        .slice(0, f.posted)
        .reverse()
        .find((m) => m.type === 'evolve-snapshot');
      if (snap?.type !== 'evolve-snapshot') throw new Error('a batch before any snapshot');
      // The threshold as the core gives it for the state the batch was sent from.
      const e = Evolution.restore(snap.state);
      try {
        expect(f.msg.cull).toBe(e.cullThreshold() ?? null);
      } finally {
        e.free();
      }
      if (f.msg.cull !== null) numbers++;
    }
    // Not vacuous: from generation 1 on, the cull is in force.
    expect(numbers).toBeGreaterThan(0);
  });

  it('equals the native CLI with the phase shift too, whatever the worker count', () => {
    const settings: EvolveSettings = { seed: 11, population: 8, generations: 2, steps: 60, phase_shift: true };
    const a = evolve(settings, 1, 5);
    const b = evolve(settings, 3, 6);
    expect(b.history).toBe(a.history);
    expect(b.champion).toBe(a.champion);
    const n = native(settings, 1);
    expect(JSON.parse(a.history)).toEqual(n.result.history);
    expect(body(a.champion)).toEqual(body(n.genome));
    expect(JSON.parse(a.champion ?? '{}')).toMatchObject({ provenance: { settings: { phase_shift: true } } });
  });

  it('resumes from a state saved mid-generation to the same end as an uninterrupted run', () => {
    const p = pool();
    p.page({ type: 'evolve-start', settings: SMALL, workers: 2 });
    p.readyAll();
    const random = rng(9);
    // Into generation 1, then pause with some of it evaluated and some in flight.
    while ((p.last('evolve-snapshot')?.generation ?? 0) < 1) expect(p.answer(random, evaluateJson)).toBe(true);
    expect(p.answer(random, evaluateJson)).toBe(true);
    p.page({ type: 'evolve-pause' });
    expect(p.coordinator.phase).toBe('pausing');
    p.drain(random, evaluateJson);
    const paused = p.last('evolve-snapshot');
    expect(paused?.phase).toBe('paused');
    expect(paused?.generation).toBe(1);
    expect(paused?.evaluated).toBeGreaterThan(0);
    expect(paused?.evaluated).toBeLessThan(paused?.toEvaluate ?? 0);
    expect(p.inFlight).toEqual([]);
    const state = paused?.state ?? '';
    // The page reloads: a new coordinator, a new pool, the saved state.
    const q = pool();
    q.page({ type: 'evolve-resume', state, workers: 3 });
    const resumed = q.last('evolve-snapshot');
    expect(resumed?.generation).toBe(1);
    expect(resumed?.evaluated).toBe(0);
    // Only what was not yet evaluated is asked for.
    expect(resumed?.toEvaluate).toBe((paused?.toEvaluate ?? 0) - (paused?.evaluated ?? 0));
    q.readyAll();
    q.drain(rng(10), evaluateJson);
    const end = finish(q);
    expect(end.history).toBe(one.history);
    expect(end.champion).toBe(one.champion);
  });

  it('restores a saved state to an equal state', () => {
    const e = Evolution.create(JSON.stringify(SMALL));
    try {
      const asked = e.ask();
      const first = asked.slice(0, 5).map((a) => `{"index":${a.index},"evaluation":${evaluateJson(a.genome, 80, 0.05, e.cullThreshold())}}`);
      expect(e.tellJson(`[${first.join(',')}]`)).toBe(false);
      const r = Evolution.restore(e.stateJson());
      try {
        expect(r.stateJson()).toBe(e.stateJson());
        expect(r.ask().map((a) => a.index)).toEqual(asked.slice(5).map((a) => a.index));
      } finally {
        r.free();
      }
    } finally {
      e.free();
    }
  });

  it('reports a bad saved state as a one-line error and keeps working', () => {
    const p = pool();
    p.page({ type: 'evolve-resume', state: '{"settings": {}}', workers: 1 });
    const errors = p.posts.filter((m) => m.type === 'evolve-error');
    expect(errors).toHaveLength(1);
    expect(errors[0]).toMatchObject({ type: 'evolve-error', during: 'resume' });
    expect(p.errors()[0]).toMatch(/^[^\n]+$/);
    expect(p.coordinator.phase).toBe('idle');
    p.page({ type: 'evolve-start', settings: { ...SMALL, generations: 1 }, workers: 1 });
    p.readyAll();
    p.drain(rng(1), evaluateJson);
    expect(p.last('evolve-snapshot')?.phase).toBe('done');
  });

  it('reports bad settings as a one-line error naming the field', () => {
    const p = pool();
    p.page({ type: 'evolve-start', settings: { ...SMALL, population: 1 }, workers: 1 });
    expect(p.errors()).toHaveLength(1);
    expect(p.errors()[0]).toMatch(/population/);
    expect(p.coordinator.phase).toBe('idle');
  });
});
