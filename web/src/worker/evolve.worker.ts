// The evolution coordinator: holds the one `Evolution` and a pool of evaluation
// workers (eval.worker.ts), each with its own wasm instance. The logic is in
// coordinator.ts; this file wires it to the worker scope and to real workers.
import { errorText, type FromCoordinator, type FromEvaluator, type ToCoordinator } from '../shared/protocol';
import { Evolution, initWeb } from '../wasm';
import { Coordinator } from './coordinator';

/** The part of the dedicated worker scope this file uses (checked under the DOM lib). */
interface WorkerScope {
  onmessage: ((event: MessageEvent<ToCoordinator>) => void) | null;
  postMessage(message: FromCoordinator): void;
}
const scope = self as unknown as WorkerScope;

let pool: Worker[] = [];
/** Counts the pools made: a message from an ended pool's worker is dropped. */
let epoch = 0;

const coordinator = new Coordinator({
  create: (settings) => Evolution.create(settings),
  restore: (state) => Evolution.restore(state),
  post: (msg) => scope.postMessage(msg),
  send: (worker, msg) => pool[worker]?.postMessage(msg),
  spawn: (count) => {
    for (const w of pool) w.terminate();
    const mine = ++epoch;
    pool = Array.from({ length: count }, (_, i) => {
      const w = new Worker(new URL('./eval.worker.ts', import.meta.url), { type: 'module', name: `eval-${i + 1}` });
      w.onmessage = (event: MessageEvent<FromEvaluator>) => {
        if (mine === epoch) coordinator.fromEvaluator(i, event.data);
      };
      w.onerror = (event) => {
        event.preventDefault();
        if (mine === epoch) coordinator.workerFailed(i, event.message || 'it could not start');
      };
      w.onmessageerror = () => {
        if (mine === epoch) coordinator.workerFailed(i, 'it sent a message that could not be read');
      };
      return w;
    });
  },
});

// The Evolution lives in this worker's own wasm instance. Resolves to null, or why it failed.
const ready: Promise<string | null> = initWeb().then(
  () => null,
  (e: unknown) => `the evolution worker could not load the simulation: ${errorText(e)}`,
);

scope.onmessage = (event) => {
  const msg = event.data;
  void ready.then((failure) => {
    const during = msg.type === 'evolve-resume' ? 'resume' : msg.type === 'evolve-start' ? 'start' : 'evaluate';
    if (failure !== null) {
      scope.postMessage({ type: 'evolve-error', during, message: failure, workers: 0 });
      return;
    }
    try {
      coordinator.fromPage(msg);
    } catch (e) {
      scope.postMessage({ type: 'evolve-error', during, message: errorText(e), workers: coordinator.workers });
    }
  });
};
