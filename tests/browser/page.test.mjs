// The built page (dist/) in headless Chromium: it loads, the worker steps the
// creature, the canvas is drawn with the creature visible, and it moves.
// Run after `vite build`: node --test tests/browser/
import assert from 'node:assert/strict';
import { writeFileSync } from 'node:fs';
import { after, before, describe, it } from 'node:test';
import { PNG } from 'pngjs';
import { openPage, waiter } from './harness.mjs';

const SHOT = process.env.EVOSWIM_SHOT; // save the first screenshot here, to look at

/** Pixel statistics of a PNG screenshot. */
function stats(png) {
  const { width, height, data } = PNG.sync.read(png);
  const colours = new Set();
  let warm = 0;
  for (let i = 0; i < data.length; i += 4) {
    const r = data[i];
    const g = data[i + 1];
    const b = data[i + 2];
    colours.add(((r >> 3) << 10) | ((g >> 3) << 5) | (b >> 3));
    // The water is blue everywhere; the creature is orange and yellow.
    if (r > b + 40 && r > 90) warm++;
  }
  return { width, height, data, pixels: width * height, colours: colours.size, warm };
}

function changedPixels(a, b) {
  assert.equal(a.data.length, b.data.length, 'the two screenshots differ in size');
  let changed = 0;
  for (let i = 0; i < a.data.length; i += 4) {
    const d = Math.abs(a.data[i] - b.data[i]) + Math.abs(a.data[i + 1] - b.data[i + 1]) + Math.abs(a.data[i + 2] - b.data[i + 2]);
    if (d > 24) changed++;
  }
  return changed;
}

