// The path editor: the preset select, the list of points (one Tab stop: the
// arrow keys move through the points and select them), the selected point's
// x, y, z with Raise and Lower (its height without a keyboard), Add, Delete and
// Fit view; and the path in the scene, with handles that a mouse, pen or finger
// drags on the plane through the point that faces the camera, so a point moves
// by what the pointer moved on screen. The model (points, selection, validity)
// is path-model.ts.
import { errorText, type Vec3 } from '../shared/protocol';
import { PRESETS, PathModel, readCoordinate, type Preset } from './path-model';
import { Roving } from './roving';
import type { SwimScene } from './scene';
import { element } from './dom';
import { fetchShipped } from './gallery';

export interface EditorHost {
  /** A path file could not be read; '' withdraws the last such message. */
  problem(message: string): void;
  /** The points changed (`final`: not in the middle of a drag). */
  changed(final: boolean): void;
  /** A new path replaced the last (a preset, a saved training's, a link's): the view may frame it. */
  replaced(): void;
  /** Someone works in the editor: the path is shown. */
  editing(): void;
}

const AXES = ['x', 'y', 'z'] as const;
/** Raise and Lower move the selected point this far (m). */
export const HEIGHT_STEP = 0.5;

/** A number as the point list shows it: at most 2 decimals, no "-0". */
function short(x: number): string {
  const r = Math.round(x * 100) / 100;
  return String(Object.is(r, -0) ? 0 : r);
}

