// A second simulation worker that only builds creatures, to check a genome (and
// path) from a file or a link with the wasm validator before the scene's worker
// gets it: the scene's worker drops its creature when a load begins, so a bad
// file checked there would stop the creature shown. Started on first use.
import { errorText, type FromWorker, type ToWorker } from '../shared/protocol';

/** A check that has not answered in this long is given up (the worker is restarted). */
const CHECK_TIMEOUT_MS = 30_000;

type Check = Extract<ToWorker, { type: 'load' | 'follow' }>;

export class GenomeChecker {
  #worker: Worker | null = null;
  #queue: Promise<void> = Promise.resolve();
  #pending: { resolve(): void; reject(e: Error): void } | null = null;

  /** Resolves when the wasm core builds the creature (on the path); rejects with its one-line message. */
  check(msg: Check): Promise<void> {
    const run = this.#queue.then(() => this.#one(msg));
    this.#queue = run.catch(() => {});
    return run;
  }

  #start(): Worker {
    if (this.#worker) return this.#worker;
    const w = new Worker(new URL('../worker/sim.worker.ts', import.meta.url), { type: 'module', name: 'check' });
    w.onmessage = (event: MessageEvent<FromWorker>) => {
      const p = this.#pending;
      if (!p) return;
      const m = event.data;
      if (m.type === 'loaded') p.resolve();
      else if (m.type === 'error') p.reject(new Error(m.message));
    };
    w.onerror = (event) => {
      event.preventDefault();
      this.#fail(new Error(`the checking worker failed: ${event.message || 'could not start'}`));
    };
    this.#worker = w;
    return w;
  }

  #fail(e: Error): void {
    this.#worker?.terminate();
    this.#worker = null;
    const p = this.#pending;
    this.#pending = null;
    p?.reject(e);
  }

  #one(msg: Check): Promise<void> {
    return new Promise<void>((resolve, reject) => {
      const timer = setTimeout(() => this.#fail(new Error('the check took too long and was stopped')), CHECK_TIMEOUT_MS);
      this.#pending = {
        resolve: () => {
          clearTimeout(timer);
          this.#pending = null;
          resolve();
        },
        reject: (e) => {
          clearTimeout(timer);
          this.#pending = null;
          reject(e);
        },
      };
      try {
        this.#start().postMessage(msg);
      } catch (e) {
        this.#fail(new Error(errorText(e)));
      }
    });
  }
}
