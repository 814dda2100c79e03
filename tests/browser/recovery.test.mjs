// Nothing lost, in the built page (dist/) in headless Chromium with real
// workers: an evaluation worker that crashes, and one that hangs, mid-run are
// replaced and their work redone, and the run ends exactly as the native CLI's;
// a training interrupted by a reload, and one whose tab crashed between
// generations, resumes from the last finished generation to the native result.
// Run after `vite build` and `cargo build --release`: node --test tests/browser/
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { after, before, describe, it } from 'node:test';
import { openAdvanced, openPage, waiter } from './harness.mjs';
import { ROOT, NATIVE } from './paths.mjs';

// Faults and reloads land mid-run by construction, not by luck: in watch mode
// (the page's default) a run waits after each generation until its champion has
// been shown for a swim cycle, so with the scene paused it holds at a generation
// boundary for as long as the test needs.
const EVOLVE = { seed: 4, population: 12, generations: 6, steps: 1000 };
const TRAIN = { seed: 3, population: 8, generations: 5, steps: 600 };

function native(args) {
  assert.ok(existsSync(NATIVE), `${NATIVE} is missing: run \`cargo build --release\``);
  return JSON.parse(execFileSync(NATIVE, [...args, '--quiet'], { cwd: ROOT, encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'] }));
}

describe('nothing lost: worker faults and reloads in Chromium', () => {
  let server;
  let browser;
  let page;
  let watch;
  let close;
  let dir;
  const problems = [];

  before(async () => {
    dir = mkdtempSync(join(tmpdir(), 'evoswim-recovery-'));
    // Only uncaught errors count: the faults injected here are reported on the console.
    ({ server, browser, page, watch, close } = await openPage({ query: '?workers=2', problems, consoleErrors: false }));
  });

  after(async () => {
    await close?.();
    if (dir) rmSync(dir, { recursive: true, force: true });
  });

  const waitFor = waiter(() => page, problems, {
    timeout: 120_000,
    state: (p) => p.evaluate(() => ({ evolution: window.__evoswim.evolution(), training: window.__evoswim.training() })),
  });

  async function fill(prefix, settings) {
    await openAdvanced(page);
    for (const [k, v] of Object.entries(settings)) await page.getByTestId(`${prefix}-${k}`).fill(String(v));
  }

  /** Pauses the scene, and waits until the run of `stage` is held at a generation boundary, its champion on show. */
  async function holdAtBoundary(stage) {
    if (!(await page.evaluate(() => window.__evoswim.playback().paused))) await page.getByTestId('pause').click();
    await waitFor(`the ${stage} run holds after a generation`, (hook) => window.__evoswim[hook]().watching !== null, stage === 'evolve' ? 'evolution' : 'training');
  }

  async function play() {
    if (await page.evaluate(() => window.__evoswim.playback().paused)) await page.getByTestId('pause').click();
  }

  it('stage 1: a crashed and a hung worker are replaced, and the run equals the native one', async () => {
    await waitFor('the page is ready', () => !document.querySelector('[data-testid="evolve-start"]').disabled);
    await fill('evolve', EVOLVE);
    await page.getByTestId('evolve-start').click();
    await waitFor('generation 1', () => window.__evoswim.evolution().generation >= 1);
    await holdAtBoundary('evolve');
    const heldAt = (await page.evaluate(() => window.__evoswim.evolution())).generation;
    assert.ok(heldAt < EVOLVE.generations, `held at generation ${heldAt}`);
    // Both workers fail on their next batch: one dies, one never answers.
    await page.evaluate(() => {
      window.__evoswim.fault('evolve', 0, 'crash');
      window.__evoswim.fault('evolve', 1, 'hang');
    });
    await play();
    await waitFor('a replaced worker is reported', () => /took its place/.test(document.querySelector('[data-testid="error"]').textContent));
    const error = await page.getByTestId('error').textContent();
    await waitFor('the run ends', () => window.__evoswim.evolution().phase === 'done');
    const view = await page.evaluate(() => window.__evoswim.evolution());
    // The last of the two reports (the error event's text says "Uncaught Error: injected crash").
    assert.match(error, /failed: (Uncaught Error: )?(injected crash|it stopped answering \(hung\)); a new one took its place and its work is redone/);
    assert.equal(view.workers, 2, 'both workers are back');
    const out = join(dir, 'evolved.json');
    const args = ['evolve', '--seed', EVOLVE.seed, '--population', EVOLVE.population, '--generations', EVOLVE.generations, '--steps', EVOLVE.steps];
    const n = native([...args.map(String), '--threads', '2', '--out', out]);
    assert.deepEqual(
      view.history.map((h) => [h.generation, h.best, h.mean]),
      n.history.map((h) => [h.generation, h.best, h.mean]),
    );
    assert.equal(view.best, n.best_fitness);
  });

  /** Training as the native CLI does it: the page's default creature on the s-curve. */
  function nativeTraining() {
    const out = join(dir, 'trained.json');
    const args = ['train', '--creature', 'public/creatures/swimmer-seed2.json', '--path', 'public/paths/s-curve.json'];
    for (const [k, v] of Object.entries(TRAIN)) args.push(`--${k}`, String(v));
    const result = native([...args, '--threads', '2', '--out', out]);
    return { result, genome: JSON.parse(readFileSync(out, 'utf8')) };
  }

  async function startTraining() {
    await waitFor('the path is loaded', () => window.__evoswim.path().length >= 2);
    await page.getByTestId('path-preset').selectOption('s-curve');
    await page.getByTestId('follow-creature').selectOption('creatures/swimmer-seed2.json');
    await fill('train', TRAIN);
    await page.getByTestId('train-start').click();
    await waitFor('training generation 1 is saved', () => {
      const t = window.__evoswim.training();
      return t.phase === 'running' && t.stored !== null && t.stored >= 1;
    });
    // Held between generations, so the reload or the crash lands mid-run.
    await holdAtBoundary('train');
    await waitFor('the generation held at is saved', () => {
      const t = window.__evoswim.training();
      return t.stored === t.generation;
    });
    const t = await page.evaluate(() => window.__evoswim.training());
    assert.ok(t.phase === 'running' && t.generation < TRAIN.generations, `training at generation ${t.generation}, ${t.phase}`);
  }

  async function resumeTraining(expected) {
    await waitFor('the saved training is offered', () => {
      const el = document.querySelector('[data-testid="train-saved"]');
      return el && !el.hidden && window.__evoswim.training().saved !== null;
    });
    const offered = await page.evaluate(() => window.__evoswim.training().saved);
    assert.equal(offered.done, false);
    assert.ok(offered.generation >= 1, `saved at generation ${offered.generation}`);
    await page.getByTestId('train-resume').click();
    await waitFor('the resumed training ends', () => window.__evoswim.training().phase === 'done');
    const view = await page.evaluate(() => window.__evoswim.training());
    assert.deepEqual(view.history, expected.result.history, 'the same generations as an uninterrupted native run');
    assert.equal(view.best, expected.result.best_fitness);
    // The editor shows the path the training was on, and the champion is on offer to follow.
    const points = await page.evaluate(() => window.__evoswim.path());
    assert.deepEqual(points, JSON.parse(readFileSync(join(ROOT, 'public/paths/s-curve.json'), 'utf8')).points);
  }

  it('stage 2: a reload mid-training resumes from the last finished generation to the native result', async () => {
    const expected = nativeTraining();
    await startTraining();
    await page.reload({ waitUntil: 'load' });
    await resumeTraining(expected);
  });

  it('stage 2: the saved state survives a crash of the tab between generations', async () => {
    const expected = nativeTraining();
    await page.getByTestId('train-discard').click().catch(() => {});
    await startTraining();
    // The renderer dies (as a tab that crashes); a new tab of the same browser profile opens the page.
    const cdp = await browser.context.newCDPSession(page);
    const crashed = new Promise((resolve) => page.once('crash', resolve));
    void cdp.send('Page.crash').catch(() => {}); // never answers: the renderer is gone
    // Bounded, and the bound must not be what ended the wait: the tab crashed.
    const outcome = await Promise.race([
      crashed.then(() => 'crashed'),
      new Promise((resolve) => setTimeout(() => resolve('no crash within 5 s'), 5000)),
    ]);
    assert.equal(outcome, 'crashed', 'Page.crash took the renderer down');
    const old = page;
    page = await browser.context.newPage();
    await old.close().catch(() => {});
    watch(page);
    await page.goto(`${server.url}?workers=2`, { waitUntil: 'load' });
    await resumeTraining(expected);
  });
});
