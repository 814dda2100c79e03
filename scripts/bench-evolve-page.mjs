#!/usr/bin/env node
// `npm run bench:evolve:page -- [--seed 1] [--population 100] [--generations 100]
//   [--steps 500] [--workers N] [--phase-shift]`: stage 1 in the built page, in
// headless Chromium, timed from Evolve to the last generation. Builds nothing:
// it serves dist/ (run `npm run build` first). Prints one JSON object on stdout:
//   {seconds, generations, evaluations, evaluations_per_second, workers, best_fitness, ...}
// Progress goes to stderr. A benchmark, not a test: the figures depend on the
// machine (and the page draws its scene with SwiftShader on the same cores).
import { existsSync } from 'node:fs';
import { join } from 'node:path';
import { launch } from '../tests/browser/chromium.mjs';
import { serve } from '../tests/browser/server.mjs';
import { UsageError, oneLine, parseFlags } from './lib/args.mjs';
import { ROOT } from './lib/proc.mjs';

const WHOLE = { '--seed': [0, Number.MAX_SAFE_INTEGER], '--population': [2, 10_000], '--generations': [1, 100_000], '--steps': [1, 1_000_000], '--workers': [1, 16] };

function whole(flags, name, fallback) {
  const text = flags.get(name);
  if (text === undefined) return fallback;
  const [min, max] = WHOLE[name];
  if (!/^\+?[0-9]+$/.test(text) || Number(text) < min || Number(text) > max) throw new UsageError(name, `${JSON.stringify(text)} is not a whole number in [${min}, ${max}]`);
  return Number(text);
}

async function main() {
  const flags = parseFlags(process.argv.slice(2), Object.keys(WHOLE), ['--phase-shift']);
  const settings = {
    seed: whole(flags, '--seed', 1),
    population: whole(flags, '--population', 100),
    generations: whole(flags, '--generations', 100),
    steps: whole(flags, '--steps', 500),
  };
  const workers = whole(flags, '--workers', null);
  const dist = join(ROOT, 'dist');
  if (!existsSync(join(dist, 'index.html'))) throw new UsageError('dist', 'dist/index.html is missing: run `npm run build` first');

  const query = new URLSearchParams(Object.entries(settings).map(([k, v]) => [k, String(v)]));
  if (flags.has('--phase-shift')) query.set('phase_shift', '1');
  if (workers !== null) query.set('workers', String(workers));

  const server = await serve(dist);
  const browser = await launch();
  const problems = [];
  try {
    const { page } = browser;
    page.on('pageerror', (err) => problems.push(err.message));
    await page.goto(`${server.url}?${query}`, { waitUntil: 'load' });
    await page.waitForFunction(() => !document.querySelector('[data-testid="evolve-start"]')?.disabled, null, { timeout: 60_000 });
    await page.getByTestId('evolve-start').click();
    let last = -1;
    for (;;) {
      const v = await page.evaluate(() => window.__evoswim.evolution());
      const error = await page.getByTestId('error').textContent();
      if (error && (await page.getByTestId('error').isVisible())) throw new Error(`the page says: ${error}`);
      if (v.generation !== last) {
        last = v.generation;
        process.stderr.write(`bench:evolve:page: generation ${v.generation} of ${v.generations}, best ${v.best ?? '–'}, ${v.seconds.toFixed(1)} s\n`);
      }
      if (v.phase === 'done') {
        const result = {
          seconds: v.seconds,
          generations: v.generations,
          evaluations: v.evaluations,
          evaluations_per_second: v.evaluations / v.seconds,
          workers: v.workers,
          best_fitness: v.best,
          seed: settings.seed,
          population: settings.population,
          steps: settings.steps,
          phase_shift: flags.has('--phase-shift'),
          hardware_concurrency: await page.evaluate(() => navigator.hardwareConcurrency),
        };
        process.stdout.write(`${JSON.stringify(result, null, 2)}\n`);
        return;
      }
      if (problems.length) throw new Error(problems.join('; '));
      await page.waitForTimeout(500);
    }
  } finally {
    await browser.close();
    await server.close();
  }
}

main().catch((e) => {
  const what = e instanceof UsageError ? `${e.what}: ` : '';
  process.stderr.write(`error: ${what}${oneLine(e?.message ?? e)}\n`);
  process.exit(e instanceof UsageError ? 2 : 1);
});
