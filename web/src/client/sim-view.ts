// The scene's simulation in real time: owns the simulation worker
// (sim.worker.ts) and the animation loop. The page owns the clock: once per
// animation frame it asks the worker for the steps owed (one request in flight
// at a time) and draws the poses, interpolated between the last two states.
// What is loaded is decided elsewhere (show.ts); this module only loads what it
// is told to, and reports what the worker says.
import type { FromWorker, LoadedMessage, PosesMessage, ToWorker, Vec3 } from '../shared/protocol';
import { assertNever } from '../shared/protocol';
import { DT } from '../shared/core-types';
import { FixedStepClock } from './clock';
import { drive, Playback } from './playback';
import type { SwimScene } from './scene';

/** Simulated seconds per step, as in the paper and the CLI's default (sim-core's `world::DT`). */
export { DT };
/** At most this many steps per request: half a second of simulated time. */
const MAX_STEPS_PER_FRAME = 10;

/** A load the worker understands. */
export type LoadRequest = Extract<ToWorker, { type: 'load' | 'load-random' | 'follow' }>;

export interface SimEvents {
  /** The creature asked for is built and drawn. */
  loaded(msg: LoadedMessage): void;
  /** The state after a frame; `stepped` is how many steps it advanced. */
  poses(msg: PosesMessage, stepped: number): void;
  /** The worker refused a load (`duringLoad`) or a step; one line. */
  failed(message: string, duringLoad: boolean): void;
}

export class SimView {
  readonly playback: Playback;
  readonly #scene: SwimScene;
  readonly #worker: Worker;
  readonly #listeners: SimEvents[] = [];
  readonly #wantsOverlay: () => boolean;
  /** Set while a load is on its way: `poses` of the previous creature are dropped. */
  #loading = true;
  #inFlight = false;
  #blewUp = false;
  #prev: Float32Array = new Float32Array(0);
  #curr: Float32Array = new Float32Array(0);
  #com: Vec3 = [0, 0, 0];
  #steps = 0;
  #target: number[] | null = null;
  /** Set while a test drives frames (`drive`): the loop asks for no steps of its own. */
  #driving = false;
  #posesWaiter: (() => void) | null = null;
  #last = performance.now();
  /** Animation frames drawn since the page loaded. */
  #frames = 0;
  /** Steps shown since the page loaded, over every creature. */
  #stepsShown = 0;

  /** `wantsOverlay`: whether the next frame should bring the simulation's overlay buffer (classroom.ts). */
  constructor(scene: SwimScene, wantsOverlay: () => boolean) {
    this.#scene = scene;
    this.#wantsOverlay = wantsOverlay;
    this.playback = new Playback(new FixedStepClock(DT, MAX_STEPS_PER_FRAME));
    this.#worker = new Worker(new URL('../worker/sim.worker.ts', import.meta.url), { type: 'module', name: 'sim' });
    this.#worker.onmessage = (event: MessageEvent<FromWorker>) => this.#onMessage(event.data);
    this.#worker.onerror = (event) => {
      event.preventDefault();
      this.#emitFailed(`The simulation worker failed: ${event.message || 'could not start'}`, this.#loading);
    };
    this.#worker.onmessageerror = () => this.#emitFailed('The simulation worker sent a message that could not be read', false);
    requestAnimationFrame((now) => this.#animate(now));
  }

  /** The worker itself, for a panel that listens beside this view (genome-panel.ts). */
  get worker(): Worker {
    return this.#worker;
  }

  listen(events: SimEvents): void {
    this.#listeners.push(events);
  }

  /** Hears how many steps each frame advanced (watch mode counts them). */
  onStepped(listener: (steps: number) => void): void {
    this.listen({ loaded: () => {}, poses: (_msg, stepped) => listener(stepped), failed: () => {} });
  }

  get steps(): number {
    return this.#steps;
  }

