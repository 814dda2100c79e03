// The simulation worker: owns one wasm Swimmer or Follower (through a Session) and steps it
// when the page asks. The page drives the clock (one `frame` request in flight at
// a time), so this worker never runs ahead of what is drawn.
import { errorText, transferables, type FromWorker, type ToWorker } from '../shared/protocol';
import { Follower, Swimmer, initWeb, randomGenome } from '../wasm';
import { Session } from './session';

/** The part of the dedicated worker scope this file uses (checked under the DOM lib). */
interface WorkerScope {
  onmessage: ((event: MessageEvent<ToWorker>) => void) | null;
  postMessage(message: FromWorker, transfer: Transferable[]): void;
}
const scope = self as unknown as WorkerScope;

function send(msg: FromWorker): void {
  scope.postMessage(msg, transferables(msg));
}

const session = new Session({
  makeSwimmer: (genome, dt, drag, physics, heading) => new Swimmer(genome, dt, drag, physics, heading),
  makeFollower: (genome, path, drag, physics) => new Follower(genome, path, drag, physics),
  randomGenome: (seed) => randomGenome(seed),
});

const ready = initWeb();

scope.onmessage = (event) => {
  // Messages that arrive while the module loads wait for it, in order.
  ready
    .then(() => {
      const reply = session.handle(event.data);
      if (reply) send(reply);
    })
    .catch((e: unknown) => {
      send({ type: 'error', message: errorText(e) });
    });
};
