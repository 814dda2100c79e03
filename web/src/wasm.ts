// The only module that imports the generated wasm-bindgen package (web/pkg, built by
// scripts/build-wasm.mjs). Everything else goes through these typed wrappers.
import init, * as pkg from '../pkg/sim_wasm.js';

/** The instance's linear memory, once instantiated. */
let memory: WebAssembly.Memory | null = null;

/** In a browser or worker: fetch and instantiate the module next to the package. */
export async function initWeb(): Promise<void> {
  memory = (await init()).memory;
}

/** Under Node (vitest): instantiate from the module's bytes. */
export function initNode(bytes: BufferSource): void {
  memory = pkg.initSync({ module: bytes }).memory;
}

/** Bytes of this instance's wasm memory (it only grows: a leak shows as growth); 0 before instantiation. */
export function wasmMemoryBytes(): number {
  return memory?.buffer.byteLength ?? 0;
}

/** The sim-wasm crate's version. */
export function version(): string {
  return pkg.version();
}

/** The result of straight swimming (`evoswim swim`): the fields of sim-core's `swim::SwimReport` that the page reads. */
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
export function swimJson(genome: string, steps: number, dt: number, physics?: string): string {
  return pkg.swim_json(genome, steps, dt, physics ?? null);
}

/** Straight swimming, parsed. */
export function swim(genome: string, steps: number, dt: number, physics?: string): SwimResult {
  return JSON.parse(swimJson(genome, steps, dt, physics)) as SwimResult;
}

/** The physics settings' defaults (`PhysicsSettings`), as JSON text. */
export function defaultPhysicsJson(): string {
  return pkg.default_physics_json();
}

/** A random valid creature (Table 1) as genome JSON; the same seed gives the same creature. */
export function randomGenome(seed: number | bigint): string {
  return pkg.random_genome_json(BigInt(seed));
}

/** Normalised genome JSON, or throws an Error with a one-line message. */
export function validateGenome(genome: string): string {
  return pkg.validate_genome_json(genome);
}

/** What `Swimmer` and `Follower` share of their wasm-bindgen classes. */
interface RawBody {
  body_parts(): number;
  central_body(): number;
  shapes(): Float32Array;
  step(n: number): boolean;
  poses(): Float32Array;
  com(): Float32Array;
  steps(): number;
  blew_up(): boolean;
  overlay(): Float32Array;
  free(): void;
}

/** A wrapper of a wasm-bindgen object `R`, named `name` in errors. Owns wasm memory: call `free()` when done. */
abstract class Owned<R extends { free(): void }> {
  #raw: R | null;
  readonly #name: string;

  protected constructor(raw: R, name: string) {
    this.#raw = raw;
    this.#name = name;
  }

  protected get live(): R {
    if (!this.#raw) throw new Error(`${this.#name} used after free()`);
    return this.#raw;
  }

  free(): void {
    this.#raw?.free();
    this.#raw = null;
  }
}

/** A creature in its own world (`Swimmer`, `Follower`). Owns wasm memory: call `free()` when done. */
abstract class Body<R extends RawBody> extends Owned<R> {
  readonly bodyParts: number;
  readonly centralBody: number;

  protected constructor(raw: R, name: string) {
    super(raw, name);
    this.bodyParts = raw.body_parts();
    this.centralBody = raw.central_body();
  }

  /** `[radius, length]` per part (length without the hemispherical caps). */
  shapes(): Float32Array {
    return this.live.shapes();
  }

  /** Advances `n` fixed steps; false once the run has blown up. */
  step(n: number): boolean {
    return this.live.step(n);
  }

  /** A fresh array of 7 floats per part: x, y, z, qx, qy, qz, qw (capsule axis = local z). */
  poses(): Float32Array {
    return this.live.poses();
  }

  com(): [number, number, number] {
    const c = this.live.com();
    return [c[0] ?? NaN, c[1] ?? NaN, c[2] ?? NaN];
  }

  steps(): number {
    return this.live.steps();
  }

  blewUp(): boolean {
    return this.live.blew_up();
  }

