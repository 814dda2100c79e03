// Figure 9 of the paper: "Neural network output (upper) and resultant controller
// signal of a joint (lower)". For the DOF chosen in the select, the lower plot
// shows the target angle the PD motor aimed for (equation 1, mapped onto the
// DOF's limits; with a brain, warped and scaled by it) and the joint's actual
// angle; with a brain (following a path) the upper plot shows the network's scale
// and phase outputs for that DOF, continuous and as held for the cycle (section
// 7.1: sampled at the start of each cycle). Every value comes from the
// simulation's overlay buffer (sim-core `inspect`), one sample per frame the
// worker answers, so at fast forward a sample may span several steps.
import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';
import { dofLabel, type OverlayView } from '../shared/overlay';
import { fmt } from './dom';

const TARGET = '#ffd34d';
const ANGLE = '#7cc8e4';
const SCALE = '#6dff8a';
const PHASE = '#ff5fa2';
const AXIS = '#9cc3d6';
const GRID = 'rgba(156, 195, 214, 0.15)';
const HEIGHT = 130;
/** Seconds of simulated time kept on the plot. */
export const WINDOW_S = 5;

/** One sample: the time and, per DOF, what the overlay said. */
interface Sample {
  time: number;
  target: Float32Array;
  angle: Float32Array;
  scaleOut: Float32Array;
  phaseOut: Float32Array;
  /** The held values as network outputs: scale `1 + o` and warp `0.5 o` turned back into o. */
  scaleHeld: Float32Array;
  phaseHeld: Float32Array;
}

/** What the tests read (`window.__evoswim.signal()`). */
export interface SignalView {
  shown: boolean;
  /** Samples on the plot. */
  points: number;
  /** The DOF plotted (0-based) and how many there are. */
  dof: number;
  dofs: number;
  brain: boolean;
  /** The newest target and actual angle of the plotted DOF (rad), or null. */
  last: { target: number; angle: number } | null;
}

function axis(label: string, scale: string): uPlot.Axis {
  return { label, scale, stroke: AXIS, grid: { stroke: GRID, width: 1 }, ticks: { stroke: GRID, width: 1 }, labelSize: 16, size: 42 };
}

export class SignalPlot {
  readonly #root: HTMLElement;
  readonly #select: HTMLSelectElement;
  readonly #note: HTMLElement;
  readonly #upperBox: HTMLElement;
  readonly #upper: uPlot;
  readonly #lower: uPlot;
  #samples: Sample[] = [];
  #labels: string[] = [];
  #brain = false;
  #shown = false;

