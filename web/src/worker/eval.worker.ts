// An evaluation worker of the pool: its own wasm instance, one stage-1
// evaluation after another, for the coordinator (evolve.worker.ts) that made it.
import { errorText, type FromEvaluator, type ToEvaluator } from '../shared/protocol';
import { evaluateJson, initWeb } from '../wasm';
import { evaluateBatch } from './evaluator';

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

scope.onmessage = (event) => {
  const msg = event.data;
  void ready.then((ok) => {
    if (!ok) return;
    switch (msg.type) {
      case 'eval-batch':
        send(evaluateBatch(evaluateJson, msg));
        return;
      default: {
        // One kind today: the check is on the literal, so a second kind must be handled here.
        const unknown: never = msg.type;
        throw new Error(`unknown message type ${JSON.stringify(unknown)}`);
      }
    }
  });
};
