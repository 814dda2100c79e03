// What the two stages' panels (evolve.ts, train.ts) share of a run: the page's
// host, the coordinator worker made on the first message, the watch box and
// its pacer, the progress bar, the pace at which better champions reach the
// scene, and opening the saved run. Each panel keeps only what differs: its
// settings, its figures, its messages and its words.
import { errorText, type PoolFault } from '../shared/protocol';
import type { ErrorSink } from './error-bar';
import type { RunOwnership } from './ownership';
import { startPageWorker } from './page-worker';
import type { RunSaver } from './saver';
import type { RunStage, ShowController } from './show';
import type { RunStore } from './store';
import { WatchPacer } from './watch';
import { element } from './dom';

/** What a stage's panel needs from the page. */
export interface RunHost<Settings> {
  errors: ErrorSink;
  /** What the scene shows, and the way to change it. */
  show: ShowController;
  /** Hears of every frame of the scene: the steps it advanced (watch mode counts them). */
  onStepped(listener: (steps: number) => void): void;
  /** Which tab keeps the saved runs. */
  ownership: RunOwnership;
  /** The `workers` figure. */
  setWorkers(n: number): void;
  /** The settings panel's part of a new run's settings (gui.ts). */
  extraSettings?(): Partial<Settings>;
  /** Simulated seconds per step of the scene. */
  dt: number;
}

/** A stage's side of the shared parts. */
export interface RunPartsSpec<To, From> {
  /** Also the prefix of the panel's ids: `<stage>-watch`, `<stage>-progress`, `<stage>-progress-text`. */
  stage: RunStage;
  /** The coordinator's name in errors: "evolution", "training". */
  what: string;
  /** Makes the coordinator (keeping the `new Worker(new URL(...))` the bundler looks for). */
  makeWorker(): Worker;
  onMessage(msg: From): void;
  /** The coordinator failed and was ended: a new one is made on the next message. */
  onLost(): void;
  /** The messages that tell the coordinator of the watch box and of a generation watched. */
  watch(on: boolean): To;
  watched(generation: number): To;
  /** Something the panel shows changed. */
  render(): void;
}

/** The coordinator, the watch box with its pacer, and the progress bar of one stage. */
export class RunParts<To, From> {
  readonly pacer: WatchPacer;
  readonly watch: HTMLInputElement;
  readonly #host: RunHost<unknown>;
  readonly #spec: RunPartsSpec<To, From>;
  readonly #progress: HTMLProgressElement;
  readonly #progressText: HTMLElement;
  #worker: Worker | null = null;

  constructor(host: RunHost<unknown>, spec: RunPartsSpec<To, From>) {
    this.#host = host;
    this.#spec = spec;
    this.watch = element<HTMLInputElement>(`${spec.stage}-watch`);
    this.#progress = element<HTMLProgressElement>(`${spec.stage}-progress`);
    this.#progressText = element(`${spec.stage}-progress-text`);
    const watch = new URLSearchParams(location.search).get('watch');
    if (watch !== null) this.watch.checked = !/^(0|false|off|no)$/i.test(watch);
    this.pacer = new WatchPacer((generation) => {
      this.send(spec.watched(generation));
      spec.render();
    });
    host.onStepped((steps) => {
      if (host.show.showsRun(spec.stage)) this.pacer.stepped(steps);
    });
    host.show.onChange(() => {
      // Nobody watches the run while the scene shows something else: it need not wait.
      if (!host.show.showsRun(spec.stage)) this.pacer.release();
      spec.render();
    });
    this.watch.addEventListener('change', () => {
      if (!this.watch.checked) this.pacer.release();
      if (this.#worker) this.send(spec.watch(this.watch.checked));
      spec.render();
    });
  }

  /** Sends `msg` to the coordinator, making it first if there is none. */
  send(msg: To | { type: 'pool-fault'; worker: number; fault: PoolFault }): void {
    const worker = this.#worker ?? this.#make();
    worker?.postMessage(msg);
  }

  /** A test's hook: pool worker `worker` dies or hangs on its next batch. */
  fault(worker: number, fault: PoolFault): void {
    if (this.#worker) this.send({ type: 'pool-fault', worker, fault });
  }

  /** The share of the generation under way that is evaluated (0 to 1), as last shown. */
  get share(): number {
    return this.#progress.max > 0 ? Math.min(1, this.#progress.value / this.#progress.max) : 0;
  }

  /** `evaluated` of `toEvaluate` of the generation under way. */
  progress(evaluated: number, toEvaluate: number): void {
    this.#progress.max = Math.max(1, toEvaluate);
    this.#progress.value = evaluated;
    this.#progressText.textContent = `${evaluated} / ${toEvaluate}`;
  }

  #make(): Worker | null {
    const spec = this.#spec;
    const worker = startPageWorker<From>(
      spec.what,
      () => spec.makeWorker(),
      (message) => this.#host.errors.show(spec.stage, message),
      (msg) => spec.onMessage(msg),
      () => {
        this.#worker = null;
        spec.onLost();
      },
    );
    if (worker) this.#worker = worker;
    return worker;
  }
}

/**
 * How often a better champion replaces the one on show while the run goes on:
 * `show` is called at once if `everyMs` have passed since the last showing,
 * otherwise once they have.
 */
export class ChampionPacing {
  readonly #everyMs: number;
  readonly #show: () => void;
  #shownAt = -Infinity;
  #timer: ReturnType<typeof setTimeout> | null = null;

  constructor(everyMs: number, show: () => void) {
    this.#everyMs = everyMs;
    this.#show = show;
  }

  /** Shows now, or when the pace allows. */
  queue(): void {
    const wait = this.#shownAt + this.#everyMs - performance.now();
    if (wait <= 0) this.#show();
    else this.#timer ??= setTimeout(() => this.#show(), wait);
  }

  /** A champion was shown now (the pace counts from here); a showing still queued is cancelled. */
  shown(): void {
    this.cancel();
    this.#shownAt = performance.now();
  }

  /** Cancels a showing still queued. */
  cancel(): void {
    if (this.#timer !== null) clearTimeout(this.#timer);
    this.#timer = null;
  }
}

/** The words of a stage's saved record in messages: "run" / "Runs", "training" / "Training". */
export interface SavedWords {
  one: string;
  many: string;
}

/**
 * Opens the stage's store for `saver` and, while `idle()`, offers the record it
 * holds (`offer`). IndexedDB missing: the run works without saving, said once.
 * A record that does not `parse` is discarded, and the page says so.
 */
export async function openSavedRun<T>(o: {
  open(): Promise<RunStore<T>>;
  saver: RunSaver<T>;
  errors: ErrorSink;
  words: SavedWords;
  idle(): boolean;
  parse(record: unknown): T;
  offer(saved: T): void;
}): Promise<void> {
  let store: RunStore<T>;
  try {
    store = await o.open();
  } catch (e) {
    o.errors.show('storage', `${o.words.many} will not be saved: IndexedDB is not available (${errorText(e)})`);
    o.saver.attach(null);
    return;
  }
  o.saver.attach(store);
  if (!o.idle()) return; // this tab's own run is saved from now on
  let record: unknown;
  try {
    record = await store.load();
  } catch (e) {
    o.errors.show('storage', `Could not read the saved ${o.words.one}: ${errorText(e)}`);
    return;
  }
  if (record === undefined || !o.idle()) return;
  let saved: T;
  try {
    saved = o.parse(record);
  } catch (e) {
    o.errors.show('storage', `The saved ${o.words.one} in this browser is unreadable and was discarded (${errorText(e)})`);
    await store.clear().catch(() => {});
    return;
  }
  o.offer(saved);
}
