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
import { launch } from '../tests/browser/chromium.mjs';
import { serve } from '../tests/browser/server.mjs';
import { UsageError, oneLine, parseFlags } from './lib/args.mjs';
import { ROOT } from './lib/proc.mjs';

const WHOLE = { '--seed': [0, Number.MAX_SAFE_INTEGER], '--population': [2, 10_000], '--generations': [1, 100_000], '--steps': [1, 1_000_000], '--workers': [1, 16] };
const PATHS = ['s-curve', 'spiral', 'heart'];
const TIMEOUT_MS = 30 * 60_000;

function whole(flags, name, fallback) {
  const text = flags.get(name);
  if (text === undefined) return fallback;
  const [min, max] = WHOLE[name];
  if (!/^\+?[0-9]+$/.test(text) || Number(text) < min || Number(text) > max) throw new UsageError(name, `${JSON.stringify(text)} is not a whole number in [${min}, ${max}]`);
  return Number(text);
}

async function main() {
  const flags = parseFlags(process.argv.slice(2), [...Object.keys(WHOLE), '--creature', '--path']);
  const settings = {
    seed: whole(flags, '--seed', 1),
    population: whole(flags, '--population', 200),
    generations: whole(flags, '--generations', 100),
    steps: whole(flags, '--steps', 1000),
  };
  const workers = whole(flags, '--workers', null);
  const creature = flags.get('--creature') ?? 'swimmer-seed2';
  const pathName = flags.get('--path') ?? 's-curve';
  if (!PATHS.includes(pathName)) throw new UsageError('--path', `${JSON.stringify(pathName)} is not a preset (${PATHS.join(', ')})`);
  const dist = join(ROOT, 'dist');
  if (!existsSync(join(dist, 'index.html'))) throw new UsageError('dist', 'dist/index.html is missing: run `npm run build` first');
  const creatureFile = `creatures/${creature}.json`;
  if (!/^[A-Za-z0-9_-]+$/.test(creature) || !existsSync(join(dist, creatureFile))) throw new UsageError('--creature', `${JSON.stringify(creature)} is not a creature in dist/creatures/`);
  const points = JSON.parse(readFileSync(join(dist, 'paths', `${pathName}.json`), 'utf8')).points;

  const query = new URLSearchParams();
  if (workers !== null) query.set('workers', String(workers));

  const server = await serve(dist);
  const browser = await launch();
  const problems = [];
  try {
    const { page } = browser;
    page.on('pageerror', (err) => problems.push(err.message));
    await page.goto(`${server.url}?${query}`, { waitUntil: 'load' });
    await page.waitForFunction(() => window.__evoswim?.path().length > 0 && !document.querySelector('[data-testid="train-start"]')?.disabled, null, { timeout: 60_000 });
    // The creature: one of the select's shipped options.
    const options = await page.getByTestId('follow-creature').locator('option').evaluateAll((os) => os.map((o) => o.value));
    if (!options.includes(creatureFile)) throw new UsageError('--creature', `${JSON.stringify(creature)} is not offered by the page (${options.filter((o) => o.endsWith('.json')).join(', ')})`);
    await page.getByTestId('follow-creature').selectOption(creatureFile);
    await page.getByTestId('path-preset').selectOption(pathName);
    await page.waitForFunction((want) => JSON.stringify(window.__evoswim.path()) === want, JSON.stringify(points), { timeout: 60_000 });
    for (const [name, value] of Object.entries(settings)) await page.getByTestId(`train-${name}`).fill(String(value));
    const error = page.getByTestId('error');
    await page.getByTestId('train-start').click();
    process.stderr.write(`bench:train:page: ${creature} on ${pathName}, seed ${settings.seed}, population ${settings.population}, ${settings.generations} generations of ${settings.steps} steps\n`);
    const deadline = Date.now() + TIMEOUT_MS;
    let last = -1;
    for (;;) {
      const v = await page.evaluate(() => window.__evoswim.training());
      const text = (await error.textContent())?.trim();
      if (text && (await error.isVisible())) throw new Error(`the page says: ${text}`);
      if (problems.length) throw new Error(problems.join('; '));
      if (v.phase !== 'idle' && v.generation !== last) {
        last = v.generation;
        process.stderr.write(`bench:train:page: generation ${v.generation} of ${v.generations}, best ${v.best ?? '–'}, ${v.seconds.toFixed(1)} s\n`);
      }
      if (v.phase === 'done') {
        const result = {
          seconds: v.seconds,
          generations: v.generations,
          evaluations: v.evaluations,
          evaluations_per_second: v.evaluations / v.seconds,
          workers: v.workers,
          best_fitness: v.best,
          population: settings.population,
          steps: settings.steps,
          seed: settings.seed,
          creature,
          path: pathName,
          hardware_concurrency: await page.evaluate(() => navigator.hardwareConcurrency),
        };
        process.stdout.write(`${JSON.stringify(result, null, 2)}\n`);
        return;
      }
      if (v.phase === 'stopped') throw new Error(`training stopped at generation ${v.generation} of ${v.generations}`);
      if (Date.now() > deadline) throw new Error(`training did not finish in ${TIMEOUT_MS / 60_000} minutes (generation ${v.generation} of ${v.generations})`);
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
