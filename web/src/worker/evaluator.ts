// A pool worker's answer to one batch, apart from the worker scope so that tests
// (and the fake pools of the coordinators' tests) use exactly what the page runs.
import { errorText, type DragForm, type EvalBatchMessage, type EvalBrainsMessage, type FromEvaluator } from '../shared/protocol';

/** `evaluate_json(genome, steps, dt, cull, drag, physics, heading)`: the evaluation's JSON text (`drag` absent: 'consistent'; `physics`, `heading` absent: the defaults). */
export type EvaluateFn = (genome: string, steps: number, dt: number, cull: number | null, drag?: DragForm, physics?: string, heading?: number) => string;

/** `evaluate_brain(context, weights)`: stage 2's report JSON text. */
export type EvaluateBrainFn = (context: string, weights: Float32Array) => string;

/** Evaluates a batch in the order given; any failure fails the batch, in one line. */
export function evaluateBatch(evaluate: EvaluateFn, msg: EvalBatchMessage): FromEvaluator {
  try {
    const results = msg.items.map((item) => ({ index: item.index, evaluation: evaluate(item.genome, msg.steps, msg.dt, msg.cull, msg.drag, msg.physics, msg.heading) }));
    return { type: 'eval-results', batch: msg.batch, results };
  } catch (e) {
    return { type: 'eval-error', batch: msg.batch, message: errorText(e) };
  }
}

/** Evaluates a batch of brains (stage 2) in the order given; the report text goes in `evaluation`. */
export function evaluateBrains(evaluate: EvaluateBrainFn, msg: EvalBrainsMessage): FromEvaluator {
  try {
    const results = msg.items.map((item) => ({ index: item.index, evaluation: evaluate(msg.context, item.weights) }));
    return { type: 'eval-results', batch: msg.batch, results };
  } catch (e) {
    return { type: 'eval-error', batch: msg.batch, message: errorText(e) };
  }
}

/** What `cachedBrainEvaluation` keeps (web/src/wasm.ts's `BrainEvaluator`). */
export interface BrainEvaluatorLike {
  evaluate(weights: Float32Array): string;
  free(): void;
}

/**
 * `evaluate_brain` with each context built once: the batches of a generation
 * share one context text, so one evaluator (its creature and paths made once)
 * is kept while the text stays the same, and freed when it changes. The reports
 * are those of `evaluate_brain` to the byte.
 */
export function cachedBrainEvaluation(make: (context: string) => BrainEvaluatorLike): EvaluateBrainFn {
  let kept: { context: string; evaluator: BrainEvaluatorLike } | null = null;
  return (context, weights) => {
    if (kept?.context !== context) {
      kept?.evaluator.free();
      kept = null;
      kept = { context, evaluator: make(context) };
    }
    return kept.evaluator.evaluate(weights);
  };
}
