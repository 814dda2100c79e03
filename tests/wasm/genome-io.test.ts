// What the page exports and imports, against the wasm core: every genome the
// core writes (random bodies, a stage-1 population after a few generations)
// passes the page's schema check, so an exported champion always imports; and
// the swimmer's own report after N steps (what the page shows and exports) is
// `evoswim swim --steps N`'s, bit for bit.
import { readFileSync } from 'node:fs';
import { beforeAll, describe, expect, it } from 'vitest';
import { checkGenomeText, exportGenome } from '../../web/src/client/genome-file';
import { Evolution, Swimmer, evaluateJson, randomGenome, swimJson, validateGenome } from '../../web/src/wasm';
import { REFERENCE, initWasm } from './helpers';

beforeAll(() => initWasm());

describe('genomes written by the core pass the page schema check', () => {
  it('300 random bodies', () => {
    for (let seed = 0; seed < 300; seed++) checkGenomeText(randomGenome(seed), `random ${seed}`);
  });

  it('a stage-1 population over four generations (mutated, grafted, crossed)', () => {
    const e = Evolution.create(JSON.stringify({ seed: 5, population: 30, generations: 4, steps: 20 }));
    try {
      let checked = 0;
      while (!e.isDone()) {
        const asked = e.ask();
        for (const a of asked) {
          checkGenomeText(a.genome, `individual ${a.index}`);
          checked++;
        }
        e.tellJson(JSON.stringify(asked.map((a) => JSON.parse(`{"index":${a.index},"evaluation":${evaluateJson(a.genome, 20, 0.05, e.cullThreshold())}}`))));
      }
      const champion = e.championGenomeJson();
      expect(champion).not.toBeNull();
      checkGenomeText(champion ?? '', 'champion');
      expect(checked).toBeGreaterThanOrEqual(90);
    } finally {
      e.free();
    }
  });
});

describe("the swimmer's report is evoswim swim's", () => {
  it('after 1, 37 and 120 steps, taken in frames of any size, and in the exported file', () => {
    const genome = readFileSync(REFERENCE, 'utf8');
    const s = new Swimmer(genome, 0.05);
    try {
      let done = 0;
      for (const [n, frames] of [
        [1, [1]],
        [37, [3, 10, 10, 13]],
        [120, [7, 76]],
      ] as const) {
        for (const f of frames) s.step(f);
        done += frames.reduce((a, b) => a + b, 0);
        expect(done).toBe(n);
        const page = JSON.parse(s.reportJson()) as { distance: number; fitness: number; steps: number };
        const cli = JSON.parse(swimJson(genome, n, 0.05)) as { distance: number; fitness: number; steps: number };
        expect(s.reportJson()).toBe(swimJson(genome, n, 0.05));
        expect(page.steps).toBe(n);
        const file = exportGenome(genome, {
          source: 'test',
          measured: { mode: 'swim', steps: n, dt: 0.05, distance: page.distance, fitness: page.fitness, blewUp: false },
          when: 't',
        });
        const m = JSON.parse(file).provenance.page.measured;
        // Through JSON and back: the same doubles.
        expect(m.distance).toBe(cli.distance);
        expect(m.fitness).toBe(cli.fitness);
        expect(swimJson(file, n, 0.05)).toBe(swimJson(genome, n, 0.05));
      }
    } finally {
      s.free();
    }
  });
});

describe('a body whose parts sit inside one another is refused on import', () => {
  // Ten parts in a chain within Table 1, each folded back onto its parent
  // (theta = phi = delta = pi): all ten in one place. The CLI refuses it with
  // the same line (cli/tests/edges.rs).
  const folded = JSON.stringify({
    format: 'evoswim-genome',
    version: 1,
    cycle_duration: 0.8,
    root: 0,
    nodes: [{ length: 1, radius: 0.4, recursion_limit: 10, dofs: [{ min: -0.6, max: 0.6, controller: { points: [0.5, -0.5], phase: 0 } }] }],
    edges: [{ from: 0, to: 0, l_percent: 1, theta: Math.PI, phi: Math.PI, delta: Math.PI, length_scale: 1, radius_scale: 1 }],
  });
  it('passes the schema, and the core names the two parts and the overlap in one line', () => {
    checkGenomeText(folded, 'folded.json');
    const want = /^nodes: body parts 0 and 5 \(nodes 0 and 0\) overlap by 0\.80 m at rest, more than the contact can push apart/;
    expect(() => validateGenome(folded)).toThrow(want);
    expect(() => new Swimmer(folded, 0.05)).toThrow(want);
  });
});
