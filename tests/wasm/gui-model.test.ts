// The settings panel against the core (over the wasm package): the panel's
// paper values are sim-core's defaults; what it sends with the paper's values
// changes no run; changed values reach the runs through the page's own
// coordinator, with the same result as `evoswim evolve --settings FILE`; and the
// core's one-line objections are the ones the page shows.
import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { copySettings, evolveExtras, PAPER, trainExtras } from '../../web/src/client/gui-model';
import type { EvolveSettings } from '../../web/src/shared/protocol';
import {
  checkEvolveSettingsJson,
  checkTrainSettingsJson,
  defaultEvolveSettingsJson,
  defaultTrainSettingsJson,
  evaluateJson,
  Evolution,
  randomGenome,
  Swimmer,
  type GenerationStats,
} from '../../web/src/wasm';
import { FakePool, rng } from '../web/fake-pool';
import { NATIVE, ROOT, initWasm } from './helpers';

let dir: string;
const pools: FakePool[] = [];

beforeAll(() => {
  initWasm();
  dir = mkdtempSync(join(tmpdir(), 'evoswim-gui-'));
});

afterAll(() => {
  for (const p of pools) p.coordinator.close();
  rmSync(dir, { recursive: true, force: true });
});

function evolve(settings: EvolveSettings): { history: string; champion: string | null } {
  const p = new FakePool({ create: (s: string) => Evolution.create(s), restore: (s: string) => Evolution.restore(s) });
  pools.push(p);
  p.page({ type: 'evolve-start', settings, workers: 2 });
  p.readyAll();
  p.drain(rng(5), evaluateJson);
  expect(p.errors()).toEqual([]);
  const done = p.last('evolve-snapshot');
  if (done?.phase !== 'done') throw new Error('the run did not finish');
  return { history: done.history, champion: done.champion };
}

const BASE: EvolveSettings = { seed: 6, population: 8, generations: 3, steps: 60, phase_shift: false };

