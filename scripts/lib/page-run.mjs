// What the page benchmarks (bench-evolve-page.mjs, bench-train-page.mjs) share:
// the flags of a run, and a run in the built page watched to its end.
import { wholeFlag } from './args.mjs';

/** The flags of a run in the page and their ranges (the page's form's). */
export const RUN_FLAGS = { '--seed': [0, Number.MAX_SAFE_INTEGER], '--population': [2, 10_000], '--generations': [1, 100_000], '--steps': [1, 1_000_000], '--workers': [1, 16] };

/** `{seed, population, generations, steps}` from the flags, each defaulting to `defaults`'; and `workers` (null: the page's choice). */
export function runFlags(flags, defaults) {
  const settings = {};
  for (const k of ['seed', 'population', 'generations', 'steps']) settings[k] = wholeFlag(flags, `--${k}`, defaults[k], RUN_FLAGS[`--${k}`]);
  return { settings, workers: wholeFlag(flags, '--workers', null, RUN_FLAGS['--workers']) };
}

/**
 * Polls the page's `window.__evoswim[hook]()` (`evolution` or `training`) every
 * half second until its phase is 'done', writing each new generation to stderr
 * after `label`; resolves to that last view. Throws what the page's error
 * element says, an uncaught page error (in `problems`), a phase in `stops`, or
 * after `timeoutMs`.
 */
export async function untilDone(page, { hook, label, problems, stops, timeoutMs = 30 * 60_000 }) {
  const error = page.getByTestId('error');
  const deadline = Date.now() + timeoutMs;
  let last = -1;
  for (;;) {
    const v = await page.evaluate((n) => window.__evoswim[n](), hook);
    const text = (await error.textContent())?.trim();
    if (text && (await error.isVisible())) throw new Error(`the page says: ${text}`);
    if (problems.length) throw new Error(problems.join('; '));
    if (v.phase !== 'idle' && v.generation !== last) {
      last = v.generation;
      process.stderr.write(`${label}: generation ${v.generation} of ${v.generations}, best ${v.best ?? '–'}, ${v.seconds.toFixed(1)} s\n`);
    }
    if (v.phase === 'done') return v;
    if (stops.includes(v.phase)) throw new Error(`the run was ${v.phase} at generation ${v.generation} of ${v.generations}`);
    if (Date.now() > deadline) throw new Error(`the run did not finish in ${timeoutMs / 60_000} minutes (generation ${v.generation} of ${v.generations})`);
    await page.waitForTimeout(500);
  }
}

/** The figures both benchmarks print for a finished run's view `v`. */
export function runFigures(v) {
  return { seconds: v.seconds, generations: v.generations, evaluations: v.evaluations, evaluations_per_second: v.evaluations / v.seconds, workers: v.workers, best_fitness: v.best };
}
