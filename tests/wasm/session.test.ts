// The worker's session over the real wasm Swimmer, as the page runs it.
import { afterEach, beforeAll, describe, expect, it } from 'vitest';
import { Swimmer, randomGenome } from '../../web/src/wasm';
import { Session } from '../../web/src/worker/session';
import { initWasm } from './helpers';

beforeAll(initWasm);

let session: Session | null = null;
afterEach(() => {
  session?.close();
  session = null;
});

describe('the worker session over wasm', () => {
  it('plays a random creature frame by frame, 7 finite floats a part', () => {
    session = new Session({ makeSwimmer: (g, dt) => new Swimmer(g, dt), randomGenome: (seed) => randomGenome(seed) });
    const loaded = session.handle({ type: 'load-random', seed: 1, dt: 0.05 });
    if (loaded?.type !== 'loaded') throw new Error(`not loaded: ${JSON.stringify(loaded)}`);
    expect(loaded.shapes).toHaveLength(2 * loaded.bodyParts);
    expect(loaded.poses).toHaveLength(7 * loaded.bodyParts);
    let steps = 0;
    let last = Array.from(loaded.poses);
    for (const n of [1, 1, 3, 10]) {
      const p = session.handle({ type: 'frame', steps: n });
      if (p?.type !== 'poses') throw new Error(`no poses: ${JSON.stringify(p)}`);
      steps += n;
      expect(p.steps).toBe(steps);
      expect(p.poses).toHaveLength(7 * loaded.bodyParts);
      expect(p.poses.every(Number.isFinite)).toBe(true);
      expect(Array.from(p.poses)).not.toEqual(last);
      last = Array.from(p.poses);
      expect(p.blewUp).toBe(false);
    }
  });

  it('reports a bad genome as a one-line error', () => {
    session = new Session({ makeSwimmer: (g, dt) => new Swimmer(g, dt), randomGenome: (seed) => randomGenome(seed) });
    expect(() => session?.handle({ type: 'load', genome: '{"format":"evoswim-genome"}', dt: 0.05 })).toThrow(/^[^\n]+$/);
  });
});
