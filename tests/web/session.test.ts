import { describe, expect, it } from 'vitest';
import type { FromWorker, Vec3 } from '../../web/src/shared/protocol';
import { MAX_STEPS_PER_FRAME, Session, type SwimmerLike } from '../../web/src/worker/session';

/** A two-part swimmer that drifts along +x, and goes non-finite after `blowUpAt` steps. */
class FakeSwimmer implements SwimmerLike {
  readonly bodyParts = 2;
  readonly centralBody = 1;
  stepsDone = 0;
  freed = false;
  constructor(
    readonly genome: string,
    readonly dt: number,
    readonly blowUpAt = Infinity,
  ) {}
  shapes(): Float32Array {
    return new Float32Array([0.1, 0.5, 0.2, 0.4]);
  }
  step(n: number): boolean {
    this.stepsDone += n;
    return !this.blewUp();
  }
  blewUp(): boolean {
    return this.stepsDone >= this.blowUpAt;
  }
  #x(): number {
    return this.blewUp() ? Number.NaN : 0.01 * this.stepsDone;
  }
  poses(): Float32Array {
    const x = this.#x();
    return new Float32Array([x, 0, 0, 0, 0, 0, 1, x, 0, 1, 0, 0, 0, 1]);
  }
  com(): Vec3 {
    return [this.#x(), 0, 0.5];
  }
  steps(): number {
    return this.stepsDone;
  }
  time(): number {
    return this.stepsDone * this.dt;
  }
  fitness(): number {
    return this.blewUp() ? Number.NaN : this.#x();
  }
  free(): void {
    if (this.freed) throw new Error('freed twice');
    this.freed = true;
  }
}

function session(blowUpAt = Infinity) {
  const made: FakeSwimmer[] = [];
  const s = new Session({
    makeSwimmer: (genome, dt) => {
      if (genome === 'bad') throw new Error('genome: bad');
      const f = new FakeSwimmer(genome, dt, blowUpAt);
      made.push(f);
      return f;
    },
    randomGenome: (seed) => `random ${seed}`,
  });
  return { s, made };
}

function poses(reply: FromWorker | null) {
  if (reply?.type !== 'poses') throw new Error(`expected poses, got ${JSON.stringify(reply)}`);
  return reply;
}

describe('the worker session', () => {
  it('loads, then answers each frame with the stepped state', () => {
    const { s } = session();
    const loaded = s.handle({ type: 'load', genome: 'g', dt: 0.05 });
    expect(loaded).toMatchObject({ type: 'loaded', genome: 'g', bodyParts: 2, centralBody: 1 });
    const p = poses(s.handle({ type: 'frame', steps: 3 }));
    expect(p.steps).toBe(3);
    expect(p.time).toBeCloseTo(0.15, 9);
    expect(p.poses).toHaveLength(14);
    expect(p.poses[0]).toBeCloseTo(0.03, 6);
    expect(p.distance).toBeCloseTo(0.03, 6);
    expect(p.blewUp).toBe(false);
  });

  it('caps the steps of one frame and ignores nonsense counts', () => {
    const { s } = session();
    s.handle({ type: 'load', genome: 'g', dt: 0.05 });
    expect(poses(s.handle({ type: 'frame', steps: 1e9 })).steps).toBe(MAX_STEPS_PER_FRAME);
    expect(poses(s.handle({ type: 'frame', steps: Number.NaN })).steps).toBe(MAX_STEPS_PER_FRAME);
    expect(poses(s.handle({ type: 'frame', steps: -5 })).steps).toBe(MAX_STEPS_PER_FRAME);
  });

  it('sends a fresh array each frame, so transferring it cannot detach its own state', () => {
    const { s } = session();
    s.handle({ type: 'load', genome: 'g', dt: 0.05 });
    const a = poses(s.handle({ type: 'frame', steps: 1 }));
    const b = poses(s.handle({ type: 'frame', steps: 0 }));
    expect(a.poses).not.toBe(b.poses);
    expect(a.poses.buffer).not.toBe(b.poses.buffer);
    expect(Array.from(b.poses)).toEqual(Array.from(a.poses));
  });

  it('never sends NaN after a blow-up: the last finite state, flagged', () => {
    const { s } = session(5);
    s.handle({ type: 'load', genome: 'g', dt: 0.05 });
    const good = poses(s.handle({ type: 'frame', steps: 4 }));
    expect(good.blewUp).toBe(false);
    for (let i = 0; i < 3; i++) {
      const p = poses(s.handle({ type: 'frame', steps: 2 }));
      expect(p.blewUp).toBe(true);
      expect(Array.from(p.poses)).toEqual(Array.from(good.poses));
      expect(p.com).toEqual(good.com);
      expect(p.poses.every(Number.isFinite)).toBe(true);
      expect(Number.isFinite(p.fitness)).toBe(true);
      expect(Number.isFinite(p.distance)).toBe(true);
    }
  });

  it("sends the swimmer's own report (evoswim swim's f64 distance and fitness) when it has one, and never its NaN", () => {
    let report = { distance: 1.2345678901234567, fitness: 9.87654321 };
    class Reporting extends FakeSwimmer {
      reportJson(): string {
        return JSON.stringify(report);
      }
    }
    const s = new Session({ makeSwimmer: (genome, dt) => new Reporting(genome, dt), randomGenome: (seed) => `random ${seed}` });
    s.handle({ type: 'load', genome: 'g', dt: 0.05 });
    const p = poses(s.handle({ type: 'frame', steps: 3 }));
    expect(p.distance).toBe(1.2345678901234567);
    expect(p.fitness).toBe(9.87654321);
    // JSON has no NaN: a report with nulls falls back on finite numbers.
    report = { distance: null, fitness: null } as never;
    const q = poses(s.handle({ type: 'frame', steps: 1 }));
    expect(q.distance).toBeCloseTo(0.04, 6);
    expect(q.fitness).toBe(0);
  });

  it('frees the previous swimmer on every load, and on close', () => {
    const { s, made } = session();
    s.handle({ type: 'load', genome: 'a', dt: 0.05 });
    s.handle({ type: 'load-random', seed: 7, dt: 0.05 });
    expect(made.map((m) => [m.genome, m.freed])).toEqual([
      ['a', true],
      ['random 7', false],
    ]);
    s.close();
    expect(made[1]?.freed).toBe(true);
  });

  it('throws on a bad genome and then has no creature to step', () => {
    const { s, made } = session();
    s.handle({ type: 'load', genome: 'a', dt: 0.05 });
    expect(() => s.handle({ type: 'load', genome: 'bad', dt: 0.05 })).toThrow('genome: bad');
    expect(made[0]?.freed).toBe(true);
    expect(s.handle({ type: 'frame', steps: 1 })).toBeNull();
  });
});

