// A pool worker's answer to one batch, apart from the worker scope so that tests
// (and the fake pools of the coordinator's tests) use exactly what the page runs.
import { errorText, type FromEvaluator, type ToEvaluator } from '../shared/protocol';

/** `evaluate_json(genome, steps, dt, cull)`: the evaluation's JSON text. */
export type EvaluateFn = (genome: string, steps: number, dt: number, cull: number | null) => string;

/** Evaluates a batch in the order given; any failure fails the batch, in one line. */
export function evaluateBatch(evaluate: EvaluateFn, msg: ToEvaluator): FromEvaluator {
  try {
    const results = msg.items.map((item) => ({ index: item.index, evaluation: evaluate(item.genome, msg.steps, msg.dt, msg.cull) }));
    return { type: 'eval-results', batch: msg.batch, results };
  } catch (e) {
    return { type: 'eval-error', batch: msg.batch, message: errorText(e) };
  }
}
