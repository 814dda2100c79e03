// Watch mode's pacing on both sides: the page counts the steps a champion has
// been shown (watch.ts), the coordinators hold between generations until told
// (watch-gate.ts).
import { describe, expect, it } from 'vitest';
import { WATCH_MIN_SECONDS, WatchPacer, watchSteps } from '../../web/src/client/watch';
import { WatchGate } from '../../web/src/worker/watch-gate';

describe('watch steps', () => {
  it('cover a full swim cycle and at least WATCH_MIN_SECONDS', () => {
    const min = Math.ceil(WATCH_MIN_SECONDS / 0.05);
    expect(min).toBe(40);
    expect(watchSteps(JSON.stringify({ cycle_duration: 0.42 }), 0.05)).toBe(min);
    expect(watchSteps(JSON.stringify({ cycle_duration: 3.01 }), 0.05)).toBe(61);
    expect(watchSteps(JSON.stringify({ cycle_duration: 1.2 }), 0.01)).toBe(200);
    // A genome that does not say: the longest cycle Table 1 allows, or the minimum.
    expect(watchSteps('not json', 0.05)).toBe(min);
    expect(watchSteps('{"cycle_duration": -1}', 0.05)).toBe(min);
  });
});

describe('the page’s pacer', () => {
  it('says a generation was watched once its champion has been shown long enough, once', () => {
    const done: number[] = [];
    const pacer = new WatchPacer((g) => done.push(g));
    pacer.wait(3, 40);
    expect(pacer.waiting).toBe(3);
    pacer.stepped(25);
    expect(pacer.remaining).toBe(15);
    expect(done).toEqual([]);
    pacer.stepped(20);
    expect(done).toEqual([3]);
    pacer.stepped(100);
    expect(done).toEqual([3]);
    expect(pacer.waiting).toBeNull();
  });

  it('releases what waits when nobody watches, and keeps the latest generation only', () => {
    const done: number[] = [];
    const pacer = new WatchPacer((g) => done.push(g));
    pacer.wait(1, 40);
    pacer.wait(0, 40); // an older one does not replace it
    expect(pacer.waiting).toBe(1);
    pacer.release();
    expect(done).toEqual([1]);
    pacer.wait(2, 0); // nothing to see: done at once
    expect(done).toEqual([1, 2]);
    pacer.wait(5, 10);
    pacer.reset();
    pacer.stepped(50);
    expect(done).toEqual([1, 2]);
  });
});

describe('the coordinators’ gate', () => {
  it('holds after a generation ends until it was watched, and only in watch mode', () => {
    const gate = new WatchGate(true);
    expect(gate.held).toBe(false);
    gate.ended(0);
    expect(gate.held).toBe(true);
    expect(gate.watched(0)).toBe(true);
    expect(gate.held).toBe(false);
    gate.ended(1);
    gate.ended(2);
    expect(gate.watched(1)).toBe(false); // generation 2 still waits
    expect(gate.watched(2)).toBe(true);
    gate.ended(3);
    expect(gate.set(false)).toBe(true); // off: released
    expect(gate.held).toBe(false);
    gate.ended(4);
    expect(gate.held).toBe(false);
    expect(new WatchGate(false).held).toBe(false);
  });

  it('waits for nothing a resumed run did before', () => {
    const gate = new WatchGate(true, 7);
    expect(gate.held).toBe(false);
    gate.ended(7);
    expect(gate.held).toBe(true);
    expect(gate.watched(Number.NaN)).toBe(false);
  });
});
