// Where a run is kept between visits: one record per stage in IndexedDB,
// written after every generation (and on pause), read back on load to offer a
// resume. Each write is one IndexedDB transaction, so a tab that crashes
// between generations leaves the last finished generation's record whole.
// `parseSavedRun` and `parseSavedTraining` check a record before the page
// trusts it (tests/web).
import { errorText, type EvolveSettings, type TrainSettings } from '../shared/protocol';
import { ChampionRecord, type ChampionEntry } from './champions';

export const RUN_FORMAT = 'evoswim-run';
export const RUN_VERSION = 1;

/** One generation of `history` as the chart and the page use it. */
export interface HistoryPoint {
  generation: number;
  best: number;
  mean: number;
  evaluated: number;
}

export interface SavedRun {
  format: typeof RUN_FORMAT;
  version: typeof RUN_VERSION;
  /** What the form showed (for a new run with the same settings). */
  settings: EvolveSettings;
  /** `Evolution.state_json()`: everything needed to go on. */
  state: string;
  generation: number;
  generations: number;
  done: boolean;
  /** `history_json()`, for the chart. */
  history: string;
  /** The best genome so far (JSON with provenance), or null before the first generation ends. */
  champion: string | null;
  /** Its fitness, or null. */
  best: number | null;
  /** Each generation's champion, one entry per change (champions.ts); absent in records saved before the slider. */
  champions?: ChampionEntry[];
  savedAt: string;
}

/** Whether an IndexedDB failure is the browser's storage being full (or over this site's quota). */
export function isQuotaError(e: unknown): boolean {
  const name = (e as { name?: unknown } | null)?.name;
  return name === 'QuotaExceededError' || /quota/i.test(errorText(e));
}

function fail(field: string, message: string): never {
  throw new Error(`saved run: ${field}: ${message}`);
}

function wholeNumber(value: unknown, field: string, min = 0): number {
  if (typeof value !== 'number' || !Number.isSafeInteger(value) || value < min) fail(field, `${JSON.stringify(value)} is not a whole number >= ${min}`);
  return value;
}

/** The history points of `history_json()` text; throws naming the bad entry. */
export function parseHistory(text: string, field = 'history'): HistoryPoint[] {
  let raw: unknown;
  try {
    raw = JSON.parse(text);
  } catch {
    fail(field, 'is not JSON');
  }
  if (!Array.isArray(raw)) fail(field, 'is not an array');
  return raw.map((h: unknown, i) => {
    const o = (typeof h === 'object' && h !== null ? h : {}) as Record<string, unknown>;
    const at = `${field}[${i}]`;
    for (const k of ['best', 'mean'] as const) if (typeof o[k] !== 'number' || !Number.isFinite(o[k])) fail(`${at}.${k}`, 'is not a finite number');
    return {
      generation: wholeNumber(o.generation, `${at}.generation`),
      best: o.best as number,
      mean: o.mean as number,
      evaluated: wholeNumber(o.evaluated, `${at}.evaluated`),
    };
  });
}

/**
 * Checks a record read from IndexedDB; throws one line naming the first bad field.
 * The state itself is checked by the core when the run is resumed.
 */
