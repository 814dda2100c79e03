// The determinism matrix (issue "Trust"): one set of runs, every place they
// can run, compared bit for bit.
//
//                     native 1 thread | native 2 threads | wasm under Node | page, 1 worker | page, 2 workers
//                                                                           (watch mode on)  (watch mode off)
//   random creatures  swim JSON (fitness, distance, final_com): native == wasm, byte for byte
//   stage 1 (evolve)  history (best, mean of every generation) and champion genome
//   stage 2 (train)   history (best, mean, survivors, checktime) and champion brain
//
// What would break it, and where each is guarded, is listed in docs/model.md
// ("Determinism"). Run after `cargo build --release`, `npm run build:wasm` and
// `vite build`: node --test tests/browser/determinism.test.mjs
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { after, before, describe, it } from 'node:test';
import { evolveWasm, trainWasm } from '../../scripts/lib/ga-wasm.mjs';
import { launch } from './chromium.mjs';
import { openAdvanced } from './harness.mjs';
import { serve } from './server.mjs';
import { ROOT, DIST, NATIVE } from './paths.mjs';

const CREATURES = [1, 2, 3, 4, 5];
const EVOLVE = { seed: 6, population: 10, generations: 3, steps: 60, phase_shift: false };
const TRAIN = { seed: 2, population: 6, generations: 3, steps: 100 };
const TRAIN_CREATURE = 'public/creatures/swimmer-seed2.json';
const TRAIN_PATH = 'public/paths/s-curve.json';

