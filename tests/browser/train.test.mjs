// Stage 2 in the built page (dist/), in headless Chromium: a preset path chosen
// in the editor (drawn, listed), a point added and deleted, a path too short to
// train explained in `error`, then training with small settings: `generation`
// advances, the chart fills, and the creature swims the path with the target
// marker moving and centre-of-mass dots left behind.
// Run after `vite build`: node --test tests/browser/
import assert from 'node:assert/strict';
import { after, before, describe, it } from 'node:test';
import { openAdvanced, openPage, waiter } from './harness.mjs';

const SETTINGS = { seed: 1, population: 6, generations: 3, steps: 100 };

describe('stage 2: the path editor and training in Chromium', () => {
  let page;
  let server;
  let close;
  const problems = [];

  before(async () => {
    ({ page, server, close } = await openPage({ problems, consoleErrors: false }));
  });

  after(() => close?.());

  const hook = (name) => page.evaluate((n) => window.__evoswim[n](), name);

  const waitFor = waiter(() => page, problems, { timeout: 45_000, state: async () => ({ training: await hook('training') }) });

  it('loads a preset path into the editor and draws it', async () => {
    await waitFor('the s-curve loads at start', () => window.__evoswim?.path().length === 41);
    assert.equal(await page.getByTestId('path-points').locator('li').count(), 41);
    await page.getByTestId('path-preset').selectOption('spiral');
    await waitFor('the spiral replaces it', () => window.__evoswim.path().length === 49);
    assert.equal(await page.getByTestId('path-points').locator('li').count(), 49);
    await page.getByRole('button', { name: 'select point 2', exact: true }).click();
    const first = await page.getByLabel('point 2 x (m)').inputValue();
    assert.match(first, /^-?\d/);
  });

  it('says in one line when a preset cannot be read, and clears the line once one is', async () => {
    server.block(/paths\/heart\.json$/);
    try {
      await page.getByTestId('path-preset').selectOption('heart');
      await waitFor('the failed preset is explained', () => /^paths\/heart\.json: HTTP 404$/.test(document.querySelector('[data-testid="error"]').textContent));
      assert.equal(await page.getByTestId('error').isVisible(), true);
      assert.equal((await hook('path')).length, 49, 'the spiral stays');
    } finally {
      server.block(null);
    }
    await page.getByTestId('path-preset').selectOption('spiral');
    await waitFor('the error line clears after a preset loads', () => document.querySelector('[data-testid="error"]').hidden);
    assert.equal((await hook('path')).length, 49);
  });

  it('adds, moves and deletes points, keyboard included', async () => {
    await page.getByTestId('path-add').click();
    await waitFor('a point is added', () => window.__evoswim.path().length === 50);
    await page.getByRole('button', { name: 'select point 2', exact: true }).click();
    await page.getByLabel('point 2 y (m)').fill('1.25');
    await page.getByLabel('point 2 y (m)').press('Enter');
    await page.getByLabel('point 2 y (m)').blur();
    await waitFor('point 2 moves', () => window.__evoswim.path()[1][1] === 1.25);
    // Select point 50 and delete it with the Delete key.
    await page.getByRole('button', { name: 'select point 50' }).click();
    await page.getByRole('button', { name: 'select point 50' }).press('Delete');
    await waitFor('a point is deleted', () => window.__evoswim.path().length === 49);
    // The edited path shows as edited in the preset select.
    assert.equal(await page.getByTestId('path-preset').inputValue(), '');
  });

  it('shows the value in use in a point field, and says why it differs from what was typed', async () => {
    await page.getByRole('button', { name: 'select point 2', exact: true }).click();
    const x = page.getByLabel('point 2 x (m)');
    await x.fill('1e9');
    await x.press('Enter');
    await waitFor('1e9 is held to the bound', () => window.__evoswim.path()[1][0] === 10000);
    assert.equal(await x.inputValue(), '10000');
    assert.match((await page.getByTestId('point-note').textContent()) ?? '', /1e9 is beyond ±10000 m.*set to 10000/);
    await x.fill('2.5');
    await x.press('Enter');
    await waitFor('a plain value is used as typed', () => window.__evoswim.path()[1][0] === 2.5);
    assert.equal(await page.getByTestId('point-note').textContent(), '');
  });

  it('closes a loop and shows where the path starts and which way it runs', async () => {
    await page.getByTestId('path-preset').selectOption('heart');
    await waitFor('the heart loads', () => window.__evoswim.path().length === 61);
    const marks = await hook('pathMarks');
    assert.equal(marks.start, 1);
    // About one arrow every 3 m of a 31.9 m path.
    assert.ok(marks.direction >= 9 && marks.direction <= 11, JSON.stringify(marks));
    await page.getByTestId('path-close').click();
    // The heart's ends lie 0.16 m apart, at its cusp: the last point snaps onto the first.
    await waitFor('the last point on the first closes the loop', () => {
      const p = window.__evoswim.path();
      return p.length === 61 && p[60].every((v, k) => v === p[0][k]);
    });
    assert.equal(await page.getByTestId('path-close').isDisabled(), true);
    assert.match((await page.getByTestId('point-note').textContent()) ?? '', /loop is closed/);
  });

  it('says why a path of fewer than 2 points cannot be trained, and keeps working', async () => {
    // Load the spiral (the heart is the preset shown: choosing it again would
    // race its reload against the deletions), then cut a copy down to one point.
    await page.getByTestId('path-preset').selectOption('spiral');
    await waitFor('the spiral loads', () => window.__evoswim.path().length === 49);
    await page.evaluate(() => {
      for (let i = 0; i < 48; i++) document.querySelector('[data-testid="path-delete"]').click();
    });
    await waitFor('one point left', () => window.__evoswim.path().length === 1);
    await page.getByTestId('train-start').click();
    await waitFor('the error explains', () => /at least 2/.test(document.querySelector('[data-testid="error"]').textContent));
    assert.equal((await hook('training')).phase, 'idle');
  });

  it('trains on the spiral: generation advances and the target moves', async () => {
    await page.getByTestId('path-preset').selectOption('spiral');
    await waitFor('the spiral loads', () => window.__evoswim.path().length === 49);
    await openAdvanced(page);
    for (const [name, value] of Object.entries(SETTINGS)) await page.getByTestId(`train-${name}`).fill(String(value));
    await page.getByTestId('train-start').click();
    await waitFor('the creature is set on the path', () => window.__evoswim.mode() === 'follow' && window.__evoswim.target() !== null);
    await waitFor('generation 1', () => Number(document.querySelector('[data-testid="generation"]').textContent) >= 1);
    await waitFor('generation 2', () => Number(document.querySelector('[data-testid="generation"]').textContent) >= 2);
    const best = (await page.getByTestId('best-fitness').textContent()).trim();
    assert.match(best, /^-?\d+\.\d+$/, `best-fitness shows ${JSON.stringify(best)}`);
    await waitFor('training ends', () => window.__evoswim.training().phase === 'done');
    assert.equal((await hook('training')).chartPoints, SETTINGS.generations);
    assert.equal((await page.getByTestId('generation').textContent()).trim(), String(SETTINGS.generations));
    // The creature swims the path: the target moves, dots are left every 10 steps.
    const a = await hook('target');
    await waitFor('the target moves', (t0) => {
      const t = window.__evoswim.target();
      return t !== null && t.some((x, k) => Math.abs(x - t0[k]) > 1e-4);
    }, a);
    await waitFor('centre-of-mass dots', () => window.__evoswim.trail() >= 3);
    const steps = await hook('steps');
    assert.ok((await hook('trail')) <= Math.floor(steps / 10) + 1, 'about one dot every 10 steps');
    assert.equal((await page.getByTestId('error').textContent()).trim(), '');
    assert.deepEqual(problems, []);
  });

  it('sets the trained creature on another path', async () => {
    assert.equal(await page.getByTestId('follow-creature').inputValue(), 'trained');
    await page.getByTestId('path-preset').selectOption('heart');
    await waitFor('the heart loads', () => window.__evoswim.path().length === 61);
    // The follower reloads on the heart: its first target lies on the heart's first segment.
    await waitFor('the follower restarts on the new path', () => window.__evoswim.mode() === 'follow' && window.__evoswim.steps() < 200 && window.__evoswim.target() !== null, undefined, 15_000);
    assert.deepEqual(problems, []);
  });
});
