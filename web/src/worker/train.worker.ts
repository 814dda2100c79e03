// The training coordinator worker (stage 2): holds the one `Training` and a
// pool of evaluation workers (eval.worker.ts), each with its own wasm instance.
// The logic is in run-coordinator.ts and train-stage.ts; host.ts wires it to
// the worker scope and to real workers.
import { Training } from '../wasm';
import { serveCoordinator } from './host';
import { TrainCoordinator, type TrainTypes } from './train-stage';

serveCoordinator<TrainTypes>('training', 'train-eval-', (deps) =>
  new TrainCoordinator({ ...deps, create: (settings, genome, path) => Training.create(settings, genome, path), restore: (state) => Training.restore(state) }),
);
