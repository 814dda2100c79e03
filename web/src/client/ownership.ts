// Which tab keeps the saved runs. A student who opens the page twice must not
// have two tabs writing the same IndexedDB records over each other: the first
// tab takes a Web Lock and owns the saved runs (offers them, saves its runs);
// another tab says so, offers nothing and saves nothing, and waits in the
// lock's queue, so it takes over once the owner closes. Without Web Locks
// (an old browser) every tab owns them, as before.

export const LOCK_NAME = 'evoswim-saved-runs';

export type Ownership = 'owner' | 'elsewhere';

/** The part of `navigator.locks` used here (a test passes its own). */
export interface LockManagerLike {
  request(name: string, options: { ifAvailable?: boolean; mode?: 'exclusive' }, callback: (lock: unknown) => Promise<unknown> | unknown): Promise<unknown>;
}

export class RunOwnership {
  #state: Ownership | null = null;
  readonly #listeners: ((state: Ownership) => void)[] = [];
  readonly #ready: Promise<Ownership>;

  constructor(locks: LockManagerLike | undefined = typeof navigator !== 'undefined' ? (navigator.locks as LockManagerLike | undefined) : undefined) {
    this.#ready = this.#claim(locks);
  }

  /** Resolves to whether this tab owns the saved runs (once asked); `onChange` hears of a later take-over. */
  ready(): Promise<Ownership> {
    return this.#ready;
  }

  /** 'owner', 'elsewhere', or null before the lock has answered. */
  get state(): Ownership | null {
    return this.#state;
  }

  get owner(): boolean {
    return this.#state === 'owner';
  }

  onChange(listener: (state: Ownership) => void): void {
    this.#listeners.push(listener);
  }

  async #claim(locks: LockManagerLike | undefined): Promise<Ownership> {
    if (!locks) return this.#set('owner');
    // Held until the tab closes: the callback's promise never settles.
    const forever = () => new Promise<never>(() => {});
    let got: boolean;
    try {
      got = await new Promise<boolean>((resolve, reject) => {
        locks
          .request(LOCK_NAME, { ifAvailable: true }, (lock) => {
            resolve(lock !== null);
            return lock === null ? undefined : forever();
          })
          .catch(reject);
      });
    } catch {
      return this.#set('owner'); // locks refused (an opaque origin): behave as one tab
    }
    if (got) return this.#set('owner');
    // Queue for it: this tab takes over when the owner closes.
    void locks
      .request(LOCK_NAME, {}, () => {
        this.#set('owner');
        return forever();
      })
      .catch(() => {});
    return this.#set('elsewhere');
  }

  #set(state: Ownership): Ownership {
    const changed = this.#state !== null && this.#state !== state;
    this.#state = state;
    if (changed) for (const f of this.#listeners) f(state);
    return state;
  }
}
