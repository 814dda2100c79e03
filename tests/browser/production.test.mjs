// The production page (`npm run build`, dist/) as a host serves it: it has
// no test hooks (they live only in the test build, dist-test/), it carries
// its service worker and web app manifest, and it shows a creature swimming.
// Run after `npm run build` (or `vite build`): node --test tests/browser/production.test.mjs
import assert from 'node:assert/strict';
import { existsSync, readdirSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { after, before, describe, it } from 'node:test';
import { openPage } from './harness.mjs';
import { PRODUCTION_DIST } from './paths.mjs';

describe('the production build', () => {
  let page;
  let close;
  const problems = [];

  before(async () => {
    assert.ok(existsSync(join(PRODUCTION_DIST, 'index.html')), `${PRODUCTION_DIST}/index.html is missing: run \`npm run build\` first`);
    ({ page, close } = await openPage({ root: PRODUCTION_DIST, serviceWorkers: 'allow', problems }));
  });

  after(() => close?.());

  it('carries no test hooks, and a service worker and manifest that list every file', () => {
    const assets = readdirSync(join(PRODUCTION_DIST, 'assets'));
    for (const f of assets.filter((a) => a.endsWith('.js'))) assert.ok(!readFileSync(join(PRODUCTION_DIST, 'assets', f), 'utf8').includes('__evoswim'), `${f} has the test hooks`);
    const manifest = JSON.parse(readFileSync(join(PRODUCTION_DIST, 'manifest.webmanifest'), 'utf8'));
    assert.equal(manifest.start_url, './');
    assert.ok(manifest.icons.some((i) => i.sizes === '512x512'));
    const sw = readFileSync(join(PRODUCTION_DIST, 'sw.js'), 'utf8');
    for (const f of [...assets.map((a) => `assets/${a}`), 'index.html', 'gallery.json', 'paths/heart.json', 'creatures/reference.json', 'schema/genome.schema.json']) {
      assert.ok(sw.includes(`"${f}"`), `the service worker does not precache ${f}`);
    }
  });

  it('shows a creature swimming, and saves itself for offline use', async () => {
    await page.waitForFunction(() => !/Loading/.test(document.querySelector('[data-testid="creature-note"]').textContent), null, { timeout: 60_000 });
    await page.waitForFunction(() => Number(document.querySelector('[data-testid="steps"]').textContent) > 5, null, { timeout: 60_000 });
    assert.equal(await page.evaluate(() => typeof window.__evoswim), 'undefined');
    await page.waitForFunction(() => navigator.serviceWorker.controller !== null, null, { timeout: 60_000 });
    assert.equal(await page.getByTestId('error').isVisible(), false);
    assert.deepEqual(problems, []);
  });
});
