// The training panel (stage 2): settings, Train / Stop, the figures, progress
// and chart, talking to the training coordinator (worker/train.worker.ts). The
// best brain so far swims the path in the scene (at most every few seconds).
import { assertNever, errorText, type FromTrainer, type PoolFault, type TrainPhase, type TrainSettings, type ToTrainer } from '../shared/protocol';
import { parseWhole, RANGES } from './settings';
import { startPageWorker } from './page-worker';
import { LatestWriter, TRAINING_FORMAT, TRAINING_VERSION, openRunStore, parseSavedTraining, type RunStore, type SavedTraining } from './store';
import { TrainChart, type TrainPoint } from './train-chart';
import { element, fmt } from './dom';

export interface TrainHost {
  showError(message: string): void;
  /** The creature to train (genome JSON) and the path (path JSON), or throws a one-line reason. */
  subject(): Promise<{ genome: string; path: string; name: string }>;
  /** Swim this genome on the current path (training started, or a better brain came). */
  follow(genome: string, note: string): void;
  /** Training finished or stopped with this champion: it is the creature to follow from now on. */
  trained(genome: string): void;
  /** Puts this path (path JSON) in the editor: a resumed training's. */
  showPath(path: string): void;
  setWorkers(n: number): void;
  /** The settings panel's part of a new training's settings (k1, k2, k3, drag form; gui.ts). */
  extraSettings?(): Partial<TrainSettings>;
}

/** What the tests read (`window.__evoswim.training()`). */
export interface TrainingView {
  phase: TrainPhase | 'idle';
  generation: number;
  generations: number;
  best: number | null;
  chartPoints: number;
  /** The pool size the coordinator reports. */
  workers: number;
  /** Brains evaluated in this run (what `evoswim train` counts as `evaluations`). */
  evaluations: number;
  /** Wall seconds from Train to now, or to the end. */
  seconds: number;
  /** A saved training on offer (unfinished: it can be resumed), or null. */
  saved: { generation: number; done: boolean } | null;
  /** Every generation so far, as `Training.history_json()` gave it. */
  history: TrainPoint[];
  /** The generation of the last record stored in IndexedDB (what a reload resumes from), or null. */
  stored: number | null;
  /** The creature with the best brain so far (genome JSON), or null. */
  champion: string | null;
}

/** The page's small defaults; the paper's are population 200, 100 generations, 1000 steps. */
export const TRAIN_DEFAULTS: TrainSettings = { seed: 1, population: 60, generations: 30, steps: 800 };
const CHAMPION_EVERY_MS = 3000;

