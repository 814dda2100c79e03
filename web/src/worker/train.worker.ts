// The stage-2 training coordinator: holds the one `Training` and a pool of
// evaluation workers (eval.worker.ts). The logic is in trainer.ts; this file
// wires it to the worker scope and to real workers.
import { errorText, type FromEvaluator, type FromTrainer, type ToTrainer } from '../shared/protocol';
import { Training, initWeb } from '../wasm';
import { Trainer } from './trainer';

/** The part of the dedicated worker scope this file uses (checked under the DOM lib). */
interface WorkerScope {
  onmessage: ((event: MessageEvent<ToTrainer>) => void) | null;
  postMessage(message: FromTrainer): void;
}
const scope = self as unknown as WorkerScope;

let pool: Worker[] = [];
/** Counts the pools made: a message from an ended pool's worker is dropped. */
let epoch = 0;

const trainer = new Trainer({
  create: (settings, genome, path) => Training.create(settings, genome, path),
  post: (msg) => scope.postMessage(msg),
  send: (worker, msg) => pool[worker]?.postMessage(msg),
  spawn: (count) => {
    for (const w of pool) w.terminate();
    const mine = ++epoch;
    pool = Array.from({ length: count }, (_, i) => {
      const w = new Worker(new URL('./eval.worker.ts', import.meta.url), { type: 'module', name: `train-eval-${i + 1}` });
      w.onmessage = (event: MessageEvent<FromEvaluator>) => {
        if (mine === epoch) trainer.fromEvaluator(i, event.data);
      };
      w.onerror = (event) => {
        event.preventDefault();
        if (mine === epoch) trainer.workerFailed(i, event.message || 'it could not start');
      };
      w.onmessageerror = () => {
        if (mine === epoch) trainer.workerFailed(i, 'it sent a message that could not be read');
      };
      return w;
    });
  },
});

const ready: Promise<string | null> = initWeb().then(
  () => null,
  (e: unknown) => `the training worker could not load the simulation: ${errorText(e)}`,
);

scope.onmessage = (event) => {
  const msg = event.data;
  void ready.then((failure) => {
    if (failure !== null) {
      scope.postMessage({ type: 'train-error', message: failure, workers: 0 });
      return;
    }
    try {
      trainer.fromPage(msg);
    } catch (e) {
      scope.postMessage({ type: 'train-error', message: errorText(e), workers: trainer.workers });
    }
  });
};
