// What the scene shows, as one state owned by one controller. The panels read
// `showing` (and hear of each change) and ask the controller to change it; only
// the controller tells the simulation (sim-view.ts) what to load. The states:
//
//   starting   nothing chosen yet (the first creature is on its way)
//   swimming   a creature swimming straight: a gallery one, a file, a link, the
//              reference, or a random one (`origin`)
//   following  a creature on the editor's path, brain on
//   champion   a stage-1 champion chosen after a run (the generation slider)
//   run        a run under way shows its champions as they come (stage 1
//              swimming straight, stage 2 on the path)
//
// A choice made during a run (a gallery click, Swim the path) takes the scene:
// the run goes on, its champions stop replacing what was chosen, and its panel
// offers to show the run again.
import type { DragForm } from '../shared/protocol';
import type { ErrorSink } from './error-bar';
import type { PathEditor } from './path-editor';
import type { SwimScene } from './scene';
import { DT, type LoadRequest, type SimView } from './sim-view';

/** Where a straight swimmer came from: a shipped file (a failed load falls back to a random creature), a checked file or link, or a seed. */
export type Origin = { kind: 'shipped'; file: string } | { kind: 'checked' } | { kind: 'random'; seed: number };

/** Stage 1 (evolve) or stage 2 (train). */
export type RunStage = 'evolve' | 'train';

export type Showing =
  | { kind: 'starting' }
  | { kind: 'swimming'; genome: string | null; note: string; origin: Origin }
  | { kind: 'following'; genome: string; note: string }
  | { kind: 'champion'; genome: string; note: string; generation: number }
  | { kind: 'run'; stage: RunStage; genome: string | null; note: string };

/** The page's fallback creature, when nothing shipped can be shown. */
const RANDOM_SEED = 1;
/** An edited path reloads the follower this long after the last change. */
const PATH_RELOAD_MS = 300;

export interface ShowHost {
  errors: ErrorSink;
  /** The note in the header: what is shown. */
  note(text: string): void;
  /** The water of the creature shown (the settings panel's): drag form, physics (`PhysicsSettings` JSON text), heading window. */
  water(): { drag: DragForm; physics: string; heading: number };
}

export class ShowController {
  readonly #sim: SimView;
  readonly #scene: SwimScene;
  readonly #editor: PathEditor;
  readonly #host: ShowHost;
  #showing: Showing = { kind: 'starting' };
  /** What is shown is the page's first creature (swimFirst), which a saved run may replace. */
  #first = false;
  /** The genome the simulation last built (what Restart and the hooks see). */
  #loaded: string | null = null;
  readonly #listeners: ((s: Showing) => void)[] = [];
  #pathTimer: ReturnType<typeof setTimeout> | null = null;

  constructor(sim: SimView, scene: SwimScene, editor: PathEditor, host: ShowHost) {
    this.#sim = sim;
    this.#scene = scene;
    this.#editor = editor;
    this.#host = host;
    sim.listen({
      loaded: (msg) => {
        this.#loaded = msg.genome;
        const s = this.#showing;
        if (s.kind === 'swimming' && s.genome === null) this.#showing = { ...s, genome: msg.genome };
      },
      poses: () => {},
      failed: (message, duringLoad) => this.#failed(message, duringLoad),
    });
  }

  get showing(): Showing {
    return this.#showing;
  }

  /** The genome JSON the simulation last built, or null. */
  get loaded(): string | null {
    return this.#loaded;
  }

  /** 'follow' while a creature swims the path (following, or a training under way), else 'swim'. */
  get mode(): 'swim' | 'follow' {
    const s = this.#showing;
    return s.kind === 'following' || (s.kind === 'run' && s.stage === 'train') ? 'follow' : 'swim';
  }

  /** Hears of every change of what is shown. */
  onChange(listener: (s: Showing) => void): void {
    this.#listeners.push(listener);
  }

