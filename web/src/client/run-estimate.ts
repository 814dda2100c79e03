// What each stage's panel says about time: before a run, about how long it
// will take on this machine (from the last run's pace, else from a short timed
// evaluation in a pace worker); during one, the time left at its own pace so
// far; after it, how long it took. And the one-click switch between the
// lesson's run size and the paper's budget, each with its time. The
// arithmetic is estimate.ts; this is its wiring to the panel's elements
// (`<stage>-estimate`, `<stage>-budget`) and to the pace worker.
import { errorText, type FromPace, type PaceMeasureMessage } from '../shared/protocol';
import {
  estimateDetail,
  estimateSeconds,
  estimateText,
  formatDuration,
  paceOfRun,
  PaceStore,
  RecentPace,
  RunClock,
  secondsLeft,
  timeLeftText,
  tookText,
  type ClockState,
  type Pace,
  type RunSize,
} from './estimate';
import { WATCH_MIN_SECONDS } from './watch';
import { element } from './dom';

/** Steps each timed evaluation simulates at most (fewer when the run's are fewer). */
const PROBE_STEPS = 200;
/** A run's pace is kept only after this much evaluating (a shorter one is mostly its start-up). */
const KEEP_AFTER_SECONDS = 1;
/** A measurement that fails (the creature or path not loaded yet) is tried this many times, this far apart. */
const MEASURE_TRIES = 3;
const RETRY_MS = 2000;

/** What a stage gives its estimate. */
export interface RunEstimateSpec {
  stage: 'evolve' | 'train';
  /** The sizes the lesson starts with, and the paper's. */
  lesson: RunSize;
  paper: RunSize;
  /** The size the form's fields hold now, or null while one is not a whole number in range. */
  size(): RunSize | null;
  /** Puts `size` in the form's fields. */
  fill(size: RunSize): void;
  /** Evaluation workers a run here uses. */
  workers(): number;
  /** The watch box is ticked. */
  watching(): boolean;
  /** What the pace depends on besides the size (the physics; stage 2's creature): a kept pace is used only for the same. */
  kind(): string;
  /** The run to time: its settings JSON and (stage 2) creature and path; throws a one-line reason. */
  subject(): Promise<{ settings: string; genome?: string; path?: string }>;
  /** Elements whose changes change the estimate (the fields, the watch box, stage 2's creature). */
  inputs: HTMLElement[];
}

/** Where a run stands, as the panel tells it at every render. */
export interface RunState {
  phase: 'idle' | 'running' | 'ended';
  /** What the run is doing now (evaluating, holding for a watched champion, or neither: paused). */
  clock: ClockState;
  /** Generations done, a fraction for the one under way. */
  done: number;
  /** The run's own size (null while idle: the fields'). */
  size: RunSize | null;
}

/** The page's measurements, one after another: two at once would each slow the other. */
let measurements: Promise<void> = Promise.resolve();

function sameSize(a: RunSize | null, b: RunSize): boolean {
  return a !== null && a.population === b.population && a.generations === b.generations && a.steps === b.steps;
}

function storage(): Storage | null {
  try {
    return globalThis.localStorage ?? null;
  } catch {
    return null;
  }
}

/** Sends `msg` to a new pace worker and ends the worker once it answers. */
function timeInWorker(msg: PaceMeasureMessage): Promise<FromPace> {
  return new Promise((resolve) => {
    let worker: Worker;
    try {
      worker = new Worker(new URL('../worker/pace.worker.ts', import.meta.url), { type: 'module', name: 'pace' });
    } catch (e) {
      resolve({ type: 'pace-error', id: msg.id, message: errorText(e) });
      return;
    }
    worker.onmessage = (event: MessageEvent<FromPace>) => {
      if (event.data.id !== msg.id) return;
      worker.terminate();
      resolve(event.data);
    };
    worker.onerror = (event) => {
      event.preventDefault();
      worker.terminate();
      resolve({ type: 'pace-error', id: msg.id, message: event.message || 'the pace worker failed' });
    };
    worker.postMessage(msg);
  });
}

