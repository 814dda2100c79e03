// The path editor: a preset select, a list of points with x, y, z inputs, Add
// and Delete, and the path drawn in the scene with handles that drag on a
// horizontal plane through the point (Shift: an upright plane facing the
// camera). The model (points, selection, validity) is path-model.ts.
import { errorText, type Vec3 } from '../shared/protocol';
import { PRESETS, PathModel, type Preset } from './path-model';
import type { SwimScene } from './scene';
import { element } from './dom';

export interface EditorHost {
  showError(message: string): void;
  /** The path changed (`final`: not in the middle of a drag). */
  changed(final: boolean): void;
}

const AXES = ['x', 'y', 'z'] as const;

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
    problem: element<HTMLParagraphElement>('path-problem'),
  };
  #drag: { index: number; pointer: number } | null = null;
  /** Counts preset loads: a late fetch of an earlier choice is dropped. */
  #loads = 0;

  constructor(scene: SwimScene, host: EditorHost) {
    this.#scene = scene;
    this.#host = host;
    const ui = this.#ui;
    ui.preset.addEventListener('change', () => {
      const name = ui.preset.value;
      if ((PRESETS as readonly string[]).includes(name)) void this.loadPreset(name as Preset);
    });
    ui.add.addEventListener('click', () => {
      this.model.add();
      this.#edited();
    });
    ui.remove.addEventListener('click', () => this.#delete());
    ui.root.addEventListener('keydown', (event) => {
      if (event.key !== 'Delete') return;
      // In a number field Delete edits the text.
      if (event.target instanceof HTMLInputElement || event.target instanceof HTMLSelectElement) return;
      event.preventDefault();
      this.#delete();
    });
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
    const url = new URL(`paths/${name}.json`, new URL(import.meta.env.BASE_URL, document.baseURI));
    try {
      const res = await fetch(url);
      if (!res.ok) throw new Error(`HTTP ${res.status}`);
      const text = await res.text();
      if (mine !== this.#loads) return false;
      this.model.load(text);
    } catch (e) {
      if (mine === this.#loads) this.#host.showError(`paths/${name}.json: ${errorText(e)}`);
      return false;
    }
    this.#ui.preset.value = name;
    this.#render();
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
    this.#host.changed(true);
  }

  /**
   * Puts path JSON text (already read from a shipped file or a share link) into
   * the editor; throws one line if it is not a path. Does not tell the host
   * (the caller starts whatever follows it), and drops a preset fetch in flight.
   */
  loadText(text: string): void {
    this.model.load(text);
    ++this.#loads;
    const name = this.model.name;
    this.#ui.preset.value = name !== null && (PRESETS as readonly string[]).includes(name) ? name : '';
    this.#render();
  }

  /** The path JSON, or null with the reason shown (and returned through `problem`). */
  pathJson(): string | null {
    return this.model.problem() === null ? this.model.toJson() : null;
  }

  #delete(): void {
    if (this.model.remove()) this.#edited();
  }

  #edited(final = true): void {
    this.#ui.preset.value = '';
    this.#render();
    this.#host.changed(final);
  }

  #render(): void {
    const m = this.model;
    const list = this.#ui.list;
    const points = m.points;
    list.replaceChildren(
      ...points.map((p, i) => {
        const li = document.createElement('li');
        if (i === m.selected) li.className = 'selected';
        const pick = document.createElement('button');
        pick.type = 'button';
        pick.textContent = String(i + 1);
        pick.setAttribute('aria-label', `select point ${i + 1}`);
        pick.setAttribute('aria-pressed', String(i === m.selected));
        pick.addEventListener('click', () => this.#select(i));
        li.append(pick);
        AXES.forEach((axis, k) => {
          const input = document.createElement('input');
          input.type = 'number';
          input.step = '0.1';
          input.value = String(p[k]);
          input.dataset['axis'] = axis;
          input.setAttribute('aria-label', `point ${i + 1} ${axis} (m)`);
          input.addEventListener('focus', () => this.#select(i, false));
          input.addEventListener('change', () => {
            const v = Number(input.value);
            if (input.value.trim() === '' || !Number.isFinite(v)) {
              input.value = String(m.points[i]?.[k] ?? 0);
              return;
            }
            const q = m.points[i];
            if (!q) return;
            q[k] = v;
            m.move(i, q);
            this.#ui.preset.value = '';
            this.#drawPath();
            this.#host.changed(true);
          });
          li.append(input);
        });
        return li;
      }),
    );
    this.#ui.remove.disabled = m.selected < 0;
    this.#drawPath();
  }

  #select(i: number, rerender = true): void {
    if (this.model.selected === i) return;
    this.model.select(i);
    if (rerender) {
      this.#render();
      (this.#ui.list.children[i]?.querySelector('button') as HTMLButtonElement | null)?.focus();
    } else {
      [...this.#ui.list.children].forEach((li, k) => li.classList.toggle('selected', k === i));
      this.#drawPath();
    }
  }

  #drawPath(): void {
    this.#scene.setPath(this.model.points, this.model.selected);
    this.#ui.problem.textContent = this.model.problem() ?? '';
  }

  #down(e: PointerEvent): void {
    if (e.button !== 0 || !this.#scene.pathShown) return; // hidden handles are not there to grab
    const i = this.#scene.pickHandle(e.clientX, e.clientY);
    if (i < 0) return;
    e.preventDefault();
    e.stopImmediatePropagation();
    this.#scene.controls.enabled = false;
    this.#drag = { index: i, pointer: e.pointerId };
    this.#scene.renderer.domElement.setPointerCapture(e.pointerId);
    this.#select(i, false);
  }

  #moveTo(e: PointerEvent): void {
    const d = this.#drag;
    if (!d || e.pointerId !== d.pointer) return;
    const p = this.model.points[d.index];
    if (!p) return;
    const q: Vec3 | null = this.#scene.planePoint(e.clientX, e.clientY, p, e.shiftKey);
    if (!q) return;
    // Horizontal: y stays; upright: only y moves.
    const next: Vec3 = e.shiftKey ? [p[0], q[1], p[2]] : [q[0], p[1], q[2]];
    this.model.move(d.index, next);
    const row = this.#ui.list.children[d.index];
    const moved = this.model.points[d.index];
    AXES.forEach((axis, k) => {
      const input = row?.querySelector<HTMLInputElement>(`input[data-axis="${axis}"]`);
      if (input && moved) input.value = String(Math.round((moved[k] ?? 0) * 1000) / 1000);
    });
    this.#ui.preset.value = '';
    this.#drawPath();
    this.#host.changed(false);
  }

  #up(e: PointerEvent): void {
    const d = this.#drag;
    if (!d || e.pointerId !== d.pointer) return;
    this.#drag = null;
    this.#scene.controls.enabled = true;
    this.#host.changed(true);
  }
}
