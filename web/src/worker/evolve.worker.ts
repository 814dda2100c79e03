// The evolution coordinator: holds the one `Evolution` and a pool of evaluation
// workers (eval.worker.ts), each with its own wasm instance. The logic is in
// coordinator.ts; this file wires it to the worker scope and to real workers
// (host.ts).
import type { FromCoordinator, ToCoordinator } from '../shared/protocol';
import { Evolution, wasmMemoryBytes } from '../wasm';
import { Coordinator } from './coordinator';
import { evalWorkers, serveWhenLoaded } from './host';

/** The part of the dedicated worker scope this file uses (checked under the DOM lib). */
interface WorkerScope {
  onmessage: ((event: MessageEvent<ToCoordinator>) => void) | null;
  postMessage(message: FromCoordinator): void;
}
const scope = self as unknown as WorkerScope;

const workers = evalWorkers('eval-', () => coordinator);

const coordinator: Coordinator = new Coordinator({
  create: (settings) => Evolution.create(settings),
  restore: (state) => Evolution.restore(state),
  post: (msg) => scope.postMessage(msg),
  send: (worker, msg) => workers.send(worker, msg),
  spawn: (count) => workers.spawn(count),
  respawn: (worker) => workers.respawn(worker),
  memory: wasmMemoryBytes,
});

// The Evolution lives in this worker's own wasm instance.
serveWhenLoaded(
  scope,
  'evolution',
  (msg) => coordinator.fromPage(msg),
  (msg, message, loaded) => {
    const during = msg.type === 'evolve-resume' ? 'resume' : msg.type === 'evolve-start' ? 'start' : 'evaluate';
    scope.postMessage({ type: 'evolve-error', during, message, workers: loaded ? coordinator.workers : 0 });
  },
);
