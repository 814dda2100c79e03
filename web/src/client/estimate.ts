// How long a run will take on this machine, and how long it has left: pure
// arithmetic over a measured pace (tests/web/estimate.test.ts). The pace is
// wall seconds one evaluation worker takes per simulated step of one
// individual, measured here (a short timed evaluation in a worker,
// worker/pace.ts) or kept from the last run (PaceStore); nothing in the page
// states a duration of its own. A run's size is population × generations ×
// steps, shared among its workers. The wall clock only measures: the
// simulation never reads it.

/** A run's size. */
export interface RunSize {
  population: number;
  generations: number;
  steps: number;
}

/** Where a pace came from. */
export type PaceSource = 'probe' | 'run';

export interface Pace {
  /** Wall seconds one worker takes per step of one individual. */
  secondsPerStep: number;
  source: PaceSource;
}

/** Seconds a run of `size` takes at `pace` with `workers` evaluation workers, at full speed. */
export function estimateSeconds(secondsPerStep: number, size: RunSize, workers: number): number {
  return (secondsPerStep * size.population * size.generations * size.steps) / Math.max(1, workers);
}

/** A pace from a run: `busySeconds` of evaluating by `workers` workers for `generations` of `population` × `steps`. */
export function paceOfRun(busySeconds: number, workers: number, generations: number, population: number, steps: number): number | null {
  const work = generations * population * steps;
  if (!(busySeconds > 0) || !(work > 0)) return null;
  return (busySeconds * Math.max(1, workers)) / work;
}

/**
 * A duration in words, rounded as an estimate deserves: "under 5 s", "40 s",
 * "1 min 30 s", "12 min", "1 h 20 min".
 */
export function formatDuration(seconds: number): string {
  if (!Number.isFinite(seconds) || seconds < 0) return '–';
  if (seconds < 5) return 'under 5 s';
  if (seconds < 60) return `${Math.round(seconds / 5) * 5} s`;
  if (seconds < 600) {
    const s10 = Math.round(seconds / 10) * 10;
    const m = Math.floor(s10 / 60);
    const s = s10 % 60;
    return s === 0 ? `${m} min` : `${m} min ${s} s`;
  }
  const minutes = Math.round(seconds / 60);
  if (minutes < 60) return `${minutes} min`;
  const h = Math.floor(minutes / 60);
  const m = minutes % 60;
  return m === 0 ? `${h} h` : `${h} h ${m} min`;
}

/** "About 40 s", or "Under 5 s" (not "About under 5 s"). */
function about(seconds: number): string {
  const d = formatDuration(seconds);
  return d.startsWith('under') ? `U${d.slice(1)}` : `About ${d}`;
}

/** "population 40 × 30 generations × 300 steps". */
export function sizeText(size: RunSize): string {
  return `population ${size.population} × ${size.generations} generation${size.generations === 1 ? '' : 's'} × ${size.steps} steps`;
}

function workersText(workers: number): string {
  return `${workers} worker${workers === 1 ? '' : 's'}`;
}

/**
 * The line before a run, short enough for two lines of the panel: how long it
 * will take here with the run's workers (named in the tooltip, estimateDetail), from `pace` (null: not measured yet). `watchSeconds`: the
 * least a watched generation is held (the watch box ticked), else 0.
 */
export function estimateText(pace: Pace | null, size: RunSize, workers: number, watchSeconds: number): string {
  if (pace === null) return 'Measuring this machine’s pace…';
  const t = estimateSeconds(pace.secondsPerStep, size, workers);
  const watch = watchSeconds > 0 ? `; watched: +${formatDuration(watchSeconds * size.generations)}` : '';
  return `${about(t)} here (${pace.source === 'run' ? 'last run’s pace' : 'timed'})${watch}.`;
}

/** The same at length (the line's tooltip): the size, the pace and where it came from. */
export function estimateDetail(pace: Pace | null, size: RunSize, workers: number, watchSeconds: number): string {
  const what = `${sizeText(size)} with ${workersText(workers)}`;
  if (pace === null) return `${what}: measuring this machine’s pace with a short timed test`;
  const from = pace.source === 'run' ? 'at the pace of the last run here' : 'at the pace of a timed test run just now';
  const us = pace.secondsPerStep * 1e6;
  const watch = watchSeconds > 0 ? `; watching each generation adds at least ${formatDuration(watchSeconds * size.generations)}` : '';
  return `${what}: about ${formatDuration(estimateSeconds(pace.secondsPerStep, size, workers))} on this machine at full speed, ${from} (${us < 10 ? us.toFixed(1) : Math.round(us)} µs a step of one individual in one worker)${watch}`;
}

/** What a run under way has done, for its time left. */
export interface RunProgress {
  /** Generations of the run, all told. */
  generations: number;
  /** Generations done (a fraction for the one under way: its evaluations back over its evaluations). */
  done: number;
  /** Generations that were done when this page started or resumed the run. */
  doneAtStart: number;
  /** Seconds spent evaluating since then (pauses and watching left out). */
  busySeconds: number;
  /** An earlier point of this run (generations done, seconds evaluating), or null: the pace since then is the run's recent one. */
  recent?: { done: number; busySeconds: number } | null;
  /** Seconds spent holding for watched champions, and how many holds. */
  watchSeconds: number;
  watched: number;
  /** Watch mode is on now; `watchMinSeconds` is the least a hold lasts. */
  watching: boolean;
  watchMinSeconds: number;
}

/**
 * Seconds left of a run: its own pace so far over what is left (since `recent`
 * when given: a run's later generations cost more, as its bodies grow), plus
 * the holds still to come if it is watched (at their mean so far, at least the
 * minimum); `fallback` (seconds per generation, from the measured pace) while
 * nothing is done yet. Null when there is neither.
 */