  get com(): Vec3 {
    return [...this.#com];
  }

  get target(): number[] | null {
    return this.#target ? [...this.#target] : null;
  }

  get loading(): boolean {
    return this.#loading;
  }

  /** A frame request is on its way to the worker (its steps may still land). */
  get inFlight(): boolean {
    return this.#inFlight;
  }

  /** Animation frames drawn so far. */
  get frames(): number {
    return this.#frames;
  }

  /** Fixed steps shown since the page loaded, over every creature. */
  get stepsShown(): number {
    return this.#stepsShown;
  }

  /** Builds a new creature in the worker; the previous one's frames still on their way are dropped. */
  load(msg: LoadRequest): void {
    this.#target = null;
    this.#scene.setTarget(null);
    this.#scene.clearTrail();
    this.#loading = true;
    this.#inFlight = false;
    this.#blewUp = false;
    this.#steps = 0;
    this.playback.reset();
    this.#worker.postMessage(msg);
  }

  /** Asks for the state as it is (a frame of no steps), so an overlay turned on while paused shows at once. */
  refresh(): void {
    if (!this.#inFlight && !this.#loading && !this.#driving) this.#request(0);
  }

  /** Drives `frames` animation frames of `seconds` each through playback at its speed, as if playing; resolves to the steps taken. */
  async drive(frames: number, seconds: number): Promise<number> {
    if (this.#driving) throw new Error('already driving');
    this.#driving = true;
    try {
      // Let a request of the animation loop land first.
      while (this.#inFlight) await new Promise<void>((done) => (this.#posesWaiter = done));
      const start = this.#steps;
      await drive(this.playback, frames, seconds, (n) => {
        const landed = new Promise<void>((done) => (this.#posesWaiter = done));
        this.#request(n);
        return landed;
      });
      return this.#steps - start;
    } finally {
      this.#driving = false;
    }
  }

  #request(steps: number): void {
    this.#inFlight = true;
    const msg: ToWorker = { type: 'frame', steps, ...(this.#wantsOverlay() ? { overlay: true } : {}) };
    this.#worker.postMessage(msg);
  }

  #onMessage(msg: FromWorker): void {
    switch (msg.type) {
      case 'loaded':
        this.#loading = false;
        this.#prev = msg.poses;
        this.#curr = msg.poses;
        this.#com = msg.com;
        this.#scene.setCreature(msg.shapes, msg.centralBody, msg.poses, msg.com);
        this.#target = msg.target ? [...msg.target] : null;
        this.#scene.setTarget(msg.target);
        for (const l of this.#listeners) l.loaded(msg);
        return;
      case 'poses': {
        if (this.#loading) return; // the previous creature's, answered before the load
        this.#inFlight = false;
        this.#prev = this.#curr;
        this.#curr = msg.poses;
        this.#com = msg.com;
        const stepped = Math.max(0, msg.steps - this.#steps);
        this.#steps = msg.steps;
        this.#stepsShown += stepped;
        if (msg.target) {
          this.#target = [...msg.target];
          this.#scene.setTarget(msg.target);
        }
        if (msg.trail) this.#scene.addTrail(msg.trail);
        if (msg.blewUp) {
          this.#blewUp = true;
          this.#prev = this.#curr;
        }
        for (const l of this.#listeners) l.poses(msg, stepped);
        const w = this.#posesWaiter;
        this.#posesWaiter = null;
        w?.();
        return;
      }
      case 'error':
        this.#inFlight = false;
        this.#emitFailed(msg.message, this.#loading);
        return;
      default:
        assertNever(msg);
    }
  }

  #emitFailed(message: string, duringLoad: boolean): void {
    for (const l of this.#listeners) l.failed(message, duringLoad);
  }

  #animate(now: number): void {
    const seconds = (now - this.#last) / 1000;
    this.#last = now;
    const live = !this.#loading && !this.#blewUp;
    this.playback.tick(seconds, live && !this.#driving);
    if (live && !this.#driving && !this.#inFlight) {
      const steps = this.playback.take();
      if (steps > 0) this.#request(steps);
    }
    this.#scene.showPoses(this.#prev, this.#curr, this.#blewUp ? 1 : this.playback.alpha());
    this.#scene.follow(this.#com, seconds);
    this.#scene.render();
    this.#frames++;
    requestAnimationFrame((t) => this.#animate(t));
  }
}
