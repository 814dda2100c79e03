// Step 2's training (stage 2): Train / Stop, watch mode, the figures,
// progress and chart, talking to the training coordinator
// (worker/train.worker.ts). The best brain so far swims the path in the scene
// while it shows the training: in watch mode each generation's best brain
// swims a full cycle before the next generation, otherwise a better one
// replaces the last at most every few seconds. Saved as it goes, like stage 1.
import { assertNever, errorText, type FromTrainCoordinator, type PoolFault, type TrainPhase, type TrainSettings, type ToTrainCoordinator } from '../shared/protocol';
import type { ErrorSink } from './error-bar';
import type { RunOwnership } from './ownership';
import { parseWhole, RANGES } from './settings';
import { startPageWorker } from './page-worker';
import { RunSaver, type Saving } from './saver';
import type { ShowController } from './show';
import { TRAINING_FORMAT, TRAINING_VERSION, openRunStore, parseSavedTraining, type SavedTraining } from './store';
import { TrainChart, type TrainPoint } from './train-chart';
import { WatchPacer, watchSteps } from './watch';
import { element, fmt } from './dom';

export interface TrainHost {
  errors: ErrorSink;
  /** What the scene shows, and the way to change it. */
  show: ShowController;
  /** Hears of every frame of the scene: the steps it advanced (watch mode counts them). */
  onStepped(listener: (steps: number) => void): void;
  ownership: RunOwnership;
  /** The creature to train (genome JSON) and the path (path JSON), or throws a one-line reason. */
  subject(): Promise<{ genome: string; path: string; name: string }>;
  /** Training finished or stopped with this champion: it is the creature to follow from now on. */
  trained(genome: string): void;
  /** Puts this path (path JSON) in the editor: a resumed training's. */
  showPath(path: string): void;
  setWorkers(n: number): void;
  /** The settings panel's part of a new training's settings (k1, k2, k3, drag form; gui.ts). */
  extraSettings?(): Partial<TrainSettings>;
  /** Simulated seconds per step of the scene. */
  dt: number;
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
  /** Whether this tab saves its training, and if not why. */
  saving: Saving;
  watch: boolean;
  /** In watch mode: the generation whose best brain is being shown before training goes on, or null. */
  watching: number | null;
  /** The scene shows this training's best brain. */
  shown: boolean;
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
    watch: element<HTMLInputElement>('train-watch'),
    chartBox: element('train-chart-box'),
    showRunBox: element('train-show-run-box'),
    showRun: element<HTMLButtonElement>('train-show-run'),
  };
  readonly #chart: TrainChart;
  #worker: Worker | null = null;
  #run = 0;
  #view: Omit<TrainingView, 'saving' | 'watch' | 'watching' | 'shown'> = {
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
  readonly #saver: RunSaver<SavedTraining>;
  readonly #pacer: WatchPacer;
  /** The best brain the scene shows of this run (an unchanged one swims on). */
  #championShown: string | null = null;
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
    const watch = new URLSearchParams(location.search).get('watch');
    if (watch !== null) this.#ui.watch.checked = !/^(0|false|off|no)$/i.test(watch);
    this.#chart = new TrainChart(element('train-chart'));
    this.#saver = new RunSaver<SavedTraining>(
      'training',
      host.ownership,
      host.errors,
      (record) => {
        this.#view.stored = record.generation;
      },
      () => this.#render(),
    );
    this.#pacer = new WatchPacer((generation) => {
      this.#send({ type: 'train-watched', generation });
      this.#render();
    });
    host.onStepped((steps) => {
      if (host.show.showsRun('train')) this.#pacer.stepped(steps);
    });
    host.show.onChange(() => {
      if (!host.show.showsRun('train')) this.#pacer.release();
      this.#render();
    });
    const ui = this.#ui;
    ui.form.addEventListener('submit', (event) => {
      event.preventDefault();
      void this.#start();
    });
    ui.stop.addEventListener('click', () => this.#send({ type: 'train-stop' }));
    ui.resume.addEventListener('click', () => this.#resume());
    ui.discard.addEventListener('click', () => void this.#discard());
    ui.watch.addEventListener('change', () => {
      if (!ui.watch.checked) this.#pacer.release();
      if (this.#worker) this.#send({ type: 'train-watch', watch: ui.watch.checked });
      this.#render();
    });
    ui.showRun.addEventListener('click', () => {
      const c = this.#champion ?? this.#subject?.genome ?? null;
      this.#championShown = c;
      host.show.runStarted('train', c, `${this.#name} with its best brain so far.`);
    });
    host.ownership.onChange((state) => {
      if (state === 'owner') void this.#open();
    });
    this.#render();
  }

  /** Opens IndexedDB and offers a saved training, if this tab owns the saved runs; training works (without saving) if that fails. */
  async init(): Promise<void> {
    if ((await this.#host.ownership.ready()) === 'owner') await this.#open();
    this.#render();
  }

  async #open(): Promise<void> {
    let store;
    try {
      store = await openRunStore<SavedTraining>(indexedDB, 'stage2');
    } catch (e) {
      this.#host.errors.show('storage', `Training will not be saved: IndexedDB is not available (${errorText(e)})`);
      this.#saver.attach(null);
      return;
    }
    this.#saver.attach(store);
    if (this.#view.phase !== 'idle') return;
    let record: unknown;
    try {
      record = await store.load();
    } catch (e) {
      this.#host.errors.show('storage', `Could not read the saved training: ${errorText(e)}`);
      return;
    }
    if (record === undefined || this.#view.phase !== 'idle') return;
    let saved: SavedTraining;
    try {
      saved = parseSavedTraining(record);
    } catch (e) {
      this.#host.errors.show('storage', `The saved training in this browser is unreadable and was discarded (${errorText(e)})`);
      await store.clear().catch(() => {});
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
    this.#host.errors.clear('train');
    this.#host.showPath(saved.path);
    this.#begin(saved.settings, { genome: saved.genome, path: saved.path, name: saved.name }, saved.champion);
    this.#view.generation = saved.generation;
    this.#showHistory(saved.history);
    this.#send({ type: 'train-resume', state: saved.state, workers: this.#workers, watch: this.#ui.watch.checked });
    this.#render();
  }

  async #discard(): Promise<void> {
    this.#hideOffer();
    this.#render();
    try {
      await this.#saver.clear();
    } catch (e) {
      this.#host.errors.show('storage', `Could not discard the saved training: ${errorText(e)}`);
    }
  }

  /** Draws `history_json()` text in the chart; sets the best. */
  #showHistory(text: string): void {
    let history: TrainPoint[] = [];
    try {
      history = JSON.parse(text) as TrainPoint[];
    } catch (e) {
      this.#host.errors.show('train', `Training: unreadable history (${errorText(e)})`);
    }
    this.#chart.setHistory(history);
    this.#view.history = history;
    const bests = history.map((h) => h.best).filter(Number.isFinite);
    this.#view.best = bests.length ? Math.min(...bests) : null;
  }

  /** Saves where a run stands (after every generation and at its end). */
  #save(phase: TrainPhase, state: string, generation: number, generations: number, history: string, champion: string | null): void {
    const subject = this.#subject;
    if (!subject) return;
    this.#saver.write({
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
    return {
      ...this.#view,
      history: [...this.#view.history],
      champion: this.#champion,
      chartPoints: this.#chart.points,
      evaluations,
      seconds,
      saving: this.#saver.saving,
      watch: this.#ui.watch.checked,
      watching: this.#pacer.waiting,
      shown: this.#host.show.showsRun('train'),
    };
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
      this.#host.errors.show('train', `Training: ${errorText(e)}`);
      this.#starting = false;
      this.#render();
      return;
    }
    this.#starting = false;
    this.#host.errors.clear('train');
    if (this.#offer) this.#hideOffer(); // a new run takes the saved one's place
    this.#begin(settings, subject, null);
    this.#showHistory('[]');
    this.#send({ type: 'train-start', settings, genome: subject.genome, path: subject.path, workers: this.#workers, watch: this.#ui.watch.checked });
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
    this.#pacer.reset();
    this.#championShown = champion ?? subject.genome;
    this.#host.show.runStarted('train', this.#championShown, champion !== null ? `${subject.name} with its best brain so far, resuming.` : `${subject.name} on the path, before training.`);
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

  #send(msg: ToTrainCoordinator): void {
    const worker = this.#worker ?? this.#make();
    worker?.postMessage(msg);
  }

  #make(): Worker | null {
    const worker = startPageWorker<FromTrainCoordinator>(
      'training',
      () => new Worker(new URL('../worker/train.worker.ts', import.meta.url), { type: 'module', name: 'train' }),
      (message) => this.#host.errors.show('train', message),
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

  #onMessage(msg: FromTrainCoordinator): void {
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
        const changed = msg.champion !== null && msg.champion !== this.#champion;
        if (msg.champion !== null) this.#champion = msg.champion;
        if (msg.phase === 'running' && this.#ui.watch.checked && msg.generation > 0 && this.#champion !== null) {
          this.#watchChampion(msg.generation - 1, this.#champion);
        } else if (changed) {
          this.#queueChampion();
        }
        if (msg.phase !== 'running') {
          this.#championNow();
          if (this.#champion) this.#host.trained(this.#champion);
          this.#host.show.runEnded('train', msg.generation - 1);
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
        // A run that could not start sends no snapshot: it is not running.
        if (this.#view.phase === 'running' && /^Could not (start training|resume the saved training)/.test(msg.message)) {
          this.#view.phase = 'idle';
          this.#host.show.runCancelled('train');
        }
        this.#host.errors.show('train', `Training: ${msg.message}`);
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

  #championNote(): string {
    return `${this.#name} with its best brain so far (generation ${this.#view.generation} of ${this.#view.generations}, best fitness ${fmt(this.#view.best, 3)}).`;
  }

  #championNow(): void {
    if (this.#championTimer !== null) clearTimeout(this.#championTimer);
    this.#championTimer = null;
    const c = this.#champion;
    if (c === null) return;
    this.#championShownAt = performance.now();
    if (c === this.#championShown) {
      this.#host.show.runNote('train', this.#championNote());
      return;
    }
    if (this.#host.show.runChampion('train', c, this.#championNote())) this.#championShown = c;
  }

  /** Watch mode: the best brain after generation `generation` swims a full cycle before the next generation. */
  #watchChampion(generation: number, genome: string): void {
    const show = this.#host.show;
    if (!show.showsRun('train')) {
      this.#send({ type: 'train-watched', generation }); // nobody watches: go on
      return;
    }
    if (genome !== this.#championShown) {
      if (show.runChampion('train', genome, this.#championNote())) this.#championShown = genome;
    } else {
      show.runNote('train', `${this.#championNote()} (unchanged)`);
    }
    this.#pacer.wait(generation, watchSteps(genome, this.#host.dt));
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
    ui.chartBox.hidden = this.#view.history.length === 0;
    ui.showRunBox.hidden = !(active && !this.#host.show.showsRun('train'));
    ui.resume.disabled = active || !this.#host.ownership.owner;
    ui.discard.disabled = !this.#host.ownership.owner;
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
          ? this.#pacer.waiting !== null
            ? `Watching generation ${this.#pacer.waiting}'s best brain before generation ${v.generation} (${v.generation} of ${v.generations} done).${this.#saver.note()}`
            : `Training generation ${v.generation} of ${v.generations} (lower fitness is better).${this.#saver.note()}${this.#host.show.showsRun('train') ? '' : ' The scene shows another creature.'}`
          : v.phase === 'stopped'
            ? `Stopped at generation ${v.generation} of ${v.generations}; the best brain so far swims the path.`
            : `Done: ${v.generations} generations, best fitness ${fmt(v.best, 3)}. Choose another path to see it follow that one.`;
  }
}