  /**
   * What the last step applied, in one fresh buffer (sim-core `inspect`; layout in
   * `web/src/shared/overlay.ts`): drag per part, joint axes and angles per DOF.
   */
  overlay(): Float32Array {
    return this.live.overlay();
  }
}

/** One creature stepping in its own world. Owns wasm memory: call `free()` when done. */
export class Swimmer extends Body<pkg.Swimmer> {
  /**
   * Throws an Error with a one-line message for a bad genome, dt or physics.
   * `drag`: the hemisphere torque (default 'consistent'); `physics`:
   * `PhysicsSettings` JSON text (default: the converged default); `heading`:
   * equation 10's heading window in seconds (default: the core's).
   */
  constructor(genome: string, dt: number, drag?: 'consistent' | 'printed', physics?: string, heading?: number) {
    super(pkg.Swimmer.in_water(genome, dt, drag ?? 'consistent', physics ?? null, heading ?? null), 'Swimmer');
  }

  /** Physics steps per step so far (their mean, where adaptive). */
  substeps(): number {
    return this.live.substeps();
  }

  /** Simulated seconds so far. */
  time(): number {
    return this.live.time();
  }

  /** Equation 10 fitness so far. */
  fitness(): number {
    return this.live.fitness();
  }

  /** The run so far as `evoswim swim` reports it (its JSON, the CLI's bytes after as many steps). */
  reportJson(): string {
    return this.live.report_json();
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
export function evaluateJson(genome: string, steps: number, dt: number, cull: number | null | undefined, drag?: 'consistent' | 'printed', physics?: string, heading?: number): string {
  return pkg.evaluate_json(genome, steps, dt, cull ?? null, drag ?? null, physics ?? null, heading ?? null);
}

/** What `Evolution.ask()` hands out: an index in the population and its genome JSON. */
export interface Asked {
  index: number;
  genome: string;
}

/** What `Evolution` and `Training` share of their wasm-bindgen classes. */
interface RawGa {
  tell_json(resultsJson: string): boolean;
  generation(): number;
  generations(): number;
  is_done(): boolean;
  state_json(): string;
  history_json(): string;
  champion_genome_json(): string | undefined;
  free(): void;
}

/** A genetic algorithm, ask/tell (`Evolution`, `Training`). Owns wasm memory: call `free()` when done. */
abstract class GaRun<R extends RawGa> extends Owned<R> {
  /**
   * Tells back results, `[{"index": i, "evaluation": {...}}]` (`Evolution`) or
   * `[{"index": i, "report": {...}}]` (`Training`); true when a generation ended.
   */
  tellJson(resultsJson: string): boolean {
    return this.live.tell_json(resultsJson);
  }

  generation(): number {
    return this.live.generation();
  }

  generations(): number {
    return this.live.generations();
  }

  isDone(): boolean {
    return this.live.is_done();
  }

  stateJson(): string {
    return this.live.state_json();
  }

  historyJson(): string {
    return this.live.history_json();
  }

  championGenomeJson(): string | null {
    return this.live.champion_genome_json() ?? null;
  }
}

/**
 * Stage 1's genetic algorithm, ask/tell (sim-core `Stage1`). The result is a
 * function of the settings only. Owns wasm memory: call `free()` when done.
 */
export class Evolution extends GaRun<pkg.Evolution> {
  private constructor(raw: pkg.Evolution) {
    super(raw, 'Evolution');
  }

  /** A new run; `settingsJson` may hold any of sim-core's `EvolveSettings`. Throws a one-line Error. */
  static create(settingsJson: string): Evolution {
    return new Evolution(new pkg.Evolution(settingsJson));
  }

  /** A run saved by `stateJson()`. Throws a one-line Error for a bad state. */
  static restore(stateJson: string): Evolution {
    return new Evolution(pkg.Evolution.from_state(stateJson));
  }

  /** The individuals still to evaluate in this generation (none once done). */
  ask(): Asked[] {
    return JSON.parse(this.live.ask_json()) as Asked[];
  }

  /** The interim cull's threshold for this generation (pass it to every evaluation). */
  cullThreshold(): number | undefined {
    return this.live.cull_threshold();
  }

  population(): number {
    return this.live.population();
  }

  settingsJson(): string {
    return this.live.settings_json();
  }

  championEvaluationJson(): string | null {
    return this.live.champion_evaluation_json() ?? null;
  }
}

// ---------------------------------------------------------------------------
// Stage 2: following a path.

/** One generation of stage 2 (`Training.history_json()`, and the native `train`'s `history`); lower is better. */
export interface TrainStats {
  generation: number;
  best: number;
  mean: number;
  survivors: number;
  heading_failures: number;
  blew_up: number;
  checktime: number;
}

/**
 * One stage-2 evaluation, as the exact JSON text the core wrote (told back to
 * `Training` unchanged). `context` is `Training.contextJson()`. Pure.
 */
export function evaluateBrain(context: string, weights: Float32Array): string {
  return pkg.evaluate_brain(context, weights);
}

/**
 * Stage 2's evaluation of a generation's brains, built once from its context
 * (`Training.contextJson()`): `evaluate` gives `evaluateBrain`'s text for the
 * same context. Owns wasm memory: call `free()`.
 */
export class BrainEvaluator extends Owned<pkg.BrainEvaluator> {
  private constructor(raw: pkg.BrainEvaluator) {
    super(raw, 'BrainEvaluator');
  }

  /** Throws a one-line Error for a context the core refuses. */
  static create(context: string): BrainEvaluator {
    return new BrainEvaluator(new pkg.BrainEvaluator(context));
  }

  /** One brain's report, as the exact JSON text the core wrote. Throws a one-line Error for weights that do not fit. */
  evaluate(weights: Float32Array): string {
    return this.live.evaluate(weights);
  }
}

/** `evoswim follow` through the wasm build, as JSON text. */
export function followJson(genome: string, path: string, steps?: number, physics?: string): string {
  return pkg.follow_json(genome, path, steps ?? null, physics ?? null);
}

/** A creature (with its brain, if the genome has one) swimming a path. Owns wasm memory: call `free()`. */
export class Follower extends Body<pkg.Follower> {
  /** Throws an Error with a one-line message for a bad genome or path. */
  constructor(genome: string, path: string, drag?: 'consistent' | 'printed', physics?: string) {
    super(pkg.Follower.in_water(genome, path, drag ?? 'consistent', physics ?? null), 'Follower');
  }

  /** The current target point (a fresh array of 3). */
  target(): Float32Array {
    return this.live.target();
  }

  /** The follow report so far (progress, mean_dmin, ...), as JSON. */
  reportJson(): string {
    return this.live.report_json();
  }
}

/** Stage 2's genetic algorithm, ask/tell (sim-core). Owns wasm memory: call `free()`. */
export class Training extends GaRun<pkg.Training> {
  private constructor(raw: pkg.Training) {
    super(raw, 'Training');
  }

  /** A new run: settings JSON (missing fields take the paper's values), the creature and the path. Throws a one-line Error. */
  static create(settingsJson: string, genome: string, path: string): Training {
    return new Training(new pkg.Training(settingsJson, genome, path));
  }

  static restore(stateJson: string): Training {
    return new Training(pkg.Training.from_state(stateJson));
  }

  /** The indices still to evaluate in this generation. */
  ask(): number[] {
    return JSON.parse(this.live.ask_json()) as number[];
  }

  /** The weight vector of individual `index`. Throws a one-line Error for an index outside the population. */
  weights(index: number): Float32Array {
    return this.live.weights(index);
  }

  /** What a pool worker needs this generation (fetch again after every generation). */
  contextJson(): string {
    return this.live.context_json();
  }

}

// ---------------------------------------------------------------------------
// The settings panel (web/src/client/gui.ts): the paper's settings and their checks.

/** sim-core `EvolveSettings::default()` (every field), as JSON. */
export function defaultEvolveSettingsJson(): string {
  return pkg.default_evolve_settings_json();
}

/** sim-core `TrainSettings::default()` (every field), as JSON. */
export function defaultTrainSettingsJson(): string {
  return pkg.default_train_settings_json();
}

/** Checks `EvolveSettings` JSON as `Evolution.create` would: the full settings JSON, or throws the one-line error. */
export function checkEvolveSettingsJson(settingsJson: string): string {
  return pkg.check_evolve_settings_json(settingsJson);
}

/** Checks `TrainSettings` JSON as `Training.create` would: the full settings JSON, or throws the one-line error. */
export function checkTrainSettingsJson(settingsJson: string): string {
  return pkg.check_train_settings_json(settingsJson);
}
