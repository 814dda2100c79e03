// The live chart of a run, one point a generation, drawn by uPlot: stage 1's
// best and mean fitness (Figure 11, left), stage 2's best fitness and survivors
// (Figure 11, right). Each stage names its two lines and its CSV; the drawing,
// the resizing and the export are the same.
import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';
import { addCsvExport } from './export';
import { fmt } from './dom';
import type { HistoryPoint } from './store';

const BEST = '#ffd34d';
const SECOND = '#7cc8e4';
const AXIS = '#9cc3d6';
const GRID = 'rgba(156, 195, 214, 0.15)';
const HEIGHT = 160;

/** Every point has its generation. */
export interface GenerationPoint {
  generation: number;
}

/** One drawn line: its legend label, the axis label of its scale, and its value at a point. */
export interface ChartLine<P> {
  label: string;
  axis: string;
  value(point: P): number;
}

/** What a stage draws: the best line, a second line (on its own right-hand axis when `ownAxis`), and the CSV. */
export interface ChartSpec<P extends GenerationPoint> {
  best: ChartLine<P>;
  second: ChartLine<P> & { ownAxis?: boolean; min?: number };
  csv: { columns: string[]; row(point: P): number[]; file: string; testId: string };
}

function axis(label: string, scale: string, side: uPlot.Axis.Side = 3): uPlot.Axis {
  return {
    label,
    scale,
    side,
    stroke: AXIS,
    grid: { stroke: GRID, width: 1, show: side !== 1 },
    ticks: { stroke: GRID, width: 1 },
    labelSize: 18,
    size: 44,
  };
}

/** Stage 1's chart: best and mean fitness (higher is better). */
export const FITNESS_CHART: ChartSpec<HistoryPoint> = {
  best: { label: 'best', axis: 'fitness', value: (h) => h.best },
  second: { label: 'mean', axis: 'fitness', value: (h) => h.mean },
  csv: { columns: ['generation', 'best', 'mean'], row: (h) => [h.generation, h.best, h.mean], file: 'evoswim-stage1-fitness.csv', testId: 'fitness-csv' },
};

/** A stage-2 generation as the coordinator sends it (`Training.history_json()`). */
export interface TrainPoint {
  generation: number;
  best: number;
  /** Exported, not drawn. */
  mean?: number;
  survivors: number;
}

/** Stage 2's chart: best fitness (lower is better) and survivors on their own axis. */
export const TRAIN_CHART: ChartSpec<TrainPoint> = {
  best: { label: 'best', axis: 'best fitness', value: (h) => h.best },
  second: { label: 'survivors', axis: 'survivors', value: (h) => h.survivors, ownAxis: true, min: 0 },
  csv: {
    columns: ['generation', 'best', 'mean', 'survivors'],
    row: (h) => [h.generation, h.best, h.mean ?? NaN, h.survivors],
    file: 'evoswim-stage2-fitness.csv',
    testId: 'train-csv',
  },
};

export class GenerationChart<P extends GenerationPoint> {
  readonly #spec: ChartSpec<P>;
  readonly #plot: uPlot;
  readonly #container: HTMLElement;
  readonly #observer: ResizeObserver | null;
  #points = 0;
  #drawScheduled: number | null = null;
  #history: readonly P[] = [];
  /** The chart's data as CSV, one row a generation. */
  readonly #csv: { refresh(): void };

  constructor(container: HTMLElement, spec: ChartSpec<P>) {
    this.#spec = spec;
    this.#container = container;
    const { best, second } = spec;
    const secondScale = second.ownAxis ? 'second' : 'y';
    const min = second.min;
    const axes = [axis('generation', 'x', 2), axis(best.axis, 'y')];
    if (second.ownAxis) axes.push(axis(second.axis, secondScale, 1));
    this.#plot = new uPlot(
      {
        width: this.#width(),
        height: HEIGHT,
        scales: {
          x: { time: false },
          y: {},
          ...(second.ownAxis ? { second: min === undefined ? {} : { range: (_u, _min, max) => [min, Math.max(min + 1, max)] } } : {}),
        },
        legend: { show: true, live: false },
        cursor: { drag: { x: false, y: false } },
        axes,
        series: [
          { label: 'generation', value: (_u, v) => (v === null ? '–' : String(v)) },
          { label: best.label, scale: 'y', stroke: BEST, width: 2, points: { show: true, size: 4, fill: BEST }, value: (_u, v) => fmt(v) },
          { label: second.label, scale: secondScale, stroke: SECOND, width: 1.5, dash: [6, 3], points: { show: false }, value: (_u, v) => fmt(v) },
        ],
      },
      [[], [], []],
      container,
    );
    this.#csv = addCsvExport(container, spec.csv.columns, () => this.#history.map((h) => spec.csv.row(h)), spec.csv.file, spec.csv.testId);
    this.#observer = typeof ResizeObserver === 'function' ? new ResizeObserver(() => this.#resize()) : null;
    this.#observer?.observe(container);
  }

  /** Generations drawn. */
  get points(): number {
    return this.#points;
  }

  /** Draws the whole history (it is small: one point a generation). */
  setHistory(history: readonly P[]): void {
    this.#points = history.length;
    this.#history = [...history];
    this.#csv.refresh();
    // Drawn at the next animation frame, once however many generations came meanwhile.
    this.#drawScheduled ??= requestAnimationFrame(() => this.#draw());
  }

  dispose(): void {
    this.#observer?.disconnect();
    this.#plot.destroy();
  }

  #draw(): void {
    this.#drawScheduled = null;
    const { best, second } = this.#spec;
    const history = this.#history;
    this.#plot.setData([history.map((h) => h.generation), history.map((h) => best.value(h)), history.map((h) => second.value(h))]);
  }

  #width(): number {
    return Math.max(200, Math.floor(this.#container.clientWidth || 280));
  }

  #resize(): void {
    const width = this.#width();
    if (width !== this.#plot.width) this.#plot.setSize({ width, height: HEIGHT });
  }
}
