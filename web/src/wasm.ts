// The only module that imports the generated wasm-bindgen package (web/pkg, built by
// scripts/build-wasm.mjs). Everything else goes through these typed wrappers.
import init, * as pkg from '../pkg/sim_wasm.js';

/** In a browser or worker: fetch and instantiate the module next to the package. */
export async function initWeb(): Promise<void> {
  await init();
}

/** Under Node (vitest): instantiate from the module's bytes. */
export function initNode(bytes: BufferSource): void {
  pkg.initSync({ module: bytes });
}

/** The sim-wasm crate's version. */
export function version(): string {
  return pkg.version();
}

/** The result of straight swimming (`evoswim swim`); see CONTRACT.md. */
export interface SwimResult {
  distance: number;
  fitness: number;
  mean_speed: number;
  body_length: number;
  body_parts: number;
  dofs: number;
  blew_up: boolean;
  steps: number;
}

/** Straight swimming with the brain off, as the exact JSON text the native CLI prints. */
export function swimJson(genome: string, steps: number, dt: number): string {
  return pkg.swim_json(genome, steps, dt);
}

/** Straight swimming, parsed. */
export function swim(genome: string, steps: number, dt: number): SwimResult {
  return JSON.parse(swimJson(genome, steps, dt)) as SwimResult;
}

/** A random valid creature (Table 1) as genome JSON; the same seed gives the same creature. */
export function randomGenome(seed: number | bigint): string {
  return pkg.random_genome_json(BigInt(seed));
}

/** Normalised genome JSON, or throws an Error with a one-line message. */
export function validateGenome(genome: string): string {
  return pkg.validate_genome_json(genome);
}

/** One creature stepping in its own world. Owns wasm memory: call `free()` when done. */
export class Swimmer {
  #raw: pkg.Swimmer | null;
  readonly bodyParts: number;
  readonly centralBody: number;

  /** Throws an Error with a one-line message for a bad genome or dt. */
  constructor(genome: string, dt: number) {
    this.#raw = new pkg.Swimmer(genome, dt);
    this.bodyParts = this.#raw.body_parts();
    this.centralBody = this.#raw.central_body();
  }

  get #live(): pkg.Swimmer {
    if (!this.#raw) throw new Error('Swimmer used after free()');
    return this.#raw;
  }

  /** `[radius, length]` per part (length without the hemispherical caps). */
  shapes(): Float32Array {
    return this.#live.shapes();
  }

  /** Advances `n` fixed steps; false once the run has blown up. */
  step(n: number): boolean {
    return this.#live.step(n);
  }

  /** A fresh array of 7 floats per part: x, y, z, qx, qy, qz, qw (capsule axis = local z). */
  poses(): Float32Array {
    return this.#live.poses();
  }

  com(): [number, number, number] {
    const c = this.#live.com();
    return [c[0] ?? NaN, c[1] ?? NaN, c[2] ?? NaN];
  }

  steps(): number {
    return this.#live.steps();
  }

  /** Simulated seconds so far. */
  time(): number {
    return this.#live.time();
  }

  blewUp(): boolean {
    return this.#live.blew_up();
  }

  /** Equation 10 fitness so far. */
  fitness(): number {
    return this.#live.fitness();
  }

  free(): void {
    this.#raw?.free();
    this.#raw = null;
  }
}

/** How a stage-1 evaluation ended. */
export type Outcome = 'complete' | 'culled' | 'blew_up';

/** One stage-1 evaluation (`evaluate_json`). */
export interface Evaluation {
  fitness: number;
  distance: number;
  steps: number;
  outcome: Outcome;
}

/** One generation's figures (`history_json`, and the native `evolve`'s `history`). */
export interface GenerationStats {
  generation: number;
  best: number;
  mean: number;
  complete: number;
  culled: number;
  blew_up: number;
  evaluated: number;
}

/**
 * One stage-1 evaluation, as the exact JSON text the core wrote (it is told
 * back to `Evolution` unchanged, so no float is re-formatted on the way).
 * `cull` is `Evolution.cullThreshold()`. Pure and deterministic.
 */
export function evaluateJson(genome: string, steps: number, dt: number, cull: number | null | undefined): string {
  return pkg.evaluate_json(genome, steps, dt, cull ?? null);
}

/** What `Evolution.ask()` hands out: an index in the population and its genome JSON. */
export interface Asked {
  index: number;
  genome: string;
}

/**
 * Stage 1's genetic algorithm, ask/tell (sim-core `Stage1`). The result is a
 * function of the settings only. Owns wasm memory: call `free()` when done.
 */
export class Evolution {
  #raw: pkg.Evolution | null;

  private constructor(raw: pkg.Evolution) {
    this.#raw = raw;
  }

  /** A new run; `settingsJson` may hold any of sim-core's `EvolveSettings`. Throws a one-line Error. */
  static create(settingsJson: string): Evolution {
    return new Evolution(new pkg.Evolution(settingsJson));
  }

  /** A run saved by `stateJson()`. Throws a one-line Error for a bad state. */
  static restore(stateJson: string): Evolution {
    return new Evolution(pkg.Evolution.from_state(stateJson));
  }

  get #live(): pkg.Evolution {
    if (!this.#raw) throw new Error('Evolution used after free()');
    return this.#raw;
  }

  /** The individuals still to evaluate in this generation (none once done). */
  ask(): Asked[] {
    return JSON.parse(this.#live.ask_json()) as Asked[];
  }

  /** Tells back evaluations, `[{"index": i, "evaluation": {...}}]`; true when a generation ended. */
  tellJson(resultsJson: string): boolean {
    return this.#live.tell_json(resultsJson);
  }

  /** The interim cull's threshold for this generation (pass it to every evaluation). */
  cullThreshold(): number | undefined {
    return this.#live.cull_threshold();
  }

  generation(): number {
    return this.#live.generation();
  }

  generations(): number {
    return this.#live.generations();
  }

  population(): number {
    return this.#live.population();
  }

  isDone(): boolean {
    return this.#live.is_done();
  }

  stateJson(): string {
    return this.#live.state_json();
  }

  settingsJson(): string {
    return this.#live.settings_json();
  }

  historyJson(): string {
    return this.#live.history_json();
  }

  championGenomeJson(): string | null {
    return this.#live.champion_genome_json() ?? null;
  }

  championEvaluationJson(): string | null {
    return this.#live.champion_evaluation_json() ?? null;
  }

  free(): void {
    this.#raw?.free();
    this.#raw = null;
  }
}
