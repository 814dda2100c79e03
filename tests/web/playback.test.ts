// The classroom's pure logic: playback (pause, single steps, speeds, shortcuts),
// the CSV of a chart, the overlay buffer's decoding, and Figure 13's projection.
import { describe, expect, it } from 'vitest';
import { DOF_FLOATS, OVERLAY_HEADER, PART_FLOATS, readOverlay, readOverlays } from '../../web/src/shared/overlay';
import { FixedStepClock } from '../../web/src/client/clock';
import { toCsv } from '../../web/src/client/export';
import { chooseProjection, scaleBar } from '../../web/src/client/figures';
import { arrowLength } from '../../web/src/client/overlays';
import { drive, Playback, SPEEDS, shortcut, speedLabel, type KeyTarget } from '../../web/src/client/playback';

const DT = 0.05;
const FRAME = 1 / 60;

function playback(): Playback {
  return new Playback(new FixedStepClock(DT, 10));
}

/** Steps taken over `frames` frames of 1/60 s, the page asking whenever nothing is in flight (every frame here). */
function run(p: Playback, frames: number): number {
  let steps = 0;
  for (let i = 0; i < frames; i++) {
    p.tick(FRAME, true);
    steps += p.take();
  }
  return steps;
}

describe('playback', () => {
  it('plays in real time at 1×: 60 frames of 1/60 s are 20 steps of 0.05 s', () => {
    const p = playback();
    expect(p.speed).toBe(1);
    expect(run(p, 60)).toBe(20);
  });

  it('takes more fixed steps per frame when faster, fewer when slower; the step stays dt', () => {
    for (const [speed, steps] of [
      [0.25, 5],
      [0.5, 10],
      [2, 40],
      [4, 80],
      [8, 160],
    ] as const) {
      const p = playback();
      expect(p.setSpeed(speed)).toBe(true);
      expect(run(p, 60)).toBe(steps);
      expect(p.clock.dt).toBe(DT);
    }
  });

  it('steps through the speeds with faster and slower, and stops at the ends', () => {
    const p = playback();
    const seen = [p.speed];
    while (p.faster()) seen.push(p.speed);
    expect(seen).toEqual([1, 2, 4, 8]);
    expect(p.canGoFaster).toBe(false);
    while (p.slower()) seen.push(p.speed);
    expect(seen.slice(4)).toEqual([4, 2, 1, 0.5, 0.25]);
    expect(p.canGoSlower).toBe(false);
    expect(p.setSpeed(3)).toBe(false);
    expect(p.speed).toBe(0.25);
    expect(SPEEDS).toEqual([0.25, 0.5, 1, 2, 4, 8]);
    expect(speedLabel(0.25)).toBe('0.25×');
  });

  it('takes nothing while paused, however long', () => {
    const p = playback();
    run(p, 10);
    p.setPaused(true);
    expect(run(p, 600)).toBe(0);
    expect(p.alpha()).toBe(1);
  });

  it('a single step pauses and asks for exactly one step, once', () => {
    const p = playback();
    p.tick(0.049, true); // almost a step owed
    p.step();
    expect(p.paused).toBe(true);
    expect(p.take()).toBe(1);
    expect(p.take()).toBe(0);
    expect(run(p, 120)).toBe(0);
    p.step();
    p.step();
    expect(p.take()).toBe(2);
  });

  it('playing again starts from now: no backlog from before the pause', () => {
    const p = playback();
    p.tick(0.04, true);
    p.setPaused(true);
    p.setPaused(false);
    p.tick(0.02, true);
    expect(p.take()).toBe(0);
  });

  it('is not ticked while the run is not live (loading, blown up)', () => {
    const p = playback();
    for (let i = 0; i < 60; i++) p.tick(FRAME, false);
    expect(p.take()).toBe(0);
  });

  it('tells its listeners of every change', () => {
    const p = playback();
    let n = 0;
    p.onChange(() => n++);
    p.faster();
    p.setPaused(true);
    p.setPaused(true); // no change
    p.step();
    p.slower();
    expect(n).toBe(4);
  });

  it('drives frames as if playing, whatever the pause, at the current speed', async () => {
    const p = playback();
    p.setPaused(true);
    const asked: number[] = [];
    const at1 = await drive(p, 60, FRAME, async (n) => {
      asked.push(n);
    });
    p.setSpeed(4);
    const at4 = await drive(p, 60, FRAME, async () => {});
    expect(at1).toBe(20);
    expect(asked.reduce((a, b) => a + b, 0)).toBe(20);
    expect(at4).toBe(80);
    expect(p.paused).toBe(true);
  });
});

