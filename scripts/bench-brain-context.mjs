// What a stage-2 pool worker saves by building a generation's context once
// (BrainEvaluator) instead of for every brain (evaluate_brain): the cost of
// building the context, and one brain's run both ways, in wasm under Node.
//   node scripts/bench-brain-context.mjs [STEPS]   (default 1000; web/pkg built)
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { ROOT } from './lib/proc.mjs';
import { loadPkg } from './lib/wasm-node.mjs';

const pkg = await loadPkg();
const steps = Number(process.argv[2] ?? 1000);
const file = (f) => readFileSync(join(ROOT, f), 'utf8');
const run = new pkg.Training(JSON.stringify({ seed: 1, population: 20, generations: 1, steps }), file('public/creatures/swimmer-seed8.json'), file('public/paths/s-curve.json'));
const context = run.context_json();
const brains = JSON.parse(run.ask_json()).map((i) => run.weights(i));
const ms = (f, n) => {
  const t0 = performance.now();
  for (let i = 0; i < n; i++) f(i);
  return (performance.now() - t0) / n;
};
const build = ms(() => new pkg.BrainEvaluator(context).free(), 200);
const evaluator = new pkg.BrainEvaluator(context);
const each = ms((i) => pkg.evaluate_brain(context, brains[i % brains.length]), brains.length);
const once = ms((i) => evaluator.evaluate(brains[i % brains.length]), brains.length);
console.log(JSON.stringify({ steps, context_bytes: context.length, build_ms: build, evaluate_brain_ms: each, built_once_ms: once, build_share: build / each }, null, 2));
evaluator.free();
run.free();
