// How long a run takes, before and during it (web/src/client/estimate.ts): the
// arithmetic over a measured pace, the words, and the split of a run's wall
// time into evaluating and watching. Pure: no clock is read here.
import { describe, expect, it } from 'vitest';
import {
  estimateDetail,
  estimateSeconds,
  estimateText,
  formatDuration,
  paceOfRun,
  PaceStore,
  RecentPace,
  RunClock,
  secondsLeft,
  sizeText,
  timeLeftText,
  tookText,
  type RunProgress,
} from '../../web/src/client/estimate';
import { DEFAULT_SETTINGS, PAPER_SETTINGS } from '../../web/src/client/settings';

const LESSON = { population: 40, generations: 40, steps: 500 };

describe('estimateSeconds', () => {
  it('is the pace times population × generations × steps, shared among the workers', () => {
    expect(estimateSeconds(1e-4, LESSON, 1)).toBeCloseTo(80, 9);
    expect(estimateSeconds(1e-4, LESSON, 2)).toBeCloseTo(40, 9);
    expect(estimateSeconds(1e-4, { ...LESSON, population: 80 }, 2)).toBeCloseTo(80, 9);
    expect(estimateSeconds(1e-4, { ...LESSON, generations: 20 }, 1)).toBeCloseTo(40, 9);
    expect(estimateSeconds(1e-4, { ...LESSON, steps: 1000 }, 1)).toBeCloseTo(160, 9);
  });

  it('counts at least one worker', () => {
    expect(estimateSeconds(1e-4, LESSON, 0)).toBe(estimateSeconds(1e-4, LESSON, 1));
  });

  it('gives back the pace a run was measured at', () => {
    const pace = paceOfRun(80, 1, 40, 40, 500);
    expect(pace).toBeCloseTo(1e-4, 12);
    // The same run on 2 workers in half the time is the same pace a worker.
    expect(paceOfRun(40, 2, 40, 40, 500)).toBeCloseTo(1e-4, 12);
    expect(estimateSeconds(pace!, LESSON, 1)).toBeCloseTo(80, 9);
  });

  it('has no pace for a run that did nothing', () => {
    expect(paceOfRun(0, 1, 40, 40, 500)).toBeNull();
    expect(paceOfRun(10, 1, 0, 40, 500)).toBeNull();
    expect(paceOfRun(Number.NaN, 1, 1, 40, 500)).toBeNull();
  });
});

describe('formatDuration', () => {
  it('rounds as an estimate deserves', () => {
    expect(formatDuration(0)).toBe('under 5 s');
    expect(formatDuration(4.9)).toBe('under 5 s');
    expect(formatDuration(12)).toBe('10 s');
    expect(formatDuration(38)).toBe('40 s');
    expect(formatDuration(59)).toBe('60 s');
    expect(formatDuration(60)).toBe('1 min');
    expect(formatDuration(94)).toBe('1 min 30 s');
    expect(formatDuration(117)).toBe('2 min');
    expect(formatDuration(599)).toBe('10 min');
    expect(formatDuration(735)).toBe('12 min');
    expect(formatDuration(3600)).toBe('1 h');
    expect(formatDuration(4800)).toBe('1 h 20 min');
  });

  it('shows a dash for what is no duration', () => {
    for (const x of [Number.NaN, Number.POSITIVE_INFINITY, -1]) expect(formatDuration(x)).toBe('–');
  });
});

