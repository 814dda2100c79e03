// The page on a 390x844 phone with touch (issue "A lesson that survives the
// classroom"), served under a sub-path: nothing wider than the screen, the
// header's buttons on it, every control at least 44 px for a finger, the
// scene in view while the controls scroll under it, a path point raised and
// lowered with taps alone, "How it works" over the whole screen, and no
// serious or critical axe-core finding.
// Run after `vite build --mode test`: node --test tests/browser/phone.test.mjs
import assert from 'node:assert/strict';
import { after, before, describe, it } from 'node:test';
import { axeFindings, offScreen, smallTargets, textUnder } from './audit.mjs';
import { openAdvanced, openPage, waiter } from './harness.mjs';

const WIDTH = 390;
const HEIGHT = 844;

describe('the page on a 390x844 phone with touch', () => {
  let page;
  let close;
  const problems = [];

  before(async () => {
    ({ page, close } = await openPage({ width: WIDTH, height: HEIGHT, touch: true, mount: '/school/evoswim/', problems }));
    await page.waitForFunction(() => (window.__evoswim?.steps() ?? 0) > 3 && !document.querySelector('[data-testid="evolve-start"]').disabled, null, { timeout: 90_000 });
  });

  after(() => close?.());

  const hook = (name, ...args) => page.evaluate(([n, a]) => window.__evoswim[n](...a), [name, args]);
  const waitFor = waiter(() => page, problems, { timeout: 60_000 });

  it('fits the screen: nothing wider than it, and the header’s buttons on it', async () => {
    assert.equal(await page.evaluate(() => matchMedia('(pointer: coarse)').matches), true, 'a touch screen');
    assert.ok((await page.evaluate(() => document.documentElement.scrollWidth)) <= WIDTH, 'the page scrolls sideways');
    assert.deepEqual(await offScreen(page), [], 'on load');
    for (const id of ['pause', 'step', 'slower', 'faster', 'restart', 'explain-toggle']) {
      const box = await page.getByTestId(id).boundingBox();
      assert.ok(box && box.x >= 0 && box.x + box.width <= WIDTH, `${id} is off the screen: ${JSON.stringify(box)}`);
    }
    await openAdvanced(page);
    assert.deepEqual(await offScreen(page), [], 'with Advanced settings open');
    assert.ok((await page.evaluate(() => document.documentElement.scrollWidth)) <= WIDTH);
  });

  it('gives every control at least 44 px for a finger, and no text under 12 px', async () => {
    assert.deepEqual(await smallTargets(page, 44), []);
    assert.deepEqual(await textUnder(page, 12), []);
  });

  it('keeps the scene in view while the controls scroll', async () => {
    const controls = {
      Evolve: page.getByTestId('evolve-start'),
      'the progress bar': page.getByTestId('evolve-progress'),
      'Swim the path': page.getByTestId('follow-start'),
      Train: page.getByTestId('train-start'),
      "the path's points": page.getByTestId('path-points'),
      'Advanced settings': page.getByTestId('advanced').locator('summary'),
      'Look inside': page.getByTestId('show-drag'),
    };
    for (const [id, locator] of Object.entries(controls)) {
      await locator.scrollIntoViewIfNeeded();
      const scene = await page.getByTestId('scene').boundingBox();
      const control = await locator.boundingBox();
      assert.ok(scene.y >= -0.5 && scene.y + scene.height <= HEIGHT + 0.5 && scene.height >= 200, `with ${id} in view the scene is at ${JSON.stringify(scene)}`);
      // The control is seen, not hidden under the pinned scene.
      assert.ok(control.y >= scene.y + scene.height - 0.5 && control.y < HEIGHT, `${id} at ${JSON.stringify(control)} under the scene at ${JSON.stringify(scene)}`);
    }
  });

  it('raises and lowers a path point with taps alone', async () => {
    await page.getByRole('button', { name: 'select point 5', exact: true }).tap();
    assert.equal(await hook('selectedPoint'), 4);
    const y0 = (await hook('path'))[4][1];
    await page.getByTestId('point-up').tap();
    await waitFor('point 5 is raised', (y) => Math.abs(window.__evoswim.path()[4][1] - (y + 0.5)) < 1e-9, y0);
    await page.getByTestId('point-down').tap();
    await page.getByTestId('point-down').tap();
    await waitFor('point 5 is lowered', (y) => Math.abs(window.__evoswim.path()[4][1] - (y - 0.5)) < 1e-9, y0);
    assert.equal(await page.getByTestId('point-y').inputValue(), String(Math.round((y0 - 0.5) * 1000) / 1000));
  });

  it('opens "How it works" over the whole screen, students’ page first', async () => {
    await page.getByTestId('explain-toggle').tap();
    const panel = page.getByTestId('explain');
    await panel.waitFor({ state: 'visible' });
    const box = await panel.boundingBox();
    assert.deepEqual([box.x, box.y, box.width, box.height].map(Math.round), [0, 0, WIDTH, HEIGHT]);
    assert.equal(await panel.locator('h3').first().textContent(), 'What you see');
    assert.deepEqual(await axeFindings(page), [], 'with How it works open');
    await page.getByTestId('explain-close').tap();
    await panel.waitFor({ state: 'hidden' });
  });

  it('has no serious or critical axe-core finding', async () => {
    assert.deepEqual(await axeFindings(page), []);
    assert.deepEqual(problems, []);
  });
});