export class RunEstimate {
  readonly #spec: RunEstimateSpec;
  readonly #line: HTMLElement;
  readonly #budget: HTMLButtonElement;
  readonly #store = new PaceStore(storage());
  readonly #clock = new RunClock();
  readonly #recent = new RecentPace();
  /** Paces measured in this page, by kind. */
  readonly #measured = new Map<string, number>();
  /** The kind being measured now, or null. */
  #measuring: string | null = null;
  /** Kinds whose measurement failed, and how often. */
  #failed = new Map<string, number>();
  #ready = false;
  #probeId = 0;
  #state: RunState = { phase: 'idle', clock: 'off', done: 0, size: null };
  #doneAtStart = 0;
  /** The kind of the run under way, as it was when it started (stage 2's creature changes at its end). */
  #runKind = '';
  #startedAt = 0;
  #took: number | null = null;
  #ticker: ReturnType<typeof setInterval> | null = null;

  constructor(spec: RunEstimateSpec) {
    this.#spec = spec;
    this.#line = element(`${spec.stage}-estimate`);
    this.#budget = element<HTMLButtonElement>(`${spec.stage}-budget`);
    this.#budget.addEventListener('click', () => {
      spec.fill(sameSize(spec.size(), spec.paper) ? spec.lesson : spec.paper);
      this.#took = null;
      this.render();
    });
    const changed = () => {
      this.#took = null;
      this.#failed.clear(); // what failed may work now
      this.render();
    };
    for (const input of spec.inputs) {
      input.addEventListener('input', changed);
      input.addEventListener('change', changed);
    }
  }

  /** The page is ready: measuring may begin (not before, so that it does not slow the page's start). */
  start(): void {
    this.#ready = true;
    this.render();
  }

  /** The pace for the run about to start, or null (with `measure`, a measurement is then under way). */
  pace(measure = true): Pace | null {
    const kind = this.#spec.kind();
    const kept = this.#store.get(kind);
    if (kept !== null) return { secondsPerStep: kept, source: 'run' };
    const measured = this.#measured.get(kind);
    if (measured !== undefined) return { secondsPerStep: measured, source: 'probe' };
    if (this.#ready && measure) this.#measure(kind);
    return null;
  }

  /** Measures the pace of `kind` in a pace worker, once at a time; renders when it is known. */
  #measure(kind: string): void {
    if (this.#measuring !== null || (this.#failed.get(kind) ?? 0) >= MEASURE_TRIES) return;
    this.#measuring = kind;
    const size = this.#spec.size() ?? this.#spec.lesson;
    const id = ++this.#probeId;
    const done = (secondsPerStep: number | null, problem?: string) => {
      this.#measuring = null;
      if (secondsPerStep !== null) this.#measured.set(kind, secondsPerStep);
      else {
        const tries = (this.#failed.get(kind) ?? 0) + 1;
        this.#failed.set(kind, tries);
        this.#problem = problem ?? 'unknown error';
        // The creature or path may still be loading: try again soon, a few times.
        if (tries < MEASURE_TRIES) setTimeout(() => this.render(), RETRY_MS);
      }
      this.render();
    };
    const stage = this.#spec.stage;
    const measure = async (): Promise<void> => {
      let subject: Awaited<ReturnType<RunEstimateSpec['subject']>>;
      try {
        subject = await this.#spec.subject();
      } catch (e) {
        done(null, errorText(e));
        return;
      }
      const msg: PaceMeasureMessage = { type: 'pace-measure', id, stage, steps: Math.min(PROBE_STEPS, size.steps), ...subject };
      const answer = await timeInWorker(msg);
      if (answer.type === 'pace-measured') done(answer.secondsPerStep);
      else done(null, answer.message);
    };
    measurements = measurements.then(measure, measure);
  }

  #problem = '';

  /** The panel's state changed (or its fields did): the line and the budget button follow. */
  show(state: RunState): void {
    const was = this.#state.phase;
    const now = performance.now();
    if (state.phase === 'running' && was !== 'running') {
      this.#clock.reset();
      this.#recent.reset(state.done);
      this.#doneAtStart = state.done;
      this.#runKind = this.#spec.kind();
      this.#startedAt = now;
      this.#took = null;
      this.#ticker ??= setInterval(() => this.render(), 1000);
    }
    if (state.phase === 'running' || was === 'running') this.#clock.set(state.phase === 'running' ? state.clock : 'off', now);
    if (state.phase !== 'running' && was === 'running') {
      if (this.#ticker !== null) clearInterval(this.#ticker);
      this.#ticker = null;
      if (state.phase === 'ended') this.#ended(state, now);
    }
    this.#state = state;
    this.render();
  }

  /** A run ended here: its pace is kept for the next estimate, and the line says how long it took. */
  #ended(state: RunState, now: number): void {
    const { busySeconds } = this.#clock.read(now);
    const did = state.done - this.#doneAtStart;
    const size = state.size;
    if (size !== null && did > 0 && busySeconds >= KEEP_AFTER_SECONDS) {
      const pace = paceOfRun(busySeconds, this.#spec.workers(), did, size.population, size.steps);
      if (pace !== null) this.#store.put(this.#runKind, pace);
    }
    this.#took = (now - this.#startedAt) / 1000;
  }

  render(): void {
    const spec = this.#spec;
    const s = this.#state;
    const workers = spec.workers();
    let text: string;
    let title = '';
    if (s.phase === 'running') {
      const size = s.size ?? spec.size() ?? spec.lesson;
      const c = this.#clock.read(performance.now());
      this.#recent.note(s.done, c.busySeconds);
      // No measuring during a run: it would slow the run, and the run's own pace is better.
      const pace = this.pace(false);
      const perGeneration = pace === null ? null : estimateSeconds(pace.secondsPerStep, { ...size, generations: 1 }, workers);
      const left = secondsLeft(
        { generations: size.generations, done: s.done, doneAtStart: this.#doneAtStart, ...c, recent: this.#recent.at(s.done), watching: spec.watching(), watchMinSeconds: WATCH_MIN_SECONDS },
        perGeneration,
      );
      const fromRun = s.done > this.#doneAtStart && c.busySeconds > 0;
      text = timeLeftText(left, fromRun);
      title = `${fromRun ? 'At this run’s pace so far (over its last generations, once it has a few)' : 'From the measured pace, until the run has a pace of its own'}${spec.watching() ? ', with the watch holds still to come' : ''}`;
    } else {
      const size = spec.size();
      const pace = size === null ? null : this.pace();
      const failed = (this.#failed.get(spec.kind()) ?? 0) >= MEASURE_TRIES;
      const watch = spec.watching() ? WATCH_MIN_SECONDS : 0;
      const before =
        size === null
          ? 'The time shows once the sizes are whole numbers in range.'
          : failed && pace === null
            ? `The pace could not be measured (${this.#problem}).`
            : estimateText(pace, size, workers, watch);
      text = this.#took !== null ? `${tookText(this.#took, workers)} Next: ${before.replace(/^About/, 'about').replace(/^Under/, 'under')}` : before;
      title = size === null ? '' : estimateDetail(pace, size, workers, watch);
    }
    if (this.#line.textContent !== text) this.#line.textContent = text;
    if (this.#line.title !== title) this.#line.title = title;
    this.#renderBudget(workers);
  }

  #renderBudget(workers: number): void {
    const spec = this.#spec;
    const toLesson = sameSize(spec.size(), spec.paper);
    const target = toLesson ? spec.lesson : spec.paper;
    const pace = this.pace(false); // the line, rendered first, measures if need be
    const time = pace === null ? '' : `: ${formatDuration(estimateSeconds(pace.secondsPerStep, target, workers))}`;
    const label = toLesson ? `Lesson size${time}` : `Paper’s budget${time}`;
    if (this.#budget.textContent !== label) this.#budget.textContent = label;
    const title = `Puts ${toLesson ? 'the lesson’s size' : 'the paper’s budget'} in the form: population ${target.population}, ${target.generations} generations of ${target.steps} steps${pace === null ? '' : `, about ${formatDuration(estimateSeconds(pace.secondsPerStep, target, workers))} here with ${workers} worker${workers === 1 ? '' : 's'}`}`;
    if (this.#budget.title !== title) this.#budget.title = title;
    this.#budget.disabled = this.#state.phase === 'running';
  }
}
