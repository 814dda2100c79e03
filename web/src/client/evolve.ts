// Step 1's panel: Evolve / Pause, watch mode, the figures, the progress bar,
// the chart and the generation slider, talking to the coordinator worker
// (worker/evolve.worker.ts). Every snapshot the coordinator sends (each
// generation, a pause, the end) is saved to IndexedDB while this tab owns the
// saved runs, so a reload offers to resume. The run's champions are handed to
// the scene (show.ts) while it shows the run: in watch mode each generation's
// champion swims a full cycle before the next generation is evaluated (watch.ts),
// otherwise a better one replaces the last at most every few seconds. After a
// run (or paused) the slider replays the champion of any generation.
import { assertNever, errorText, type EvolvePhase, type EvolveSettings, type FromEvolveCoordinator, type ToEvolveCoordinator, type PoolFault, type MemoryFigures } from '../shared/protocol';
import { FITNESS_CHART, GenerationChart } from './chart';
import { ChampionRecord } from './champions';
import { RunSaver, type Saving } from './saver';
import { DEFAULT_SETTINGS, PAPER_SETTINGS, RANGES, parseWhole, settingsFromFields, settingsFromQuery, workerCount } from './settings';
import type { ShowController } from './show';
import { RUN_FORMAT, RUN_VERSION, openRunStore, parseHistory, parseSavedRun, type HistoryPoint, type SavedRun } from './store';
import { ChampionPacing, openSavedRun, RunParts, type RunHost } from './run-panel';
import { watchSteps } from './watch';
import { RunEstimate, type RunState } from './run-estimate';
import { element, fmt } from './dom';

/** What the panel needs from the page. */
export type PanelHost = RunHost<EvolveSettings>;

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
  /** Whether this tab saves its run, and if not why. */
  saving: Saving;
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
  /** Watch mode is on. */
  watch: boolean;
  /** In watch mode: the generation whose champion is being shown before the run goes on, or null. */
  watching: number | null;
  /** Generations with a champion to replay, and the one the slider shows (null: none chosen). */
  replay: { generations: number; first: number | null; shown: number | null; enabled: boolean };
  /** The scene shows this run's champions. */
  shown: boolean;
}

/** A new best creature replaces the one swimming at most this often while a run goes on (watch mode off). */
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

