// The live fitness chart: best and mean fitness per generation, drawn by uPlot.
import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';
import { addCsvExport } from './export';
import type { HistoryPoint } from './store';
import { fmt } from './dom';

const BEST = '#ffd34d';
const MEAN = '#7cc8e4';
const AXIS = '#9cc3d6';
const GRID = 'rgba(156, 195, 214, 0.15)';
const HEIGHT = 160;

function axis(label: string): uPlot.Axis {
  return { label, stroke: AXIS, grid: { stroke: GRID, width: 1 }, ticks: { stroke: GRID, width: 1 }, labelSize: 18, size: 44 };
}

export class FitnessChart {
  readonly #plot: uPlot;
  readonly #container: HTMLElement;
  readonly #observer: ResizeObserver | null;
  #points = 0;
  #drawScheduled: number | null = null;
  #history: readonly HistoryPoint[] = [];
  /** Figure 11 (left): the chart's data as CSV, one row a generation. */
  readonly #csv: { refresh(): void };

  constructor(container: HTMLElement) {
    this.#container = container;
    this.#plot = new uPlot(
      {
        width: this.#width(),
        height: HEIGHT,
        scales: { x: { time: false } },
        legend: { show: true, live: false },
        cursor: { drag: { x: false, y: false } },
        axes: [axis('generation'), axis('fitness')],
        series: [
          { label: 'generation', value: (_u, v) => (v === null ? '–' : String(v)) },
          { label: 'best', stroke: BEST, width: 2, points: { show: true, size: 4, fill: BEST }, value: (_u, v) => fmt(v) },
          { label: 'mean', stroke: MEAN, width: 1.5, dash: [6, 3], points: { show: false }, value: (_u, v) => fmt(v) },
        ],
      },
      [[], [], []],
      container,
    );
    this.#csv = addCsvExport(container, ['generation', 'best', 'mean'], () => this.#history.map((h) => [h.generation, h.best, h.mean]), 'evoswim-stage1-fitness.csv', 'fitness-csv');
    this.#observer = typeof ResizeObserver === 'function' ? new ResizeObserver(() => this.#resize()) : null;
    this.#observer?.observe(container);
  }

  /** Generations drawn. */
  get points(): number {
    return this.#points;
  }

  /** Draws the whole history (it is small: one point a generation). */
  setHistory(history: readonly HistoryPoint[]): void {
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
    const history = this.#history;
    this.#plot.setData([history.map((h) => h.generation), history.map((h) => h.best), history.map((h) => h.mean)]);
  }

  #width(): number {
    return Math.max(200, Math.floor(this.#container.clientWidth || 280));
  }

  #resize(): void {
    const width = this.#width();
    if (width !== this.#plot.width) this.#plot.setSize({ width, height: HEIGHT });
  }
}

