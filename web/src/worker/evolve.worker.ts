// The evolution coordinator worker (stage 1): holds the one `Evolution` and a
// pool of evaluation workers (eval.worker.ts), each with its own wasm instance.
// The logic is in run-coordinator.ts and evolve-stage.ts; host.ts wires it to
// the worker scope and to real workers.
import { Evolution } from '../wasm';
import { EvolveCoordinator, type EvolveTypes } from './evolve-stage';
import { serveCoordinator } from './host';

serveCoordinator<EvolveTypes>('evolution', 'eval-', (deps) =>
  new EvolveCoordinator({ ...deps, create: (settings) => Evolution.create(settings), restore: (state) => Evolution.restore(state) }),
);
