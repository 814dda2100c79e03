// The "Look inside" panel for a classroom: labelled toggles for what the scene
// shows (drag arrows, joint axes, Figure 7's target and look-ahead, Figure 13's
// dots, Figure 12's strobe), Figure 9's signal plot of one joint DOF, and the
// PNG exports of Figures 12 and 13. It builds its own markup inside the page's
// `#classroom` section and glues overlays.ts, signal-plot.ts and figures.ts to
// the messages main.ts receives; it asks for the simulation's overlay buffer
// only while something shown needs it (`wantsOverlay`).
import { readOverlays } from '../shared/overlay';
import type { LoadedMessage, PosesMessage, Vec3 } from '../shared/protocol';
import { Figures, type FiguresView } from './figures';
import { SceneOverlays, type OverlayCounts } from './overlays';
import type { SwimScene } from './scene';
import { SignalPlot, type SignalView } from './signal-plot';

/** The toggles, their labels and defaults. */
const TOGGLES = [
  { id: 'show-drag', label: 'drag force and torque arrows', hint: 'equations 2 to 9 as applied in the last step: force green, torque violet, length growing with the logarithm of their size', on: false },
  { id: 'show-axes', label: 'joint axes', hint: 'each DOF’s hinge through the joint: x red, y green, z (twist) blue', on: false },
  { id: 'show-target', label: 'target point and look-ahead', hint: 'Figure 7: the point the creature steers for while following a path, and the line to it from the centre of mass', on: true },
  { id: 'show-trail', label: 'trajectory dots every 10 steps', hint: 'Figure 13: the centre of mass, swimming straight or following', on: true },
  { id: 'show-strobe', label: 'strobe: the body every 30 steps', hint: 'Figure 12: ghosts of the body over the run', on: false },
] as const;
type ToggleId = (typeof TOGGLES)[number]['id'];

/** A preview of Figure 13 is redrawn at most this often (ms). */
const PREVIEW_MS = 500;

function make<K extends keyof HTMLElementTagNameMap>(tag: K, props: Partial<Record<string, string>> = {}, text?: string): HTMLElementTagNameMap[K] {
  const el = document.createElement(tag);
  for (const [k, v] of Object.entries(props)) if (v !== undefined) el.setAttribute(k, v);
  if (text !== undefined) el.textContent = text;
  return el;
}

/** What the tests read (`window.__evoswim.classroom()`). */
export interface ClassroomView {
  overlays: OverlayCounts;
  signal: SignalView;
  figures: FiguresView;
  /** Overlay buffers received since the page loaded. */
  overlaysReceived: number;
  /** Whether the centre-of-mass dots and the target marker are drawn. */
  trailShown: boolean;
  targetShown: boolean;
}

export class Classroom {
  readonly #scene: SwimScene;
  readonly #overlays: SceneOverlays;
  readonly #signal: SignalPlot;
  readonly #figures: Figures;
  readonly #toggles = new Map<ToggleId, HTMLInputElement>();
  readonly #preview: HTMLCanvasElement;
  #target: number[] | null = null;
  #com: Vec3 = [0, 0, 0];
  #received = 0;
  #previewAt = -Infinity;
  readonly #refresh: () => void;