export class PathEditor {
  readonly model = new PathModel();
  readonly #host: EditorHost;
  readonly #scene: SwimScene;
  readonly #ui = {
    root: element<HTMLDivElement>('path-editor'),
    preset: element<HTMLSelectElement>('path-preset'),
    list: element<HTMLOListElement>('path-points'),
    add: element<HTMLButtonElement>('path-add'),
    remove: element<HTMLButtonElement>('path-delete'),
    close: element<HTMLButtonElement>('path-close'),
    note: element<HTMLParagraphElement>('point-note'),
    fit: element<HTMLButtonElement>('path-fit'),
    problem: element<HTMLParagraphElement>('path-problem'),
    edit: element<HTMLFieldSetElement>('point-edit'),
    editTitle: element('point-edit-title'),
    up: element<HTMLButtonElement>('point-up'),
    down: element<HTMLButtonElement>('point-down'),
    inputs: AXES.map((a) => element<HTMLInputElement>(`point-${a}`)),
  };
  readonly #roving: Roving;
  #drag: { index: number; pointer: number; plane: { to(x: number, y: number): Vec3 | null } } | null = null;
  /** Counts preset loads: a late fetch of an earlier choice is dropped. */
  #loads = 0;

  constructor(scene: SwimScene, host: EditorHost) {
    this.#scene = scene;
    this.#host = host;
    const ui = this.#ui;
    this.#roving = new Roving(ui.list, () => [...ui.list.querySelectorAll<HTMLButtonElement>('button.point')], {
      orientation: 'vertical',
      moved: (i) => this.#select(i, false),
    });
    ui.preset.addEventListener('change', () => {
      const name = ui.preset.value;
      this.#host.editing();
      if ((PRESETS as readonly string[]).includes(name)) void this.loadPreset(name as Preset);
    });
    ui.add.addEventListener('click', () => {
      this.model.add();
      this.#edited();
      this.#focusSelected();
    });
    ui.remove.addEventListener('click', () => this.#delete());
    ui.close.addEventListener('click', () => {
      if (!this.model.close()) return;
      this.#ui.note.textContent = 'The loop is closed: the last point is on the first.';
      this.#edited();
      this.#focusSelected();
    });
    ui.fit.addEventListener('click', () => {
      this.#host.editing();
      scene.fitPath(this.model.points);
    });
    ui.up.addEventListener('click', () => this.#raise(HEIGHT_STEP));
    ui.down.addEventListener('click', () => this.#raise(-HEIGHT_STEP));
    ui.inputs.forEach((input, k) => {
      input.addEventListener('change', () => {
        const i = this.model.selected;
        const q = this.model.points[i];
        if (!q) {
          this.#fillInputs();
          return;
        }
        // The field shows the value in use, and says why when it is not what was typed.
        const { value, note } = readCoordinate(input.value, q[k] ?? 0, AXES[k] ?? 'x');
        q[k] = value;
        this.model.move(i, q);
        this.#pointMoved(i, true);
        input.value = String(Math.round((this.model.points[i]?.[k] ?? value) * 1000) / 1000);
        if (note) this.#ui.note.textContent = note;
      });
    });
    ui.list.addEventListener('keydown', (event) => {
      if (event.key !== 'Delete' && event.key !== 'Backspace') return;
      if (!(event.target instanceof HTMLButtonElement)) return;
      event.preventDefault();
      this.#delete();
      this.#focusSelected();
    });
    for (const type of ['focusin', 'pointerdown', 'input', 'change']) ui.root.addEventListener(type, () => this.#host.editing());
    const canvas = scene.renderer.domElement;
    // Capture: before OrbitControls sees the press, so a handle drags instead of orbiting.
    canvas.addEventListener('pointerdown', (e) => this.#down(e), { capture: true });
    canvas.addEventListener('pointermove', (e) => this.#moveTo(e));
    canvas.addEventListener('pointerup', (e) => this.#up(e));
    canvas.addEventListener('pointercancel', (e) => this.#up(e));
  }

  /** Fetches public/paths/<name>.json into the editor. */
  async loadPreset(name: Preset): Promise<boolean> {
    const mine = ++this.#loads;
    let text: string;
    try {
      text = await fetchShipped(`paths/${name}.json`);
      if (mine !== this.#loads) return false;
      this.model.load(text);
    } catch (e) {
      if (mine === this.#loads) this.#host.problem(errorText(e));
      return false;
    }
    this.#host.problem('');
    this.#ui.preset.value = name;
    this.#render();
    this.#host.replaced();
    this.#host.changed(true);
    return true;
  }

  /**
   * Puts a path file's text (a resumed training's, or a shared link's) in the
   * editor; throws a one-line reason for a bad one and keeps the current path.
   */
  loadJson(text: string): void {
    ++this.#loads; // a preset still loading does not replace it
    this.model.load(text);
    this.#ui.preset.value = '';
    this.#render();
    this.#host.replaced();
    this.#host.changed(true);
  }

  /**
   * Puts path JSON text (already read from a shipped file or a share link) into
   * the editor; throws one line if it is not a path. Does not reload a follower
   * (the caller starts whatever follows it), and drops a preset fetch in flight.
   */
  loadText(text: string): void {
    this.model.load(text);
    ++this.#loads;
    const name = this.model.name;
    this.#ui.preset.value = name !== null && (PRESETS as readonly string[]).includes(name) ? name : '';
    this.#render();
    this.#host.replaced();
  }

  /** The path JSON, or null when it cannot be followed (`model.problem()` says why). */
  pathJson(): string | null {
    return this.model.problem() === null ? this.model.toJson() : null;
  }

  #delete(): void {
    if (this.model.remove()) this.#edited();
  }

  #raise(dy: number): void {
    const i = this.model.selected;
    const p = this.model.points[i];
    if (!p) return;
    this.model.move(i, [p[0], p[1] + dy, p[2]]);
    this.#pointMoved(i, true);
  }

  #edited(final = true): void {
    this.#ui.preset.value = '';
    this.#render();
    this.#host.changed(final);
  }

  /** Point `i` moved (typed, raised, dragged): its row, the fields and the scene follow. */
  #pointMoved(i: number, final: boolean): void {
    this.#ui.preset.value = '';
    this.#ui.note.textContent = '';
    if (final && i === this.model.length - 1 && this.model.snapEnd()) {
      this.#ui.note.textContent = 'The last point snapped onto the first: the loop is closed.';
    }
    const row = this.#ui.list.children[i];
    const p = this.model.points[i];
    const label = row?.querySelector('.point-at');
    if (label && p) label.textContent = this.#at(p);
    this.#fillInputs();
    this.#drawPath();
    this.#host.changed(final);
  }

  #at(p: Vec3): string {
    return `(${short(p[0])}, ${short(p[1])}, ${short(p[2])})`;
  }

  #render(): void {
    const m = this.model;
    const list = this.#ui.list;
    list.replaceChildren(
      ...m.points.map((p, i) => {
        const li = document.createElement('li');
        const b = document.createElement('button');
        b.type = 'button';
        b.className = 'point';
        b.dataset['index'] = String(i);
        const n = document.createElement('span');
        n.className = 'point-no';
        n.textContent = String(i + 1);
        const at = document.createElement('span');
        at.className = 'point-at';
        at.textContent = this.#at(p);
        b.append(n, at);
        b.setAttribute('aria-label', `select point ${i + 1}`);
        b.setAttribute('aria-describedby', 'path-help');
        b.addEventListener('click', () => this.#select(i, false));
        li.append(b);
        return li;
      }),
    );
    this.#mark();
    this.#drawPath();
  }

  /** The selection shown: the list's pressed point (the list's Tab stop), the fields, the handle. */
  #mark(): void {
    const m = this.model;
    [...this.#ui.list.children].forEach((li, k) => {
      const on = k === m.selected;
      li.classList.toggle('selected', on);
      li.querySelector('button')?.setAttribute('aria-pressed', String(on));
    });
    if (m.selected >= 0) this.#roving.setCurrent(m.selected);
    this.#roving.refresh();
    this.#ui.remove.disabled = m.selected < 0;
    this.#ui.close.disabled = m.length < 3 || m.closed;
    this.#fillInputs();
  }

  #fillInputs(): void {
    const m = this.model;
    const p = m.points[m.selected];
    const ui = this.#ui;
    ui.edit.disabled = !p;
    ui.editTitle.textContent = p ? `Point ${m.selected + 1}` : 'Point (none selected)';
    ui.inputs.forEach((input, k) => {
      input.setAttribute('aria-label', p ? `point ${m.selected + 1} ${AXES[k]} (m)` : `${AXES[k]} (m)`);
      const v = p ? String(Math.round((p[k] ?? 0) * 1000) / 1000) : '';
      if (input.value !== v && document.activeElement !== input) input.value = v;
      else if (document.activeElement === input && !p) input.value = '';
    });
  }

  #select(i: number, focus: boolean): void {
    if (this.model.selected !== i) {
      this.model.select(i);
      this.#mark();
      this.#drawPath();
    }
    if (focus) this.#focusSelected();
  }

  #focusSelected(): void {
    (this.#ui.list.children[this.model.selected]?.querySelector('button') as HTMLButtonElement | null)?.focus();
  }

  #drawPath(): void {
    this.#scene.setPath(this.model.points, this.model.selected);
    this.#ui.close.disabled = this.model.length < 3 || this.model.closed;
    this.#ui.problem.textContent = this.model.problem() ?? '';
  }

  #down(e: PointerEvent): void {
    if (e.button !== 0 || !this.#scene.pathShown) return; // hidden handles are not there to grab
    const kind = e.pointerType === 'touch' ? 'touch' : e.pointerType === 'pen' ? 'pen' : 'mouse';
    const i = this.#scene.pickHandle(e.clientX, e.clientY, kind);
    if (i < 0) return;
    const p = this.model.points[i];
    const plane = p ? this.#scene.dragPlane(p, e.clientX, e.clientY) : null;
    if (!plane) return;
    e.preventDefault();
    e.stopImmediatePropagation();
    this.#scene.controls.enabled = false;
    this.#drag = { index: i, pointer: e.pointerId, plane };
    this.#scene.renderer.domElement.setPointerCapture(e.pointerId);
    this.#select(i, false);
  }

  #moveTo(e: PointerEvent): void {
    const d = this.#drag;
    if (!d || e.pointerId !== d.pointer) return;
    const next = d.plane.to(e.clientX, e.clientY);
    if (!next) return;
    this.model.move(d.index, next);
    this.#pointMoved(d.index, false);
  }

  #up(e: PointerEvent): void {
    const d = this.#drag;
    if (!d || e.pointerId !== d.pointer) return;
    this.#drag = null;
    this.#scene.controls.enabled = true;
    this.#pointMoved(d.index, true);
  }
}
