// Step 2's training (stage 2): Train / Stop, watch mode, the figures,
// progress and chart, talking to the training coordinator
// (worker/train.worker.ts). The best brain so far swims the path in the scene
// while it shows the training: in watch mode each generation's best brain
// swims a full cycle before the next generation, otherwise a better one
// replaces the last at most every few seconds. Saved as it goes, like stage 1.
import { assertNever, errorText, type FromTrainCoordinator, type PoolFault, type TrainPhase, type TrainSettings, type ToTrainCoordinator } from '../shared/protocol';
import { parseWhole, RANGES } from './settings';
import { RunSaver, type Saving } from './saver';
import type { ShowController } from './show';
import { TRAINING_FORMAT, TRAINING_VERSION, openRunStore, parseSavedTraining, type SavedTraining } from './store';
import { GenerationChart, TRAIN_CHART, type TrainPoint } from './chart';
import { ChampionPacing, openSavedRun, RunParts, type RunHost } from './run-panel';
import { watchSteps } from './watch';
import { RunEstimate, type RunState } from './run-estimate';
import { element, fmt } from './dom';

/** What the panel needs from the page: a run's host, and the creature and path to train. */
export interface TrainHost extends RunHost<TrainSettings> {
  /** The creature to train (genome JSON) and the path (path JSON), or throws a one-line reason. */
  subject(): Promise<{ genome: string; path: string; name: string }>;
  /** Training finished or stopped with this champion: it is the creature to follow from now on. */
  trained(genome: string): void;
  /** Puts this path (path JSON) in the editor: a resumed training's. */
  showPath(path: string): void;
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

/**
 * The page's defaults, sized for a lesson: at most 2 minutes in 1 worker on a
 * 2-core laptop (README, "Following a path"; BENCHMARKS.md, "The page's
 * default runs"). The paper's budget (TRAIN_PAPER) is one click away.
 */
export const TRAIN_DEFAULTS: TrainSettings = { seed: 1, population: 20, generations: 10, steps: 600 };
/** The paper's stage 2: population 200, 100 generations of 1000 steps (the command line's defaults). */
export const TRAIN_PAPER: TrainSettings = { seed: 1, population: 200, generations: 100, steps: 1000 };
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
    status: element('train-status'),
    // Shared with stage 1: whichever runs last writes them.
    generation: element('generation'),
    generationsOf: element('generations'),
    best: element('best-fitness'),
    chartBox: element('train-chart-box'),
    showRunBox: element('train-show-run-box'),
    showRun: element<HTMLButtonElement>('train-show-run'),
  };
  readonly #chart: GenerationChart<TrainPoint>;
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
  readonly #parts: RunParts<ToTrainCoordinator, FromTrainCoordinator>;
  readonly #pacing = new ChampionPacing(CHAMPION_EVERY_MS, () => this.#championNow());
  readonly #estimate: RunEstimate;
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
  #name = '';

  constructor(host: TrainHost, workers: number) {
    this.#host = host;
    this.#workers = workers;
    this.#view.workers = workers;
    this.#chart = new GenerationChart(element('train-chart'), TRAIN_CHART);
    this.#saver = new RunSaver<SavedTraining>(
      'training',
      host.ownership,
      host.errors,
      (record) => {
        this.#view.stored = record.generation;
      },
      () => this.#render(),
    );
    this.#parts = new RunParts<ToTrainCoordinator, FromTrainCoordinator>(host, {
      stage: 'train',
      what: 'training',
      makeWorker: () => new Worker(new URL('../worker/train.worker.ts', import.meta.url), { type: 'module', name: 'train' }),
      onMessage: (msg) => this.#onMessage(msg),
      onLost: () => {
        this.#view.phase = 'idle';
        this.#render();
      },
      watch: (watch) => ({ type: 'train-watch', watch }),
      watched: (generation) => ({ type: 'train-watched', generation }),
      render: () => this.#render(),
    });
    const ui = this.#ui;
    const creature = element<HTMLSelectElement>('follow-creature');
    this.#estimate = new RunEstimate({
      stage: 'train',
      lesson: TRAIN_DEFAULTS,
      paper: TRAIN_PAPER,
      size: () => {
        try {
          const { population, generations, steps } = this.#settings();
          return { population, generations, steps };
        } catch {
          return null;
        }
      },
      fill: (size) => {
        ui.population.value = String(size.population);
        ui.generations.value = String(size.generations);
        ui.steps.value = String(size.steps);
      },
      workers: () => this.#workers,
      watching: () => this.#parts.watch.checked,
      kind: () => `train ${creature.value} ${JSON.stringify(host.extraSettings?.() ?? {})}`,
      subject: async () => {
        const settings = { ...this.#settings(), ...host.extraSettings?.() };
        const { genome, path } = await host.subject();
        return { settings: JSON.stringify(settings), genome, path };
      },
      inputs: [ui.fields, this.#parts.watch, creature],
    });
    ui.form.addEventListener('submit', (event) => {
      event.preventDefault();
      void this.#start();
    });
    ui.stop.addEventListener('click', () => this.#send({ type: 'train-stop' }));
    ui.resume.addEventListener('click', () => this.#resume());
    ui.discard.addEventListener('click', () => void this.#discard());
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
    this.#estimate.start();
  }

  async #open(): Promise<void> {
    await openSavedRun<SavedTraining>({
      open: () => openRunStore<SavedTraining>(indexedDB, 'stage2'),
      saver: this.#saver,
      errors: this.#host.errors,
      words: { one: 'training', many: 'Training' },
      idle: () => this.#view.phase === 'idle',
      parse: parseSavedTraining,
      offer: (saved) => this.#offerSaved(saved),
    });
  }

  /** Shows a saved training: its chart and figures; unfinished, it can be resumed. */
  #offerSaved(saved: SavedTraining): void {
    this.#offer = saved;
    this.#view.saved = { generation: saved.generation, done: saved.done };
    this.#ui.savedNote.textContent = saved.done
      ? `A finished training of ${saved.name} (${saved.generations} generations, seed ${saved.settings.seed}), saved in this browser.`
      : `Training of ${saved.name} saved in this browser after generation ${saved.generation} of ${saved.generations} (seed ${saved.settings.seed}, population ${saved.settings.population}).`;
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
    this.#send({ type: 'train-resume', state: saved.state, workers: this.#workers, watch: this.#parts.watch.checked });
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
      watch: this.#parts.watch.checked,
      watching: this.#parts.pacer.waiting,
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
    this.#send({ type: 'train-start', settings, genome: subject.genome, path: subject.path, workers: this.#workers, watch: this.#parts.watch.checked });
    this.#render();
  }

  /** The page's side of a run starting (new or resumed). */
  #begin(settings: TrainSettings, subject: { genome: string; path: string; name: string }, champion: string | null): void {
    this.#subject = { settings, ...subject };
    this.#view.stored = null; // nothing of this run is stored yet
    this.#name = subject.name;
    this.#champion = champion;
    Object.assign(this.#view, { phase: 'running', generation: 0, generations: settings.generations, best: null });
    this.#parts.progress(0, settings.population);
    // The creature as it is (or its best brain so far) swims the path until a trained brain comes.
    this.#parts.pacer.reset();
    this.#championShown = champion ?? subject.genome;
    this.#host.show.runStarted('train', this.#championShown, champion !== null ? `${subject.name} with its best brain so far, resuming.` : `${subject.name} on the path, before training.`);
    this.#pacing.shown();
    this.#asked.clear();
    this.#current = { generation: 0, evaluated: 0 };
    this.#startedAt = performance.now();
    this.#endedAt = null;
  }

  /** A test's hook: pool worker `worker` dies or hangs on its next batch. */
  fault(worker: number, fault: PoolFault): void {
    this.#parts.fault(worker, fault);
  }

  #send(msg: ToTrainCoordinator): void {
    this.#parts.send(msg);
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
        this.#parts.progress(msg.evaluated, msg.toEvaluate);
        this.#save(msg.phase, msg.state, msg.generation, msg.generations, msg.history, msg.champion);
        const changed = msg.champion !== null && msg.champion !== this.#champion;
        if (msg.champion !== null) this.#champion = msg.champion;
        if (msg.phase === 'running' && this.#parts.watch.checked && msg.generation > 0 && this.#champion !== null) {
          this.#watchChampion(msg.generation - 1, this.#champion);
        } else if (changed) {
          this.#pacing.queue();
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
        // A batch's progress that arrives after the run stopped is of a generation that never ended.
        if (msg.run < this.#run || this.#view.phase !== 'running') return;
        this.#view.generation = msg.generation;
        this.#view.workers = msg.workers;
        this.#host.setWorkers(msg.workers);
        this.#count(msg.generation, msg.evaluated, msg.toEvaluate);
        this.#parts.progress(msg.evaluated, msg.toEvaluate);
        this.#ui.generation.textContent = String(msg.generation);
        this.#estimate.show(this.#runState());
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

  #championNote(): string {
    return `${this.#name} with its best brain so far (after generation ${this.#view.generation} of ${this.#view.generations}, best fitness ${fmt(this.#view.best, 3)}).`;
  }

  #championNow(): void {
    this.#pacing.cancel();
    const c = this.#champion;
    if (c === null) return;
    this.#pacing.shown();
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
    this.#parts.pacer.wait(generation, watchSteps(genome, this.#host.dt));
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
          ? this.#parts.pacer.waiting !== null
            ? `Watching generation ${this.#parts.pacer.waiting + 1}'s best brain before generation ${v.generation + 1} (${v.generation} of ${v.generations} done).${this.#saver.note()}`
            : `Training generation ${Math.min(v.generation + 1, v.generations)} of ${v.generations} (${v.generation} done; lower fitness is better).${this.#saver.note()}${this.#host.show.showsRun('train') ? '' : ' The scene shows another creature.'}`
          : v.phase === 'stopped'
            ? `Stopped after generation ${v.generation} of ${v.generations}; the best brain so far swims the path.`
            : `Done: ${v.generations} generations, best fitness ${fmt(v.best, 3)}. Choose another path to see it follow that one.`;
    this.#estimate.show(this.#runState());
  }

  /** Where the run stands, for the estimate of its time. */
  #runState(): RunState {
    const v = this.#view;
    const phase = v.phase === 'idle' ? 'idle' : v.phase === 'running' ? 'running' : 'ended';
    const done = v.phase === 'done' ? v.generations : v.generation + this.#parts.share;
    return { phase, clock: this.#parts.pacer.waiting !== null ? 'watch' : 'busy', done, size: phase === 'idle' ? null : (this.#subject?.settings ?? null) };
  }
}
