#!/usr/bin/env node
// `npm run bench:train:page -- [--seed 1] [--population 200] [--generations 100]
//   [--steps 1000] [--workers N] [--creature swimmer-seed2] [--path s-curve]`:
// stage 2 in the built page, in headless Chromium, timed from Train to the last
// generation (the paper's settings by default). Builds nothing: it serves dist/
// (run `npm run build` first). Prints one JSON object on stdout:
//   {seconds, generations, evaluations, evaluations_per_second, workers, best_fitness, ...}
// Progress goes to stderr. A benchmark, not a test: the figures depend on the
// machine (and the page draws its scene with SwiftShader on the same cores).
// The same settings give the same best_fitness as `evoswim train --creature
// public/creatures/<creature>.json --path public/paths/<path>.json ...`.
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { openAdvanced, openPage } from '../tests/browser/harness.mjs';
import { UsageError, parseFlags, runCli } from './lib/args.mjs';
import { RUN_FLAGS, runFigures, runFlags, untilDone } from './lib/page-run.mjs';
import { ROOT } from './lib/proc.mjs';

const PATHS = ['s-curve', 'spiral', 'heart'];

runCli(async (argv) => {
  const flags = parseFlags(argv, [...Object.keys(RUN_FLAGS), '--creature', '--path']);
  const { settings, workers } = runFlags(flags, { seed: 1, population: 200, generations: 100, steps: 1000 });
  const creature = flags.get('--creature') ?? 'swimmer-seed2';
  const pathName = flags.get('--path') ?? 's-curve';
  if (!PATHS.includes(pathName)) throw new UsageError('--path', `${JSON.stringify(pathName)} is not a preset (${PATHS.join(', ')})`);
  const dist = join(ROOT, 'dist');
  if (!existsSync(join(dist, 'index.html'))) throw new UsageError('dist', 'dist/index.html is missing: run `npm run build` first');
  const creatureFile = `creatures/${creature}.json`;
  if (!/^[A-Za-z0-9_-]+$/.test(creature) || !existsSync(join(dist, creatureFile))) throw new UsageError('--creature', `${JSON.stringify(creature)} is not a creature in dist/creatures/`);
  const points = JSON.parse(readFileSync(join(dist, 'paths', `${pathName}.json`), 'utf8')).points;

  // Watch mode off: the benchmark times the run, not its showing.
  const query = new URLSearchParams({ watch: '0' });
  if (workers !== null) query.set('workers', String(workers));
  const problems = [];
  const { page, close } = await openPage({ query: `?${query}`, problems, consoleErrors: false });
  try {
    await page.waitForFunction(() => window.__evoswim?.path().length > 0 && !document.querySelector('[data-testid="train-start"]')?.disabled, null, { timeout: 60_000 });
    // The creature: one of the select's shipped options.
    const options = await page.getByTestId('follow-creature').locator('option').evaluateAll((os) => os.map((o) => o.value));
    if (!options.includes(creatureFile)) throw new UsageError('--creature', `${JSON.stringify(creature)} is not offered by the page (${options.filter((o) => o.endsWith('.json')).join(', ')})`);
    await page.getByTestId('follow-creature').selectOption(creatureFile);
    await page.getByTestId('path-preset').selectOption(pathName);
    await page.waitForFunction((want) => JSON.stringify(window.__evoswim.path()) === want, JSON.stringify(points), { timeout: 60_000 });
    await openAdvanced(page);
    for (const [name, value] of Object.entries(settings)) await page.getByTestId(`train-${name}`).fill(String(value));
    await page.getByTestId('train-start').click();
    process.stderr.write(`bench:train:page: ${creature} on ${pathName}, seed ${settings.seed}, population ${settings.population}, ${settings.generations} generations of ${settings.steps} steps\n`);
    const v = await untilDone(page, { hook: 'training', label: 'bench:train:page', problems, stops: ['stopped'] });
    const result = {
      ...runFigures(v),
      ...settings,
      creature,
      path: pathName,
      hardware_concurrency: await page.evaluate(() => navigator.hardwareConcurrency),
    };
    process.stdout.write(`${JSON.stringify(result, null, 2)}\n`);
    return 0;
  } finally {
    await close();
  }
});
