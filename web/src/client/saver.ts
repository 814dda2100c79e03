// Saving a stage's run as it goes, for both panels (evolve.ts, train.ts): the
// newest record only (store.ts's LatestWriter), and only while this tab owns
// the saved runs (ownership.ts). When the browser's storage is full the run
// goes on and the page says, once, that it can no longer save; other failures
// are reported as they come and the next generation tries again.
import { errorText } from '../shared/protocol';
import type { ErrorSink } from './error-bar';
import type { RunOwnership } from './ownership';
import { isQuotaError, LatestWriter, type RunStore } from './store';

/** Why a run is saved or not (what the tests and the status lines read). */
export type Saving = 'saving' | 'elsewhere' | 'full' | 'unavailable';

export class RunSaver<T> {
  readonly #errors: ErrorSink;
  readonly #what: string;
  readonly #ownership: RunOwnership;
  #writer: LatestWriter<T> | null = null;
  #full = false;
  readonly #written: (record: T) => void;
  readonly #changed: () => void;

  /** `what`: "run" or "training", in messages; `written` hears of each record stored; `changed` of a change of `saving`. */
  constructor(what: string, ownership: RunOwnership, errors: ErrorSink, written: (record: T) => void = () => {}, changed: () => void = () => {}) {
    this.#what = what;
    this.#ownership = ownership;
    this.#errors = errors;
    this.#written = written;
    this.#changed = changed;
  }

  /** The store to write to (null: IndexedDB could not be opened). */
  attach(store: RunStore<T> | null): void {
    this.#writer = store
      ? new LatestWriter<T>(
          store,
          (e) => this.#failed(e),
          (record) => {
            this.#errors.clear('storage');
            this.#written(record);
          },
        )
      : null;
    this.#changed();
  }

  get saving(): Saving {
    if (this.#full) return 'full';
    if (!this.#ownership.owner) return 'elsewhere';
    return this.#writer ? 'saving' : 'unavailable';
  }

  /** Saves `record` (unless a newer one comes first); `then` once it is stored. Nothing while another tab owns the runs or storage is full. */
  write(record: T, then?: () => void): void {
    if (this.saving !== 'saving') return;
    this.#writer?.write(record, then);
  }

  /** Empties the store (a discard); not while another tab owns it. */
  async clear(): Promise<void> {
    if (!this.#ownership.owner) return;
    await this.#writer?.clear();
  }

  async settled(): Promise<void> {
    await this.#writer?.settled();
  }

  /** A short sentence for the status line when the run is not being saved, or ''. */
  note(): string {
    switch (this.saving) {
      case 'full':
        return ` Not saved: the browser's storage is full.`;
      case 'elsewhere':
        return ' Not saved: another evoswim tab keeps the saved runs.';
      case 'unavailable':
        return ' Not saved: this browser gives the page no storage.';
      default:
        return '';
    }
  }

  #failed(e: unknown): void {
    if (isQuotaError(e)) {
      if (!this.#full) {
        this.#full = true;
        this.#errors.show('storage', `The browser's storage is full: the ${this.#what} goes on, but this page can no longer save it (free some space, or export the genome)`);
        this.#changed();
      }
      return;
    }
    this.#errors.show('storage', `Could not save the ${this.#what}: ${errorText(e)}`);
  }
}
