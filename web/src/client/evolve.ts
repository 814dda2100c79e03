// The evolution panel: settings, Evolve / Pause, the figures, the progress bar
// and the chart, talking to the coordinator worker (worker/evolve.worker.ts).
// Every snapshot the coordinator sends (each generation, a pause, the end) is
// saved to IndexedDB, so a reload offers to resume; the best creature so far is
// handed to the page to swim in the scene.
import { assertNever, errorText, type EvolvePhase, type EvolveSettings, type FromCoordinator, type ToCoordinator, type PoolFault, type MemoryFigures } from '../shared/protocol';
import { FitnessChart } from './chart';
import { startPageWorker } from './page-worker';
import { DEFAULT_SETTINGS, settingsFromFields, settingsFromQuery, workerCount } from './settings';
import { LatestWriter, RUN_FORMAT, RUN_VERSION, openRunStore, parseHistory, parseSavedRun, type HistoryPoint, type RunStore, type SavedRun } from './store';
import { element, fmt } from './dom';

export interface PanelHost {
  /** One line in the page's error element ('' hides it). */
  showError(message: string): void;
  /** Swim this genome in the scene, with a note on what it is. */
  showChampion(genome: string, note: string): void;
  /** The `workers` figure. */
  setWorkers(n: number): void;
  /** The settings panel's part of a new run's settings (rates, ranges, drag form; gui.ts). */
  extraSettings?(): Partial<EvolveSettings>;
}

/** What the tests and the benchmark read (`window.__evoswim.evolution()`). */
export interface EvolutionView {
  phase: EvolvePhase | 'idle';
  generation: number;
  generations: number;
  best: number | null;
  workers: number;
  /** Simulated evaluations of the run (every generation's `evaluated`). */
  evaluations: number;
  /** Wall seconds from Evolve (or Resume) in this page to now, or to the end. */
  seconds: number;
  /** What IndexedDB holds of this run: the generation and phase of the last write, or null. */
  saved: { generation: number; phase: EvolvePhase } | null;
  /** Generations drawn on the chart. */
  chartPoints: number;
  /** A saved unfinished run is on offer. */
  resumable: boolean;
  /** Every generation so far: best and mean fitness, runs simulated. */
  history: HistoryPoint[];
  /** Wasm memory of the coordinator and each pool worker at the last snapshot (bytes), or null. */
  memory: MemoryFigures | null;
  /** The best genome so far (JSON with provenance), or null. */
  champion: string | null;
}

/** A new best creature replaces the one swimming at most this often while a run goes on. */
const CHAMPION_EVERY_MS = 4000;

/** The page's settings from the settings JSON of a run (the core's, with every field). */
function pageSettings(settingsJson: string): EvolveSettings {
  const s = JSON.parse(settingsJson) as Partial<EvolveSettings>;
  return {
    seed: s.seed ?? DEFAULT_SETTINGS.seed,
    population: s.population ?? DEFAULT_SETTINGS.population,
    generations: s.generations ?? DEFAULT_SETTINGS.generations,
    steps: s.steps ?? DEFAULT_SETTINGS.steps,
    phase_shift: s.phase_shift ?? false,
  };
}

