// The live training chart: best fitness (left axis; lower is better in stage 2)
// and survivors (right axis) per generation, drawn by uPlot.
import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';
import { addCsvExport } from './export';

const BEST = '#ffd34d';
const SURVIVORS = '#7cc8e4';
const AXIS = '#9cc3d6';
const GRID = 'rgba(156, 195, 214, 0.15)';
const HEIGHT = 160;

export interface TrainPoint {
  generation: number;
  best: number;
  /** In the history the coordinator sends (`Training.history_json()`); exported, not drawn. */
  mean?: number;
  survivors: number;
}

export class TrainChart {
  readonly #plot: uPlot;
  readonly #container: HTMLElement;
  #points = 0;
  #drawScheduled: number | null = null;
  #history: readonly TrainPoint[] = [];
  /** Figure 11 (right): the chart's data as CSV, one row a generation. */
  readonly #csv: { refresh(): void };

  constructor(container: HTMLElement) {
    this.#container = container;
    const axis = (label: string, scale: string, side: uPlot.Axis.Side = 3): uPlot.Axis => ({
      label,
      scale,
      side,
      stroke: AXIS,
      grid: { stroke: GRID, width: 1, show: side !== 1 },
      ticks: { stroke: GRID, width: 1 },
      labelSize: 18,
      size: 44,
    });
    this.#plot = new uPlot(
      {
        width: this.#width(),
        height: HEIGHT,
        scales: { x: { time: false }, fitness: {}, survivors: { range: (_u, _min, max) => [0, Math.max(1, max)] } },
        legend: { show: true, live: false },
        cursor: { drag: { x: false, y: false } },
        axes: [axis('generation', 'x', 2), axis('best fitness', 'fitness'), axis('survivors', 'survivors', 1)],
        series: [
          { label: 'generation' },
          { label: 'best', scale: 'fitness', stroke: BEST, width: 2, points: { show: true, size: 4, fill: BEST } },
          { label: 'survivors', scale: 'survivors', stroke: SURVIVORS, width: 1.5, dash: [6, 3], points: { show: false } },
        ],
      },
      [[], [], []],
      container,
    );
    this.#csv = addCsvExport(
      container,
      ['generation', 'best', 'mean', 'survivors'],
      () => this.#history.map((h) => [h.generation, h.best, h.mean ?? NaN, h.survivors]),
      'evoswim-stage2-fitness.csv',
      'train-csv',
    );
    if (typeof ResizeObserver === 'function') new ResizeObserver(() => this.#resize()).observe(container);
  }

  get points(): number {
    return this.#points;
  }

  setHistory(history: readonly TrainPoint[]): void {
    this.#points = history.length;
    this.#history = [...history];
    this.#csv.refresh();
    // Drawn at the next animation frame, once however many generations came meanwhile.
    this.#drawScheduled ??= requestAnimationFrame(() => this.#draw());
  }

  #draw(): void {
    this.#drawScheduled = null;
    const history = this.#history;
    this.#plot.setData([history.map((h) => h.generation), history.map((h) => h.best), history.map((h) => h.survivors)]);
  }

  #width(): number {
    return Math.max(200, Math.floor(this.#container.clientWidth || 280));
  }

  #resize(): void {
    const width = this.#width();
    if (width !== this.#plot.width) this.#plot.setSize({ width, height: HEIGHT });
  }
}
