// The classroom controls in the built page (dist/), in headless Chromium:
// pause and a single step; fast forward and slow motion compared by steps over
// the same driven frames (never by wall time, which a loaded machine bends);
// shortcuts that stay out of text fields; the toggles, with drag arrows and joint
// axes drawn from the simulation's own overlay; Figure 9's signal plot; Figure
// 12's strobe and Figure 13's trajectory as PNG downloads; Figure 11's charts
// staying after a tiny run of each stage, and their CSV downloads.
// Run after `vite build`: node --test --test-concurrency=1 tests/browser/classroom.test.mjs
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { after, before, describe, it } from 'node:test';
import { PNG } from 'pngjs';
import { openAdvanced, openPage, waiter } from './harness.mjs';

const PNG_MAGIC = [0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a];

describe('the classroom controls in Chromium', () => {
  let page;
  let close;
  const problems = [];

  before(async () => {
    ({ page, close } = await openPage({ width: 1280, height: 800, problems }));
    await waitFor('the creature swims', () => (window.__evoswim?.steps() ?? 0) >= 3, undefined, 60_000);
  });

  after(() => close?.());

  const hook = (name, ...args) => page.evaluate(([n, a]) => window.__evoswim[n](...a), [name, args]);
  const steps = () => hook('steps');
  const classroom = () => hook('classroom');

  const waitFor = waiter(() => page, problems, { timeout: 30_000, polling: 50 });

  /** Focus on nothing in particular, as after clicking the page's background. */
  const blur = () => page.evaluate(() => document.activeElement instanceof HTMLElement && document.activeElement.blur());

  /** Pauses (Space on the page) and waits for a request in flight to land. */
  async function pause() {
    if ((await hook('playback')).paused) return;
    await blur();
    await page.keyboard.press('Space');
    assert.equal((await hook('playback')).paused, true, 'Space did not pause');
    await settle();
  }

  /** Waits until no frame request is in flight (none is sent while paused); returns the steps. */
  async function settle() {
    await waitFor('no frame request in flight', () => !window.__evoswim.inFlight());
    return steps();
  }

  /** Waits for `n` more animation frames: what would have moved, had anything been asked for. */
  async function frames(n) {
    const f0 = await hook('frames');
    await waitFor(`${n} frames`, ([f, k]) => window.__evoswim.frames() >= f + k, [f0, n]);
  }

  async function download(testid) {
    const [file] = await Promise.all([page.waitForEvent('download', { timeout: 30_000 }), page.getByTestId(testid).click()]);
    const path = await file.path();
    return { name: file.suggestedFilename(), bytes: readFileSync(path) };
  }

  it('labels the playback controls and shows the speed', async () => {
    for (const name of ['Pause', 'Step', 'Slower', 'Faster']) assert.equal(await page.getByRole('button', { name, exact: true }).count(), 1, name);
    assert.equal((await page.getByTestId('speed').textContent())?.trim(), '1×');
    assert.equal(await page.getByTestId('pause').getAttribute('aria-keyshortcuts'), 'Space');
    assert.deepEqual(await hook('playback'), { speed: 1, paused: false });
  });

  it('pauses, then a single step advances exactly one step', async () => {
    await pause();
    assert.equal(await page.getByRole('button', { name: 'Play', exact: true }).count(), 1, 'the Pause button offers Play');
    const held = await steps();
    await frames(30);
    assert.equal(await steps(), held, 'steps advanced while paused');

    await page.keyboard.press('.');
    await waitFor('one step', (s) => window.__evoswim.steps() === s + 1, held);
    await settle();
    await frames(30);
    assert.equal(await steps(), held + 1, 'a single step took more than one step');

    // The Step button, from the keyboard.
    await page.getByTestId('step').focus();
    await page.keyboard.press('Enter');
    await waitFor('a second step', (s) => window.__evoswim.steps() === s + 2, held);
    await settle();
    await frames(20);
    assert.equal(await steps(), held + 2);
    assert.equal((await hook('playback')).paused, true);
  });

  it('fast forward takes more fixed steps over the same frames, slow motion fewer', async () => {
    await pause();
    // 60 frames of 1/60 s: one second of wall time at each speed.
    const at1 = await hook('drive', 60, 1 / 60);
    await blur();
    await page.keyboard.press(']');
    await page.keyboard.press(']');
    assert.equal((await page.getByTestId('speed').textContent())?.trim(), '4×');
    assert.equal((await hook('playback')).speed, 4);
    const at4 = await hook('drive', 60, 1 / 60);
    await page.getByTestId('faster').click();
    assert.equal((await page.getByTestId('speed').textContent())?.trim(), '8×');
    assert.equal(await page.getByTestId('faster').isDisabled(), true, 'Faster is disabled at the fastest');
    const at8 = await hook('drive', 60, 1 / 60);
    for (let i = 0; i < 5; i++) await page.keyboard.press('[');
    assert.equal((await page.getByTestId('speed').textContent())?.trim(), '0.25×');
    const atQuarter = await hook('drive', 60, 1 / 60);
    // The step is always dt = 0.05 s: 20 steps a second at 1×.
    assert.deepEqual([atQuarter, at1, at4, at8], [5, 20, 80, 160]);
    await page.keyboard.press(']');
    await page.keyboard.press(']');
    assert.equal((await hook('playback')).speed, 1);
  });

  it('keeps the shortcuts out of text fields', async () => {
    await pause();
    const held = await steps();
    await openAdvanced(page);
    const seed = page.getByTestId('evolve-seed');
    await seed.focus();
    await page.keyboard.press('.');
    await page.keyboard.press(']');
    await page.keyboard.press('Space');
    await frames(30);
    assert.equal(await steps(), held, '. in a number field stepped the simulation');
    assert.deepEqual(await hook('playback'), { speed: 1, paused: true });
    await seed.fill('1');
  });

  it('shows the toggles, and drag arrows and joint axes from the simulation', async () => {
    for (const name of ['drag force and torque arrows', 'joint axes', 'target point and look-ahead', 'trajectory dots every 10 steps', 'strobe: the body every 30 steps']) {
      assert.equal(await page.getByLabel(name, { exact: false }).count(), 1, `no checkbox labelled ${name}`);
    }
    await pause();
    let c = await classroom();
    assert.equal(c.overlays.forceArrows, 0);
    assert.equal(c.overlays.jointAxes, 0);
    const received = c.overlaysReceived;
    // Keyboard: focus the box and press Space.
    await page.getByTestId('show-drag').focus();
    await page.keyboard.press('Space');
    assert.equal(await page.getByTestId('show-drag').isChecked(), true);
    await page.getByTestId('show-axes').check();
    await blur();
    await page.keyboard.press('.');
    await waitFor('an overlay arrives', (n) => window.__evoswim.classroom().overlaysReceived > n, received);
    c = await classroom();
    const parts = Number(await page.getByTestId('body-parts').textContent());
    assert.ok(c.overlays.forceArrows >= 1 && c.overlays.forceArrows <= parts, `force arrows ${c.overlays.forceArrows} of ${parts} parts`);
    assert.ok(c.overlays.jointAxes >= 1, 'no joint axis drawn');
    await page.getByTestId('show-drag').uncheck();
    await page.getByTestId('show-axes').uncheck();
    c = await classroom();
    assert.equal(c.overlays.forceArrows, 0);
    assert.equal(c.overlays.jointAxes, 0);
    // The dots: kept, and shown or hidden.
    assert.equal(c.trailShown, true);
    await page.getByTestId('show-trail').uncheck();
    assert.equal((await classroom()).trailShown, false);
    await page.getByTestId('show-trail').check();
    assert.equal((await classroom()).trailShown, true);
  });

  it("plots a joint DOF's target and actual angle (Figure 9)", async () => {
    await page.getByTestId('show-signal').check();
    await blur();
    await page.keyboard.press('Space'); // play
    await waitFor('samples on the plot', () => window.__evoswim.classroom().signal.points >= 15);
    const s = (await classroom()).signal;
    assert.equal(s.shown, true);
    assert.ok(s.dofs >= 1);
    assert.equal(await page.getByTestId('signal-dof').locator('option').count(), s.dofs);
    assert.ok(Number.isFinite(s.last.target) && Number.isFinite(s.last.angle), JSON.stringify(s.last));
    if (s.dofs >= 2) {
      await page.getByTestId('signal-dof').selectOption('1');
      assert.equal((await classroom()).signal.dof, 1);
    }
    // The target's yellow line is on the plot's canvas.
    const drawn = await page.evaluate(() => {
      const canvas = document.querySelector('[data-testid="signal-plot"] canvas');
      const { data } = canvas.getContext('2d').getImageData(0, 0, canvas.width, canvas.height);
      let yellow = 0;
      for (let i = 0; i < data.length; i += 4) if (data[i] > 200 && data[i + 1] > 170 && data[i + 2] < 120 && data[i + 3] > 100) yellow++;
      return yellow;
    });
    assert.ok(drawn > 20, `only ${drawn} yellow pixels on the signal plot`);
    await page.getByTestId('show-signal').uncheck();
  });

  it('keeps the body every 30 steps and exports the strobe (Figure 12) and the trajectory (Figure 13) as PNG', async () => {
    await page.getByTestId('show-strobe').check();
    const now = await steps();
    await waitFor('two more ghosts', (s) => window.__evoswim.steps() >= Math.ceil((s + 1) / 30) * 30 + 30, now, 60_000);
    const f = (await classroom()).figures;
    assert.equal(f.strobeShown, true);
    assert.ok(f.ghosts >= 2, `ghosts ${f.ghosts}`);
    assert.ok(f.ghostSteps.every((s) => s % 30 === 0), `ghost steps ${f.ghostSteps}`);
    assert.ok(f.dots >= 3, `dots ${f.dots}`);

    const strobe = await download('export-strobe');
    assert.match(strobe.name, /\.png$/);
    assert.deepEqual([...strobe.bytes.subarray(0, 8)], PNG_MAGIC);
    const shot = PNG.sync.read(strobe.bytes);
    const canvas = await page.evaluate(() => [document.querySelector('[data-testid="scene"]').width, document.querySelector('[data-testid="scene"]').height]);
    assert.deepEqual([shot.width, shot.height], canvas);

    const trajectory = await download('export-trajectory');
    assert.deepEqual([...trajectory.bytes.subarray(0, 8)], PNG_MAGIC);
    const t = PNG.sync.read(trajectory.bytes);
    assert.deepEqual([t.width, t.height], [1200, 900]);
    // The dots are drawn red on the dark water colour.
    let red = 0;
    for (let i = 0; i < t.data.length; i += 4) if (t.data[i] > 200 && t.data[i + 1] < 120 && t.data[i + 2] < 120) red++;
    assert.ok(red > 50, `only ${red} red pixels in the trajectory picture`);
  });

  it("keeps stage 1's chart after a tiny run and exports it as CSV (Figure 11)", async () => {
    await openAdvanced(page);
    await page.getByTestId('evolve-population').fill('4');
    await page.getByTestId('evolve-generations').fill('2');
    await page.getByTestId('evolve-steps').fill('20');
    await page.getByTestId('evolve-start').click();
    await waitFor('stage 1 is done', () => window.__evoswim.evolution().phase === 'done', undefined, 120_000);
    await frames(5);
    const v = await hook('evolution');
    assert.equal(v.chartPoints, 2);
    assert.equal(await page.getByTestId('fitness-chart').isVisible(), true, 'the chart is hidden after the run');
    const { name, bytes } = await download('fitness-csv');
    assert.match(name, /\.csv$/);
    const [header, ...rows] = bytes.toString('utf8').trim().split('\n');
    assert.equal(header, 'generation,best,mean');
    assert.deepEqual(
      rows.map((r) => r.split(',').map(Number)),
      v.history.map((h) => [h.generation, h.best, h.mean]),
    );
  });

  it("keeps stage 2's chart after a tiny training and exports it as CSV (Figure 11)", async () => {
    await page.getByTestId('train-population').fill('4');
    await page.getByTestId('train-generations').fill('2');
    await page.getByTestId('train-steps').fill('20');
    await page.getByTestId('train-start').click();
    await waitFor('stage 2 is done', () => window.__evoswim.training().phase === 'done', undefined, 120_000);
    await frames(5);
    const v = await hook('training');
    assert.equal(v.chartPoints, 2);
    assert.equal(await page.getByTestId('train-chart').isVisible(), true, 'the chart is hidden after the run');
    const { bytes } = await download('train-csv');
    const [header, ...rows] = bytes.toString('utf8').trim().split('\n');
    assert.equal(header, 'generation,best,mean,survivors');
    const cells = rows.map((r) => r.split(',').map(Number));
    assert.equal(cells.length, v.chartPoints);
    assert.deepEqual(
      cells.map((c) => c[0]),
      cells.map((_, i) => cells[0][0] + i),
      'one row per generation, in order',
    );
    for (const c of cells) {
      assert.equal(c.length, 4);
      assert.ok(c.every(Number.isFinite), `row ${c}`);
      assert.ok(c[3] >= 0 && c[3] <= 4, `survivors ${c[3]}`);
    }
    assert.equal(Math.min(...cells.map((c) => c[1])).toFixed(6), v.best.toFixed(6));
  });

  it('said nothing wrong', () => {
    assert.deepEqual(problems, []);
  });
});