export class EvolvePanel {
  readonly #host: PanelHost;
  readonly #ui = {
    form: element<HTMLFormElement>('evolve-form'),
    fields: element<HTMLFieldSetElement>('evolve-fields'),
    seed: element<HTMLInputElement>('evolve-seed'),
    population: element<HTMLInputElement>('evolve-population'),
    generations: element<HTMLInputElement>('evolve-generations'),
    steps: element<HTMLInputElement>('evolve-steps'),
    phaseShift: element<HTMLInputElement>('evolve-phase-shift'),
    start: element<HTMLButtonElement>('evolve-start'),
    pause: element<HTMLButtonElement>('evolve-pause'),
    saved: element<HTMLDivElement>('evolve-saved'),
    savedNote: element<HTMLParagraphElement>('evolve-saved-note'),
    resume: element<HTMLButtonElement>('evolve-resume'),
    discard: element<HTMLButtonElement>('evolve-discard'),
    generation: element('generation'),
    generationsOf: element('generations'),
    best: element('best-fitness'),
    progress: element<HTMLProgressElement>('evolve-progress'),
    progressText: element('evolve-progress-text'),
    chart: element('fitness-chart'),
    status: element('evolve-status'),
  };
  readonly #chart: FitnessChart;
  readonly #workers: number;
  #coordinator: Worker | null = null;
  #store: RunStore | null = null;
  /** Writes only the newest record to IndexedDB, so writes never pile up. */
  #writer: LatestWriter<SavedRun> | null = null;
  /** The champion last handed to the scene, when, and one waiting for its turn. */
  #championShownAt = -Infinity;
  #championWaiting: { genome: string; note: string } | null = null;
  #championTimer: ReturnType<typeof setTimeout> | null = null;
  #offered: SavedRun | null = null;
  #view: EvolutionView;
  #history: HistoryPoint[] = [];
  #champion: string | null = null;
  #settings: EvolveSettings = DEFAULT_SETTINGS;
  #startedAt = 0;
  #endedAt: number | null = null;
  #initialised = false;
  /** Resume was pressed: the offer waits for the coordinator's answer. */
  #resuming = false;
  readonly #query: URLSearchParams;

  constructor(host: PanelHost) {
    this.#host = host;
    this.#query = new URLSearchParams(location.search);
    const query = settingsFromQuery(location.search);
    if (query.errors.length) host.showError(query.errors.join('; '));
    this.#workers = workerCount(query.workers, navigator.hardwareConcurrency);
    this.#fill(query.settings);
    this.#view = {
      phase: 'idle',
      generation: 0,
      generations: query.settings.generations,
      best: null,
      workers: this.#workers,
      evaluations: 0,
      seconds: 0,
      saved: null,
      chartPoints: 0,
      resumable: false,
      history: [],
      memory: null,
      champion: null,
    };
    host.setWorkers(this.#workers);
    this.#chart = new FitnessChart(this.#ui.chart);
    this.#ui.form.addEventListener('submit', (event) => {
      event.preventDefault();
      this.#start();
    });
    this.#ui.pause.addEventListener('click', () => this.#togglePause());
    this.#ui.resume.addEventListener('click', () => this.#resume());
    this.#ui.discard.addEventListener('click', () => void this.#discard());
    this.#render();
  }

  /** Opens IndexedDB and offers a saved run; the panel works (without saving) if that fails. */
  async init(): Promise<void> {
    try {
      this.#store = await openRunStore();
    } catch (e) {
      this.#host.showError(`Runs will not be saved: IndexedDB is not available (${errorText(e)})`);
      this.#ready();
      return;
    }
    this.#writer = new LatestWriter(this.#store, (e) => this.#host.showError(`Could not save the run: ${errorText(e)}`));
    let record: unknown;
    try {
      record = await this.#store.load();
    } catch (e) {
      this.#host.showError(`Could not read the saved run: ${errorText(e)}`);
      this.#ready();
      return;
    }
    if (record !== undefined && this.#view.phase === 'idle') {
      try {
        this.#offer(parseSavedRun(record));
        // The URL's settings still win in the form.
        if (this.#query.size > 0) this.#fill(this.#withQuery(this.#settings));
      } catch (e) {
        this.#host.showError(`The saved run in this browser is unreadable and was discarded (${errorText(e)})`);
        await this.#store.clear().catch(() => {});
      }
    }
    this.#ready();
  }

  view(): EvolutionView {
    const end = this.#endedAt ?? performance.now();
    return { ...this.#view, seconds: this.#startedAt ? (end - this.#startedAt) / 1000 : 0, chartPoints: this.#chart.points, resumable: this.#offered !== null && !this.#offered.done, history: [...this.#history], champion: this.#champion };
  }

  /** `base` with the settings the URL names (the URL wins over a saved run's). */
  #withQuery(base: EvolveSettings): EvolveSettings {
    return settingsFromQuery(this.#query.toString(), base).settings;
  }

  #ready(): void {
    this.#initialised = true;
    this.#render();
  }

  #fill(s: EvolveSettings): void {
    this.#settings = s;
    this.#ui.seed.value = String(s.seed);
    this.#ui.population.value = String(s.population);
    this.#ui.generations.value = String(s.generations);
    this.#ui.steps.value = String(s.steps);
    this.#ui.phaseShift.checked = s.phase_shift;
  }

  /** Shows a saved run: its figures, chart and champion; unfinished, it can be resumed. */
  #offer(run: SavedRun): void {
    this.#offered = run;
    this.#fill(run.settings);
    this.#history = parseHistory(run.history);
    this.#chart.setHistory(this.#history);
    this.#view.generation = run.generation;
    this.#view.generations = run.generations;
    this.#view.best = run.best;
    this.#view.evaluations = this.#history.reduce((n, h) => n + h.evaluated, 0);
    this.#view.saved = { generation: run.generation, phase: run.done ? 'done' : 'paused' };
    this.#ui.savedNote.textContent = run.done
      ? `A finished run of ${run.generations} generations (seed ${run.settings.seed}), saved in this browser.`
      : `A run saved in this browser at generation ${run.generation} of ${run.generations} (seed ${run.settings.seed}, population ${run.settings.population}).`;
    this.#ui.resume.hidden = run.done;
    this.#ui.saved.hidden = false;
    this.#showChampion(run.champion, run.best, run.done ? 'finished run' : 'saved run');
    this.#render();
  }

  #hideOffer(): void {
    this.#offered = null;
    this.#ui.saved.hidden = true;
  }

  #readSettings(): EvolveSettings | null {
    try {
      return settingsFromFields({
        seed: this.#ui.seed.value,
        population: this.#ui.population.value,
        generations: this.#ui.generations.value,
        steps: this.#ui.steps.value,
        phase_shift: this.#ui.phaseShift.checked,
      });
    } catch (e) {
      this.#host.showError(`Settings: ${errorText(e)}`);
      return null;
    }
  }

  #start(): void {
    if (this.#view.phase === 'running' || this.#view.phase === 'pausing') return;
    const settings = this.#readSettings();
    if (!settings) return;
    this.#host.showError('');
    this.#hideOffer();
    this.#settings = settings;
    this.#reset(settings.generations);
    this.#startedAt = performance.now();
    this.#send({ type: 'evolve-start', settings: { ...settings, ...this.#host.extraSettings?.() }, workers: this.#workers });
  }

  #resume(): void {
    const run = this.#offered;
    if (!run || run.done) return;
    this.#host.showError('');
    this.#settings = run.settings;
    this.#startedAt = performance.now();
    this.#endedAt = null;
    this.#resuming = true;
    this.#render();
    this.#ui.status.textContent = `Resuming at generation ${run.generation}…`;
    this.#send({ type: 'evolve-resume', state: run.state, workers: this.#workers });
  }

  async #discard(): Promise<void> {
    this.#hideOffer();
    this.#reset(this.#settings.generations);
    this.#view.phase = 'idle';
    this.#view.saved = null;
    this.#render();
    try {
      await this.#writer?.clear();
    } catch (e) {
      this.#host.showError(`Could not discard the saved run: ${errorText(e)}`);
    }
  }

  #reset(generations: number): void {
    this.#history = [];
    this.#chart.setHistory([]);
    this.#champion = null;
    this.#championWaiting = null;
    if (this.#championTimer !== null) clearTimeout(this.#championTimer);
    this.#championTimer = null;
    this.#startedAt = 0;
    this.#endedAt = null;
    Object.assign(this.#view, { generation: 0, generations, best: null, evaluations: 0, saved: null });
    this.#ui.progress.value = 0;
    this.#ui.progress.max = 1;
    this.#ui.progressText.textContent = '0 / 0';
  }

  #togglePause(): void {
    const phase = this.#view.phase;
    if (phase === 'running') this.#send({ type: 'evolve-pause' });
    else if (phase === 'paused' || phase === 'pausing') this.#send({ type: 'evolve-continue' });
  }

  /** A test's hook: pool worker `worker` dies or hangs on its next batch. */
  fault(worker: number, fault: PoolFault): void {
    if (this.#coordinator) this.#send({ type: 'pool-fault', worker, fault });
  }

  #send(msg: ToCoordinator): void {
    const worker = this.#coordinator ?? this.#makeCoordinator();
    if (worker) worker.postMessage(msg);
  }

  #makeCoordinator(): Worker | null {
    const worker = startPageWorker<FromCoordinator>(
      'evolution',
      () => new Worker(new URL('../worker/evolve.worker.ts', import.meta.url), { type: 'module', name: 'evolve' }),
      (message) => this.#host.showError(message),
      (msg) => this.#onMessage(msg),
      () => {
        // A new one is made on the next Evolve or Resume.
        this.#coordinator = null;
        this.#view.phase = 'idle';
        this.#resuming = false;
        this.#render();
      },
    );
    if (worker) this.#coordinator = worker;
    return worker;
  }

  #onMessage(msg: FromCoordinator): void {
    switch (msg.type) {
      case 'evolve-snapshot': {
        if (this.#offered) this.#hideOffer(); // a resumed run is this page's now
        this.#resuming = false;
        this.#view.phase = msg.phase;
        this.#view.generation = msg.generation;
        this.#view.generations = msg.generations;
        this.#view.workers = msg.workers;
        this.#history = parseHistory(msg.history);
        this.#view.memory = msg.memory ?? null;
        this.#view.evaluations = this.#history.reduce((n, h) => n + h.evaluated, 0);
        this.#chart.setHistory(this.#history);
        const best = msg.championEvaluation ? (JSON.parse(msg.championEvaluation) as { fitness: number }).fitness : null;
        this.#view.best = best;
        this.#progress(msg.evaluated, msg.toEvaluate);
        this.#showChampion(msg.champion, best, msg.phase === 'done' ? 'finished run' : 'evolving');
        // Paused or done: the best one swims now.
        if (msg.phase === 'paused' || msg.phase === 'done') this.#championNow();
        if (msg.phase === 'done' && this.#endedAt === null) this.#endedAt = performance.now();
        this.#save(msg.phase, {
          format: RUN_FORMAT,
          version: RUN_VERSION,
          settings: pageSettings(msg.settings),
          state: msg.state,
          generation: msg.generation,
          generations: msg.generations,
          done: msg.phase === 'done',
          history: msg.history,
          champion: msg.champion,
          best,
          savedAt: new Date().toISOString(),
        });
        this.#render();
        return;
      }
      case 'evolve-progress':
        this.#view.phase = msg.phase;
        this.#view.generation = msg.generation;
        this.#view.workers = msg.workers;
        this.#progress(msg.evaluated, msg.toEvaluate);
        this.#render();
        return;
      case 'evolve-error': {
        this.#view.workers = msg.workers;
        if (msg.during === 'resume') this.#resuming = false;
        const what = msg.during === 'resume' ? 'Could not resume the saved run' : msg.during === 'start' ? 'Could not start evolution' : 'Evolution';
        this.#host.showError(`${what}: ${msg.message}`);
        this.#render();
        return;
      }
      default:
        assertNever(msg);
    }
  }

  #progress(evaluated: number, toEvaluate: number): void {
    this.#ui.progress.max = Math.max(1, toEvaluate);
    this.#ui.progress.value = evaluated;
    this.#ui.progressText.textContent = `${evaluated} / ${toEvaluate}`;
  }

  #showChampion(genome: string | null, best: number | null, what: string): void {
    if (genome === null || genome === this.#champion) return;
    this.#champion = genome;
    let generation = '?';
    try {
      generation = String((JSON.parse(genome) as { provenance?: { generation?: number } }).provenance?.generation ?? '?');
    } catch {
      // the note just lacks the generation
    }
    this.#championWaiting = { genome, note: `Best so far (${what}): from generation ${generation}, fitness ${fmt(best, 3)}.` };
    const wait = this.#championShownAt + CHAMPION_EVERY_MS - performance.now();
    if (wait <= 0) this.#championNow();
    else this.#championTimer ??= setTimeout(() => this.#championNow(), wait);
  }

  /** Hands the waiting champion to the scene. */
  #championNow(): void {
    if (this.#championTimer !== null) clearTimeout(this.#championTimer);
    this.#championTimer = null;
    const c = this.#championWaiting;
    if (!c) return;
    this.#championWaiting = null;
    this.#championShownAt = performance.now();
    this.#host.showChampion(c.genome, c.note);
  }

  #save(phase: EvolvePhase, run: SavedRun): void {
    this.#writer?.write(run, () => {
      this.#view.saved = { generation: run.generation, phase };
      this.#render();
    });
  }

  #render(): void {
    const v = this.#view;
    const ui = this.#ui;
    const active = v.phase === 'running' || v.phase === 'pausing';
    ui.generation.textContent = String(v.generation);
    ui.generationsOf.textContent = String(v.generations);
    ui.best.textContent = fmt(v.best, 3);
    this.#host.setWorkers(v.workers);
    ui.fields.disabled = active;
    // Not before IndexedDB has been read: a saved run is offered first.
    ui.start.disabled = active || !this.#initialised || this.#resuming;
    const pausable = v.phase === 'running' || v.phase === 'pausing' || v.phase === 'paused';
    ui.pause.disabled = !pausable;
    const held = v.phase === 'pausing' || v.phase === 'paused';
    ui.pause.textContent = held ? 'Continue evolution' : 'Pause evolution';
    ui.pause.setAttribute('aria-pressed', String(held));
    ui.resume.disabled = active || this.#resuming;
    ui.discard.disabled = this.#resuming;
    ui.status.textContent = this.#statusText();
  }

  #statusText(): string {
    const v = this.#view;
    const saved = v.saved ? ` Saved at generation ${v.saved.generation}.` : '';
    switch (v.phase) {
      case 'idle':
        return this.#offered ? '' : `Press Evolve to run ${v.generations} generations in ${v.workers} worker${v.workers === 1 ? '' : 's'}.`;
      case 'running':
        return `Evaluating generation ${v.generation} (${v.generation} of ${v.generations} done).${saved}`;
      case 'pausing':
        return 'Pausing: waiting for the evaluations in flight…';
      case 'paused':
        return `Paused at generation ${v.generation} of ${v.generations}.${saved}`;
      case 'done':
        return `Done: ${v.generations} generations, best fitness ${fmt(v.best, 3)}.${saved}`;
      default:
        return assertNever(v.phase);
    }
  }
}