  /** `root` holds the plots; it is hidden until `show(true)`. */
  constructor(root: HTMLElement, select: HTMLSelectElement, note: HTMLElement) {
    this.#root = root;
    this.#select = select;
    this.#note = note;
    this.#upperBox = document.createElement('div');
    this.#upperBox.className = 'signal-upper';
    this.#upperBox.setAttribute('role', 'img');
    this.#upperBox.setAttribute('aria-label', "The brain's scale and phase outputs for the chosen DOF over time");
    const lowerBox = document.createElement('div');
    lowerBox.className = 'signal-lower';
    lowerBox.setAttribute('data-testid', 'signal-plot');
    lowerBox.setAttribute('role', 'img');
    lowerBox.setAttribute('aria-label', 'Target and actual angle of the chosen joint DOF over time');
    root.append(this.#upperBox, lowerBox);
    const width = this.#width();
    const time = { label: 'time (s)', value: (_u: uPlot, v: number | null) => fmt(v) };
    this.#upper = new uPlot(
      {
        width,
        height: HEIGHT,
        scales: { x: { time: false }, o: { range: [-1, 1] } },
        legend: { show: true, live: false },
        cursor: { drag: { x: false, y: false } },
        axes: [axis('time (s)', 'x'), axis('network output', 'o')],
        series: [
          time,
          { label: 'scale output', scale: 'o', stroke: SCALE, width: 1.5, value: (_u, v) => fmt(v) },
          { label: 'phase output', scale: 'o', stroke: PHASE, width: 1.5, value: (_u, v) => fmt(v) },
          { label: 'scale held', scale: 'o', stroke: SCALE, width: 1, dash: [5, 3], value: (_u, v) => fmt(v) },
          { label: 'phase held', scale: 'o', stroke: PHASE, width: 1, dash: [5, 3], value: (_u, v) => fmt(v) },
        ],
      },
      [[], [], [], [], []],
      this.#upperBox,
    );
    this.#lower = new uPlot(
      {
        width,
        height: HEIGHT,
        scales: { x: { time: false }, rad: {} },
        legend: { show: true, live: false },
        cursor: { drag: { x: false, y: false } },
        axes: [axis('time (s)', 'x'), axis('angle (rad)', 'rad')],
        series: [
          time,
          { label: 'target', scale: 'rad', stroke: TARGET, width: 2, value: (_u, v) => fmt(v) },
          { label: 'actual', scale: 'rad', stroke: ANGLE, width: 1.5, dash: [6, 3], value: (_u, v) => fmt(v) },
        ],
      },
      [[], [], []],
      lowerBox,
    );
    select.addEventListener('change', () => this.#draw());
    if (typeof ResizeObserver === 'function') new ResizeObserver(() => this.#resize()).observe(root);
    this.show(false);
  }

  get shown(): boolean {
    return this.#shown;
  }

  show(shown: boolean): void {
    this.#shown = shown;
    this.#root.hidden = !shown;
    this.#select.disabled = !shown || this.#labels.length === 0;
    if (shown) {
      this.#resize();
      this.#draw();
    }
  }

  /** Adds one overlay's sample (a time going back means a new run: the plot starts again). */
  add(view: OverlayView): void {
    const last = this.#samples[this.#samples.length - 1];
    const n = view.dofs.length;
    if (last && (view.time < last.time || last.target.length !== n)) this.clear();
    if (last && view.time === last.time) return;
    this.#brain = view.brain;
    const labels = view.dofs.map((d, i) => dofLabel(d, i));
    if (labels.join('|') !== this.#labels.join('|')) this.#setLabels(labels);
    const pick = (f: (d: OverlayView['dofs'][number]) => number) => Float32Array.from(view.dofs, f);
    this.#samples.push({
      time: view.time,
      target: pick((d) => d.target),
      angle: pick((d) => d.angle),
      scaleOut: pick((d) => d.scaleOutput),
      phaseOut: pick((d) => d.phaseOutput),
      scaleHeld: pick((d) => d.heldScale - 1),
      phaseHeld: pick((d) => 2 * d.heldShift),
    });
    const from = view.time - WINDOW_S;
    let drop = 0;
    while (drop < this.#samples.length && (this.#samples[drop]?.time ?? 0) < from) drop++;
    if (drop) this.#samples.splice(0, drop);
    if (this.#shown) this.#draw();
  }

  clear(): void {
    this.#samples = [];
    this.#brain = false;
    this.#setLabels([]);
    this.#draw();
  }

  view(): SignalView {
    const k = this.#dof();
    const last = this.#samples[this.#samples.length - 1];
    return {
      shown: this.#shown,
      points: this.#samples.length,
      dof: k,
      dofs: this.#labels.length,
      brain: this.#brain,
      last: last && k < last.target.length ? { target: last.target[k] ?? NaN, angle: last.angle[k] ?? NaN } : null,
    };
  }

  #dof(): number {
    const k = Number(this.#select.value);
    return Number.isInteger(k) && k >= 0 ? k : 0;
  }

  #setLabels(labels: string[]): void {
    const keep = this.#dof();
    this.#labels = labels;
    this.#select.replaceChildren(
      ...labels.map((label, i) => {
        const o = document.createElement('option');
        o.value = String(i);
        o.textContent = label;
        return o;
      }),
    );
    if (labels.length) this.#select.value = String(Math.min(keep, labels.length - 1));
    this.#select.disabled = !this.#shown || labels.length === 0;
  }

  #draw(): void {
    const k = this.#dof();
    const s = this.#samples;
    const col = (f: (x: Sample) => Float32Array) => s.map((x) => {
      const v = f(x)[k];
      return v === undefined || !Number.isFinite(v) ? null : v;
    });
    const t = s.map((x) => x.time);
    this.#lower.setData([t, col((x) => x.target), col((x) => x.angle)]);
    this.#upperBox.hidden = !this.#brain;
    if (this.#brain) this.#upper.setData([t, col((x) => x.scaleOut), col((x) => x.phaseOut), col((x) => x.scaleHeld), col((x) => x.phaseHeld)]);
    this.#note.textContent = s.length === 0
      ? 'Waiting for the simulation…'
      : this.#brain
        ? 'Upper: the brain’s outputs for this DOF (dashed: held for the cycle). Lower: the resulting target angle and the joint’s actual angle.'
        : 'No brain: the controller runs as evolved (equation 1). The target angle and the joint’s actual angle.';
  }

  #width(): number {
    return Math.max(200, Math.floor(this.#root.clientWidth || 280));
  }

  #resize(): void {
    if (!this.#shown) return;
    const width = this.#width();
    if (width !== this.#lower.width) {
      this.#lower.setSize({ width, height: HEIGHT });
      this.#upper.setSize({ width, height: HEIGHT });
    }
  }
}