describe('the session following a path', () => {
  /** Moves 0.01 m along +x a step; the target runs 1 m ahead of it. */
  class FakeFollower {
    readonly bodyParts = 1;
    readonly centralBody = 0;
    n = 0;
    freed = false;
    shapes(): Float32Array {
      return new Float32Array([0.1, 0.5]);
    }
    step(k: number): boolean {
      this.n += k;
      return true;
    }
    poses(): Float32Array {
      return new Float32Array([0.01 * this.n, 0, 0, 0, 0, 0, 1]);
    }
    com(): Vec3 {
      return [0.01 * this.n, 0, 0];
    }
    target(): Float32Array {
      return new Float32Array([0.01 * this.n + 1, 0, 0]);
    }
    steps(): number {
      return this.n;
    }
    blewUp(): boolean {
      return false;
    }
    reportJson(): string {
      return JSON.stringify({ fitness: -this.n, progress: this.n / 1000, mean_dmin: 0.5 });
    }
    free(): void {
      this.freed = true;
    }
  }

  it('loads a follower, sends the target, and leaves a dot at every 10th step', () => {
    const made: FakeFollower[] = [];
    const session = new Session({
      makeSwimmer: () => {
        throw new Error('not this one');
      },
      makeFollower: () => {
        const f = new FakeFollower();
        made.push(f);
        return f;
      },
      randomGenome: () => '{}',
    });
    const loaded = session.handle({ type: 'follow', genome: '{"g":1}', path: '{}' });
    expect(loaded?.type).toBe('loaded');
    if (loaded?.type !== 'loaded') return;
    expect([...(loaded.target ?? [])]).toEqual([1, 0, 0]);
    const a = session.handle({ type: 'frame', steps: 7 });
    const b = session.handle({ type: 'frame', steps: 25 });
    if (a?.type !== 'poses' || b?.type !== 'poses') throw new Error('poses expected');
    expect(a.trail?.length).toBe(0);
    // Steps 8 to 32 pass 10, 20 and 30.
    expect([...(b.trail ?? [])].map((x) => Math.round(x * 100) / 100)).toEqual([0.1, 0, 0, 0.2, 0, 0, 0.3, 0, 0]);
    expect(b.steps).toBe(32);
    expect(b.target?.[0]).toBeCloseTo(1.32, 5);
    expect(b.follow).toEqual({ progress: 0.032, meanDmin: 0.5 });
    // Swimming straight again frees the follower and sends no target.
    const none = new Session({ makeSwimmer: () => { throw new Error('bad genome'); }, randomGenome: () => '{}' });
    expect(() => none.handle({ type: 'follow', genome: '{}', path: '{}' })).toThrow(/cannot follow/);
    session.close();
    expect(made[0]?.freed).toBe(true);
  });
});
