// What the evolution and training panels (evolve.ts, train.ts) share of
// starting their coordinator worker and hearing it fail.
import { errorText } from '../shared/protocol';

/**
 * Starts the `what` worker through `make` (which keeps the `new Worker(new URL(...))`
 * the bundler looks for), wired to `onMessage`. If it fails, the error is shown,
 * the worker ended and `onFailed` told (a new one is made on the next message).
 * Null, with the error shown, if it could not be made.
 */
export function startPageWorker<M>(
  what: string,
  make: () => Worker,
  showError: (message: string) => void,
  onMessage: (msg: M) => void,
  onFailed: () => void,
): Worker | null {
  let worker: Worker;
  try {
    worker = make();
  } catch (e) {
    showError(`The ${what} worker could not start: ${errorText(e)}`);
    return null;
  }
  worker.onmessage = (event: MessageEvent<M>) => onMessage(event.data);
  worker.onerror = (event) => {
    event.preventDefault();
    showError(`The ${what} worker failed: ${event.message || 'it could not start'}`);
    worker.terminate();
    onFailed();
  };
  worker.onmessageerror = () => showError(`The ${what} worker sent a message that could not be read`);
  return worker;
}
