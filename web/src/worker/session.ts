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

/** What a session needs of a path follower (web/src/wasm.ts's `Follower`). */
export interface FollowerLike {
  readonly bodyParts: number;
  readonly centralBody: number;
  shapes(): Float32Array;
  step(n: number): boolean;
  poses(): Float32Array;
  com(): Vec3;
  target(): Float32Array;
  steps(): number;
  blewUp(): boolean;
  reportJson(): string;
  free(): void;
}

export interface SessionDeps {
  /** Builds a swimmer; throws an Error with a one-line message for a bad genome. */
  makeSwimmer(genome: string, dt: number): SwimmerLike;
  /** Builds a path follower; throws an Error with a one-line message for a bad genome or path. */
  makeFollower?(genome: string, path: string): FollowerLike;
  randomGenome(seed: number): string;
}

/** A centre-of-mass dot is left every this many steps while following a path (Figure 13). */
export const TRAIL_EVERY = 10;
/** The follower's step (the core's default dt), for the time shown. */
const FOLLOW_DT = 0.05;

/** A follower seen as a swimmer, plus what only following has. */
interface Body extends SwimmerLike {
  follower: FollowerLike | null;
}

function swimmerBody(s: SwimmerLike): Body {
  return {
    follower: null,
    bodyParts: s.bodyParts,
    centralBody: s.centralBody,
    shapes: () => s.shapes(),
    step: (n) => s.step(n),
    poses: () => s.poses(),
    com: () => s.com(),
    steps: () => s.steps(),
    time: () => s.time(),
    blewUp: () => s.blewUp(),
    fitness: () => s.fitness(),
    free: () => s.free(),
  };
}

function followerBody(f: FollowerLike): Body {
  return {
    follower: f,
    bodyParts: f.bodyParts,
    centralBody: f.centralBody,
    shapes: () => f.shapes(),
    step: (n) => f.step(n),
    poses: () => f.poses(),
    com: () => f.com(),
    steps: () => f.steps(),
    time: () => f.steps() * FOLLOW_DT,
    blewUp: () => f.blewUp(),
    fitness: () => {
      const r = JSON.parse(f.reportJson()) as { fitness?: unknown };
      return typeof r.fitness === 'number' ? r.fitness : NaN;
    },
    free: () => f.free(),
  };
}

/** At most this many steps per request, whatever the page asks. */
export const MAX_STEPS_PER_FRAME = 200;

interface Run {
  swimmer: Body;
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
      case 'follow': {
        const make = this.#deps.makeFollower;
        if (!make) throw new Error('this worker cannot follow paths');
        this.close();
        return this.#start(msg.genome, followerBody(make(msg.genome, msg.path)));
      }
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
    // The old creature goes first, whether or not the new one builds.
    this.close();
    return this.#start(genome, swimmerBody(this.#deps.makeSwimmer(genome, dt)));
  }

  #start(genome: string, swimmer: Body): FromWorker {
    this.close();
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
      target: swimmer.follower ? finiteOrNull(swimmer.follower.target()) : null,
    };
  }

  #frame(steps: number): FromWorker | null {
    const run = this.#run;
    if (!run) return null;
    const n = Number.isFinite(steps) ? Math.max(0, Math.min(MAX_STEPS_PER_FRAME, Math.floor(steps))) : 0;
    const { swimmer } = run;
    const trail: number[] = [];
    if (!run.blewUp && n > 0) {
      let ok = true;
      if (swimmer.follower) {
        // Step to every multiple of TRAIL_EVERY on the way and leave a dot there.
        let left = n;
        while (left > 0 && ok) {
          const now = swimmer.steps();
          const chunk = Math.min(left, TRAIL_EVERY - (now % TRAIL_EVERY));
          ok = swimmer.step(chunk);
          left -= chunk;
          if (ok && swimmer.steps() % TRAIL_EVERY === 0) {
            const c = swimmer.com();
            if (allFinite(c)) trail.push(...c);
          }
        }
      } else {
        ok = swimmer.step(n);
      }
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
    const f = swimmer.follower;
    let follow: { progress: number; meanDmin: number } | null = null;
    if (f) {
      const r = JSON.parse(f.reportJson()) as { progress?: unknown; mean_dmin?: unknown };
      follow = { progress: typeof r.progress === 'number' ? r.progress : NaN, meanDmin: typeof r.mean_dmin === 'number' ? r.mean_dmin : NaN };
    }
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
      target: f ? finiteOrNull(f.target()) : null,
      trail: f ? new Float32Array(trail) : null,
      follow,
    };
  }
}

function finiteOrNull(a: Float32Array): Float32Array | null {
  return a.length === 3 && allFinite(a) ? a : null;
}
