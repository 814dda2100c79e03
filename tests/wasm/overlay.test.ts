// The classroom's data path over the real wasm build: the worker's session sends
// sim-core `inspect`'s overlay buffer only when a frame asks for it, the page's
// decoder reads it (drag per part, a unit axis per DOF), and the dots every 10
// steps and the poses every 30 come for straight swimming as for following.
import { readFileSync } from 'node:fs';
import { afterEach, beforeAll, describe, expect, it } from 'vitest';
import { readOverlay, readOverlays } from '../../web/src/shared/overlay';
import { Follower, Swimmer } from '../../web/src/wasm';
import { Session } from '../../web/src/worker/session';
import { initWasm, REFERENCE, ROOT } from './helpers';

beforeAll(initWasm);

let session: Session | null = null;
afterEach(() => {
  session?.close();
  session = null;
});

function make(): Session {
  return new Session({
    makeSwimmer: (g, dt) => new Swimmer(g, dt),
    makeFollower: (g, p) => new Follower(g, p),
    randomGenome: () => {
      throw new Error('not used');
    },
  });
}

describe('the overlay and figure data over wasm', () => {
  it('sends the overlay only when asked, one per step, and it describes every part and DOF', () => {
    session = make();
    const loaded = session.handle({ type: 'load', genome: readFileSync(REFERENCE, 'utf8'), dt: 0.05 });
    if (loaded?.type !== 'loaded') throw new Error('not loaded');
    const plain = session.handle({ type: 'frame', steps: 3 });
    if (plain?.type !== 'poses') throw new Error('no poses');
    expect(plain.overlay).toBeUndefined();
    const asked = session.handle({ type: 'frame', steps: 2, overlay: true });
    if (asked?.type !== 'poses' || !asked.overlay) throw new Error('no overlay');
    const views = readOverlays(asked.overlay);
    expect(views.map((v) => v.steps)).toEqual([4, 5]);
    const view = views[1];
    if (!view) return;
    // A frame of no steps (a paused page turning an overlay on) gets the state as it is.
    const still = session.handle({ type: 'frame', steps: 0, overlay: true });
    if (still?.type !== 'poses' || !still.overlay) throw new Error('no overlay for a frame of no steps');
    expect([...still.overlay]).toEqual([...asked.overlay.subarray(asked.overlay.length / 2)]);
    expect(readOverlay(still.overlay)?.steps).toBe(5);
    expect(view.time).toBeCloseTo(0.25, 5);
    expect(view.brain).toBe(false);
    expect(view.parts).toHaveLength(loaded.bodyParts);
    expect(view.dofs.length).toBeGreaterThan(0);
    // Each part's centre is its pose; water pushes back on the moving parts.
    view.parts.forEach((p, i) => expect(p.centre).toEqual([...asked.poses.slice(7 * i, 7 * i + 3)]));
    expect(view.parts.some((p) => Math.hypot(...p.force) > 0)).toBe(true);
    for (const d of view.dofs) {
      expect(Math.hypot(...d.axis)).toBeCloseTo(1, 5);
      expect(Number.isFinite(d.target) && Number.isFinite(d.angle)).toBe(true);
      expect(d.part).toBeGreaterThan(0); // the root has no joint
      expect(d.part).toBeLessThan(loaded.bodyParts);
    }
  });

  it('leaves a dot every 10 steps and a pose every 30 when swimming straight', () => {
    session = make();
    const loaded = session.handle({ type: 'load', genome: readFileSync(REFERENCE, 'utf8'), dt: 0.05 });
    if (loaded?.type !== 'loaded') throw new Error('not loaded');
    const p = session.handle({ type: 'frame', steps: 65 });
    if (p?.type !== 'poses') throw new Error('no poses');
    expect(p.trail).toHaveLength(6 * 3);
    const size = 1 + 7 * loaded.bodyParts;
    expect(p.strobe).toHaveLength(2 * size);
    expect([p.strobe?.[0], p.strobe?.[size]]).toEqual([30, 60]);
  });

  it("a follower's overlay carries the brain's outputs", () => {
    session = make();
    const genome = readFileSync(`${ROOT}public/creatures/s-curve-follower.json`, 'utf8');
    const path = readFileSync(`${ROOT}public/paths/s-curve.json`, 'utf8');
    session.handle({ type: 'follow', genome, path });
    const p = session.handle({ type: 'frame', steps: 30, overlay: true });
    if (p?.type !== 'poses' || !p.overlay) throw new Error('no overlay');
    const views = readOverlays(p.overlay);
    expect(views).toHaveLength(30);
    const view = views[29];
    expect(view?.brain).toBe(true);
    for (const d of view?.dofs ?? []) {
      expect(Math.abs(d.scaleOutput)).toBeLessThan(1);
      expect(Math.abs(d.phaseOutput)).toBeLessThan(1);
      expect(d.heldScale).toBeGreaterThanOrEqual(0);
      expect(d.heldScale).toBeLessThanOrEqual(2);
    }
    expect(Number.isFinite(view?.durationOutput)).toBe(true);
  });
});