  /** Whether the scene shows the run of `stage` (its champions replace each other). */
  showsRun(stage: RunStage): boolean {
    const s = this.#showing;
    return s.kind === 'run' && s.stage === stage;
  }

  /** A creature swimming straight, chosen now. */
  swim(genome: string, note: string, origin: Origin): void {
    this.#set({ kind: 'swimming', genome, note, origin });
    this.#load({ type: 'load', genome, dt: DT });
  }

  /** The page's first creature: skipped once something else is shown or chosen. */
  swimFirst(genome: string, note: string, origin: Origin): void {
    if (this.#showing.kind !== 'starting') return;
    this.swim(genome, note, origin);
    this.#first = true;
  }

  /**
   * A saved run's champion, found on load: it replaces the page's first creature
   * (whichever of the two the page reads first), but nothing chosen since.
   */
  swimSaved(genome: string, note: string, origin: Origin): void {
    if (this.#showing.kind !== 'starting' && !this.#first) return;
    this.swim(genome, note, origin);
  }

  /** The fallback: a random creature, with why. */
  random(reason: string): void {
    this.#set({ kind: 'swimming', genome: null, note: `${reason}: showing a random creature (seed ${RANDOM_SEED}).`, origin: { kind: 'random', seed: RANDOM_SEED } });
    this.#load({ type: 'load-random', seed: RANDOM_SEED, dt: DT });
  }

  /** `genome` on the editor's path; false (with the reason in the error line) when the path cannot be followed. */
  follow(genome: string, note: string): boolean {
    if (!this.#startFollow(genome)) return false;
    this.#set({ kind: 'following', genome, note });
    return true;
  }

  /**
   * A run of `stage` starts (or resumes) and takes the scene: `genome` swims
   * until its first champion comes (null: the creature shown swims on meanwhile).
   */
  runStarted(stage: RunStage, genome: string | null, note: string): void {
    if (genome !== null && stage === 'train' && !this.#startFollow(genome)) return;
    this.#set({ kind: 'run', stage, genome: genome ?? this.#loaded, note });
    if (genome !== null && stage === 'evolve') this.#load({ type: 'load', genome, dt: DT });
  }

  /** A run of `stage` could not start: the creature shown stays, as a plain swimmer or follower. */
  runCancelled(stage: RunStage): void {
    const s = this.#showing;
    if (s.kind !== 'run' || s.stage !== stage || s.genome === null) return;
    this.#set(stage === 'train' ? { kind: 'following', genome: s.genome, note: s.note } : { kind: 'swimming', genome: s.genome, note: s.note, origin: { kind: 'checked' } });
  }

  /** The run of `stage` has a new champion: shown if the scene shows that run; false (not shown) otherwise. */
  runChampion(stage: RunStage, genome: string, note: string): boolean {
    if (!this.showsRun(stage)) return false;
    if (stage === 'train') {
      if (!this.#startFollow(genome)) return false;
    } else {
      this.#load({ type: 'load', genome, dt: DT });
    }
    this.#set({ kind: 'run', stage, genome, note });
    return true;
  }

  /** Only the note changes (the same champion swims on into another generation). */
  runNote(stage: RunStage, note: string): void {
    const s = this.#showing;
    if (s.kind !== 'run' || s.stage !== stage) return;
    this.#set({ ...s, note });
  }

  /** The run of `stage` ended: if the scene shows it, what it shows becomes a plain champion or follower. */
  runEnded(stage: RunStage, generation: number): void {
    const s = this.#showing;
    if (s.kind !== 'run' || s.stage !== stage || s.genome === null) return;
    this.#set(stage === 'evolve' ? { kind: 'champion', genome: s.genome, note: s.note, generation } : { kind: 'following', genome: s.genome, note: s.note });
  }

  /** A stage-1 champion of generation `generation` (the slider, or a saved run's), swimming straight. */
  champion(genome: string, note: string, generation: number): void {
    this.#set({ kind: 'champion', genome, note, generation });
    this.#load({ type: 'load', genome, dt: DT });
  }

  /** Restart: the creature shown starts again from its first step. */
  restart(): void {
    this.#reload();
  }

  /** The water changed: the creature shown swims again in it. */
  waterChanged(): void {
    if (this.#loaded === null || this.#sim.loading) return;
    this.#reload();
  }

  /** A new path replaced the editor's last (a preset, a saved training's, a link's): framed if it is on show. */
  pathReplaced(): void {
    if (this.#scene.pathShown || this.mode === 'follow') this.#scene.fitPath(this.#editor.model.points);
  }

  /** The editor's points changed (`final`: not mid-drag): a follower swims the new path, once the edits settle. */
  pathChanged(final: boolean): void {
    if (!final || this.mode !== 'follow') return;
    if (this.#pathTimer !== null) clearTimeout(this.#pathTimer);
    this.#pathTimer = setTimeout(() => {
      this.#pathTimer = null;
      if (this.mode === 'follow' && this.#editor.model.problem() === null) this.#reload();
    }, PATH_RELOAD_MS);
  }

  /** The genome the scene's follower is on the path with, when following. */
  get followGenome(): string | null {
    const s = this.#showing;
    if (s.kind === 'following') return s.genome;
    if (s.kind === 'run' && s.stage === 'train') return s.genome;
    return null;
  }

  #reload(): void {
    const s = this.#showing;
    this.#host.errors.clear('creature');
    switch (s.kind) {
      case 'starting':
        return;
      case 'following':
        this.#startFollow(s.genome);
        return;
      case 'run':
        if (s.genome === null) return;
        if (s.stage === 'train') this.#startFollow(s.genome);
        else this.#load({ type: 'load', genome: s.genome, dt: DT });
        return;
      case 'swimming':
        if (s.origin.kind === 'random') this.#load({ type: 'load-random', seed: s.origin.seed, dt: DT });
        else if (s.genome !== null) this.#load({ type: 'load', genome: s.genome, dt: DT });
        return;
      case 'champion':
        this.#load({ type: 'load', genome: s.genome, dt: DT });
        return;
      default:
        s satisfies never;
    }
  }

  /** Sets `genome` on the editor's path in the simulation; false (with the reason shown) when the path cannot be followed. */
  #startFollow(genome: string): boolean {
    const path = this.#editor.pathJson();
    if (path === null) {
      this.#host.errors.show('follow', this.#editor.model.problem() ?? 'The path cannot be followed');
      return false;
    }
    this.#host.errors.clear('follow');
    // Entering the path from elsewhere frames it; an edit or a new brain on the same path keeps the view.
    if (this.mode !== 'follow' || !this.#scene.framed) this.#scene.fitPath(this.#editor.model.points);
    this.#load({ type: 'follow', genome, path });
    return true;
  }

  #load(msg: LoadRequest): void {
    // The path is drawn while following it or editing it, not over a straight swimmer.
    const follow = msg.type === 'follow';
    this.#scene.setPathShown(follow);
    if (!follow) this.#scene.unframe();
    const w = this.#host.water();
    this.#sim.load(msg.type === 'follow' ? { ...msg, drag: w.drag, physics: w.physics } : { ...msg, ...w });
  }

  #set(next: Showing): void {
    this.#showing = next;
    this.#first = false;
    if (next.kind !== 'starting') this.#host.note(next.note);
    for (const l of this.#listeners) l(next);
  }

  #failed(message: string, duringLoad: boolean): void {
    const s = this.#showing;
    if (duringLoad && s.kind === 'swimming' && s.origin.kind === 'shipped') {
      this.#host.errors.show('creature', `${s.origin.file}: ${message}`);
      this.random(`Could not load ${s.origin.file}`);
      return;
    }
    this.#host.errors.show('creature', message);
    // A failed step: hold still rather than fail again every frame (Play retries).
    if (!duringLoad) this.#sim.playback.setPaused(true);
  }
}
