// Watch mode's hold between generations, for the run coordinator of either
// stage (run-coordinator.ts): after a generation ends, the next is not handed
// out until the page says the champion of the one that ended has been shown (a
// full swim cycle at least). It only paces the run: what is evaluated, and every result,
// stay the same, so a watched run equals an unwatched one bit for bit.
// Pure (tests/web/watch-gate.test.ts).

export class WatchGate {
  #on: boolean;
  /** The last generation that ended (0-based), whose champion the page is to show. */
  #ended = -1;
  /** The last generation whose champion the page said it has shown. */
  #watched = -1;

  /** `on`: watch mode; `done`: generations already complete (a resumed run waits for none of them). */
  constructor(on: boolean, done = 0) {
    this.#on = on;
    this.#ended = done - 1;
    this.#watched = done - 1;
  }

  /** Whether the run must wait for the page before handing out more work. */
  get held(): boolean {
    return this.#on && this.#watched < this.#ended;
  }

  get on(): boolean {
    return this.#on;
  }

  /** Watch mode on or off; true when that released a held run. */
  set(on: boolean): boolean {
    const was = this.held;
    this.#on = on;
    return was && !this.held;
  }

  /** Generation `generation` (0-based) ended. */
  ended(generation: number): void {
    this.#ended = Math.max(this.#ended, generation);
  }

  /** The page showed generation `generation`'s champion; true when that released a held run. */
  watched(generation: number): boolean {
    const was = this.held;
    if (Number.isSafeInteger(generation)) this.#watched = Math.max(this.#watched, generation);
    return was && !this.held;
  }
}
