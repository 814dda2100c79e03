#!/usr/bin/env node
// `npm run bench:evolve:page -- [--seed 1] [--population 100] [--generations 100]
//   [--steps 500] [--workers N] [--phase-shift]`: stage 1 in the built page, in
// headless Chromium, timed from Evolve to the last generation. Builds nothing:
// it serves dist/ (run `npm run build` first). Prints one JSON object on stdout:
//   {seconds, generations, evaluations, evaluations_per_second, workers, best_fitness, ...}
// Progress goes to stderr. A benchmark, not a test: the figures depend on the
// machine (and the page draws its scene with SwiftShader on the same cores).
import { openPage } from '../tests/browser/harness.mjs';
import { parseFlags, runCli } from './lib/args.mjs';
import { RUN_FLAGS, runFigures, runFlags, untilDone } from './lib/page-run.mjs';

runCli(async (argv) => {
  const flags = parseFlags(argv, Object.keys(RUN_FLAGS), ['--phase-shift']);
  const { settings, workers } = runFlags(flags, { seed: 1, population: 100, generations: 100, steps: 500 });
  const query = new URLSearchParams(Object.entries(settings).map(([k, v]) => [k, String(v)]));
  if (flags.has('--phase-shift')) query.set('phase_shift', '1');
  if (workers !== null) query.set('workers', String(workers));
  // Watch mode off: the benchmark times the run, not its showing.
  query.set('watch', '0');

  const problems = [];
  const { page, close } = await openPage({ query: `?${query}`, problems, consoleErrors: false });
  try {
    await page.waitForFunction(() => !document.querySelector('[data-testid="evolve-start"]')?.disabled, null, { timeout: 60_000 });
    await page.getByTestId('evolve-start').click();
    const v = await untilDone(page, { hook: 'evolution', label: 'bench:evolve:page', problems, stops: ['paused'] });
    const result = {
      ...runFigures(v),
      ...settings,
      phase_shift: flags.has('--phase-shift'),
      hardware_concurrency: await page.evaluate(() => navigator.hardwareConcurrency),
    };
    process.stdout.write(`${JSON.stringify(result, null, 2)}\n`);
    return 0;
  } finally {
    await close();
  }
});
