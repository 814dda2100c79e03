// What each run panel says about time, in the built page (dist-test/) in
// headless Chromium: before a run, an estimate for this machine from a
// measured pace that follows the form's sizes and the paper's-budget button;
// during a run, the time left; after it, how long it took, and the next
// estimate at that run's pace (kept in the browser). Every wait is for a
// condition; no figure is timed here.
// Run after `npm run build:test`: node --test tests/browser/estimate.test.mjs
import assert from 'node:assert/strict';
import { after, before, describe, it } from 'node:test';
import { openAdvanced, openPage, waiter } from './harness.mjs';

const DURATION = '(under 5 s|\\d+ s|\\d+ min( \\d+ s)?|\\d+ h( \\d+ min)?)';
const ESTIMATE = new RegExp(`^(About \\d.*|Under 5 s) here \\((timed|last run’s pace)\\)`);
const LEFT = /^((About|Under) .* left( \(estimated\))?\.|Time left: measuring…)$/;

describe('the run panels tell the time', () => {
  let page;
  let close;
  const problems = [];

  before(async () => {
    ({ page, close } = await openPage({ problems, consoleErrors: false }));
  });

  after(() => close?.());

  const hook = (name) => page.evaluate((n) => window.__evoswim[n](), name);
  const text = (id) => page.getByTestId(id).textContent();
  const waitFor = waiter(() => page, problems, {
    timeout: 90_000,
    state: async () => ({ evolve: await text('evolve-estimate'), train: await text('train-estimate'), evolution: (await hook('evolution')).phase, training: (await hook('training')).phase }),
  });
  const matches = ([id, source]) => new RegExp(source).test(document.querySelector(`[data-testid="${id}"]`).textContent);
  /** The size and the pace's source are told at length in the line's tooltip. */
  const detailed = ([id, source]) => new RegExp(source).test(document.querySelector(`[data-testid="${id}"]`).title);
  const title = (id) => page.getByTestId(id).getAttribute('title');

  it('says before a run how long each stage takes here, from a timed test', async () => {
    await waitFor('stage 1’s estimate', matches, ['evolve-estimate', ESTIMATE.source]);
    await waitFor('stage 2’s estimate', matches, ['train-estimate', ESTIMATE.source]);
    assert.match(await text('evolve-estimate'), /\(timed\)/);
    assert.match(await title('evolve-estimate'), /^population 30 × 30 generations × 500 steps with \d+ workers?: about .+ on this machine at full speed, at the pace of a timed test run just now \([0-9.]+ µs a step/);
    assert.match(await title('train-estimate'), /^population 20 × 10 generations × 600 steps with \d+ workers?: about .+, at the pace of a timed test run just now/);
    // Watch mode is on by default: the least it adds is said.
    assert.match(await text('evolve-estimate'), /; watched: \+1 min\.$/);
    assert.match(await text('evolve-budget'), new RegExp(`^Paper’s budget: ${DURATION}$`));
    assert.match(await title('evolve-budget'), /population 100, 100 generations of 500 steps, about .+ here/);
    assert.match(await text('train-budget'), new RegExp(`^Paper’s budget: ${DURATION}$`));
    assert.match(await title('train-budget'), /population 200, 100 generations of 1000 steps, about .+ here/);
  });

  it('puts the paper’s budget in the form in one click, with its time, and back', async () => {
    const lesson = await text('evolve-estimate');
    await page.getByTestId('evolve-budget').click();
    await waitFor('the paper’s budget is estimated', detailed, ['evolve-estimate', '^population 100 × 100 generations × 500 steps']);
    assert.match(await text('evolve-estimate'), ESTIMATE);
    assert.notEqual(await text('evolve-estimate'), lesson);
    assert.match(await text('evolve-budget'), new RegExp(`^Lesson size: ${DURATION}$`));
    assert.match(await title('evolve-budget'), /population 30, 30 generations of 500 steps/);
    await openAdvanced(page);
    assert.deepEqual(
      await Promise.all(['evolve-population', 'evolve-generations', 'evolve-steps'].map((id) => page.getByTestId(id).inputValue())),
      ['100', '100', '500'],
    );
    await page.getByTestId('evolve-budget').click();
    await waitFor('back to the lesson', detailed, ['evolve-estimate', '^population 30 × 30 generations × 500 steps']);
    assert.equal(await text('evolve-estimate'), lesson);
    await page.getByTestId('train-budget').click();
    await waitFor('stage 2’s paper budget', detailed, ['train-estimate', '^population 200 × 100 generations × 1000 steps']);
    assert.deepEqual(await Promise.all(['train-population', 'train-generations', 'train-steps'].map((id) => page.getByTestId(id).inputValue())), ['200', '100', '1000']);
    await page.getByTestId('train-budget').click();
    await waitFor('stage 2 back to the lesson', detailed, ['train-estimate', '^population 20 × 10 generations × 600 steps']);
  });

  it('follows the sizes typed, and the watch box', async () => {
    await page.getByTestId('evolve-population').fill('10');
    await page.getByTestId('evolve-generations').fill('5');
    await page.getByTestId('evolve-steps').fill('500');
    await waitFor('the typed size is estimated', detailed, ['evolve-estimate', '^population 10 × 5 generations × 500 steps with']);
    assert.match(await text('evolve-estimate'), ESTIMATE);
    await page.getByTestId('evolve-population').fill('1'); // below the least population
    await waitFor('a bad size says so', matches, ['evolve-estimate', 'whole numbers in range']);
    await page.getByTestId('evolve-population').fill('10');
    await waitFor('and back', detailed, ['evolve-estimate', '^population 10 × 5 generations × 500 steps with']);
    await page.getByTestId('evolve-watch').uncheck();
    await waitFor('unwatched, no watching is added', matches, ['evolve-estimate', '\\(timed\\)\\.$']);
    await page.getByTestId('evolve-watch').check();
    await waitFor('watched, it is', matches, ['evolve-estimate', '; watched: \\+10 s\\.$']);
  });

  it('says the time left during a run of stage 1, how long it took after, and estimates the next at its pace', async () => {
    // Watched, so that each generation is held in view while the time left shows.
    await page.getByTestId('evolve-start').click();
    await waitFor('a time left while evolving', () => {
      const v = window.__evoswim.evolution();
      return v.phase === 'running' && /^((About|Under) .* left|Time left: measuring…)/.test(document.querySelector('[data-testid="evolve-estimate"]').textContent);
    });
    assert.match(await text('evolve-estimate'), LEFT);
    assert.equal(await page.getByTestId('evolve-budget').isDisabled(), true, 'no size changes during a run');
    await waitFor('the run ends', () => window.__evoswim.evolution().phase === 'done', undefined, 180_000);
    assert.match(await text('evolve-estimate'), /^Took .+, \d+ workers?\. Next: (about|under) .+ \(last run’s pace\)/);
    // The pace is kept: a reload estimates at it.
    await page.reload({ waitUntil: 'load' });
    await waitFor('the estimate after a reload', matches, ['evolve-estimate', ESTIMATE.source]);
    assert.match(await text('evolve-estimate'), /\(last run’s pace\)/);
    assert.match(await title('evolve-estimate'), /at the pace of the last run here/);
  });

  it('says the time left during a training, and how long it took', async () => {
    await waitFor('stage 2 is ready', () => window.__evoswim.path().length > 0 && !document.querySelector('[data-testid="train-start"]').disabled);
    await openAdvanced(page);
    for (const [name, value] of Object.entries({ population: 6, generations: 3, steps: 100 })) await page.getByTestId(`train-${name}`).fill(String(value));
    await page.getByTestId('train-start').click();
    await waitFor('a time left while training', () => {
      const v = window.__evoswim.training();
      return v.phase === 'running' && /^((About|Under) .* left|Time left: measuring…)/.test(document.querySelector('[data-testid="train-estimate"]').textContent);
    });
    await waitFor('the training ends', () => window.__evoswim.training().phase === 'done', undefined, 180_000);
    // The trained creature is the one to follow now: its pace is kept, or measured.
    assert.match(await text('train-estimate'), /^Took .+, \d+ workers?\. Next: (about|under|Measuring)/);
    assert.deepEqual(problems, []);
  });
});
