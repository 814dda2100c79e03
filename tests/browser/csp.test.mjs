// The built page (dist/) under a strict Content-Security-Policy, in headless
// Chromium: no eval of any kind but WebAssembly's, scripts and workers from the
// page's own origin only. A host may serve it so (the README gives the
// header): the creature swims, genome files are checked against the schema
// and imported, and stage 1 runs in its workers to the end, with no violation.
// Run after `vite build`: node --test tests/browser/
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { after, before, describe, it } from 'node:test';
import { openAdvanced, openPage, waiter } from './harness.mjs';
import { ROOT } from './paths.mjs';
import { CSP } from './policy.mjs';

describe('the page under a strict Content-Security-Policy in Chromium', () => {
  let server;
  let page;
  let close;
  const problems = [];

  before(async () => {
    ({ server, page, close } = await openPage({
      headers: { 'content-security-policy': CSP },
      problems,
      // Every violation the document sees (workers' own loads show as failed runs below).
      prepare: (browser) =>
        browser.page.addInitScript(() => {
          window.__violations = [];
          document.addEventListener('securitypolicyviolation', (e) => window.__violations.push(`${e.violatedDirective} ${e.blockedURI}`));
        }),
    }));
  });

  after(() => close?.());

  const violations = () => page.evaluate(() => window.__violations);
  const errorText = async () => ((await page.getByTestId('error').isVisible()) ? ((await page.getByTestId('error').textContent()) ?? '') : '');

  const waitFor = waiter(() => page, problems, { state: async () => ({ violations: await violations() }) });

  it('is served with the policy, and the creature swims', async () => {
    const response = await page.request.get(server.url);
    assert.equal(response.headers()['content-security-policy'], CSP);
    await waitFor('the creature swims', () => (window.__evoswim?.steps() ?? 0) >= 20);
    assert.deepEqual(await violations(), []);
    assert.deepEqual(problems, []);
  });

  it('checks a genome file against the schema and imports it', async () => {
    const good = readFileSync(join(ROOT, 'public/creatures/swimmer-seed1.json'), 'utf8');
    const wide = JSON.parse(good);
    wide.nodes[0].radius = 0.9;
    await page.getByTestId('import-genome').setInputFiles({ name: 'too-wide.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(wide)) });
    await waitFor('the bad file is refused', () => document.querySelector('[data-testid="error"]').hidden === false);
    assert.equal(await errorText(), 'too-wide.json: /nodes/0/radius must be <= 0.4');

    await page.getByTestId('import-genome').setInputFiles({ name: 'seed1.json', mimeType: 'application/json', buffer: Buffer.from(good) });
    const canonical = (text) => {
      const g = JSON.parse(text);
      delete g.provenance;
      return JSON.stringify(g);
    };
    await waitFor('the file is shown', (g) => {
      const shown = window.__evoswim.genome();
      if (!shown) return false;
      const o = JSON.parse(shown);
      delete o.provenance;
      return JSON.stringify(o) === g;
    }, canonical(good));
    assert.equal(await errorText(), '');
    assert.deepEqual(await violations(), []);
  });

  it('runs stage 1 in its workers to the end', async () => {
    await waitFor('Evolve is enabled', () => !document.querySelector('[data-testid="evolve-start"]').disabled);
    await openAdvanced(page);
    for (const [k, v] of Object.entries({ seed: 3, population: 6, generations: 3, steps: 60 })) await page.getByTestId(`evolve-${k}`).fill(String(v));
    await page.getByTestId('evolve-start').click();
    await waitFor('the run is done', () => window.__evoswim.evolution().phase === 'done');
    const v = await page.evaluate(() => window.__evoswim.evolution());
    assert.equal(v.history.length, 3);
    assert.ok(Number.isFinite(v.best));
    assert.deepEqual(await violations(), []);
    assert.deepEqual(problems, []);
  });
});
