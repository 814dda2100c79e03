// An evaluation worker of the pool: its own wasm instance, one evaluation after
// another (stage 1's genomes or stage 2's brains), for the coordinator
// (evolve.worker.ts or train.worker.ts) that made it.
import { assertNever, errorText, type FromEvaluator, type PoolFault, type ToEvaluator } from '../shared/protocol';
import { BrainEvaluator, evaluateJson, initWeb, wasmMemoryBytes } from '../wasm';
import { cachedBrainEvaluation, evaluateBatch, evaluateBrains } from './evaluator';

/** The part of the dedicated worker scope this file uses (checked under the DOM lib). */
interface WorkerScope {
  onmessage: ((event: MessageEvent<ToEvaluator>) => void) | null;
  postMessage(message: FromEvaluator): void;
}
const scope = self as unknown as WorkerScope;

function send(msg: FromEvaluator): void {
  scope.postMessage(msg);
}

const ready = initWeb().then(
  () => {
    send({ type: 'eval-ready' });
    return true;
  },
  (e: unknown) => {
    send({ type: 'eval-error', batch: null, message: `could not load the simulation: ${errorText(e)}` });
    return false;
  },
);

/** Stage 2's brains, each generation's context built once. */
const evaluateBrain = cachedBrainEvaluation((context) => BrainEvaluator.create(context));

/** Results carry this worker's wasm memory size. */
function withMemory(msg: FromEvaluator): FromEvaluator {
  return msg.type === 'eval-results' ? { ...msg, memory: wasmMemoryBytes() } : msg;
}

/** A fault a test asked for (`eval-fault`), carried out on the next batch. */
let fault: PoolFault | null = null;

/** Fails as a real worker would: an uncaught error (its `error` event), or a loop that never answers. */
function failNow(kind: PoolFault): void {
  if (kind === 'crash') {
    setTimeout(() => {
      throw new Error('injected crash');
    });
    return;
  }
  for (;;) {
    // hung: only terminate() ends this
  }
}

scope.onmessage = (event) => {
  const msg = event.data;
  if (msg.type === 'eval-fault') {
    fault = msg.fault;
    return;
  }
  void ready.then((ok) => {
    if (!ok) return;
    if (fault !== null) {
      const kind = fault;
      fault = null;
      failNow(kind);
      return;
    }
    switch (msg.type) {
      case 'eval-batch':
        send(withMemory(evaluateBatch(evaluateJson, msg)));
        return;
      case 'eval-brains':
        send(withMemory(evaluateBrains(evaluateBrain, msg)));
        return;
      default:
        assertNever(msg);
    }
  });
};
