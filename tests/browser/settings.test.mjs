// The settings panel (lil-gui, web/src/client/gui.ts) and the explain panel
// (explain.ts) in the built page (dist/), in headless Chromium: both appear and
// work from the keyboard; values changed in the panel change what the runs do
// (the seed, the elite fraction, Table 1's ranges and the drag form in stage 1,
// k1 k2 k3 in stage 2, the drag form of the creature shown); a bad value is
// explained in one line in `error` by the core, runs refuse it, and the page
// keeps working; Reset puts back the paper's values; values persist over a
// reload and can come from the URL.
// Run after `vite build`: node --test --test-concurrency=1 tests/browser/settings.test.mjs
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { after, before, describe, it } from 'node:test';
import { openAdvanced, openPage, waiter } from './harness.mjs';
import { ROOT, NATIVE } from './paths.mjs';

/** A tiny stage-1 run. */
const TINY = { population: 4, generations: 2, steps: 20 };

describe('the settings and explain panels in Chromium', () => {
  let server;
  let page;
  let close;
  const problems = [];

  before(async () => {
    ({ server, page, close } = await openPage({ width: 1280, height: 860, query: '?watch=0', problems }));
  });

  after(() => close?.());

  const view = () => page.evaluate(() => window.__evoswim.settings());
  const errorText = async () => ((await page.getByTestId('error').isVisible()) ? ((await page.getByTestId('error').textContent()) ?? '') : '');

  const waitFor = waiter(() => page, problems, { polling: 50, state: async () => ({ settings: await view() }) });

  /** The text input of a panel control, its folder opened first. */
  async function control(testid, tag = 'input') {
    await openAdvanced(page);
    await page.evaluate((id) => {
      let el = document.querySelector(`[data-testid="${id}"]`);
      while (el) {
        if (el.classList?.contains('lil-closed')) el.querySelector(':scope > .lil-title')?.click();
        el = el.parentElement;
      }
    }, testid);
    const input = page.locator(`[data-testid="${testid}"] ${tag}`).first();
    await input.waitFor({ state: 'visible' });
    return input;
  }

  /** Types `value` into a panel control as a person would, and leaves it; waits for the core's check. */
  async function setControl(testid, value) {
    const input = await control(testid);
    await input.fill(String(value));
    await input.press('Enter');
    await waitFor('the settings are checked', () => window.__evoswim.settings().checked);
  }

  async function setDrag(form) {
    const select = await control('settings-drag_form', 'select');
    // lil-gui's options are indexed; their labels name the form.
    await select.selectOption({ label: form === 'printed' ? 'as printed (l²)' : 'consistent (l³, ours)' });
    await waitFor('the drag form is set', (f) => window.__evoswim.settings().settings.drag_form === f, form);
  }

  async function reset() {
    await openAdvanced(page);
    await page.locator('[data-testid="settings-reset"] button').click();
    await waitFor('back to the paper', () => window.__evoswim.settings().paper && window.__evoswim.settings().checked);
  }

  /** A tiny stage-1 run from the form's settings and the panel's; resolves to the evolution's view when done. */
  async function evolve(extra = {}) {
    await waitFor('Evolve is enabled', () => !document.querySelector('[data-testid="evolve-start"]').disabled);
    const s = { ...TINY, ...extra };
    await openAdvanced(page);
    await page.getByTestId('evolve-population').fill(String(s.population));
    await page.getByTestId('evolve-generations').fill(String(s.generations));
    await page.getByTestId('evolve-steps').fill(String(s.steps));
    await page.getByTestId('evolve-start').click();
    await waitFor('the run is done', () => window.__evoswim.evolution().phase === 'done', undefined, 120_000);
    // This run's champion (the one before may still be on screen for a moment): its fitness and settings.
    await waitFor('the champion is shown', () => {
      const p = JSON.parse(window.__evoswim.genome() ?? 'null')?.provenance;
      if (p?.made_by !== 'evoswim page, stage 1') return false;
      const s = window.__evoswim.settings().settings;
      const close = (a, b) => Math.abs(a - b) < 1e-6;
      return (
        p.fitness === window.__evoswim.evolution().best &&
        p.settings.seed === Number(document.querySelector('[data-testid="evolve-seed"]').value) &&
        p.settings.drag_form === s.drag_form &&
        close(p.settings.elite_fraction, s.elite_fraction) &&
        ['radius', 'length', 'body_parts'].every((k) => close(p.settings.ranges[k][0], s.ranges[k][0]) && close(p.settings.ranges[k][1], s.ranges[k][1]))
      );
    });
    return page.evaluate(() => ({ evolution: window.__evoswim.evolution(), genome: JSON.parse(window.__evoswim.genome()) }));
  }

  it('shows the settings panel, labelled and keyboard-reachable, with the paper’s values', async () => {
    // Closed at first, under "Advanced settings", below the two steps.
    assert.equal(await page.getByTestId('advanced').evaluate((d) => d.open), false);
    await openAdvanced(page);
    const panel = page.getByTestId('settings');
    await panel.waitFor({ state: 'visible' });
    assert.ok(await panel.locator('.lil-gui').count(), 'no lil-gui panel');
    const v = await view();
    assert.equal(v.paper, true);
    assert.equal(v.problem, null);
    // Table 1, section 8, equation 11.
    assert.deepEqual(v.settings.ranges.radius, [0.1, 0.4]);
    assert.deepEqual(v.settings.ranges.length, [0.2, 1]);
    assert.deepEqual(v.settings.ranges.body_parts, [3, 10]);
    assert.deepEqual(v.settings.ranges.control_points, [2, 6]);
    assert.deepEqual(v.settings.ranges.cycle_duration, [0.3, 1.2]);
    assert.deepEqual(
      [v.settings.elite_fraction, v.settings.copy_rate, v.settings.crossover_rate, v.settings.graft_rate, v.settings.random_rate, v.settings.fitter_probability],
      [0.2, 0.3, 0.3, 0.3, 0.1, 0.9],
    );
    assert.deepEqual([v.settings.k1, v.settings.k2, v.settings.k3], [0.1, 2, 1]);
    assert.equal(v.settings.drag_form, 'consistent');
    // Every input and select of the panel has an accessible name, and none is out of the tab order.
    const unnamed = await page.evaluate(() =>
      [...document.querySelectorAll('[data-testid="settings"] input, [data-testid="settings"] select, [data-testid="settings"] button')]
        .filter((el) => {
          const by = el.getAttribute('aria-labelledby');
          const named = (by && document.getElementById(by)?.textContent?.trim()) || el.textContent?.trim() || el.getAttribute('aria-label');
          return !named || el.tabIndex < 0;
        })
        .map((el) => el.outerHTML.slice(0, 80)),
    );
    assert.deepEqual(unnamed, []);
    // The seed is the form's: typed in one, it shows in the other.
    await page.getByTestId('evolve-seed').fill('7');
    await waitFor('the panel shows the form’s seed', () => window.__evoswim.settings().seed === 7);
    await setControl('settings-seed', 3);
    assert.equal(await page.getByTestId('evolve-seed').inputValue(), '3');
    // Reachable with Tab: the elite fraction's field takes the focus and the arrow keys.
    const elite = await control('settings-elite_fraction');
    await elite.focus();
    await page.keyboard.press('ArrowUp');
    await waitFor('ArrowUp raised the elite fraction', () => window.__evoswim.settings().settings.elite_fraction > 0.2);
    await reset();
    assert.deepEqual(problems, []);
  });

  it('opens and closes the explain panel with its button and the keyboard', async () => {
    const toggle = page.getByTestId('explain-toggle');
    const panel = page.getByTestId('explain');
    assert.equal(await panel.isVisible(), false);
    assert.equal(await toggle.getAttribute('aria-expanded'), 'false');
    assert.equal(await toggle.getAttribute('aria-controls'), 'explain');
    await toggle.click();
    await panel.waitFor({ state: 'visible' });
    assert.equal(await toggle.getAttribute('aria-expanded'), 'true');
    const text = (await panel.textContent()) ?? '';
    for (const needle of ['Figure 3', '(1)', '(2)', '(6–8)', '(10)', '(11)', '(12)', '(13)', 'k1', 'consistent', 'printed', 'Momentum is conserved', 'What to try next']) {
      assert.ok(text.includes(needle) || text.replace(/\s+/g, '').includes(needle.replace(/\s+/g, '')), `the explain panel lacks ${needle}`);
    }
    assert.equal(await page.evaluate(() => document.activeElement?.id), 'explain-title', 'the focus goes to the panel');
    // Escape closes it and gives the focus back to the button.
    await page.keyboard.press('Escape');
    await panel.waitFor({ state: 'hidden' });
    assert.equal(await page.evaluate(() => document.activeElement?.dataset.testid), 'explain-toggle');
    // Enter on the focused button opens it; the button again closes it.
    await page.keyboard.press('Enter');
    await panel.waitFor({ state: 'visible' });
    await toggle.click();
    await panel.waitFor({ state: 'hidden' });
    assert.equal(await toggle.getAttribute('aria-expanded'), 'false');
    assert.deepEqual(problems, []);
  });

  let paperBest = null;

  it('changes what stage 1 does: the seed, the elite fraction, the ranges, the drag form', async () => {
    await setControl('settings-seed', 1);
    const a = await evolve();
    paperBest = a.evolution.best;
    assert.ok(Number.isFinite(paperBest));
    assert.equal(a.genome.provenance.seed, 1);
    // The same settings again: the same run.
    const again = await evolve();
    assert.equal(again.evolution.best, paperBest);
    // Another seed through the panel: another run.
    await setControl('settings-seed', 2);
    const b = await evolve();
    assert.equal(b.genome.provenance.seed, 2);
    assert.notEqual(b.evolution.best, paperBest, 'seed 2 gave the best fitness of seed 1');
    await setControl('settings-seed', 1);

    // Elites are not run again: with half of 4 kept, generation 1 simulates 2 of them, with 20% (1 kept) 3.
    assert.equal(a.evolution.history[1].evaluated, 3);
    await setControl('settings-elite_fraction', 0.5);
    const elites = await evolve();
    assert.equal(elites.evolution.history[1].evaluated, 2);
    assert.ok(Math.abs(elites.genome.provenance.settings.elite_fraction - 0.5) < 1e-6);
    await reset();

    // Narrowed Table 1 ranges: every node of the champion inside them.
    await setControl('settings-ranges-radius-min', 0.3);
    await setControl('settings-ranges-radius-max', 0.35);
    await setControl('settings-ranges-length-min', 0.5);
    await setControl('settings-ranges-length-max', 0.6);
    await setControl('settings-ranges-body_parts-min', 4);
    await setControl('settings-ranges-body_parts-max', 4);
    assert.equal((await view()).problem, null);
    const narrow = await evolve();
    // (Provenance writes the core's f32 settings as f64.)
    const [lo, hi] = narrow.genome.provenance.settings.ranges.radius;
    assert.ok(Math.abs(lo - 0.3) < 1e-6 && Math.abs(hi - 0.35) < 1e-6, `provenance radius range ${lo}, ${hi}`);
    for (const n of narrow.genome.nodes) {
      assert.ok(n.radius >= 0.3 && n.radius <= 0.35, `radius ${n.radius}`);
      assert.ok(n.length >= 0.5 && n.length <= 0.6, `length ${n.length}`);
    }
    await waitFor('the champion’s 4 parts are shown', () => document.querySelector('[data-testid="body-parts"]').textContent === '4');
    await reset();

    // Printed water in the evaluations: another run from the same seed.
    await setDrag('printed');
    const printed = await evolve();
    assert.equal(printed.genome.provenance.settings.drag_form, 'printed');
    assert.notEqual(printed.evolution.best, paperBest, 'the printed drag form gave the same run');
    await reset();
    const back = await evolve();
    assert.equal(back.evolution.best, paperBest, 'back to the paper’s values, the run is the first one again');
    assert.deepEqual(problems, []);
  });

  it('downloads the settings as a file the native CLI runs to the same evolution', async () => {
    assert.ok(existsSync(NATIVE), `${NATIVE} is missing: run \`cargo build --release\``);
    await setControl('settings-seed', 5);
    await setControl('settings-crossover_rate', 0.6);
    await setControl('settings-ranges-cycle_duration-max', 0.8);
    await setDrag('printed');
    const run = await evolve();
    const dir = mkdtempSync(join(tmpdir(), 'evoswim-settings-'));
    try {
      const [download] = await Promise.all([page.waitForEvent('download'), page.locator('[data-testid="settings-download"] button').click()]);
      const file = join(dir, download.suggestedFilename());
      await download.saveAs(file);
      const settings = JSON.parse(readFileSync(file, 'utf8'));
      assert.equal(settings.seed, 5);
      assert.equal(settings.population, TINY.population);
      assert.equal(settings.drag_form, 'printed');
      assert.deepEqual(settings.ranges.cycle_duration, [0.3, 0.8]);
      const out = join(dir, 'best.json');
      const native = JSON.parse(execFileSync(NATIVE, ['evolve', '--settings', file, '--out', out, '--quiet'], { encoding: 'utf8' }));
      const figures = (h) => h.map(({ generation, best, mean, evaluated }) => ({ generation, best, mean, evaluated }));
      assert.deepEqual(figures(native.history), figures(run.evolution.history));
      assert.equal(native.best_fitness, run.evolution.best);
      const body = (g) => JSON.stringify({ ...g, provenance: undefined });
      assert.equal(body(JSON.parse(readFileSync(out, 'utf8'))), body(run.genome));
    } finally {
      rmSync(dir, { recursive: true, force: true });
    }
    await reset();
    await setControl('settings-seed', 1);
    assert.deepEqual(problems, []);
  });

  it('explains a bad value in one line from the core, refuses runs with it, and keeps working', async () => {
    // Within its cap each, but min above max.
    await setControl('settings-ranges-radius-min', 0.35);
    await setControl('settings-ranges-radius-max', 0.2);
    const v = await view();
    assert.equal(v.problem, 'ranges.radius: min 0.35 is above max 0.2');
    assert.equal(await errorText(), 'Settings: ranges.radius: min 0.35 is above max 0.2');
    // A run refuses the same values, in one line.
    await waitFor('Evolve is enabled', () => !document.querySelector('[data-testid="evolve-start"]').disabled);
    await page.getByTestId('evolve-start').click();
    await waitFor('the run is refused', () => /Could not start evolution: ranges\.radius: min 0\.35 is above max 0\.2/.test(document.querySelector('[data-testid="error"]').textContent));
    assert.ok(!(await errorText()).includes('\n'));
    // A value beyond the hard cap cannot be typed: the control holds it at the cap.
    await setControl('settings-ranges-radius-min', 0.01);
    assert.equal((await view()).settings.ranges.radius[0], 0.1);
    // All four breeding rates 0: no way to make a child.
    await reset();
    for (const k of ['copy_rate', 'crossover_rate', 'graft_rate', 'random_rate']) await setControl(`settings-${k}`, 0);
    assert.match((await view()).problem ?? '', /^copy_rate: the four breeding rates/);
    assert.match(await errorText(), /^Settings: copy_rate: the four breeding rates/);
    // k1 = k2 = k3 = 0 for stage 2.
    await reset();
    for (const k of ['k1', 'k2', 'k3']) await setControl(`settings-${k}`, 0);
    assert.match((await view()).problem ?? '', /^k1: k1, k2 and k3 are all 0/);
    // The page keeps working: the creature swims, and after Reset the error goes and a run works.
    const s0 = await page.evaluate(() => window.__evoswim.steps());
    await waitFor('the creature swims on', (s) => window.__evoswim.steps() > s || window.__evoswim.steps() < s, s0);
    await reset();
    assert.equal(await errorText(), '');
    const ok = await evolve();
    assert.equal(ok.evolution.best, paperBest);
    assert.deepEqual(problems, []);
  });

  it('resets to the paper’s values', async () => {
    await setControl('settings-graft_rate', 0.7);
    await setControl('settings-mutation-step', 0.4);
    await setControl('settings-ranges-dofs-max', 2);
    await setControl('settings-k2', 5);
    await setDrag('printed');
    let v = await view();
    assert.equal(v.paper, false);
    assert.equal(v.settings.graft_rate, 0.7);
    assert.equal(v.settings.mutation.step, 0.4);
    assert.deepEqual(v.settings.ranges.dofs, [1, 2]);
    assert.equal(v.settings.k2, 5);
    await reset();
    v = await view();
    assert.equal(v.settings.graft_rate, 0.3);
    assert.equal(v.settings.mutation.step, 0.1);
    assert.deepEqual(v.settings.ranges.dofs, [1, 3]);
    assert.equal(v.settings.k2, 2);
    assert.equal(v.settings.drag_form, 'consistent');
    // The controls show them too.
    assert.equal(await (await control('settings-graft_rate')).inputValue(), '0.3');
    assert.equal(await (await control('settings-k2')).inputValue(), '2');
    assert.equal(await (await control('settings-drag_form', 'select')).evaluate((el) => el.selectedOptions[0]?.textContent), 'consistent (l³, ours)');
    assert.deepEqual(problems, []);
  });

  it('swims the creature shown differently in printed water', async () => {
    // Pause, then step exactly 100 steps of the same creature in each water.
    await waitFor('a creature swims', () => window.__evoswim.genome() !== null && window.__evoswim.steps() > 0);
    if (!(await page.evaluate(() => window.__evoswim.playback().paused))) await page.getByTestId('pause').click();
    await waitFor('paused', () => window.__evoswim.playback().paused);
    const genome = await page.evaluate(() => window.__evoswim.genome());
    const swim = async () => {
      const steps = await page.evaluate(() => window.__evoswim.drive(10, 0.5));
      const after = await page.evaluate(() => ({ steps: window.__evoswim.steps(), com: window.__evoswim.com(), genome: window.__evoswim.genome() }));
      assert.equal(steps, 100);
      assert.equal(after.steps, 100);
      assert.equal(after.genome, genome, 'the same creature');
      return after.com;
    };
    await page.getByTestId('restart').click();
    const consistent = await swim();
    await setDrag('printed'); // the creature swims again, in printed water
    assert.equal(await page.evaluate(() => window.__evoswim.steps()), 0, 'changing the water restarts the creature');
    const printed = await swim();
    assert.notDeepEqual(printed, consistent, 'the printed drag form swam exactly as the consistent one');
    await setDrag('consistent');
    const again = await swim();
    assert.deepEqual(again, consistent, 'back in consistent water, the same swim');
    await page.getByTestId('pause').click();
    assert.deepEqual(problems, []);
  });

  it('changes what stage 2 does: k1, k2, k3', async () => {
    await openAdvanced(page);
    await page.getByTestId('train-population').fill('4');
    await page.getByTestId('train-generations').fill('1');
    await page.getByTestId('train-steps').fill('60');
    const train = async () => {
      await waitFor('Train is enabled', () => !document.querySelector('[data-testid="train-start"]').disabled);
      // The same creature each time (after training, the trained one is offered first).
      await page.getByTestId('follow-creature').selectOption('creatures/swimmer-seed2.json');
      const before = await page.evaluate(() => window.__evoswim.training().phase);
      await page.getByTestId('train-start').click();
      // A run that follows a finished one: wait for this one to start before waiting for its end.
      if (before === 'done') await waitFor('training started', () => window.__evoswim.training().phase !== 'done');
      await waitFor('training is done', () => window.__evoswim.training().phase === 'done', undefined, 120_000);
      return page.evaluate(() => window.__evoswim.training().best);
    };
    const paper = await train();
    assert.ok(Number.isFinite(paper));
    await setControl('settings-k1', 1);
    await setControl('settings-k2', 0);
    await setControl('settings-k3', 0);
    const onlyDistance = await train();
    assert.ok(Number.isFinite(onlyDistance));
    assert.notEqual(onlyDistance, paper);
    await reset();
    assert.equal(await train(), paper, 'back to the paper’s k, the same training');
    assert.deepEqual(problems, []);
  });

  it('keeps the values over a reload, and takes them from the URL', async () => {
    await setControl('settings-ranges-radius-max', 0.25);
    await setDrag('printed');
    await page.reload({ waitUntil: 'load' });
    await openAdvanced(page);
    await page.getByTestId('settings').waitFor({ state: 'visible' });
    let v = await view();
    assert.deepEqual(v.settings.ranges.radius, [0.1, 0.25]);
    assert.equal(v.settings.drag_form, 'printed');
    await reset();
    // From the URL, over what is stored; a bad parameter is reported and left out.
    await page.goto(`${server.url}?k1=0.5&ranges.length=0.3,0.6&drag_form=printed&elite_fraction=lots`, { waitUntil: 'load' });
    await waitFor('the settings are checked', () => window.__evoswim.settings().checked);
    v = await view();
    assert.equal(v.settings.k1, 0.5);
    assert.deepEqual(v.settings.ranges.length, [0.3, 0.6]);
    assert.equal(v.settings.drag_form, 'printed');
    assert.equal(v.settings.elite_fraction, 0.2);
    assert.match(await errorText(), /URL elite_fraction: "lots" is not a number/);
    // Out of the caps from the URL: the core says so.
    await page.goto(`${server.url}?ranges.radius=0.05,0.3`, { waitUntil: 'load' });
    await waitFor('the settings are checked', () => window.__evoswim.settings().checked);
    assert.equal((await view()).problem, 'ranges.radius: [0.05, 0.3] is outside the allowed [0.1, 0.4]');
    assert.match(await errorText(), /^Settings: ranges\.radius: \[0\.05, 0\.3\] is outside the allowed \[0\.1, 0\.4\]$/);
    await reset();
    assert.equal(await errorText(), '');
    assert.deepEqual(problems, []);
  });
});