export class TrainPanel {
  readonly #host: TrainHost;
  readonly #workers: number;
  readonly #ui = {
    form: element<HTMLFormElement>('train-form'),
    fields: element<HTMLFieldSetElement>('train-fields'),
    seed: element<HTMLInputElement>('train-seed'),
    population: element<HTMLInputElement>('train-population'),
    generations: element<HTMLInputElement>('train-generations'),
    steps: element<HTMLInputElement>('train-steps'),
    saved: element<HTMLDivElement>('train-saved'),
    savedNote: element<HTMLParagraphElement>('train-saved-note'),
    resume: element<HTMLButtonElement>('train-resume'),
    discard: element<HTMLButtonElement>('train-discard'),
    start: element<HTMLButtonElement>('train-start'),
    stop: element<HTMLButtonElement>('train-stop'),
    progress: element<HTMLProgressElement>('train-progress'),
    progressText: element('train-progress-text'),
    status: element('train-status'),
    // Shared with stage 1: whichever runs last writes them.
    generation: element('generation'),
    generationsOf: element('generations'),
    best: element('best-fitness'),
  };
  readonly #chart: TrainChart;
  #worker: Worker | null = null;
  #run = 0;
  #view: TrainingView = {
    phase: 'idle',
    generation: 0,
    generations: TRAIN_DEFAULTS.generations,
    best: null,
    chartPoints: 0,
    workers: 0,
    evaluations: 0,
    seconds: 0,
    saved: null,
    history: [],
    stored: null,
    champion: null,
  };
  #store: RunStore<SavedTraining> | null = null;
  #writer: LatestWriter<SavedTraining> | null = null;
  /** The saved training on offer. */
  #offer: SavedTraining | null = null;
  /** What this run trains: saved with every generation. */
  #subject: { settings: TrainSettings; genome: string; path: string; name: string } | null = null;
  /** Brains handed out per generation, and how many of the current one are back: `evaluations`. */
  #asked = new Map<number, number>();
  #current = { generation: 0, evaluated: 0 };
  #startedAt: number | null = null;
  #endedAt: number | null = null;
  #starting = false;
  #champion: string | null = null;
  #championShownAt = -Infinity;
  #championTimer: ReturnType<typeof setTimeout> | null = null;
  #name = '';

  constructor(host: TrainHost, workers: number) {
    this.#host = host;
    this.#workers = workers;
    this.#view.workers = workers;
    this.#chart = new TrainChart(element('train-chart'));
    this.#ui.form.addEventListener('submit', (event) => {
      event.preventDefault();
      void this.#start();
    });
    this.#ui.stop.addEventListener('click', () => this.#send({ type: 'train-stop' }));
    this.#ui.resume.addEventListener('click', () => this.#resume());
    this.#ui.discard.addEventListener('click', () => void this.#discard());
    this.#render();
  }

  /** Opens IndexedDB and offers a saved training; training works (without saving) if that fails. */
  async init(): Promise<void> {
    try {
      this.#store = await openRunStore<SavedTraining>(indexedDB, 'stage2');
    } catch (e) {
      this.#host.showError(`Training will not be saved: IndexedDB is not available (${errorText(e)})`);
      return;
    }
    this.#writer = new LatestWriter(
      this.#store,
      (e) => this.#host.showError(`Could not save the training: ${errorText(e)}`),
      (record) => {
        this.#view.stored = record.generation;
      },
    );
    let record: unknown;
    try {
      record = await this.#store.load();
    } catch (e) {
      this.#host.showError(`Could not read the saved training: ${errorText(e)}`);
      return;
    }
    if (record === undefined || this.#view.phase !== 'idle') return;
    let saved: SavedTraining;
    try {
      saved = parseSavedTraining(record);
    } catch (e) {
      this.#host.showError(`The saved training in this browser is unreadable and was discarded (${errorText(e)})`);
      await this.#store.clear().catch(() => {});
      return;
    }
    this.#offerSaved(saved);
  }

  /** Shows a saved training: its chart and figures; unfinished, it can be resumed. */
  #offerSaved(saved: SavedTraining): void {
    this.#offer = saved;
    this.#view.saved = { generation: saved.generation, done: saved.done };
    this.#ui.savedNote.textContent = saved.done
      ? `A finished training of ${saved.name} (${saved.generations} generations, seed ${saved.settings.seed}), saved in this browser.`
      : `Training of ${saved.name} saved in this browser at generation ${saved.generation} of ${saved.generations} (seed ${saved.settings.seed}, population ${saved.settings.population}).`;
    this.#ui.resume.hidden = saved.done;
    this.#ui.saved.hidden = false;
    this.#showHistory(saved.history);
    Object.assign(this.#view, { generation: saved.generation, generations: saved.generations });
    if (saved.champion !== null) this.#host.trained(saved.champion);
    this.#render();
  }

  #hideOffer(): void {
    this.#offer = null;
    this.#view.saved = null;
    this.#ui.saved.hidden = true;
  }

  /** Goes on with the saved training from its last finished generation. */
  #resume(): void {
    const saved = this.#offer;
    if (!saved || saved.done || this.#view.phase === 'running') return;
    this.#hideOffer();
    this.#host.showError('');
    this.#host.showPath(saved.path);
    this.#begin(saved.settings, { genome: saved.genome, path: saved.path, name: saved.name }, saved.champion);
    this.#view.generation = saved.generation;
    this.#showHistory(saved.history);
    this.#send({ type: 'train-resume', state: saved.state, workers: this.#workers });
    this.#render();
  }

  async #discard(): Promise<void> {
    this.#hideOffer();
    this.#render();
    try {
      await this.#writer?.clear();
    } catch (e) {
      this.#host.showError(`Could not discard the saved training: ${errorText(e)}`);
    }
  }

  /** Draws `history_json()` text in the chart; sets the best. */
  #showHistory(text: string): void {
    let history: TrainPoint[] = [];
    try {
      history = JSON.parse(text) as TrainPoint[];
    } catch (e) {
      this.#host.showError(`Training: unreadable history (${errorText(e)})`);
    }
    this.#chart.setHistory(history);
    this.#view.history = history;
    const bests = history.map((h) => h.best).filter(Number.isFinite);
    this.#view.best = bests.length ? Math.min(...bests) : null;
  }

  /** Saves where a run stands (after every generation and at its end). */
  #save(phase: TrainPhase, state: string, generation: number, generations: number, history: string, champion: string | null): void {
    const subject = this.#subject;
    if (!this.#writer || !subject) return;
    this.#writer.write({
      format: TRAINING_FORMAT,
      version: TRAINING_VERSION,
      settings: subject.settings,
      state,
      generation,
      generations,
      done: phase === 'done',
      history,
      champion,
      genome: subject.genome,
      name: subject.name,
      path: subject.path,
      savedAt: new Date().toISOString(),
    });
  }

  view(): TrainingView {
    let evaluations = this.#current.evaluated;
    for (const [g, n] of this.#asked) if (g < this.#current.generation) evaluations += n;
    const start = this.#startedAt;
    const seconds = start === null ? 0 : ((this.#endedAt ?? performance.now()) - start) / 1000;
    return { ...this.#view, history: [...this.#view.history], champion: this.#champion, chartPoints: this.#chart.points, evaluations, seconds };
  }

  #settings(): TrainSettings {
    const ui = this.#ui;
    return {
      seed: parseWhole(ui.seed.value, 'seed', RANGES.seed),
      population: parseWhole(ui.population.value, 'population', RANGES.population),
      generations: parseWhole(ui.generations.value, 'generations', RANGES.generations),
      steps: parseWhole(ui.steps.value, 'steps', RANGES.steps),
    };
  }

  async #start(): Promise<void> {
    if (this.#view.phase === 'running' || this.#starting) return;
    let settings: TrainSettings;
    let subject: { genome: string; path: string; name: string };
    this.#starting = true;
    this.#render();
    try {
      settings = { ...this.#settings(), ...this.#host.extraSettings?.() };
      subject = await this.#host.subject();
    } catch (e) {
      this.#host.showError(`Training: ${errorText(e)}`);
      this.#starting = false;
      this.#render();
      return;
    }
    this.#starting = false;
    this.#host.showError('');
    if (this.#offer) this.#hideOffer(); // a new run takes the saved one's place
    this.#begin(settings, subject, null);
    this.#showHistory('[]');
    this.#send({ type: 'train-start', settings, genome: subject.genome, path: subject.path, workers: this.#workers });
    this.#render();
  }

  /** The page's side of a run starting (new or resumed). */
  #begin(settings: TrainSettings, subject: { genome: string; path: string; name: string }, champion: string | null): void {
    this.#subject = { settings, ...subject };
    this.#view.stored = null; // nothing of this run is stored yet
    this.#name = subject.name;
    this.#champion = champion;
    Object.assign(this.#view, { phase: 'running', generation: 0, generations: settings.generations, best: null });
    this.#progress(0, settings.population);
    // The creature as it is (or its best brain so far) swims the path until a trained brain comes.
    if (champion !== null) this.#host.follow(champion, `${subject.name} with its best brain so far, resuming.`);
    else this.#host.follow(subject.genome, `${subject.name} on the path, before training.`);
    this.#championShownAt = performance.now();
    this.#asked.clear();
    this.#current = { generation: 0, evaluated: 0 };
    this.#startedAt = performance.now();
    this.#endedAt = null;
  }

  /** A test's hook: pool worker `worker` dies or hangs on its next batch. */
  fault(worker: number, fault: PoolFault): void {
    if (this.#worker) this.#send({ type: 'pool-fault', worker, fault });
  }

  #send(msg: ToTrainer): void {
    const worker = this.#worker ?? this.#make();
    worker?.postMessage(msg);
  }

  #make(): Worker | null {
    const worker = startPageWorker<FromTrainer>(
      'training',
      () => new Worker(new URL('../worker/train.worker.ts', import.meta.url), { type: 'module', name: 'train' }),
      (message) => this.#host.showError(message),
      (msg) => this.#onMessage(msg),
      () => {
        this.#worker = null;
        this.#view.phase = 'idle';
        this.#render();
      },
    );
    if (worker) this.#worker = worker;
    return worker;
  }

  #onMessage(msg: FromTrainer): void {
    switch (msg.type) {
      case 'train-snapshot': {
        if (msg.run < this.#run) return;
        this.#run = msg.run;
        this.#view.phase = msg.phase;
        this.#view.generation = msg.generation;
        this.#view.generations = msg.generations;
        this.#view.workers = msg.workers;
        this.#host.setWorkers(msg.workers);
        this.#count(msg.generation, msg.evaluated, msg.toEvaluate);
        if (msg.phase !== 'running') this.#endedAt ??= performance.now();
        this.#showHistory(msg.history);
        this.#progress(msg.evaluated, msg.toEvaluate);
        this.#save(msg.phase, msg.state, msg.generation, msg.generations, msg.history, msg.champion);
        if (msg.champion !== null && msg.champion !== this.#champion) {
          this.#champion = msg.champion;
          this.#queueChampion();
        }
        if (msg.phase !== 'running') {
          this.#championNow();
          if (this.#champion) this.#host.trained(this.#champion);
        }
        this.#render();
        return;
      }
      case 'train-progress':
        if (msg.run < this.#run) return;
        this.#view.generation = msg.generation;
        this.#view.workers = msg.workers;
        this.#host.setWorkers(msg.workers);
        this.#count(msg.generation, msg.evaluated, msg.toEvaluate);
        this.#progress(msg.evaluated, msg.toEvaluate);
        this.#ui.generation.textContent = String(msg.generation);
        return;
      case 'train-error':
        this.#host.setWorkers(msg.workers);
        this.#host.showError(`Training: ${msg.message}`);
        this.#render();
        return;
      default:
        assertNever(msg);
    }
  }

  #count(generation: number, evaluated: number, toEvaluate: number): void {
    if (toEvaluate > 0) this.#asked.set(generation, toEvaluate);
    this.#current = { generation, evaluated };
  }

  #queueChampion(): void {
    const wait = this.#championShownAt + CHAMPION_EVERY_MS - performance.now();
    if (wait <= 0) this.#championNow();
    else this.#championTimer ??= setTimeout(() => this.#championNow(), wait);
  }

  #championNow(): void {
    if (this.#championTimer !== null) clearTimeout(this.#championTimer);
    this.#championTimer = null;
    const c = this.#champion;
    if (c === null) return;
    this.#championShownAt = performance.now();
    this.#host.follow(c, `${this.#name} with its best brain so far (generation ${this.#view.generation} of ${this.#view.generations}, best fitness ${fmt(this.#view.best, 3)}).`);
  }

  #progress(evaluated: number, toEvaluate: number): void {
    this.#ui.progress.max = Math.max(1, toEvaluate);
    this.#ui.progress.value = evaluated;
    this.#ui.progressText.textContent = `${evaluated} / ${toEvaluate}`;
  }

  #render(): void {
    const v = this.#view;
    const ui = this.#ui;
    const active = v.phase === 'running';
    ui.fields.disabled = active;
    ui.start.disabled = active || this.#starting;
    ui.stop.disabled = !active;
    if (v.phase !== 'idle') {
      ui.generation.textContent = String(v.generation);
      ui.generationsOf.textContent = String(v.generations);
      ui.best.textContent = fmt(v.best, 3);
    }
    ui.status.textContent =
      v.phase === 'idle'
        ? this.#starting
          ? 'Starting…'
          : `Press Train to train the creature's brain on the path in ${this.#workers} worker${this.#workers === 1 ? '' : 's'}.`
        : v.phase === 'running'
          ? `Training generation ${v.generation} of ${v.generations} (lower fitness is better).`
          : v.phase === 'stopped'
            ? `Stopped at generation ${v.generation} of ${v.generations}; the best brain so far swims the path.`
            : `Done: ${v.generations} generations, best fitness ${fmt(v.best, 3)}. Choose another path to see it follow that one.`;
  }
}
