// What every browser test does first: serve the built page (dist/), open it in a
// fresh headless Chromium, and note what goes wrong in it; and a wait that, on
// a time-out, says where the page stood.
import assert from 'node:assert/strict';
import { existsSync } from 'node:fs';
import { join } from 'node:path';
import { launch } from './chromium.mjs';
import { serve } from './server.mjs';
import { DIST } from './paths.mjs';

/**
 * Serves the test build (dist-test/, or `root`) under /evoswim/ (or `mount`; with
 * `headers` on every file), launches Chromium at `width` × `height` (service
 * workers blocked unless `serviceWorkers: 'allow'`; a phone with `touch`), runs
 * `prepare(browser, server)` (permissions, init
 * scripts), then loads the page with `query`. The page's uncaught errors, and
 * unless `consoleErrors` is false its console errors (and with `failedRequests`
 * its failed requests), go into `problems`. Resolves to
 * `{ server, browser, context, page, watch(page), close() }`; `watch` does the
 * same for a page opened later.
 */
export async function openPage({ width, height, query = '', headers, problems = [], consoleErrors = true, failedRequests = false, prepare, serviceWorkers, touch, root = DIST, mount = '/evoswim/' } = {}) {
  assert.ok(existsSync(join(root, 'index.html')), `${root}/index.html is missing: run \`npx vite build --mode test\` first`);
  const server = await serve(root, mount, { headers });
  const browser = await launch({ width, height, serviceWorkers, touch });
  const watch = (page) => {
    page.on('pageerror', (err) => problems.push(`pageerror: ${err.message}`));
    if (consoleErrors) {
      // Warnings are SwiftShader's noise ("GPU stall due to ReadPixels"); errors count.
      page.on('console', (msg) => {
        if (msg.type() === 'error') problems.push(`console.error: ${msg.text().slice(0, 500)} (${msg.location().url || 'page'})`);
      });
    }
    if (failedRequests) page.on('requestfailed', (req) => problems.push(`request failed: ${req.url()} ${req.failure()?.errorText ?? ''}`));
  };
  watch(browser.page);
  await prepare?.(browser, server);
  await browser.page.goto(`${server.url}${query}`, { waitUntil: 'load' });
  return {
    server,
    browser,
    context: browser.context,
    page: browser.page,
    watch,
    close: async () => {
      await browser.close();
      await server.close();
    },
  };
}

/**
 * A `waitFor(what, fn, arg, timeout)` over the page `page()` gives: waits for
 * `fn(arg)` to be truthy in it. On a time-out it throws what it waited for, the
 * page's error element, each entry of `await state(page)` and the `problems`.
 */
export function waiter(page, problems, { timeout: byDefault = 60_000, polling = 100, state } = {}) {
  return async (what, fn, arg, timeout = byDefault) => {
    const p = page();
    try {
      await p.waitForFunction(fn, arg, { timeout, polling });
    } catch (e) {
      const lines = [`${what}: ${e.message}`];
      lines.push(`error element: ${JSON.stringify(await p.getByTestId('error').textContent().catch(() => '?'))}`);
      const extra = state ? await state(p).catch((err) => ({ state: `? (${err.message})` })) : {};
      for (const [k, v] of Object.entries(extra)) lines.push(`${k}: ${JSON.stringify(v)}`);
      lines.push(`page problems:\n  ${problems.join('\n  ')}`);
      throw new Error(lines.join('\n'));
    }
  };
}

/** Opens "Advanced settings" (where the runs' settings are) if it is closed. */
export async function openAdvanced(page) {
  const details = page.getByTestId('advanced');
  if (!(await details.evaluate((d) => d.open))) await details.locator('summary').click();
}
