// The worker's state and its answers to the page, apart from the worker scope so
// that tests can drive it directly: one Swimmer at a time, freed when replaced.
import { assertNever, type FromWorker, type ToWorker, type Vec3 } from '../shared/protocol';

/** What a session needs of a swimmer (web/src/wasm.ts's `Swimmer`). */
export interface SwimmerLike {
  readonly bodyParts: number;
  readonly centralBody: number;
  shapes(): Float32Array;
  step(n: number): boolean;
  poses(): Float32Array;
  com(): Vec3;
  steps(): number;
  time(): number;
  blewUp(): boolean;
  fitness(): number;
  free(): void;
}

export interface SessionDeps {
  /** Builds a swimmer; throws an Error with a one-line message for a bad genome. */
  makeSwimmer(genome: string, dt: number): SwimmerLike;
  randomGenome(seed: number): string;
}

/** At most this many steps per request, whatever the page asks. */
export const MAX_STEPS_PER_FRAME = 200;

interface Run {
  swimmer: SwimmerLike;
  start: Vec3;
  /** The last poses and com that were all finite: what is shown after a blow-up. */
  lastPoses: Float32Array;
  lastCom: Vec3;
  blewUp: boolean;
}

function allFinite(values: ArrayLike<number>): boolean {
  for (let i = 0; i < values.length; i++) if (!Number.isFinite(values[i])) return false;
  return true;
}

export class Session {
  #run: Run | null = null;
  readonly #deps: SessionDeps;

  constructor(deps: SessionDeps) {
    this.#deps = deps;
  }

  /** The reply to one message from the page (null: none). Throws on a failed load. */
  handle(msg: ToWorker): FromWorker | null {
    switch (msg.type) {
      case 'load':
        return this.#load(msg.genome, msg.dt);
      case 'load-random':
        return this.#load(this.#deps.randomGenome(msg.seed), msg.dt);
      case 'frame':
        return this.#frame(msg.steps);
      default:
        return assertNever(msg);
    }
  }

  /** Frees the swimmer. */
  close(): void {
    this.#run?.swimmer.free();
    this.#run = null;
  }

  #load(genome: string, dt: number): FromWorker {
    this.close();
    const swimmer = this.#deps.makeSwimmer(genome, dt);
    const poses = swimmer.poses();
    const com = swimmer.com();
    if (poses.length !== 7 * swimmer.bodyParts || !allFinite(poses) || !allFinite(com)) {
      swimmer.free();
      throw new Error('the developed body has no valid pose');
    }
    this.#run = { swimmer, start: com, lastPoses: poses.slice(), lastCom: com, blewUp: false };
    return {
      type: 'loaded',
      genome,
      shapes: swimmer.shapes(),
      centralBody: swimmer.centralBody,
      bodyParts: swimmer.bodyParts,
      poses,
      com,
    };
  }

  #frame(steps: number): FromWorker | null {
    const run = this.#run;
    if (!run) return null;
    const n = Number.isFinite(steps) ? Math.max(0, Math.min(MAX_STEPS_PER_FRAME, Math.floor(steps))) : 0;
    const { swimmer } = run;
    if (!run.blewUp && n > 0) {
      const ok = swimmer.step(n);
      const poses = swimmer.poses();
      const com = swimmer.com();
      if (ok && !swimmer.blewUp() && allFinite(poses) && allFinite(com)) {
        run.lastPoses = poses;
        run.lastCom = com;
      } else {
        run.blewUp = true;
      }
    }
    const c = run.lastCom;
    const s = run.start;
    const time = swimmer.time();
    const fitness = swimmer.fitness();
    return {
      type: 'poses',
      // A copy goes out (to be transferred); the last finite poses stay here.
      poses: run.lastPoses.slice(),
      com: c,
      time: Number.isFinite(time) ? time : 0,
      steps: swimmer.steps(),
      fitness: Number.isFinite(fitness) ? fitness : 0,
      distance: Math.hypot(c[0] - s[0], c[1] - s[1], c[2] - s[2]),
      blewUp: run.blewUp,
    };
  }
}
