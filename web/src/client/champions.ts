// Each generation's champion of a stage-1 run, for the generation slider that
// replays any of them after the run. The champion after generation k is the
// best genome found up to k (the coordinator's `champion` in the snapshot that
// ends k); with elites it changes only now and then, so the record keeps one
// entry per change (`from`: the first generation it was champion after), and
// a run of 100 generations holds a handful of small genomes. Saved with the
// run in IndexedDB. Pure (tests/web/champions.test.ts).

/** From generation `from` (0-based) on, `genome` was the champion. */
export interface ChampionEntry {
  from: number;
  genome: string;
}

export class ChampionRecord {
  #entries: ChampionEntry[] = [];
  /** Generations recorded: 0 to generations - 1. */
  #generations = 0;

  /** `entries` as saved (checked; throws one line naming the bad entry) for a run of `generations` done. */
  static from(entries: unknown, generations: number): ChampionRecord {
    const r = new ChampionRecord();
    r.load(entries, generations);
    return r;
  }

  /** Replaces the record with `entries` as saved (see `from`); throws, unchanged, on a bad one. */
  load(entries: unknown, generations: number): void {
    const r = new ChampionRecord();
    r.#fill(entries, generations);
    this.#entries = r.#entries;
    this.#generations = r.#generations;
  }

  #fill(entries: unknown, generations: number): void {
    const r = this;
    if (entries === undefined) return; // a record saved before the slider: nothing to replay
    if (!Array.isArray(entries)) throw new Error('champions: is not an array');
    let last = -1;
    entries.forEach((e: unknown, i) => {
      const o = (typeof e === 'object' && e !== null ? e : {}) as Record<string, unknown>;
      if (typeof o.from !== 'number' || !Number.isSafeInteger(o.from) || o.from <= last || o.from >= generations) throw new Error(`champions[${i}].from: ${JSON.stringify(o.from)} is not a generation after the last, below ${generations}`);
      if (typeof o.genome !== 'string' || o.genome === '') throw new Error(`champions[${i}].genome: is not a non-empty string`);
      last = o.from;
      r.#entries.push({ from: o.from, genome: o.genome });
    });
    r.#generations = r.#entries.length ? generations : 0;
  }

  /** Generations with a champion recorded (the slider's range ends at this - 1). */
  get generations(): number {
    return this.#generations;
  }

  /** The first generation with a champion (a resumed old record starts late), or null. */
  get first(): number | null {
    return this.#entries[0]?.from ?? null;
  }

  /** Champion changes recorded. */
  get changes(): number {
    return this.#entries.length;
  }

  /** Generation `generation` ended with `genome` as champion; earlier generations are kept, later ones dropped. */
  record(generation: number, genome: string | null): void {
    if (genome === null || !Number.isSafeInteger(generation) || generation < 0) return;
    // A run resumed from an older save: forget what came after it.
    if (generation < this.#generations) this.#truncate(generation);
    const last = this.#entries[this.#entries.length - 1];
    if (!last || last.genome !== genome) this.#entries.push({ from: generation, genome });
    this.#generations = generation + 1;
  }

  /** The champion after generation `generation`, with the generation it first was champion, or null. */
  at(generation: number): ChampionEntry | null {
    if (!(generation >= 0 && generation < this.#generations)) return null;
    let found: ChampionEntry | null = null;
    for (const e of this.#entries) {
      if (e.from > generation) break;
      found = e;
    }
    return found ? { ...found } : null;
  }

  /** The entries as saved. */
  toJSON(): ChampionEntry[] {
    return this.#entries.map((e) => ({ ...e }));
  }

  clear(): void {
    this.#entries = [];
    this.#generations = 0;
  }

  #truncate(generations: number): void {
    this.#entries = this.#entries.filter((e) => e.from < generations);
    this.#generations = this.#entries.length ? generations : 0;
  }
}