describe('the settings panel and the core', () => {
  it('has the core’s defaults as the paper’s values', () => {
    const core = JSON.parse(defaultEvolveSettingsJson()) as Record<string, unknown>;
    const e = evolveExtras(PAPER);
    const physics = core.physics as { integrator: string; muscle: { stress: number; time_constant: number } };
    expect({ integrator: physics.integrator, muscle: physics.muscle }).toEqual(e.physics);
    for (const [k, v] of Object.entries(e)) {
      if (k === 'ranges' || k === 'mutation' || k === 'physics') continue;
      // sim-core writes its f32 values in their shortest form: 0.2, not 0.20000000298023224.
      expect(core[k], k).toEqual(v);
    }
    const ranges = core.ranges as Record<string, [number, number]>;
    for (const [k, [lo, hi]] of Object.entries(e.ranges)) expect(ranges[k], k).toEqual([lo, hi]);
    expect(Object.keys(ranges).sort()).toEqual(Object.keys(e.ranges).sort());
    const mutation = core.mutation as Record<string, number>;
    for (const [k, v] of Object.entries(e.mutation)) expect(mutation[k], k).toEqual(v);
    expect(Object.keys(mutation).sort()).toEqual(Object.keys(e.mutation).sort());
    const train = JSON.parse(defaultTrainSettingsJson()) as Record<string, unknown>;
    const tp = train.physics as { integrator: string; muscle: unknown };
    expect({ k1: train.k1, k2: train.k2, k3: train.k3, drag_form: train.drag_form, physics: { integrator: tp.integrator, muscle: tp.muscle } }).toEqual(trainExtras(PAPER));
  });

  it('accepts the paper’s values, and says what is wrong with bad ones in one line', () => {
    expect(() => checkEvolveSettingsJson(JSON.stringify({ seed: 1, ...evolveExtras(PAPER) }))).not.toThrow();
    expect(() => checkTrainSettingsJson(JSON.stringify(trainExtras(PAPER)))).not.toThrow();
    const bad = copySettings(PAPER);
    bad.ranges.radius = [0.3, 0.2];
    expect(() => checkEvolveSettingsJson(JSON.stringify(evolveExtras(bad)))).toThrow(/^ranges\.radius: min 0\.3 is above max 0\.2$/);
    bad.ranges.radius = [0.05, 0.2];
    expect(() => checkEvolveSettingsJson(JSON.stringify(evolveExtras(bad)))).toThrow(/^ranges\.radius: \[0\.05, 0\.2\] is outside the allowed \[0\.1, 0\.4\]$/);
    expect(() => checkEvolveSettingsJson(JSON.stringify({ elite_fraction: 1.5 }))).toThrow(/^elite_fraction: 1\.5 is out of range \[0, 1\]$/);
    expect(() => checkTrainSettingsJson(JSON.stringify({ k2: -1 }))).toThrow(/^k2: -1 is out of range \[0, 100\]$/);
    // The coordinator refuses to start such a run, with the same line.
    const p = new FakePool({ create: (s: string) => Evolution.create(s), restore: (s: string) => Evolution.restore(s) });
    pools.push(p);
    p.page({ type: 'evolve-start', settings: { ...BASE, ranges: { radius: [0.3, 0.2] } }, workers: 1 });
    expect(p.errors()).toEqual(['ranges.radius: min 0.3 is above max 0.2']);
  });

  it('changes no run with the paper’s values, and changes the run with others', () => {
    const plain = evolve(BASE);
    const paper = evolve({ ...BASE, ...evolveExtras(PAPER) });
    expect(paper.history).toBe(plain.history);
    const narrow = copySettings(PAPER);
    narrow.ranges.radius = [0.25, 0.3];
    narrow.ranges.scale = [1, 1];
    const other = evolve({ ...BASE, ...evolveExtras(narrow) });
    expect(other.history).not.toBe(plain.history);
    const g = JSON.parse(other.champion ?? 'null') as { nodes: { radius: number }[]; edges: { radius_scale: number }[] };
    for (const n of g.nodes) expect(n.radius >= 0.25 && n.radius <= 0.3).toBe(true);
    for (const e of g.edges) expect(e.radius_scale).toBe(1);
  });

  it('gives the native CLI’s run for the same settings file (`evoswim evolve --settings`)', () => {
    if (!existsSync(NATIVE)) throw new Error(`${NATIVE} is missing: run \`cargo build --release\``);
    const s = copySettings(PAPER);
    s.elite_fraction = 0.25;
    s.copy_rate = 0.5;
    s.graft_rate = 0.1;
    s.mutation.parameters_per_genotype = 5;
    s.ranges.length = [0.4, 0.9];
    s.ranges.body_parts = [4, 8];
    s.drag_form = 'printed';
    const settings = { ...BASE, ...evolveExtras(s) };
    const page = evolve(settings);
    const file = join(dir, 'settings.json');
    writeFileSync(file, JSON.stringify(settings));
    const out = join(dir, 'native.json');
    const stdout = execFileSync(NATIVE, ['evolve', '--settings', file, '--out', out, '--quiet'], { cwd: ROOT, encoding: 'utf8' });
    const native = JSON.parse(stdout) as { history: GenerationStats[] };
    expect(JSON.parse(page.history)).toEqual(native.history);
    const body = (text: string) => {
      const g = JSON.parse(text) as Record<string, unknown>;
      delete g.provenance;
      return g;
    };
    expect(body(page.champion ?? '{}')).toEqual(body(readFileSync(out, 'utf8')));
  });

  it('swims a creature differently in printed water, and the same in the default one', () => {
    const genome = randomGenome(130);
    const run = (drag?: 'consistent' | 'printed') => {
      const s = new Swimmer(genome, 0.05, drag);
      s.step(200);
      const com = s.com();
      s.free();
      return com;
    };
    expect(run('consistent')).toEqual(run());
    expect(run('printed')).not.toEqual(run());
    expect(() => new Swimmer(genome, 0.05, 'wet' as 'printed')).toThrow(/drag_form/);
    // The evaluations of stage 1 too.
    const e = (drag?: 'consistent' | 'printed') => evaluateJson(genome, 200, 0.05, null, drag);
    expect(e('consistent')).toBe(e());
    expect(e('printed')).not.toBe(e());
  });
});