export function secondsLeft(p: RunProgress, fallbackPerGeneration: number | null): number | null {
  const left = Math.max(0, p.generations - p.done);
  const did = p.done - p.doneAtStart;
  const r = p.recent;
  let evaluating: number;
  if (r && p.done - r.done >= 1 && p.busySeconds > r.busySeconds) evaluating = ((p.busySeconds - r.busySeconds) / (p.done - r.done)) * left;
  else if (did > 0 && p.busySeconds > 0) evaluating = (p.busySeconds / did) * left;
  else if (fallbackPerGeneration !== null) evaluating = fallbackPerGeneration * left;
  else return null;
  const holdsLeft = p.watching ? Math.max(0, Math.ceil(left - 1e-9)) : 0;
  const perHold = p.watched > 0 ? Math.max(p.watchMinSeconds, p.watchSeconds / p.watched) : p.watchMinSeconds;
  return evaluating + holdsLeft * perHold;
}

/** Generations back that the recent pace looks: at least RECENT_MIN, and a quarter of what this run has done. */
export const RECENT_MIN = 3;

/**
 * The points of a run to take its recent pace from: one at every whole
 * generation done. `at(done)` is the latest at least max(RECENT_MIN, a
 * quarter of the generations done since `start`) back, or null.
 */
export class RecentPace {
  #points: { done: number; busySeconds: number }[] = [];
  #start = 0;

  reset(start: number): void {
    this.#points = [{ done: start, busySeconds: 0 }];
    this.#start = start;
  }

  /** The run stands at `done` after `busySeconds` of evaluating. */
  note(done: number, busySeconds: number): void {
    const last = this.#points.at(-1);
    if (!last || Math.floor(done) > Math.floor(last.done)) this.#points.push({ done, busySeconds });
  }

  at(done: number): { done: number; busySeconds: number } | null {
    const back = Math.max(RECENT_MIN, (done - this.#start) / 4);
    let found: { done: number; busySeconds: number } | null = null;
    for (const p of this.#points) if (p.done <= done - back) found = p;
    return found;
  }
}

/** The line during a run; `fromRun`: at the run's own pace so far (else the measured pace's estimate). */
export function timeLeftText(seconds: number | null, fromRun: boolean): string {
  if (seconds === null) return 'Time left: measuring…';
  return `${about(seconds)} left${fromRun ? '' : ' (estimated)'}.`;
}

/** The line after a run. */
export function tookText(seconds: number, workers: number): string {
  return `Took ${formatDuration(seconds)}, ${workersText(workers)}.`;
}

/** What a run is doing now, for RunClock. */
export type ClockState = 'off' | 'busy' | 'watch';

/**
 * Splits a run's wall time (ms from the caller's clock) into evaluating and
 * holding for watched champions; pauses count as neither. Told every change
 * of state; pure apart from the times it is given.
 */
export class RunClock {
  #state: ClockState = 'off';
  #since = 0;
  #busy = 0;
  #watch = 0;
  #holds = 0;

  /** From `now` on the run is in `state`. */
  set(state: ClockState, now: number): void {
    this.#add(now);
    if (state === 'watch' && this.#state !== 'watch') this.#holds++;
    this.#state = state;
    this.#since = now;
  }

  /** Starts again from nothing. */
  reset(): void {
    this.#state = 'off';
    this.#busy = 0;
    this.#watch = 0;
    this.#holds = 0;
  }

  #add(now: number): void {
    const dt = Math.max(0, now - this.#since);
    if (this.#state === 'busy') this.#busy += dt;
    else if (this.#state === 'watch') this.#watch += dt;
  }

  get state(): ClockState {
    return this.#state;
  }

  /** Seconds evaluating, holding and the holds begun, up to `now`. */
  read(now: number): { busySeconds: number; watchSeconds: number; watched: number } {
    const dt = Math.max(0, now - this.#since);
    return {
      busySeconds: (this.#busy + (this.#state === 'busy' ? dt : 0)) / 1000,
      watchSeconds: (this.#watch + (this.#state === 'watch' ? dt : 0)) / 1000,
      watched: this.#holds,
    };
  }
}

/** Where paces are kept (localStorage, or a Map in tests). */
export interface PaceStorage {
  getItem(key: string): string | null;
  setItem(key: string, value: string): void;
}

const PACE_KEY = 'evoswim.pace.v1';

/**
 * The last run's pace of each kind of run (a stage, its physics, for stage 2
 * its creature), kept in the browser so that the next estimate starts from
 * it. Unreadable or missing storage: nothing kept, nothing thrown.
 */
export class PaceStore {
  readonly #storage: PaceStorage | null;

  constructor(storage: PaceStorage | null) {
    this.#storage = storage;
  }

  #all(): Record<string, { secondsPerStep: number; at: string }> {
    try {
      const v = JSON.parse(this.#storage?.getItem(PACE_KEY) ?? '{}') as unknown;
      return v !== null && typeof v === 'object' ? (v as Record<string, { secondsPerStep: number; at: string }>) : {};
    } catch {
      return {};
    }
  }

  /** The pace kept for `kind`, or null. */
  get(kind: string): number | null {
    const p = this.#all()[kind]?.secondsPerStep;
    return typeof p === 'number' && Number.isFinite(p) && p > 0 ? p : null;
  }

  put(kind: string, secondsPerStep: number, at: Date = new Date()): void {
    if (!(secondsPerStep > 0) || !Number.isFinite(secondsPerStep)) return;
    const all = this.#all();
    all[kind] = { secondsPerStep, at: at.toISOString() };
    try {
      this.#storage?.setItem(PACE_KEY, JSON.stringify(all));
    } catch {
      // storage full or refused: the next estimate measures again
    }
  }
}