describe('estimateText', () => {
  it('says the time and where the pace came from, in a few words', () => {
    expect(estimateText({ secondsPerStep: 1e-4, source: 'probe' }, LESSON, 1, 0)).toBe('About 1 min 20 s here (timed).');
    expect(estimateText({ secondsPerStep: 1e-4, source: 'run' }, LESSON, 2, 0)).toBe('About 40 s here (last run’s pace).');
  });

  it('changes with the population, generations, steps and workers', () => {
    const pace = { secondsPerStep: 1e-4, source: 'probe' as const };
    const base = estimateText(pace, LESSON, 1, 0);
    const changed = [
      estimateText(pace, { ...LESSON, population: 100 }, 1, 0),
      estimateText(pace, { ...LESSON, generations: 100 }, 1, 0),
      estimateText(pace, { ...LESSON, steps: 1000 }, 1, 0),
      estimateText(pace, LESSON, 4, 0),
    ];
    for (const text of changed) expect(text).not.toBe(base);
    expect(changed[0]).toBe('About 3 min 20 s here (timed).');
    expect(changed[3]).toBe('About 20 s here (timed).');
  });

  it('adds the least time watching takes when the watch box is ticked', () => {
    expect(estimateText({ secondsPerStep: 1e-4, source: 'probe' }, LESSON, 1, 2)).toBe('About 1 min 20 s here (timed); watched: +1 min 20 s.');
  });

  it('says it is measuring while there is no pace, and states no duration of its own', () => {
    expect(estimateText(null, LESSON, 1, 2)).toBe('Measuring this machine’s pace…');
  });

  it('says the size, the pace and its source at length', () => {
    expect(estimateDetail({ secondsPerStep: 1e-4, source: 'probe' }, LESSON, 1, 2)).toBe(
      `${sizeText(LESSON)} with 1 worker: about 1 min 20 s on this machine at full speed, at the pace of a timed test run just now (100 µs a step of one individual in one worker); watching each generation adds at least 1 min 20 s`,
    );
    expect(estimateDetail({ secondsPerStep: 2.5e-6, source: 'run' }, LESSON, 2, 0)).toMatch(/at the pace of the last run here \(2\.5 µs a step/);
    expect(estimateDetail(null, LESSON, 1, 0)).toBe('population 40 × 40 generations × 500 steps with 1 worker: measuring this machine’s pace with a short timed test');
  });
});

function progress(p: Partial<RunProgress>): RunProgress {
  return { generations: 40, done: 0, doneAtStart: 0, busySeconds: 0, watchSeconds: 0, watched: 0, watching: false, watchMinSeconds: 2, ...p };
}

describe('secondsLeft', () => {
  it('is the run’s own pace so far over what is left', () => {
    expect(secondsLeft(progress({ done: 10, busySeconds: 20 }), null)).toBeCloseTo(60, 9);
    expect(secondsLeft(progress({ done: 10.5, busySeconds: 21 }), 99)).toBeCloseTo(59, 9);
  });

  it('counts from where this page started a resumed run', () => {
    expect(secondsLeft(progress({ done: 30, doneAtStart: 20, busySeconds: 20 }), null)).toBeCloseTo(20, 9);
  });

  it('falls back on the measured pace before anything is done, and on nothing without one', () => {
    expect(secondsLeft(progress({}), 2)).toBeCloseTo(80, 9);
    expect(secondsLeft(progress({ done: 20, doneAtStart: 20 }), 2)).toBeCloseTo(40, 9);
    expect(secondsLeft(progress({}), null)).toBeNull();
  });

  it('adds the holds still to come while watched, at their mean and at least the minimum', () => {
    expect(secondsLeft(progress({ done: 10, busySeconds: 20, watching: true }), null)).toBeCloseTo(60 + 30 * 2, 9);
    expect(secondsLeft(progress({ done: 10, busySeconds: 20, watching: true, watched: 10, watchSeconds: 30 }), null)).toBeCloseTo(60 + 30 * 3, 9);
    expect(secondsLeft(progress({ done: 10, busySeconds: 20, watching: true, watched: 10, watchSeconds: 5 }), null)).toBeCloseTo(60 + 30 * 2, 9);
    // Watch mode turned off: no more holds.
    expect(secondsLeft(progress({ done: 10, busySeconds: 20, watching: false, watched: 10, watchSeconds: 30 }), null)).toBeCloseTo(60, 9);
  });

  it('takes the recent pace when given: a run’s later generations cost more', () => {
    // 10 generations in 20 s, the last 4 of them in 12 s: 3 s a generation from now on.
    expect(secondsLeft(progress({ done: 10, busySeconds: 20, recent: { done: 6, busySeconds: 8 } }), null)).toBeCloseTo(30 * 3, 9);
    // Less than a generation back, or no time spent since: the pace so far.
    expect(secondsLeft(progress({ done: 10, busySeconds: 20, recent: { done: 9.5, busySeconds: 18 } }), null)).toBeCloseTo(60, 9);
    expect(secondsLeft(progress({ done: 10, busySeconds: 20, recent: null }), null)).toBeCloseTo(60, 9);
  });

  it('is nothing once the run is done', () => {
    expect(secondsLeft(progress({ done: 40, busySeconds: 80, watching: true }), null)).toBe(0);
  });

  it('reads as words', () => {
    expect(timeLeftText(65, true)).toBe('About 1 min 10 s left.');
    expect(timeLeftText(65, false)).toBe('About 1 min 10 s left (estimated).');
    expect(timeLeftText(null, false)).toBe('Time left: measuring…');
    expect(timeLeftText(3, true)).toBe('Under 5 s left.');
    expect(estimateText({ secondsPerStep: 1e-9, source: 'run' }, LESSON, 1, 0)).toBe('Under 5 s here (last run’s pace).');
    expect(tookText(93, 1)).toBe('Took 1 min 30 s, 1 worker.');
  });
});

describe('RecentPace', () => {
  it('keeps a point at each whole generation and looks back a quarter of the run, at least 3 generations', () => {
    const r = new RecentPace();
    r.reset(0);
    expect(r.at(0.5)).toBeNull();
    for (let g = 0.5; g <= 20; g += 0.5) r.note(g, g * 2);
    // At 8 done: 3 back (a quarter is 2): the point noted at 5.
    expect(r.at(8)).toEqual({ done: 5, busySeconds: 10 });
    // At 20 done: 5 back.
    expect(r.at(20)).toEqual({ done: 15, busySeconds: 30 });
    expect(r.at(2)).toBeNull();
  });

  it('counts from where this page started a resumed run', () => {
    const r = new RecentPace();
    r.reset(10);
    r.note(11, 2);
    r.note(12, 4);
    expect(r.at(12)).toBeNull();
    r.note(13, 6);
    expect(r.at(13)).toEqual({ done: 10, busySeconds: 0 });
  });
});

describe('RunClock', () => {
  it('splits the wall time into evaluating and watching, and leaves pauses out', () => {
    const clock = new RunClock();
    clock.set('busy', 1000);
    clock.set('watch', 3000); // 2 s evaluating
    clock.set('busy', 4500); // 1.5 s watching
    clock.set('off', 5000); // 0.5 s evaluating, then paused
    clock.set('busy', 9000); // 4 s paused
    expect(clock.read(10_000)).toEqual({ busySeconds: 3.5, watchSeconds: 1.5, watched: 1 });
    clock.set('watch', 10_000);
    clock.set('watch', 10_500); // still the same hold
    expect(clock.read(11_000)).toEqual({ busySeconds: 3.5, watchSeconds: 2.5, watched: 2 });
  });

  it('starts again from nothing', () => {
    const clock = new RunClock();
    clock.set('busy', 0);
    clock.set('off', 5000);
    clock.reset();
    expect(clock.read(9000)).toEqual({ busySeconds: 0, watchSeconds: 0, watched: 0 });
  });
});

describe('PaceStore', () => {
  function memory(): Map<string, string> & { getItem(k: string): string | null; setItem(k: string, v: string): void } {
    const m = new Map<string, string>() as Map<string, string> & { getItem(k: string): string | null; setItem(k: string, v: string): void };
    m.getItem = (k) => m.get(k) ?? null;
    m.setItem = (k, v) => void m.set(k, v);
    return m;
  }

  it('keeps the last pace of each kind of run', () => {
    const storage = memory();
    const store = new PaceStore(storage);
    expect(store.get('evolve {}')).toBeNull();
    store.put('evolve {}', 1e-4);
    store.put('train a {}', 5e-4);
    store.put('evolve {}', 2e-4);
    expect(new PaceStore(storage).get('evolve {}')).toBe(2e-4);
    expect(new PaceStore(storage).get('train a {}')).toBe(5e-4);
    expect(new PaceStore(storage).get('train b {}')).toBeNull();
  });

  it('keeps nothing that is no pace, and survives unreadable or missing storage', () => {
    const storage = memory();
    const store = new PaceStore(storage);
    store.put('x', 0);
    store.put('y', Number.NaN);
    expect(store.get('x')).toBeNull();
    expect(store.get('y')).toBeNull();
    storage.set('evoswim.pace.v1', '{not json');
    expect(store.get('x')).toBeNull();
    store.put('x', 1e-4);
    expect(store.get('x')).toBe(1e-4);
    const none = new PaceStore(null);
    none.put('x', 1);
    expect(none.get('x')).toBeNull();
    const full = new PaceStore({ getItem: () => null, setItem: () => { throw new Error('QuotaExceededError'); } });
    expect(() => full.put('x', 1)).not.toThrow();
  });
});

describe('the page’s run sizes', () => {
  it('start at the lesson’s size, with the paper’s budget one click away', () => {
    expect(DEFAULT_SETTINGS).toEqual({ seed: 1, population: 30, generations: 30, steps: 500, phase_shift: false });
    expect(PAPER_SETTINGS).toEqual({ seed: 1, population: 100, generations: 100, steps: 500, phase_shift: false });
  });
});
