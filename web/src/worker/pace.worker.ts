// The pace worker: made by the page (client/pace-probe.ts) to time a few
// evaluations before a run, then ended. Its logic is pace.ts.
import { errorText, type FromPace, type ToPace } from '../shared/protocol';
import { BrainEvaluator, Evolution, Training, evaluateJson, initWeb } from '../wasm';
import { measurePace, type PaceDeps } from './pace';

interface WorkerScope {
  onmessage: ((event: MessageEvent<ToPace>) => void) | null;
  postMessage(message: FromPace): void;
}
const scope = self as unknown as WorkerScope;

const deps: PaceDeps = {
  individuals: (settingsJson) => {
    const ga = Evolution.create(settingsJson);
    try {
      return { genomes: ga.ask().map((a) => a.genome), settingsJson: ga.settingsJson() };
    } finally {
      ga.free();
    }
  },
  evaluate: evaluateJson,
  brains: (settingsJson, genome, path) => {
    const ga = Training.create(settingsJson, genome, path);
    try {
      return { context: ga.contextJson(), weights: ga.ask().map((i) => ga.weights(i)) };
    } finally {
      ga.free();
    }
  },
  evaluateBrain: (() => {
    let kept: { context: string; evaluator: BrainEvaluator } | null = null;
    return (context: string, weights: Float32Array) => {
      if (kept?.context !== context) {
        kept?.evaluator.free();
        kept = { context, evaluator: BrainEvaluator.create(context) };
      }
      return kept.evaluator.evaluate(weights);
    };
  })(),
  now: () => performance.now(),
};

const ready = initWeb();

scope.onmessage = (event) => {
  const msg = event.data;
  ready.then(
    () => scope.postMessage(measurePace(deps, msg)),
    (e: unknown) => scope.postMessage({ type: 'pace-error', id: msg.id, message: `could not load the simulation: ${errorText(e)}` }),
  );
};