function run(cmd, args) {
  return execFileSync(cmd, args, { cwd: ROOT, encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'] });
}
const native = (args) => run(NATIVE, args);

/** A genome without its provenance (which says how it was made: threads, time). */
function body(genome) {
  assert.ok(genome, 'a champion');
  const g = JSON.parse(genome);
  delete g.provenance;
  return g;
}

const stats = (history) => history.map((h) => JSON.stringify(h));

describe('the determinism matrix', () => {
  let dir;
  let server;
  let browser;
  const results = { evolve: {}, train: {} };

  before(async () => {
    assert.ok(existsSync(NATIVE), `${NATIVE} is missing: run \`cargo build --release\``);
    assert.ok(existsSync(join(DIST, 'index.html')), `${DIST}/index.html is missing: run \`npx vite build\` first`);
    dir = mkdtempSync(join(tmpdir(), 'evoswim-matrix-'));
    server = await serve(DIST);
    browser = await launch();
  });

  after(async () => {
    await browser?.close();
    await server?.close();
    if (dir) rmSync(dir, { recursive: true, force: true });
  });

  it('random creatures swim the same natively and in wasm under Node, byte for byte', () => {
    for (const seed of CREATURES) {
      const file = join(dir, `random-${seed}.json`);
      native(['random', '--seed', String(seed), '--out', file]);
      const n = native(['swim', '--creature', file, '--steps', '300']);
      const w = run(process.execPath, ['scripts/swim-wasm.mjs', '--creature', file, '--steps', '300']);
      assert.equal(w, n, `seed ${seed}`);
      const report = JSON.parse(n);
      assert.equal(report.final_com.length, 3);
      assert.ok(report.final_com.every(Number.isFinite));
    }
  });

  it('stage 1 and 2 natively with 1 and 2 threads', () => {
    for (const threads of [1, 2]) {
      const out = join(dir, `evolved-${threads}.json`);
      const args = ['evolve', '--quiet', '--threads', String(threads), '--out', out];
      for (const k of ['seed', 'population', 'generations', 'steps']) args.push(`--${k}`, String(EVOLVE[k]));
      const r = JSON.parse(native(args));
      results.evolve[`native ${threads}`] = { history: r.history, champion: readFileSync(out, 'utf8') };

      const tout = join(dir, `trained-${threads}.json`);
      const targs = ['train', '--quiet', '--threads', String(threads), '--creature', TRAIN_CREATURE, '--path', TRAIN_PATH, '--out', tout];
      for (const k of ['seed', 'population', 'generations', 'steps']) targs.push(`--${k}`, String(TRAIN[k]));
      const t = JSON.parse(native(targs));
      results.train[`native ${threads}`] = { history: t.history, champion: readFileSync(tout, 'utf8') };
    }
  });

  it('stage 1 and 2 in wasm under Node', async () => {
    results.evolve.wasm = await evolveWasm(EVOLVE);
    results.train.wasm = await trainWasm(TRAIN, readFileSync(join(ROOT, TRAIN_CREATURE), 'utf8'), readFileSync(join(ROOT, TRAIN_PATH), 'utf8'));
  });

  for (const workers of [1, 2]) {
    it(`stage 1 and 2 in the page with ${workers} worker${workers === 1 ? '' : 's'}`, async () => {
      const page = await browser.context.newPage();
      const problems = [];
      page.on('pageerror', (e) => problems.push(e.message));
      try {
        // One worker with watch mode on (each generation waits for its champion to be shown), two with it off:
        // watching changes only the pace of a run, never a result.
        await page.goto(`${server.url}?workers=${workers}&watch=${workers === 1 ? 1 : 0}`, { waitUntil: 'load' });
        const waitFor = async (what, fn) => {
          try {
            await page.waitForFunction(fn, null, { timeout: 180_000, polling: 100 });
          } catch (e) {
            const error = await page.getByTestId('error').textContent().catch(() => '?');
            throw new Error(`${what} (${workers} workers): ${e.message}; error element: ${error}; ${problems.join('; ')}`);
          }
        };
        await waitFor('ready', () => !document.querySelector('[data-testid="evolve-start"]').disabled);
        await openAdvanced(page);
        for (const k of ['seed', 'population', 'generations', 'steps']) await page.getByTestId(`evolve-${k}`).fill(String(EVOLVE[k]));
        await page.getByTestId('evolve-start').click();
        await waitFor('evolution ends', () => window.__evoswim.evolution().phase === 'done');
        const e = await page.evaluate(() => window.__evoswim.evolution());
        assert.equal(e.workers, workers);
        results.evolve[`page ${workers}`] = { history: e.history, champion: e.champion };

        await waitFor('the path is loaded', () => window.__evoswim.path().length >= 2);
        await page.getByTestId('path-preset').selectOption('s-curve');
        await page.getByTestId('follow-creature').selectOption('creatures/swimmer-seed2.json');
        for (const k of ['seed', 'population', 'generations', 'steps']) await page.getByTestId(`train-${k}`).fill(String(TRAIN[k]));
        await page.getByTestId('train-start').click();
        await waitFor('training ends', () => window.__evoswim.training().phase === 'done');
        const t = await page.evaluate(() => window.__evoswim.training());
        results.train[`page ${workers}`] = { history: t.history, champion: t.champion };
        assert.deepEqual(problems, []);
      } finally {
        await page.close();
      }
    });
  }

  it('every cell of the matrix is the same run', () => {
    for (const stage of ['evolve', 'train']) {
      const cells = results[stage];
      assert.deepEqual(Object.keys(cells).sort(), ['native 1', 'native 2', 'page 1', 'page 2', 'wasm'], `${stage}: every cell ran`);
      const reference = cells['native 1'];
      for (const [where, r] of Object.entries(cells)) {
        // The page's history holds the fields the chart uses; compare those of the native history.
        const keys = Object.keys(r.history[0] ?? {});
        assert.ok(keys.includes('best') && keys.includes('mean') && keys.includes('generation'), `${stage}: ${where} history has ${keys}`);
        assert.equal(r.history.length, stage === 'evolve' ? EVOLVE.generations : TRAIN.generations, `${stage}: ${where} generations`);
        const ref = reference.history.map((h) => Object.fromEntries(keys.map((k) => [k, h[k]])));
        assert.deepEqual(stats(r.history), stats(ref), `${stage}: ${where} history`);
        assert.deepEqual(body(r.champion), body(reference.champion), `${stage}: ${where} champion`);
      }
    }
  });
});