describe('keyboard shortcuts', () => {
  const el = (tagName: string, type?: string, extra: Partial<KeyTarget> = {}): KeyTarget => ({ tagName, ...(type ? { type } : {}), ...extra });
  const body = el('BODY');

  it('Space pauses, . steps, [ and ] change the speed', () => {
    expect(shortcut(' ', body)).toBe('toggle');
    expect(shortcut('.', body)).toBe('step');
    expect(shortcut('[', body)).toBe('slower');
    expect(shortcut(']', body)).toBe('faster');
    expect(shortcut('a', body)).toBeNull();
    expect(shortcut('.', el('CANVAS'))).toBe('step');
  });

  it('none fires while typing in a field', () => {
    for (const t of [el('INPUT', 'number'), el('INPUT', 'text'), el('INPUT'), el('TEXTAREA'), el('SELECT'), el('DIV', undefined, { isContentEditable: true })]) {
      for (const key of [' ', '.', '[', ']']) expect(shortcut(key, t), `${key} in ${JSON.stringify(t)}`).toBeNull();
    }
  });

  it('Space leaves buttons, checkboxes and links to their own press; the others still work there', () => {
    for (const t of [el('BUTTON'), el('INPUT', 'checkbox'), el('A'), el('SUMMARY'), el('DIV', undefined, { getAttribute: (n) => (n === 'role' ? 'button' : null) })]) {
      expect(shortcut(' ', t)).toBeNull();
    }
    expect(shortcut('.', el('BUTTON'))).toBe('step');
    expect(shortcut(']', el('INPUT', 'checkbox'))).toBe('faster');
  });

  it('none fires with a modifier held', () => {
    expect(shortcut('.', body, true)).toBeNull();
    expect(shortcut(' ', body, true)).toBeNull();
  });
});

describe('CSV export', () => {
  it('writes a header and one row per generation, numbers in full', () => {
    const csv = toCsv(['generation', 'best', 'mean'], [
      [0, 1.5, 0.25],
      [1, 2.0000001, -3],
    ]);
    expect(csv).toBe('generation,best,mean\n0,1.5,0.25\n1,2.0000001,-3\n');
  });

  it('leaves non-finite numbers empty and quotes text with commas', () => {
    expect(toCsv(['a', 'b'], [[NaN, 'x,y']])).toBe('a,b\n,"x,y"\n');
  });
});

describe('the overlay buffer', () => {
  it('decodes parts and DOFs at the documented offsets', () => {
    const parts = 2;
    const dofs = 1;
    const b = new Float32Array(OVERLAY_HEADER + PART_FLOATS * parts + DOF_FLOATS * dofs).map((_, i) => i);
    b.set([parts, dofs, 1, 2.5, 50, 0.8, 0.1, 0.25], 0);
    const v = readOverlay(b);
    expect(v).not.toBeNull();
    if (!v) return;
    expect([v.brain, v.time, v.steps, v.duration, v.cyclePhase]).toEqual([true, 2.5, 50, Math.fround(0.8), 0.25]);
    expect(v.parts[1]?.force).toEqual([20, 21, 22]);
    expect(v.parts[1]?.torque).toEqual([23, 24, 25]);
    const d = v.dofs[0];
    expect(d?.anchor).toEqual([26, 27, 28]);
    expect([d?.target, d?.angle, d?.part, d?.axisIndex, d?.scaleOutput, d?.phaseOutput]).toEqual([32, 33, 34, 35, 38, 39]);
  });

  it('reads the buffers of several steps laid one after the other', () => {
    const one = (steps: number) => new Float32Array(OVERLAY_HEADER + PART_FLOATS).fill(0).map((x, i) => (i === 0 ? 1 : i === 4 ? steps : x));
    const both = new Float32Array([...one(7), ...one(8), 1, 2]);
    expect(readOverlays(both).map((v) => v.steps)).toEqual([7, 8]);
  });

  it('refuses a buffer whose length does not match its header', () => {
    expect(readOverlay(new Float32Array([1, 0, 0, 0, 0, 0, 0, 0]))).toBeNull();
    expect(readOverlay(new Float32Array(3))).toBeNull();
  });
});

describe('figures and arrows', () => {
  it('draws a level path in plan and an upright one from the side', () => {
    const level = chooseProjection([
      [0, 0, 0],
      [10, 0.5, 3],
      [4, -0.2, 9],
    ]);
    expect([level.across, level.up, level.upIsUp]).toEqual([0, 2, false]);
    const upright = chooseProjection([
      [0, 0, 0],
      [0.2, 8, 1],
      [0.1, 3, 7],
    ]);
    expect([upright.across, upright.up, upright.upIsUp]).toEqual([2, 1, true]);
  });

  it('picks a round scale bar', () => {
    expect(scaleBar(30)).toBe(5);
    expect(scaleBar(12)).toBe(2);
    expect(scaleBar(4)).toBe(0.5);
    expect(scaleBar(0)).toBe(1);
  });

  it('draws no arrow for no force, and longer arrows for larger forces', () => {
    expect(arrowLength(0, 10)).toBe(0);
    expect(arrowLength(NaN, 10)).toBe(0);
    expect(arrowLength(10, 10)).toBeGreaterThan(arrowLength(1, 10));
    expect(arrowLength(1000, 10)).toBeGreaterThan(arrowLength(100, 10));
    expect(arrowLength(1000, 10)).toBeLessThan(1.1);
  });
});

describe('the poses message', () => {
  it('transfers the overlay and strobe buffers with the rest', async () => {
    const { transferables } = await import('../../web/src/shared/protocol');
    const poses = new Float32Array(7);
    const overlay = new Float32Array(8);
    const strobe = new Float32Array(8);
    const trail = new Float32Array(3);
    const list = transferables({ type: 'poses', poses, com: [0, 0, 0], time: 0, steps: 30, fitness: 0, distance: 0, blewUp: false, target: null, trail, follow: null, overlay, strobe });
    expect(list).toEqual([poses.buffer, trail.buffer, overlay.buffer, strobe.buffer]);
  });
});