export function parseSavedRun(value: unknown): SavedRun {
  if (typeof value !== 'object' || value === null || Array.isArray(value)) fail('record', 'is not an object');
  const r = value as Record<string, unknown>;
  if (r.format !== RUN_FORMAT) fail('format', `${JSON.stringify(r.format)} is not "${RUN_FORMAT}"`);
  if (r.version !== RUN_VERSION) fail('version', `${JSON.stringify(r.version)} is not ${RUN_VERSION}`);
  const s = (typeof r.settings === 'object' && r.settings !== null ? r.settings : fail('settings', 'is not an object')) as Record<string, unknown>;
  const settings: EvolveSettings = {
    seed: wholeNumber(s.seed, 'settings.seed'),
    population: wholeNumber(s.population, 'settings.population', 2),
    generations: wholeNumber(s.generations, 'settings.generations', 1),
    steps: wholeNumber(s.steps, 'settings.steps', 1),
    phase_shift: typeof s.phase_shift === 'boolean' ? s.phase_shift : fail('settings.phase_shift', 'is not true or false'),
  };
  if (typeof r.state !== 'string' || r.state === '') fail('state', 'is not a non-empty string');
  const generation = wholeNumber(r.generation, 'generation');
  const generations = wholeNumber(r.generations, 'generations', 1);
  if (generation > generations) fail('generation', `${generation} is past generations (${generations})`);
  if (typeof r.done !== 'boolean') fail('done', 'is not true or false');
  if (typeof r.history !== 'string') fail('history', 'is not a string');
  const history = parseHistory(r.history);
  if (history.length !== generation) fail('history', `has ${history.length} generations, not ${generation}`);
  if (r.champion !== null && typeof r.champion !== 'string') fail('champion', 'is not a string or null');
  if (r.best !== null && (typeof r.best !== 'number' || !Number.isFinite(r.best))) fail('best', 'is not a finite number or null');
  if (typeof r.savedAt !== 'string') fail('savedAt', 'is not a string');
  let champions: ChampionEntry[] | undefined;
  try {
    champions = r.champions === undefined ? undefined : ChampionRecord.from(r.champions, generation).toJSON();
  } catch (e) {
    fail('champions', errorText(e).replace(/^champions/, ''));
  }
  return {
    format: RUN_FORMAT,
    version: RUN_VERSION,
    settings,
    state: r.state,
    generation,
    generations,
    done: r.done,
    history: r.history,
    champion: r.champion as string | null,
    best: r.best as number | null,
    ...(champions ? { champions } : {}),
    savedAt: r.savedAt,
  };
}

export const TRAINING_FORMAT = 'evoswim-training';
export const TRAINING_VERSION = 1;

/** A stage-2 run as saved. */
export interface SavedTraining {
  format: typeof TRAINING_FORMAT;
  version: typeof TRAINING_VERSION;
  settings: TrainSettings;
  /** `Training.state_json()`: the creature, the path and the population, everything needed to go on. */
  state: string;
  generation: number;
  generations: number;
  done: boolean;
  /** `history_json()`, for the chart. */
  history: string;
  /** The creature with the best brain so far, or null. */
  champion: string | null;
  /** The creature trained (genome JSON) and what the page called it. */
  genome: string;
  name: string;
  /** The path trained on (path JSON). */
  path: string;
  savedAt: string;
}

/** Checks a stage-2 record read from IndexedDB; throws one line naming the first bad field. */
export function parseSavedTraining(value: unknown): SavedTraining {
  const failT = (field: string, message: string): never => {
    throw new Error(`saved training: ${field}: ${message}`);
  };
  if (typeof value !== 'object' || value === null || Array.isArray(value)) failT('record', 'is not an object');
  const r = value as Record<string, unknown>;
  if (r.format !== TRAINING_FORMAT) failT('format', `${JSON.stringify(r.format)} is not "${TRAINING_FORMAT}"`);
  if (r.version !== TRAINING_VERSION) failT('version', `${JSON.stringify(r.version)} is not ${TRAINING_VERSION}`);
  if (typeof r.settings !== 'object' || r.settings === null || Array.isArray(r.settings)) failT('settings', 'is not an object');
  const s = r.settings as Record<string, unknown>;
  const whole = (v: unknown, field: string, min: number): number => {
    if (typeof v !== 'number' || !Number.isSafeInteger(v) || v < min) failT(field, `${JSON.stringify(v)} is not a whole number >= ${min}`);
    return v as number;
  };
  const settings = {
    ...(s as object),
    seed: whole(s.seed, 'settings.seed', 0),
    population: whole(s.population, 'settings.population', 2),
    generations: whole(s.generations, 'settings.generations', 1),
    steps: whole(s.steps, 'settings.steps', 1),
  } as TrainSettings;
  for (const k of ['state', 'genome', 'path'] as const) if (typeof r[k] !== 'string' || r[k] === '') failT(k, 'is not a non-empty string');
  const generation = whole(r.generation, 'generation', 0);
  const generations = whole(r.generations, 'generations', 1);
  if (generation > generations) failT('generation', `${generation} is past generations (${generations})`);
  if (typeof r.done !== 'boolean') failT('done', 'is not true or false');
  if (typeof r.history !== 'string') failT('history', 'is not a string');
  let history: unknown;
  try {
    history = JSON.parse(r.history as string);
  } catch {
    failT('history', 'is not JSON');
  }
  if (!Array.isArray(history) || history.length !== generation) failT('history', `does not hold ${generation} generations`);
  if (r.champion !== null && typeof r.champion !== 'string') failT('champion', 'is not a string or null');
  if (typeof r.name !== 'string') failT('name', 'is not a string');
  if (typeof r.savedAt !== 'string') failT('savedAt', 'is not a string');
  return {
    format: TRAINING_FORMAT,
    version: TRAINING_VERSION,
    settings,
    state: r.state as string,
    generation,
    generations,
    done: r.done as boolean,
    history: r.history as string,
    champion: r.champion as string | null,
    genome: r.genome as string,
    name: r.name as string,
    path: r.path as string,
    savedAt: r.savedAt as string,
  };
}