  /** `refresh` asks the worker for the state as it is (a frame of no steps), so an overlay turned on while paused shows at once. */
  constructor(root: HTMLElement, scene: SwimScene, refresh: () => void = () => {}) {
    this.#scene = scene;
    this.#refresh = refresh;
    this.#overlays = new SceneOverlays((o) => scene.add(o));
    this.#figures = new Figures(scene);

    const title = make('h2', { id: 'classroom-title' }, 'Look inside');
    const fields = make('fieldset', { class: 'toggles' });
    fields.append(make('legend', {}, 'Show in the scene'));
    for (const t of TOGGLES) {
      const input = make('input', { type: 'checkbox', id: t.id, 'data-testid': t.id, 'aria-describedby': `${t.id}-hint` });
      input.checked = t.on;
      const label = make('label', { class: 'check', for: t.id });
      label.append(input, ` ${t.label} `, make('span', { class: 'hint', id: `${t.id}-hint` }, `(${t.hint})`));
      fields.append(label);
      this.#toggles.set(t.id, input);
      input.addEventListener('change', () => this.#apply());
    }

    const signalTitle = make('h3', { id: 'signal-title' }, 'Controller signal (Figure 9)');
    const showSignal = make('input', { type: 'checkbox', id: 'show-signal', 'data-testid': 'show-signal' });
    const signalLabel = make('label', { class: 'check', for: 'show-signal' });
    signalLabel.append(showSignal, ' plot one joint’s controller signal');
    const dofLabel = make('label', { for: 'signal-dof' }, 'joint DOF');
    const dof = make('select', { id: 'signal-dof', 'data-testid': 'signal-dof' });
    const note = make('p', { class: 'hint', id: 'signal-note', role: 'status' });
    const plots = make('div', { class: 'signal-plots', id: 'signal-plots', 'aria-describedby': 'signal-note' });
    this.#signal = new SignalPlot(plots, dof, note);
    showSignal.addEventListener('change', () => {
      this.#signal.show(showSignal.checked);
      note.hidden = !showSignal.checked;
      if (showSignal.checked) this.#refresh();
    });
    note.hidden = true;

    const figuresTitle = make('h3', {}, 'Figures');
    const strobe = make('button', { type: 'button', id: 'export-strobe', 'data-testid': 'export-strobe' }, 'Export strobe picture (PNG)');
    strobe.setAttribute('aria-describedby', 'export-strobe-hint');
    const strobeHint = make('p', { class: 'hint', id: 'export-strobe-hint' }, 'Figure 12: the body every 30 steps over the run so far, seen from the side.');
    strobe.addEventListener('click', () => this.#figures.exportStrobePng());
    this.#preview = make('canvas', { id: 'trajectory-preview', 'data-testid': 'trajectory-preview', width: '400', height: '300', role: 'img', 'aria-label': 'Figure 13: the centre of mass every 10 steps over the path' });
    const figure = make('figure', { class: 'chart' });
    figure.append(this.#preview, make('figcaption', {}, 'Figure 13: the centre of mass every 10 steps (red) over the path (white)'));
    const trajectory = make('button', { type: 'button', id: 'export-trajectory', 'data-testid': 'export-trajectory' }, 'Export trajectory (PNG)');
    trajectory.addEventListener('click', () => this.#figures.exportTrajectoryPng());
    const controls = (...els: HTMLElement[]) => {
      const div = make('div', { class: 'controls' });
      div.append(...els);
      return div;
    };

    root.setAttribute('aria-labelledby', 'classroom-title');
    root.append(title, fields, signalTitle, signalLabel, dofLabel, dof, note, plots, figuresTitle, controls(strobe), strobeHint, figure, controls(trajectory));
    this.#apply();
    this.#drawPreview(true);
  }

  /** Whether the next `frame` should ask for the overlay buffer. */
  get wantsOverlay(): boolean {
    return this.#overlays.wantsOverlay || this.#signal.shown;
  }

  /** A new creature is shown (`path`: the path it follows, or null). */
  loaded(msg: LoadedMessage, path: readonly Vec3[] | null): void {
    this.#overlays.clear();
    this.#signal.clear();
    this.#figures.setCreature(msg.shapes, msg.centralBody, msg.poses);
    this.#figures.setPath(path);
    this.#com = msg.com;
    this.#target = msg.target ? [...msg.target] : null;
    this.#overlays.setLookAhead(this.#com, this.#target);
    this.#drawPreview(true);
  }

  /** The state after a frame (main.ts has drawn the rest). */
  poses(msg: PosesMessage): void {
    this.#com = msg.com;
    if (msg.target) this.#target = [...msg.target];
    this.#overlays.setLookAhead(this.#com, this.#target);
    if (msg.trail) this.#figures.addTrail(msg.trail);
    if (msg.strobe) this.#figures.addStrobe(msg.strobe);
    if (msg.overlay) {
      const views = readOverlays(msg.overlay);
      for (const view of views) this.#signal.add(view);
      const last = views[views.length - 1];
      if (last) {
        this.#received++;
        this.#overlays.update(last);
      }
    }
    this.#drawPreview(false);
  }

  view(): ClassroomView {
    return {
      overlays: this.#overlays.counts(),
      signal: this.#signal.view(),
      figures: this.#figures.view(),
      overlaysReceived: this.#received,
      trailShown: this.#scene.trailShown,
      targetShown: this.#scene.showTarget,
    };
  }

  #on(id: ToggleId): boolean {
    return this.#toggles.get(id)?.checked ?? false;
  }

  #apply(): void {
    this.#overlays.showDrag(this.#on('show-drag'));
    this.#overlays.showAxes(this.#on('show-axes'));
    const target = this.#on('show-target');
    this.#overlays.showLookAhead(target);
    this.#scene.showTarget = target;
    this.#scene.setTarget(this.#target);
    this.#overlays.setLookAhead(this.#com, this.#target);
    this.#scene.trailShown = this.#on('show-trail');
    this.#figures.showStrobe(this.#on('show-strobe'));
    if (this.#overlays.wantsOverlay) this.#refresh();
  }

  #drawPreview(now: boolean): void {
    const t = performance.now();
    if (!now && t - this.#previewAt < PREVIEW_MS) return;
    this.#previewAt = t;
    this.#figures.drawTrajectoryInto(this.#preview, ''); // the figure's caption says what it is
  }
}
