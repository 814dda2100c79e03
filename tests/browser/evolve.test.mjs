// Stage 1 in the built page (dist/), in headless Chromium: settings typed into
// the form, Evolve, the live figures and chart, Pause, a reload that offers the
// saved run, Resume going on from where it was, the champion swimming, and the
// generations equal to the native CLI's for the same settings. Then bad saved
// runs in IndexedDB: explained in one line, and the page keeps working.
// Run after `vite build` and `cargo build --release`: node --test tests/browser/
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { after, before, describe, it } from 'node:test';
import { openAdvanced, openPage, waiter } from './harness.mjs';
import { ROOT, NATIVE } from './paths.mjs';

// Watch mode (the page's default) shows each generation's champion for at
// least 2 s of simulated time before the next generation is evaluated, so a
// run of 30 generations lasts at least a minute of playback however fast the
// machine: the test pauses, reloads and resumes well inside it. The native
// check below runs as many generations as the page did.
const SETTINGS = { seed: 1, population: 10, generations: 30, steps: 300 };

describe('stage 1 evolution in Chromium', () => {
  let server;
  let page;
  let close;
  const problems = [];

  before(async () => {
    ({ server, page, close } = await openPage({ problems }));
  });

  after(() => close?.());

  const evolution = () => page.evaluate(() => window.__evoswim.evolution());
  const generation = async () => {
    const text = (await page.getByTestId('generation').textContent())?.trim() ?? '';
    assert.match(text, /^\d+$/, `generation shows ${JSON.stringify(text)}`);
    return Number(text);
  };

  /** Waits for `fn` in the page; on a time-out says where evolution stood and what the page said. */
  const waitFor = waiter(() => page, problems, { timeout: 120_000, state: async () => ({ evolution: { ...(await evolution()), history: undefined } }) });

  /** The chart's canvas: drawn (many pixels set) and showing the best line's yellow. */
  async function chartPixels() {
    return page.evaluate(() => {
      const chart = document.querySelector('[data-testid="fitness-chart"]');
      const canvas = chart?.querySelector('canvas');
      if (!canvas) return null;
      const ctx = canvas.getContext('2d');
      const { data } = ctx.getImageData(0, 0, canvas.width, canvas.height);
      let drawn = 0;
      let yellow = 0;
      for (let i = 0; i < data.length; i += 4) {
        if (data[i + 3] > 0) drawn++;
        if (data[i] > 200 && data[i + 1] > 170 && data[i + 2] < 120 && data[i + 3] > 100) yellow++;
      }
      return { width: canvas.width, height: canvas.height, drawn, yellow };
    });
  }

  /** Champion on screen: the genome shown came from this run, and it swims. */
  async function assertChampionSwims() {
    await waitFor('the champion is shown', () => (window.__evoswim.genome() ?? '').includes('evoswim page, stage 1'));
    const s0 = await page.evaluate(() => window.__evoswim.steps());
    const genome = await page.evaluate(() => window.__evoswim.genome());
    await waitFor('the champion swims', ([s, g]) => window.__evoswim.genome() !== g || window.__evoswim.steps() >= s + 5, [s0, genome], 30_000);
    const provenance = JSON.parse(await page.evaluate(() => window.__evoswim.genome())).provenance;
    assert.equal(provenance.seed, SETTINGS.seed);
    assert.equal(provenance.settings.population, SETTINGS.population);
  }

  let pausedAt = 0;

  it('evolves with the settings typed in, shows the figures and the chart, and pauses', async () => {
    await waitFor('Evolve is enabled', () => !document.querySelector('[data-testid="evolve-start"]').disabled);
    assert.equal(await page.getByTestId('evolve-resume').isVisible(), false, 'a fresh profile offers no saved run');
    assert.equal(await page.getByTestId('evolve-watch').isChecked(), true, 'watch mode is on by default');
    await openAdvanced(page);
    await page.getByLabel('seed', { exact: true }).fill(String(SETTINGS.seed));
    await page.getByLabel('population', { exact: true }).fill(String(SETTINGS.population));
    await page.getByLabel('generations', { exact: true }).fill(String(SETTINGS.generations));
    await page.getByLabel('steps per evaluation', { exact: true }).fill(String(SETTINGS.steps));
    assert.equal(await page.getByLabel(/phase shift/).isChecked(), false);
    await page.getByTestId('evolve-start').click();
    await waitFor('generation reaches 2', () => Number(document.querySelector('[data-testid="generation"]').textContent) >= 2);

    const pause = page.getByTestId('evolve-pause');
    assert.equal(await pause.textContent(), 'Pause evolution');
    await pause.focus();
    await page.keyboard.press('Enter');
    // The button answers at once, before the coordinator has.
    assert.equal(await pause.textContent(), 'Continue evolution');
    assert.equal(await pause.getAttribute('aria-pressed'), 'true');
    // Paused once the evaluations in flight are back, and the state is in IndexedDB.
    await waitFor('paused and saved', () => {
      const v = window.__evoswim.evolution();
      return v.phase === 'paused' && v.saved?.phase === 'paused' && v.saved.generation === v.generation;
    });
    pausedAt = await generation();
    assert.ok(pausedAt >= 2 && pausedAt < SETTINGS.generations, `paused at generation ${pausedAt}`);
    // Unpaused, 80 more steps of the scene would have let at least one more generation through.
    const s0 = await page.evaluate(() => window.__evoswim.steps());
    await waitFor('80 steps of the scene', (s) => window.__evoswim.steps() >= s + 80, s0);
    assert.equal(await generation(), pausedAt, 'the generation went on while paused');

    const v = await evolution();
    assert.equal(v.history.length, pausedAt);
    assert.equal(v.chartPoints, pausedAt);
    assert.equal(v.evaluations, v.history.reduce((n, h) => n + h.evaluated, 0));
    const best = Number((await page.getByTestId('best-fitness').textContent())?.trim());
    assert.ok(Number.isFinite(best), 'best-fitness is not a number');
    assert.equal(best.toFixed(3), Math.max(...v.history.map((h) => h.best)).toFixed(3));
    const workers = Number((await page.getByTestId('workers').textContent())?.trim());
    assert.ok(Number.isInteger(workers) && workers >= 1, `workers: ${workers}`);
    assert.equal(workers, v.workers);

    const progress = page.locator('progress[data-testid="evolve-progress"]');
    assert.equal(await progress.count(), 1);
    assert.ok((await progress.getAttribute('max')) !== null);

    const chart = await chartPixels();
    assert.ok(chart, 'fitness-chart has no canvas');
    assert.ok(chart.width >= 150 && chart.height >= 100, `chart canvas ${chart.width}x${chart.height}`);
    assert.ok(chart.drawn > 500, `only ${chart.drawn} pixels drawn on the chart`);
    assert.ok(chart.yellow > 20, `only ${chart.yellow} pixels of the best line`);

    await assertChampionSwims();
    assert.deepEqual(problems, []);
  });

  it('offers the saved run after a reload, and resuming goes on from where it was', async () => {
    await page.reload({ waitUntil: 'load' });
    const resume = page.getByTestId('evolve-resume');
    await resume.waitFor({ state: 'visible', timeout: 30_000 });
    assert.equal(await page.getByTestId('evolve-discard').isVisible(), true);
    assert.equal(await generation(), pausedAt, 'the saved generation is not shown after the reload');
    const offered = await evolution();
    assert.equal(offered.resumable, true);
    assert.equal(offered.chartPoints, pausedAt);
    // The settings of the saved run are back in the form.
    assert.equal(await page.getByLabel('population', { exact: true }).inputValue(), String(SETTINGS.population));
    await assertChampionSwims();

    await resume.focus();
    await page.keyboard.press('Enter');
    await waitFor(
      'the generation goes on after resuming',
      (k) => Number(document.querySelector('[data-testid="generation"]').textContent) >= k,
      pausedAt + 2,
    );
    // It only goes forward: sampled over 10 frames of the page.
    const seen = await page.evaluate(
      () =>
        new Promise((resolve) => {
          const out = [];
          const tick = () => {
            out.push(Number(document.querySelector('[data-testid="generation"]').textContent));
            if (out.length < 10) requestAnimationFrame(tick);
            else resolve(out);
          };
          tick();
        }),
    );
    assert.ok(
      seen.every((g, i) => g >= pausedAt + 2 && (i === 0 || g >= seen[i - 1])),
      `generations seen after resuming: ${seen}`,
    );
    assert.equal(await resume.isVisible(), false);
    assert.equal(await page.getByTestId('evolve-pause').textContent(), 'Pause evolution');
    // Pause, so the figures hold still to be compared.
    await page.getByTestId('evolve-pause').click();
    await waitFor('paused again', () => window.__evoswim.evolution().phase === 'paused');
    const v = await evolution();
    assert.ok(v.generation >= pausedAt + 2);
    assert.equal(v.history.length, v.generation);
    assert.deepEqual(
      v.history.map((h) => h.generation),
      v.history.map((_, i) => i),
    );
    assert.deepEqual(problems, []);
  });

  it('gives the native CLI’s generations, across the pause and the reload', async (t) => {
    if (!existsSync(NATIVE)) {
      assert.fail(`${NATIVE} is missing: run \`cargo build --release\``);
    }
    const v = await evolution();
    const dir = mkdtempSync(join(tmpdir(), 'evoswim-evolve-browser-'));
    t.after(() => rmSync(dir, { recursive: true, force: true }));
    const out = join(dir, 'best.json');
    const args = ['evolve', '--seed', String(SETTINGS.seed), '--population', String(SETTINGS.population)];
    args.push('--generations', String(v.generation), '--steps', String(SETTINGS.steps), '--out', out, '--quiet');
    const native = JSON.parse(execFileSync(NATIVE, args, { cwd: ROOT, encoding: 'utf8' }));
    assert.deepEqual(
      v.history,
      native.history.map((h) => ({ generation: h.generation, best: h.best, mean: h.mean, evaluated: h.evaluated })),
    );
    assert.equal(v.best, native.best_fitness);
  });

  it('explains a saved state the core refuses, in one line, and keeps working', async () => {
    await writeSavedRun(page, {
      format: 'evoswim-run',
      version: 1,
      settings: { seed: 5, population: 10, generations: 4, steps: 60, phase_shift: false },
      state: '{"settings": {"population": 10}, "bogus": true}',
      generation: 0,
      generations: 4,
      done: false,
      history: '[]',
      champion: null,
      best: null,
      savedAt: new Date().toISOString(),
    });
    await page.reload({ waitUntil: 'load' });
    await page.getByTestId('evolve-resume').waitFor({ state: 'visible', timeout: 30_000 });
    await page.getByTestId('evolve-resume').click();
    const error = page.getByTestId('error');
    await error.waitFor({ state: 'visible', timeout: 30_000 });
    const text = (await error.textContent()) ?? '';
    assert.match(text, /^Could not resume the saved run: \S/);
    assert.doesNotMatch(text, /\n/);
    // Still usable: discard it, then a short run goes to the end.
    await page.getByTestId('evolve-discard').click();
    assert.equal(await page.getByTestId('evolve-resume').isVisible(), false);
    await openAdvanced(page);
    await page.getByLabel('generations', { exact: true }).fill('2');
    await page.getByTestId('evolve-start').click();
    await waitFor('a short run finishes', () => window.__evoswim.evolution().phase === 'done');
    assert.equal(await generation(), 2);
    assert.equal(await error.isVisible(), false, 'a new run should clear the old error');
  });

  it('explains an unreadable saved record in one line and discards it', async () => {
    await writeSavedRun(page, 42);
    await page.reload({ waitUntil: 'load' });
    const error = page.getByTestId('error');
    await error.waitFor({ state: 'visible', timeout: 30_000 });
    const text = (await error.textContent()) ?? '';
    assert.match(text, /^The saved run in this browser is unreadable and was discarded \(saved run: record: is not an object\)$/);
    await waitFor('Evolve is enabled', () => !document.querySelector('[data-testid="evolve-start"]').disabled);
    assert.equal(await page.getByTestId('evolve-resume').isVisible(), false);
    assert.equal(await generation(), 0);
    await page.waitForFunction(() => (window.__evoswim?.steps() ?? 0) > 0, null, { timeout: 30_000 });
    // The bad record is gone: the next visit is clean.
    await page.reload({ waitUntil: 'load' });
    await waitFor('Evolve is enabled', () => !document.querySelector('[data-testid="evolve-start"]').disabled);
    assert.equal(await error.isVisible(), false);
  });

  it('explains evaluation workers that fail to load in one line, and continuing with new ones recovers', async () => {
    server.block(/eval\.worker-/);
    try {
      await page.reload({ waitUntil: 'load' });
      await waitFor('Evolve is enabled', () => !document.querySelector('[data-testid="evolve-start"]').disabled);
      await openAdvanced(page);
      await page.getByLabel('population', { exact: true }).fill('10');
      await page.getByLabel('generations', { exact: true }).fill('2');
      await page.getByLabel('steps per evaluation', { exact: true }).fill('60');
      await page.getByTestId('evolve-start').click();
      await waitFor('the run is paused for want of workers', () => window.__evoswim.evolution().phase === 'paused');
      const error = page.getByTestId('error');
      assert.equal(await error.isVisible(), true);
      const text = (await error.textContent()) ?? '';
      assert.match(text, /^Evolution: Evaluation worker \d of \d failed: .+; 0 left; the run is paused/);
      assert.doesNotMatch(text, /\n/);
      assert.equal(await generation(), 0);
      assert.ok(server.requests.some(([status, path]) => status === 404 && /eval\.worker-/.test(path)));
    } finally {
      server.block(null);
    }
    // The scene still runs, and Continue brings up a new pool that finishes the run.
    const steps = await page.evaluate(() => window.__evoswim.steps());
    await page.waitForFunction((s) => window.__evoswim.steps() > s, steps, { timeout: 30_000 });
    await page.getByTestId('evolve-pause').click();
    await waitFor('the run finishes with new workers', () => window.__evoswim.evolution().phase === 'done');
    assert.equal(await generation(), 2);
    assert.ok(Number((await page.getByTestId('workers').textContent())?.trim()) >= 1);
  });
});

/** Puts `record` where the page keeps its saved run (IndexedDB evoswim / runs / stage1). */
async function writeSavedRun(page, record) {
  await page.evaluate(
    (value) =>
      new Promise((resolve, reject) => {
        const open = indexedDB.open('evoswim', 1);
        open.onupgradeneeded = () => open.result.createObjectStore('runs');
        open.onerror = () => reject(open.error);
        open.onsuccess = () => {
          const tx = open.result.transaction('runs', 'readwrite');
          tx.objectStore('runs').put(value, 'stage1');
          tx.oncomplete = () => {
            open.result.close();
            resolve();
          };
          tx.onerror = () => reject(tx.error);
        };
      }),
    record,
  );
}