/** The one saved run of a stage. */
export interface RunStore<T = SavedRun> {
  /** The record as stored (check it with `parseSavedRun` / `parseSavedTraining`), or undefined. */
  load(): Promise<unknown>;
  save(run: T): Promise<void>;
  clear(): Promise<void>;
}

const DB_NAME = 'evoswim';
const DB_VERSION = 1;
const STORE = 'runs';
/** The record of each stage. */
export type RunKey = 'stage1' | 'stage2';

function request<T>(req: IDBRequest<T>): Promise<T> {
  return new Promise((resolve, reject) => {
    req.onsuccess = () => resolve(req.result);
    req.onerror = () => reject(req.error ?? new Error('IndexedDB request failed'));
  });
}

/** Opens (creating on first use) the page's IndexedDB database, for the record of stage `key`. */
export async function openRunStore<T = SavedRun>(factory: IDBFactory = indexedDB, key: RunKey = 'stage1'): Promise<RunStore<T>> {
  const open = factory.open(DB_NAME, DB_VERSION);
  open.onupgradeneeded = () => {
    if (!open.result.objectStoreNames.contains(STORE)) open.result.createObjectStore(STORE);
  };
  const db = await new Promise<IDBDatabase>((resolve, reject) => {
    open.onsuccess = () => resolve(open.result);
    open.onerror = () => reject(open.error ?? new Error('IndexedDB could not be opened'));
    open.onblocked = () => reject(new Error('IndexedDB is blocked by another tab'));
  });
  const tx = (mode: IDBTransactionMode) => db.transaction(STORE, mode).objectStore(STORE);
  const done = (t: IDBTransaction) =>
    new Promise<void>((resolve, reject) => {
      t.oncomplete = () => resolve();
      t.onerror = () => reject(t.error ?? new Error('IndexedDB write failed'));
      t.onabort = () => reject(t.error ?? new Error('IndexedDB write aborted'));
    });
  return {
    load: () => request(tx('readonly').get(key)) as Promise<unknown>,
    save: async (run) => {
      const store = tx('readwrite');
      store.put(run, key);
      await done(store.transaction);
    },
    clear: async () => {
      const store = tx('readwrite');
      store.delete(key);
      await done(store.transaction);
    },
  };
}

/**
 * Writes the newest of the records given to `store`, one write at a time: a
 * record that comes while one is being written waits, and is replaced by any
 * newer one (only the last generation matters). `failed` hears of errors.
 */
export class LatestWriter<T> {
  readonly #store: RunStore<T>;
  readonly #failed: (e: unknown) => void;
  readonly #written: (record: T) => void;
  #next: { record: T; then: (() => void) | undefined } | null = null;
  #writing: Promise<void> | null = null;

  /** `written` hears of each record once it is stored. */
  constructor(store: RunStore<T>, failed: (e: unknown) => void, written: (record: T) => void = () => {}) {
    this.#store = store;
    this.#failed = failed;
    this.#written = written;
  }

  /** Writes `record` unless a newer one comes first; `then` runs once it is stored. */
  write(record: T, then?: () => void): void {
    this.#next = { record, then };
    this.#writing ??= this.#drain();
  }

  /** Forgets the record waiting to be written, waits for the one being written, then empties the store. */
  async clear(): Promise<void> {
    this.#next = null;
    await this.#writing;
    await this.#store.clear();
  }

  /** Resolves once everything given has been written (or failed). */
  async settled(): Promise<void> {
    await this.#writing;
  }

  async #drain(): Promise<void> {
    try {
      for (let n = this.#next; n !== null; n = this.#next) {
        this.#next = null;
        try {
          await this.#store.save(n.record);
          this.#written(n.record);
          n.then?.();
        } catch (e) {
          this.#failed(e);
        }
      }
    } finally {
      this.#writing = null;
    }
  }
}
