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
