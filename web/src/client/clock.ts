// Real-time playback of a fixed-step simulation: wall-clock time accumulates, whole
// steps of `dt` simulated seconds are taken out of it. The accumulator is capped, so
// a slow worker or a hidden tab never makes it spiral: the excess is dropped and
// the creature simply swims slower than real time for a moment.

export class FixedStepClock {
  #acc = 0;

  /**
   * @param dt simulated seconds per step (> 0)
   * @param maxSteps most steps one `take()` returns; also caps the backlog
   */
  constructor(
    readonly dt: number,
    readonly maxSteps: number,
  ) {
    if (!(dt > 0) || !Number.isFinite(dt)) throw new RangeError(`dt must be a positive number, got ${dt}`);
    if (!(maxSteps >= 1) || !Number.isInteger(maxSteps)) throw new RangeError(`maxSteps must be a positive integer, got ${maxSteps}`);
  }

  /** Adds wall-clock seconds; non-finite or negative deltas count as 0. */
  tick(wallSeconds: number): void {
    if (!(wallSeconds > 0) || !Number.isFinite(wallSeconds)) return;
    this.#acc = Math.min(this.#acc + wallSeconds, this.maxSteps * this.dt);
  }

  /** The whole steps owed (at most maxSteps), removed from the backlog. */
  take(): number {
    // The small epsilon keeps 3 × (1/60 s) from coming out as 0.04999… → 0 steps.
    const n = Math.min(this.maxSteps, Math.floor(this.#acc / this.dt + 1e-9));
    this.#acc = Math.max(0, this.#acc - n * this.dt);
    return n;
  }

  /** How far into the next step the wall clock is, 0 to 1: for interpolating poses. */
  alpha(): number {
    return Math.min(1, this.#acc / this.dt);
  }

  reset(): void {
    this.#acc = 0;
  }
}
