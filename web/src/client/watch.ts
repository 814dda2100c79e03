// Watch mode, on the page's side: each generation's champion is shown for at
// least one full swim cycle (and at least WATCH_MIN_SECONDS of simulated time)
// before the coordinator may go on to the next generation. Counted in the
// scene's fixed steps, never in wall time: a paused scene holds the run, and
// fast forward shortens the wait. The coordinator's half is
// worker/watch-gate.ts. Pure (tests/web/watch.test.ts).

/** A champion is shown at least this long (simulated seconds), however short its cycle. */
export const WATCH_MIN_SECONDS = 2;
/** The longest cycle Table 1 allows; used when a genome does not say. */
const MAX_CYCLE = 1.2;

/** The steps of `dt` that show a genome for a full swim cycle and at least WATCH_MIN_SECONDS. */
export function watchSteps(genome: string, dt: number): number {
  let cycle = MAX_CYCLE;
  try {
    const d = (JSON.parse(genome) as { cycle_duration?: unknown }).cycle_duration;
    if (typeof d === 'number' && Number.isFinite(d) && d > 0) cycle = d;
  } catch {
    // not JSON: the longest cycle
  }
  return Math.max(Math.ceil(cycle / dt - 1e-9), Math.ceil(WATCH_MIN_SECONDS / dt - 1e-9));
}

/**
 * Counts the steps the scene has shown of a generation's champion and says when
 * it has been seen for long enough (`done(generation)`, once per generation).
 */
export class WatchPacer {
  readonly #done: (generation: number) => void;
  #pending: { generation: number; need: number; seen: number } | null = null;

  constructor(done: (generation: number) => void) {
    this.#done = done;
  }

  /** The generation whose champion is being watched, or null. */
  get waiting(): number | null {
    return this.#pending?.generation ?? null;
  }

  /** Steps still to be shown before the run goes on (0 when nothing waits). */
  get remaining(): number {
    const p = this.#pending;
    return p ? Math.max(0, p.need - p.seen) : 0;
  }

  /** Generation `generation`'s champion is on show now: done once `need` more steps have been shown. */
  wait(generation: number, need: number): void {
    const p = this.#pending;
    // A later generation replaces an earlier one still waiting: the run needs only the latest.
    if (p && p.generation > generation) return;
    this.#pending = { generation, need: Math.max(0, need), seen: 0 };
    this.#check();
  }

  /** The scene took `steps` more steps of the champion on show. */
  stepped(steps: number): void {
    const p = this.#pending;
    if (!p || !(steps > 0)) return;
    p.seen += steps;
    this.#check();
  }

  /** Nothing is watched any more (the scene shows something else, or watch mode is off): what waits is done now. */
  release(): void {
    const p = this.#pending;
    if (!p) return;
    p.seen = p.need;
    this.#check();
  }

  /** Forgets what waits (a new run). */
  reset(): void {
    this.#pending = null;
  }

  #check(): void {
    const p = this.#pending;
    if (!p || p.seen < p.need) return;
    this.#pending = null;
    this.#done(p.generation);
  }
}
