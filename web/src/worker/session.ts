// The worker's state and its answers to the page, apart from the worker scope so
// that tests can drive it directly: one Swimmer at a time, freed when replaced.
import { assertNever, type DragForm, type FromWorker, type ToWorker, type Vec3 } from '../shared/protocol';
import { DT } from '../shared/core-types';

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
  /** The run so far as `evoswim swim` reports it (JSON with f64 `distance` and `fitness`), when available. */
  reportJson?(): string;
  /** sim-core `inspect`'s buffer of what the last step applied (`PosesMessage.overlay`), when available. */
  overlay?(): Float32Array;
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
  /** As `SwimmerLike.overlay`, with the brain's outputs. */
  overlay?(): Float32Array;
  free(): void;
}

export interface SessionDeps {
  /** Builds a swimmer; throws an Error with a one-line message for a bad genome. */
  makeSwimmer(genome: string, dt: number, drag?: DragForm, physics?: string, heading?: number): SwimmerLike;
  /** Builds a path follower; throws an Error with a one-line message for a bad genome or path. */
  makeFollower?(genome: string, path: string, drag?: DragForm, physics?: string): FollowerLike;
  randomGenome(seed: number): string;
}

/** A centre-of-mass dot is left every this many steps (Figure 13). */
export const TRAIL_EVERY = 10;
/** The whole pose is kept every this many steps, for the strobe picture (Figure 12); a multiple of TRAIL_EVERY. */
export const STROBE_EVERY = 30;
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
    ...(s.reportJson ? { reportJson: () => (s.reportJson as () => string).call(s) } : {}),
    ...(s.overlay ? { overlay: () => (s.overlay as () => Float32Array).call(s) } : {}),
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
    time: () => f.steps() * DT,
    blewUp: () => f.blewUp(),
    fitness: () => {
      const r = JSON.parse(f.reportJson()) as { fitness?: unknown };
      return typeof r.fitness === 'number' ? r.fitness : NaN;
    },
    ...(f.overlay ? { overlay: () => (f.overlay as () => Float32Array).call(f) } : {}),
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
        return this.#load(msg.genome, msg.dt, msg.drag, msg.physics, msg.heading);
      case 'load-random':
        return this.#load(this.#deps.randomGenome(msg.seed), msg.dt, msg.drag, msg.physics, msg.heading);
      case 'follow': {
        const make = this.#deps.makeFollower;
        if (!make) throw new Error('this worker cannot follow paths');
        this.close();
        return this.#start(msg.genome, followerBody(make(msg.genome, msg.path, msg.drag, msg.physics)));
      }
      case 'frame':
        return this.#frame(msg.steps, msg.overlay === true);
      default:
        return assertNever(msg);
    }
  }

  /** Frees the swimmer. */
  close(): void {
    this.#run?.swimmer.free();
    this.#run = null;
  }

  #load(genome: string, dt: number, drag?: DragForm, physics?: string, heading?: number): FromWorker {
    // The old creature goes first, whether or not the new one builds.
    this.close();
    return this.#start(genome, swimmerBody(this.#deps.makeSwimmer(genome, dt, drag, physics, heading)));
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

  #frame(steps: number, wantOverlay: boolean): FromWorker | null {
    const run = this.#run;
    if (!run) return null;
    const n = Number.isFinite(steps) ? Math.max(0, Math.min(MAX_STEPS_PER_FRAME, Math.floor(steps))) : 0;
    const { swimmer } = run;
    const trail: number[] = [];
    const strobe: number[] = [];
    // Asked for the overlay: one step at a time, and the overlay of each (Figure 9's plot gets every step).
    const overlays: Float32Array[] = [];
    const stepOverlays = wantOverlay && swimmer.overlay !== undefined;
    if (!run.blewUp && n > 0) {
      let ok = true;
      // Step to every multiple of TRAIL_EVERY on the way and leave a dot there
      // (Figure 13); at every multiple of STROBE_EVERY keep the whole pose (Figure 12).
      let left = n;
      while (left > 0 && ok) {
        const now = swimmer.steps();
        const chunk = stepOverlays ? 1 : Math.min(left, TRAIL_EVERY - (now % TRAIL_EVERY));
        ok = swimmer.step(chunk);
        left -= chunk;
        if (ok && stepOverlays && swimmer.overlay) overlays.push(swimmer.overlay());
        const at = swimmer.steps();
        if (ok && at % TRAIL_EVERY === 0) {
          const c = swimmer.com();
          if (allFinite(c)) trail.push(...c);
          if (at % STROBE_EVERY === 0) {
            const p = swimmer.poses();
            if (allFinite(p)) strobe.push(at, ...p);
          }
        }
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
    // Straight swimming: distance and fitness exactly as `evoswim swim` prints them after as many steps (f64).
    const report = swimReport(swimmer);
    const fitness = report ? report.fitness : swimmer.fitness();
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
      distance: report && Number.isFinite(report.distance) ? report.distance : Math.hypot(c[0] - s[0], c[1] - s[1], c[2] - s[2]),
      blewUp: run.blewUp,
      target: f ? finiteOrNull(f.target()) : null,
      trail: new Float32Array(trail),
      follow,
      // No step taken (a paused page turning an overlay on): the state as it is.
      ...(stepOverlays && n === 0 && !run.blewUp && swimmer.overlay ? { overlay: swimmer.overlay() } : overlays.length ? { overlay: concat(overlays) } : {}),
      ...(strobe.length ? { strobe: new Float32Array(strobe) } : {}),
    };
  }
}

/** The swimmer's own report (`evoswim swim`'s distance and fitness), or null for a follower or a swimmer without one. */
function swimReport(swimmer: Body): { distance: number; fitness: number } | null {
  if (swimmer.follower || !swimmer.reportJson) return null;
  const r = JSON.parse(swimmer.reportJson()) as { distance?: unknown; fitness?: unknown };
  return { distance: typeof r.distance === 'number' ? r.distance : NaN, fitness: typeof r.fitness === 'number' ? r.fitness : NaN };
}

function concat(parts: Float32Array[]): Float32Array {
  if (parts.length === 1 && parts[0]) return parts[0];
  const out = new Float32Array(parts.reduce((n, p) => n + p.length, 0));
  let at = 0;
  for (const p of parts) {
    out.set(p, at);
    at += p.length;
  }
  return out;
}

function finiteOrNull(a: Float32Array): Float32Array | null {
  return a.length === 3 && allFinite(a) ? a : null;
}
