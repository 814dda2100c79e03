// What both coordinator workers (evolve.worker.ts, train.worker.ts) do to meet
// the worker scope (`serveCoordinator`): their run coordinator
// (run-coordinator.ts), in this worker's own wasm instance, wired to the page
// and to a pool of real evaluation workers (eval.worker.ts), with the page's
// messages handled once the simulation has loaded.
import { errorText, type FromEvaluator, type ToEvaluator } from '../shared/protocol';
import { initWeb, wasmMemoryBytes } from '../wasm';
import type { CoordinatorDeps, RunCoordinator, StageTypes } from './run-coordinator';

/** What a pool's workers answer to (the run coordinator). */
export interface PoolOwner {
  fromEvaluator(worker: number, msg: FromEvaluator): void;
  workerFailed(worker: number, message: string): void;
  /** The watchdog, called every `WATCHDOG_MS` while a pool exists. */
  tick(): void;
}

/** The part of the dedicated worker scope a coordinator worker uses (checked under the DOM lib). */
interface WorkerScope<T extends StageTypes> {
  onmessage: ((event: MessageEvent<T['toCoordinator']>) => void) | null;
  postMessage(message: T['fromCoordinator']): void;
}

/**
 * Serves the coordinator `make` makes (the `what` worker's: 'evolution' or
 * 'training') to the page, its pool's workers named `${prefix}${i + 1}`.
 * `make` adds the stage's `create` and `restore` to the deps it is given.
 */
export function serveCoordinator<T extends StageTypes>(
  what: string,
  prefix: string,
  make: (deps: Omit<CoordinatorDeps<T>, 'create' | 'restore'>) => RunCoordinator<T>,
): void {
  const scope = self as unknown as WorkerScope<T>;
  const workers = evalWorkers(prefix, () => coordinator);
  const coordinator: RunCoordinator<T> = make({
    post: (msg) => scope.postMessage(msg),
    send: (worker, msg) => workers.send(worker, msg),
    spawn: (count) => workers.spawn(count),
    respawn: (worker) => workers.respawn(worker),
    memory: wasmMemoryBytes,
  });
  // The run lives in this worker's own wasm instance.
  serveWhenLoaded(
    scope,
    what,
    (msg) => coordinator.fromPage(msg),
    (msg, message, loaded) => coordinator.pageFailed(msg, message, loaded),
  );
}

/** How often the pool's owner looks for hung workers. */
export const WATCHDOG_MS = 1000;

/**
 * `spawn`, `respawn` and `send` for a coordinator's deps: workers named
 * `${prefix}${i + 1}`, answering to `owner()`. A message from an ended worker
 * (of an ended pool, or one replaced) is dropped.
 */
export function evalWorkers(prefix: string, owner: () => PoolOwner): {
  spawn(count: number): void;
  respawn(worker: number): void;
  send(worker: number, msg: ToEvaluator): void;
} {
  let pool: Worker[] = [];
  /** Counts the workers made: each answers only while it is the one in its slot. */
  let made = 0;
  let mine: number[] = [];
  let watchdog: ReturnType<typeof setInterval> | null = null;

  const start = (i: number): Worker => {
    const id = ++made;
    mine[i] = id;
    const live = () => mine[i] === id;
    const w = new Worker(new URL('./eval.worker.ts', import.meta.url), { type: 'module', name: `${prefix}${i + 1}` });
    w.onmessage = (event: MessageEvent<FromEvaluator>) => {
      if (live()) owner().fromEvaluator(i, event.data);
    };
    w.onerror = (event) => {
      event.preventDefault();
      if (live()) owner().workerFailed(i, event.message || 'it could not start');
    };
    w.onmessageerror = () => {
      if (live()) owner().workerFailed(i, 'it sent a message that could not be read');
    };
    return w;
  };

  return {
    send: (worker, msg) => pool[worker]?.postMessage(msg),
    spawn: (count) => {
      for (const w of pool) w.terminate();
      mine = [];
      pool = Array.from({ length: count }, (_, i) => start(i));
      watchdog ??= setInterval(() => owner().tick(), WATCHDOG_MS);
    },
    respawn: (worker) => {
      if (worker < 0 || worker >= pool.length) return;
      pool[worker]?.terminate();
      pool[worker] = start(worker);
    },
  };
}

/**
 * Loads the simulation (the `what` worker's) and then hands each page message
 * to `handle`; if loading failed, or `handle` throws, `error` says so (`loaded`
 * false when the simulation never loaded).
 */
export function serveWhenLoaded<M>(
  scope: { onmessage: ((event: MessageEvent<M>) => void) | null },
  what: string,
  handle: (msg: M) => void,
  error: (msg: M, message: string, loaded: boolean) => void,
): void {
  // Resolves to null, or why it failed.
  const ready: Promise<string | null> = initWeb().then(
    () => null,
    (e: unknown) => `the ${what} worker could not load the simulation: ${errorText(e)}`,
  );
  scope.onmessage = (event) => {
    const msg = event.data;
    void ready.then((failure) => {
      if (failure !== null) {
        error(msg, failure, false);
        return;
      }
      try {
        handle(msg);
      } catch (e) {
        error(msg, errorText(e), true);
      }
    });
  };
}