describe('the page in Chromium', () => {
  let server;
  let context;
  let page;
  let close;
  const problems = [];

  before(async () => {
    ({ server, context, page, close } = await openPage({ problems, failedRequests: true }));
  });

  after(() => close?.());

  /** Asserts, and on failure shows what the page said. */
  function check(fn) {
    try {
      fn();
    } catch (e) {
      if (!problems.length) throw e;
      throw new Error(`${e.message}\npage problems:\n  ${problems.join('\n  ')}`, { cause: e });
    }
  }

  /** Console errors and warnings, less the expected 404 while no reference.json ships. */
  const unexpected = () => problems.filter((p) => !p.includes('creatures/reference.json'));

  const waitFor = waiter(() => page, problems, {
    state: async (p) => ({ note: await p.getByTestId('creature-note').textContent(), requests: server.requests }),
  });
  /** Waits for the worker to report at least `n` steps; explains a time-out. */
  const waitForSteps = (n, timeout) => waitFor(`the worker did not reach ${n} steps`, (k) => (window.__evoswim?.steps() ?? 0) >= k, n, timeout);

  it('loads under a sub-path and the worker steps the creature', async () => {
    await waitForSteps(1);
    const error = page.getByTestId('error');
    check(() => assert.deepEqual(unexpected(), []));
    assert.equal(await error.isHidden(), true, `error shown: ${await error.textContent()}`);
    // Evaluation workers for stage 1: one per core less one left for the page, at least one.
    const workers = Number((await page.getByTestId('workers').textContent())?.trim());
    const cores = await page.evaluate(() => navigator.hardwareConcurrency);
    assert.equal(workers, Math.max(1, Math.min(16, cores - 1)));
    const parts = Number(await page.getByTestId('body-parts').textContent());
    assert.ok(parts >= 3 && parts <= 10, `body parts ${parts}`);
    const note = (await page.getByTestId('creature-note').textContent()) ?? '';
    // The gallery's default creature (public/gallery.json), or the fallbacks.
    assert.match(note, /Swimmer, seed 8|reference|random creature/i);
    // Every request the page made was served (the reference may be absent for now).
    const failed = server.requests.filter(([status, path]) => status !== 200 && !path.endsWith('creatures/reference.json'));
    assert.deepEqual(failed, []);
  });

  it('draws the creature in the water, and it moves', async () => {
    const canvas = page.getByTestId('scene');
    const com0 = await page.evaluate(() => window.__evoswim.com());
    const steps0 = await page.evaluate(() => window.__evoswim.steps());
    const first = await canvas.screenshot();
    if (SHOT) writeFileSync(SHOT, first);
    // A second of swimming: 20 fixed steps of 0.05 s.
    await waitForSteps(steps0 + 20);
    const second = await canvas.screenshot();
    const com1 = await page.evaluate(() => window.__evoswim.com());
    const steps1 = await page.evaluate(() => window.__evoswim.steps());

    const a = stats(first);
    const b = stats(second);
    check(() => {
      assert.ok(a.width >= 300 && a.height >= 200, `canvas ${a.width}x${a.height}`);
      // Not blank: a gradient, fog, a grid and shaded capsules give many colours.
      assert.ok(a.colours >= 40, `only ${a.colours} distinct colours: is the canvas drawn?`);
      // The creature is on screen: warm pixels against the blue water.
      assert.ok(a.warm >= a.pixels * 0.002, `only ${a.warm} of ${a.pixels} pixels look like the creature`);
      assert.ok(b.warm >= b.pixels * 0.002, `only ${b.warm} of ${b.pixels} creature pixels in the second frame`);
      const changed = changedPixels(a, b);
      assert.ok(changed >= 50, `only ${changed} pixels changed in 20 steps: is it moving?`);
      assert.ok(steps1 - steps0 >= 20, `only ${steps1 - steps0} steps`);
      assert.ok(com0.every(Number.isFinite) && com1.every(Number.isFinite), `com ${com0} → ${com1}`);
      const moved = Math.hypot(com1[0] - com0[0], com1[1] - com0[1], com1[2] - com0[2]);
      assert.ok(moved > 1e-6, `the centre of mass did not move (${com0} → ${com1})`);
    });
  });

  it('pauses, plays and restarts from the keyboard', async () => {
    const pause = page.getByRole('button', { name: 'Pause', exact: true });
    await pause.focus();
    await page.keyboard.press('Enter');
    const play = page.getByRole('button', { name: 'Play', exact: true });
    assert.equal(await play.getAttribute('aria-pressed'), 'true');
    // A request in flight may still land; then nothing moves however many frames are drawn.
    await waitFor('no frame request in flight', () => !window.__evoswim.inFlight());
    const held = await page.evaluate(() => window.__evoswim.steps());
    const frames = await page.evaluate(() => window.__evoswim.frames());
    await waitFor('30 frames drawn while paused', (f) => window.__evoswim.frames() >= f + 30, frames);
    assert.equal(await page.evaluate(() => window.__evoswim.steps()), held, 'steps advanced while paused');

    await play.focus();
    await page.keyboard.press('Space');
    await waitForSteps(held + 3, 10_000);

    const before = await page.evaluate(() => window.__evoswim.steps());
    await page.getByRole('button', { name: 'Restart', exact: true }).focus();
    await page.keyboard.press('Enter');
    await page.waitForFunction((b) => window.__evoswim.steps() < b, before, { timeout: 10_000 });
    await waitForSteps(2, 10_000);
    check(() => assert.deepEqual(unexpected(), []));
  });

  it("explains a bad default creature's file in one line and swims a random creature instead", async () => {
    const other = await context.newPage();
    const errors = [];
    other.on('pageerror', (err) => errors.push(err.message));
    await other.route('**/creatures/swimmer-seed8.json', (route) =>
      route.fulfill({ status: 200, contentType: 'application/json', body: '{"format": "not-a-genome"}' }),
    );
    try {
      await other.goto(server.url, { waitUntil: 'load' });
      await other.waitForFunction(() => (window.__evoswim?.steps() ?? 0) > 0, null, { timeout: 60_000 });
      const error = other.getByTestId('error');
      assert.equal(await error.isVisible(), true);
      assert.equal(await error.getAttribute('role'), 'alert');
      const text = (await error.textContent()) ?? '';
      assert.match(text, /^creatures\/swimmer-seed8\.json: \S/);
      assert.doesNotMatch(text, /\n/);
      assert.match((await other.getByTestId('creature-note').textContent()) ?? '', /random creature/);
      assert.deepEqual(errors, []);
    } finally {
      await other.close();
    }
  });
});
