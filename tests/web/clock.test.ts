import { describe, expect, it } from 'vitest';
import { FixedStepClock } from '../../web/src/client/clock';

const DT = 0.05;

/** Feeds wall-clock deltas, taking steps after each, as the page does every frame. */
function play(clock: FixedStepClock, deltas: number[]): number[] {
  return deltas.map((d) => {
    clock.tick(d);
    return clock.take();
  });
}

describe('FixedStepClock', () => {
  it('keeps simulated time with wall time at 60 fps', () => {
    const clock = new FixedStepClock(DT, 10);
    const steps = play(clock, Array(600).fill(1 / 60)); // ten seconds
    const total = steps.reduce((a, b) => a + b, 0);
    expect(total).toBe(200);
    // One step every third frame, never two at once at this rate.
    expect(Math.max(...steps)).toBe(1);
    expect(steps.slice(0, 6)).toEqual([0, 0, 1, 0, 0, 1]);
  });

  it('takes several steps after a long frame', () => {
    const clock = new FixedStepClock(DT, 10);
    expect(play(clock, [0.26])).toEqual([5]);
    // The 0.01 s left over carries into the next frame.
    expect(play(clock, [0.04])).toEqual([1]);
  });

  it('never takes more than the cap, and drops the backlog beyond it', () => {
    const clock = new FixedStepClock(DT, 10);
    expect(play(clock, [30])).toEqual([10]); // a hidden tab for 30 s
    expect(play(clock, [0])).toEqual([0]); // no spiral: the excess is gone
    for (const d of [1, 5, 1e6]) {
      clock.tick(d);
      expect(clock.take()).toBeLessThanOrEqual(10);
    }
  });

  it('lets time pile up while a request is in flight, up to the cap', () => {
    const clock = new FixedStepClock(DT, 4);
    for (let i = 0; i < 9; i++) clock.tick(1 / 60); // 0.15 s, nothing taken
    expect(clock.take()).toBe(3);
    for (let i = 0; i < 60; i++) clock.tick(1 / 60);
    expect(clock.take()).toBe(4);
  });

  it('ignores negative and non-finite deltas', () => {
    const clock = new FixedStepClock(DT, 10);
    expect(play(clock, [-1, Number.NaN, Number.POSITIVE_INFINITY, Number.NEGATIVE_INFINITY])).toEqual([0, 0, 0, 0]);
    expect(clock.alpha()).toBe(0);
  });

  it('reports how far into the next step it is', () => {
    const clock = new FixedStepClock(DT, 10);
    clock.tick(0.075);
    expect(clock.take()).toBe(1);
    expect(clock.alpha()).toBeCloseTo(0.5, 9);
    clock.reset();
    expect(clock.alpha()).toBe(0);
    expect(clock.take()).toBe(0);
  });

  it('rejects a bad dt or cap', () => {
    expect(() => new FixedStepClock(0, 10)).toThrow(RangeError);
    expect(() => new FixedStepClock(Number.NaN, 10)).toThrow(RangeError);
    expect(() => new FixedStepClock(DT, 0)).toThrow(RangeError);
    expect(() => new FixedStepClock(DT, 1.5)).toThrow(RangeError);
  });
});