/** The generation a champion genome says it came from, or null. */
function bornIn(genome: string): number | null {
  try {
    const g = (JSON.parse(genome) as { provenance?: { generation?: unknown } }).provenance?.generation;
    return typeof g === 'number' ? g : null;
  } catch {
    return null;
  }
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
    chart: element('fitness-chart'),
    chartBox: element('evolve-chart-box'),
    status: element('evolve-status'),
    showRunBox: element('evolve-show-run-box'),
    showRun: element<HTMLButtonElement>('evolve-show-run'),
    replayBox: element('evolve-replay-box'),
    replay: element<HTMLInputElement>('evolve-replay'),
    replayValue: element('evolve-replay-value'),
  };
  readonly #chart: GenerationChart<HistoryPoint>;
  readonly #workers: number;
  readonly #saver: RunSaver<SavedRun>;
  readonly #parts: RunParts<ToEvolveCoordinator, FromEvolveCoordinator>;
  readonly #pacing = new ChampionPacing(CHAMPION_EVERY_MS, () => this.#championNow());
  readonly #record = new ChampionRecord();
  readonly #estimate: RunEstimate;
  /** A champion waiting for its turn in the scene (watch mode off). */
  #championWaiting: { genome: string; note: string } | null = null;
  /** The champion the scene shows of this run (so an unchanged one swims on). */
  #championShown: string | null = null;
  #offered: SavedRun | null = null;
  #view: Omit<EvolutionView, 'saving' | 'watch' | 'watching' | 'replay' | 'shown'>;
  #history: HistoryPoint[] = [];
  #champion: string | null = null;
  #settings: EvolveSettings = DEFAULT_SETTINGS;
  #startedAt = 0;
  #endedAt: number | null = null;
  #initialised = false;
  /** Resume was pressed: the offer waits for the coordinator's answer. */
  #resuming = false;
  /** Pause was pressed and the coordinator has not yet said it is pausing: the button answers at once. */
  #pauseAsked = false;
  /** The generation the slider shows, or null. */
  #replayed: number | null = null;
  readonly #query: URLSearchParams;

  constructor(host: PanelHost) {
    this.#host = host;
    this.#query = new URLSearchParams(location.search);
    const query = settingsFromQuery(location.search);
    if (query.errors.length) host.errors.show('url', query.errors.join('; '));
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
    this.#saver = new RunSaver<SavedRun>('run', host.ownership, host.errors, () => {}, () => this.#render());
    this.#parts = new RunParts<ToEvolveCoordinator, FromEvolveCoordinator>(host, {
      stage: 'evolve',
      what: 'evolution',
      makeWorker: () => new Worker(new URL('../worker/evolve.worker.ts', import.meta.url), { type: 'module', name: 'evolve' }),
      onMessage: (msg) => this.#onMessage(msg),
      onLost: () => {
        // A new one is made on the next Evolve or Resume.
        this.#view.phase = 'idle';
        this.#resuming = false;
        this.#pauseAsked = false;
        this.#render();
      },
      watch: (watch) => ({ type: 'evolve-watch', watch }),
      watched: (generation) => ({ type: 'evolve-watched', generation }),
      render: () => this.#render(),
    });
    this.#chart = new GenerationChart(this.#ui.chart, FITNESS_CHART);
    const ui = this.#ui;
    this.#estimate = new RunEstimate({
      stage: 'evolve',
      lesson: DEFAULT_SETTINGS,
      paper: PAPER_SETTINGS,
      size: () => {
        try {
          return { population: parseWhole(ui.population.value, 'population', RANGES.population), generations: parseWhole(ui.generations.value, 'generations', RANGES.generations), steps: parseWhole(ui.steps.value, 'steps', RANGES.steps) };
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
      kind: () => `evolve ${JSON.stringify(host.extraSettings?.() ?? {})}`,
      subject: async () => {
        // Read without the error line: Evolve says what is wrong when pressed.
        const settings = settingsFromFields({ seed: ui.seed.value, population: ui.population.value, generations: ui.generations.value, steps: ui.steps.value, phase_shift: ui.phaseShift.checked });
        return { settings: JSON.stringify({ ...settings, ...host.extraSettings?.() }) };
      },
      inputs: [ui.fields, this.#parts.watch],
    });
    ui.form.addEventListener('submit', (event) => {
      event.preventDefault();
      this.#start();
    });
    ui.pause.addEventListener('click', () => this.#togglePause());
    ui.resume.addEventListener('click', () => this.#resume());
    ui.discard.addEventListener('click', () => void this.#discard());
    ui.showRun.addEventListener('click', () => this.#showRun());
    ui.replay.addEventListener('input', () => this.#replay(Number(ui.replay.value)));
    host.ownership.onChange((state) => {
      if (state === 'owner') void this.#takeOver();
    });
    this.#render();
  }

  /** Opens IndexedDB and offers a saved run, if this tab owns the saved runs; the panel works (without saving) if that fails. */
  async init(): Promise<void> {
    const owner = (await this.#host.ownership.ready()) === 'owner';
    if (owner) await this.#open();
    this.#ready();
  }

  view(): EvolutionView {
    const end = this.#endedAt ?? performance.now();
    return {
      ...this.#view,
      seconds: this.#startedAt ? (end - this.#startedAt) / 1000 : 0,
      chartPoints: this.#chart.points,
      resumable: this.#offered !== null && !this.#offered.done,
      history: [...this.#history],
      champion: this.#champion,
      saving: this.#saver.saving,
      watch: this.#parts.watch.checked,
      watching: this.#parts.pacer.waiting,
      replay: { generations: this.#record.generations, first: this.#record.first, shown: this.#replayed, enabled: !this.#ui.replay.disabled && !this.#ui.replayBox.hidden },
      shown: this.#host.show.showsRun('evolve'),
    };
  }

  /** This tab has just become the keeper of the saved runs (the other tab closed). */
  async #takeOver(): Promise<void> {
    await this.#open();
    this.#render();
  }

  /** Opens the store and, while nothing runs here, offers its run. */
  async #open(): Promise<void> {
    await openSavedRun<SavedRun>({
      open: () => openRunStore(),
      saver: this.#saver,
      errors: this.#host.errors,
      words: { one: 'run', many: 'Runs' },
      idle: () => this.#view.phase === 'idle',
      parse: parseSavedRun,
      offer: (run) => {
        this.#offer(run);
        // The URL's settings still win in the form.
        if (this.#query.size > 0) this.#fill(this.#withQuery(this.#settings));
      },
    });
  }

  /** `base` with the settings the URL names (the URL wins over a saved run's). */
  #withQuery(base: EvolveSettings): EvolveSettings {
    return settingsFromQuery(this.#query.toString(), base).settings;
  }

  #ready(): void {
    this.#initialised = true;
    this.#render();
    this.#estimate.start();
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
    this.#champion = run.champion;
    this.#record.load(run.champions, run.generation);
    this.#ui.savedNote.textContent = run.done
      ? `A finished run of ${run.generations} generations (seed ${run.settings.seed}), saved in this browser.`
      : `A run saved in this browser after generation ${run.generation} of ${run.generations} (seed ${run.settings.seed}, population ${run.settings.population}).`;
    this.#ui.resume.hidden = run.done;
    this.#ui.saved.hidden = false;
    if (run.champion !== null) this.#host.show.swimSaved(run.champion, this.#championNote(run.champion, run.best, run.done ? 'finished run' : 'saved run'), { kind: 'checked' });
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
      this.#host.errors.show('evolve', `Settings: ${errorText(e)}`);
      return null;
    }
  }

  #start(): void {
    if (this.#view.phase === 'running' || this.#view.phase === 'pausing') return;
    const settings = this.#readSettings();
    if (!settings) return;
    this.#host.errors.clear('evolve');
    this.#hideOffer();
    this.#settings = settings;
    this.#reset(settings.generations);
    this.#startedAt = performance.now();
    this.#host.show.runStarted('evolve', null, 'Evolving: the first generation is being evaluated…');
    this.#send({ type: 'evolve-start', settings: { ...settings, ...this.#host.extraSettings?.() }, workers: this.#workers, watch: this.#parts.watch.checked });
  }

  #resume(): void {
    const run = this.#offered;
    if (!run || run.done) return;
    this.#host.errors.clear('evolve');
    this.#settings = run.settings;
    this.#startedAt = performance.now();
    this.#endedAt = null;
    this.#resuming = true;
    this.#replayed = null;
    this.#parts.pacer.reset();
    this.#championShown = null;
    this.#host.show.runStarted('evolve', run.champion, run.champion ? this.#championNote(run.champion, run.best, 'resuming') : `Resuming after generation ${run.generation}…`);
    this.#championShown = run.champion;
    this.#render();
    this.#ui.status.textContent = `Resuming after generation ${run.generation}…`;
    this.#send({ type: 'evolve-resume', state: run.state, workers: this.#workers, watch: this.#parts.watch.checked });
  }

  async #discard(): Promise<void> {
    this.#hideOffer();
    this.#reset(this.#settings.generations);
    this.#view.phase = 'idle';
    this.#view.saved = null;
    this.#render();
    try {
      await this.#saver.clear();
    } catch (e) {
      this.#host.errors.show('storage', `Could not discard the saved run: ${errorText(e)}`);
    }
  }

  #reset(generations: number): void {
    this.#history = [];
    this.#chart.setHistory([]);
    this.#champion = null;
    this.#championShown = null;
    this.#championWaiting = null;
    this.#pacing.cancel();
    this.#record.clear();
    this.#replayed = null;
    this.#parts.pacer.reset();
    this.#pauseAsked = false;
    this.#startedAt = 0;
    this.#endedAt = null;
    Object.assign(this.#view, { generation: 0, generations, best: null, evaluations: 0, saved: null });
    this.#parts.progress(0, 0);
  }

  #togglePause(): void {
    const phase = this.#view.phase;
    if (phase === 'running' && !this.#pauseAsked) {
      // The button answers now; the coordinator pauses once the evaluations in flight are back.
      this.#pauseAsked = true;
      this.#send({ type: 'evolve-pause' });
    } else if (phase === 'paused' || phase === 'pausing' || this.#pauseAsked) {
      this.#pauseAsked = false;
      this.#send({ type: 'evolve-continue' });
    }
    this.#render();
  }

  /** A test's hook: pool worker `worker` dies or hangs on its next batch. */
  fault(worker: number, fault: PoolFault): void {
    this.#parts.fault(worker, fault);
  }

  #send(msg: ToEvolveCoordinator): void {
    this.#parts.send(msg);
  }

  #onMessage(msg: FromEvolveCoordinator): void {
    switch (msg.type) {
      case 'evolve-snapshot': {
        if (this.#offered) this.#hideOffer(); // a resumed run is this page's now
        this.#resuming = false;
        if (msg.phase !== 'running') this.#pauseAsked = false;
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
        this.#parts.progress(msg.evaluated, msg.toEvaluate);
        if (msg.generation > 0) this.#record.record(msg.generation - 1, msg.champion);
        this.#champion = msg.champion;
        this.#newChampion(msg.generation - 1, msg.champion, best, msg.phase);
        if (msg.phase === 'done' && this.#endedAt === null) this.#endedAt = performance.now();
        if (msg.phase === 'done') this.#host.show.runEnded('evolve', msg.generation - 1);
        this.#saver.write(
          {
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
            champions: this.#record.toJSON(),
            savedAt: new Date().toISOString(),
          },
          () => {
            this.#view.saved = { generation: msg.generation, phase: msg.phase };
            this.#render();
          },
        );
        this.#render();
        return;
      }
      case 'evolve-progress':
        if (msg.phase !== 'running') this.#pauseAsked = false;
        this.#view.phase = msg.phase;
        this.#view.generation = msg.generation;
        this.#view.workers = msg.workers;
        this.#parts.progress(msg.evaluated, msg.toEvaluate);
        this.#render();
        return;
      case 'evolve-error': {
        this.#view.workers = msg.workers;
        if (msg.during === 'resume') this.#resuming = false;
        if (msg.during === 'start' || msg.during === 'resume') this.#host.show.runCancelled('evolve');
        const what = msg.during === 'resume' ? 'Could not resume the saved run' : msg.during === 'start' ? 'Could not start evolution' : 'Evolution';
        // A run refused at its start is refused for its settings: a later good check of them clears the line.
        this.#host.errors.show(msg.during === 'start' ? 'settings' : 'evolve', `${what}: ${msg.message}`);
        this.#render();
        return;
      }
      default:
        assertNever(msg);
    }
  }

  #championNote(genome: string, best: number | null, what: string): string {
    const g = bornIn(genome);
    return `Best so far (${what}): from generation ${g === null || g === undefined ? '?' : g + 1}, fitness ${fmt(best, 3)}.`;
  }

  /** The champion after generation `generation` (0-based; -1: none ended yet) arrived with a snapshot. */
  #newChampion(generation: number, genome: string | null, best: number | null, phase: EvolvePhase): void {
    const show = this.#host.show;
    const watching = this.#parts.watch.checked && phase === 'running' && generation >= 0;
    if (genome === null) return;
    const what = phase === 'done' ? 'finished run' : phase === 'paused' ? 'paused' : `generation ${generation + 1}`;
    const note = this.#championNote(genome, best, what);
    if (watching) {
      if (show.showsRun('evolve')) {
        if (genome !== this.#championShown) {
          this.#championShown = genome;
          show.runChampion('evolve', genome, note);
        } else {
          show.runNote('evolve', `${note} (unchanged)`);
        }
        this.#parts.pacer.wait(generation, watchSteps(genome, this.#host.dt));
      } else {
        this.#send({ type: 'evolve-watched', generation }); // nobody watches: go on
      }
      return;
    }
    if (genome === this.#championShown && phase === 'running') return;
    this.#championWaiting = { genome, note };
    // Paused or done: the best one swims now.
    if (phase !== 'running') {
      this.#championNow();
      return;
    }
    this.#pacing.queue();
  }

  /** Hands the waiting champion to the scene (if it shows the run). */
  #championNow(): void {
    this.#pacing.cancel();
    const c = this.#championWaiting;
    if (!c) return;
    this.#championWaiting = null;
    this.#pacing.shown();
    if (c.genome === this.#championShown) {
      this.#host.show.runNote('evolve', c.note);
      return;
    }
    if (this.#host.show.runChampion('evolve', c.genome, c.note)) this.#championShown = c.genome;
  }

  /** "Show the run's champion": the scene goes back to the run. */
  #showRun(): void {
    const c = this.#champion;
    this.#championShown = c;
    this.#host.show.runStarted('evolve', c, c ? this.#championNote(c, this.#view.best, 'evolving') : 'Evolving…');
    this.#render();
  }

  /** The slider: the champion after generation `g` swims. */
  #replay(g: number): void {
    const e = this.#record.at(g);
    if (!e) return;
    this.#replayed = g;
    const from = e.from === g ? '' : ` (champion since generation ${e.from + 1})`;
    this.#host.show.champion(e.genome, `The champion after generation ${g + 1}${from}, replayed.`, g);
    this.#render();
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
    const held = v.phase === 'pausing' || v.phase === 'paused' || this.#pauseAsked;
    const label = held ? 'Continue evolution' : 'Pause evolution';
    if (ui.pause.textContent !== label) ui.pause.textContent = label;
    ui.pause.setAttribute('aria-pressed', String(held));
    ui.resume.disabled = active || this.#resuming || !this.#host.ownership.owner;
    ui.discard.disabled = this.#resuming || !this.#host.ownership.owner;
    ui.chartBox.hidden = this.#history.length === 0;
    // A run under way that the scene does not show: offer to show it.
    ui.showRunBox.hidden = !(active && !this.#host.show.showsRun('evolve') && this.#champion !== null);
    // The slider: after a run, or while paused.
    const n = this.#record.generations;
    const replayable = n > 0 && !active;
    ui.replayBox.hidden = !replayable;
    ui.replay.disabled = !replayable;
    if (replayable) {
      ui.replay.min = String(this.#record.first ?? 0);
      ui.replay.max = String(n - 1);
      const value = this.#replayed ?? n - 1;
      if (ui.replay.value !== String(value)) ui.replay.value = String(value);
      ui.replayValue.textContent = String(value + 1);
      ui.replay.setAttribute('aria-valuetext', `generation ${value + 1} of ${n}`);
    }
    const status = this.#statusText();
    if (ui.status.textContent !== status) ui.status.textContent = status;
    this.#estimate.show(this.#runState());
  }

  /** Where the run stands, for the estimate of its time. */
  #runState(): RunState {
    const v = this.#view;
    const phase = v.phase === 'idle' ? 'idle' : v.phase === 'done' ? 'ended' : 'running';
    const clock = v.phase === 'paused' ? 'off' : this.#parts.pacer.waiting !== null ? 'watch' : 'busy';
    return { phase, clock, done: v.phase === 'done' ? v.generations : v.generation + this.#parts.share, size: phase === 'idle' ? null : this.#settings };
  }

  #statusText(): string {
    const v = this.#view;
    const saved = v.saved ? ` Saved after generation ${v.saved.generation}.` : '';
    const notSaved = v.phase === 'idle' ? '' : this.#saver.note();
    const elsewhere = this.#host.show.showsRun('evolve') ? '' : ' The scene shows another creature.';
    switch (v.phase) {
      case 'idle':
        if (this.#offered) return '';
        return `Press Evolve to run ${v.generations} generations in ${v.workers} worker${v.workers === 1 ? '' : 's'}.${this.#host.ownership.state === 'elsewhere' ? ' Another evoswim tab keeps the saved runs: runs here are not saved.' : ''}`;
      case 'running':
        if (this.#pauseAsked) return 'Pausing: waiting for the evaluations in flight…';
        if (this.#parts.pacer.waiting !== null) return `Watching generation ${this.#parts.pacer.waiting + 1}'s champion before generation ${v.generation + 1} is evaluated (${v.generation} of ${v.generations} done).${saved}${notSaved}`;
        return `Evaluating generation ${Math.min(v.generation + 1, v.generations)} of ${v.generations} (${v.generation} done).${saved}${notSaved}${elsewhere}`;
      case 'pausing':
        return 'Pausing: waiting for the evaluations in flight…';
      case 'paused':
        return `Paused after generation ${v.generation} of ${v.generations}.${saved}${notSaved}`;
      case 'done':
        return `Done: ${v.generations} generations, best fitness ${fmt(v.best, 3)}.${saved}${notSaved}${this.#record.generations > 0 ? ' Move the slider to replay any generation’s champion.' : ''}`;
      default:
        return assertNever(v.phase);
    }
  }
}
