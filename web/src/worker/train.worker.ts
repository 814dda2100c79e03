// The stage-2 training coordinator: holds the one `Training` and a pool of
// evaluation workers (eval.worker.ts). The logic is in trainer.ts; this file
// wires it to the worker scope and to real workers (host.ts).
import type { FromTrainer, ToTrainer } from '../shared/protocol';
import { Training, wasmMemoryBytes } from '../wasm';
import { evalWorkers, serveWhenLoaded } from './host';
import { Trainer } from './trainer';

/** The part of the dedicated worker scope this file uses (checked under the DOM lib). */
interface WorkerScope {
  onmessage: ((event: MessageEvent<ToTrainer>) => void) | null;
  postMessage(message: FromTrainer): void;
}
const scope = self as unknown as WorkerScope;

const workers = evalWorkers('train-eval-', () => trainer);

const trainer: Trainer = new Trainer({
  create: (settings, genome, path) => Training.create(settings, genome, path),
  restore: (state) => Training.restore(state),
  post: (msg) => scope.postMessage(msg),
  send: (worker, msg) => workers.send(worker, msg),
  spawn: (count) => workers.spawn(count),
  respawn: (worker) => workers.respawn(worker),
  memory: wasmMemoryBytes,
});

serveWhenLoaded(
  scope,
  'training',
  (msg) => trainer.fromPage(msg),
  (_msg, message, loaded) => scope.postMessage({ type: 'train-error', message, workers: loaded ? trainer.workers : 0 }),
);
