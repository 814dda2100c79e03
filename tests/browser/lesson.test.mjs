// A lesson, as a teacher and a class meet the page (issue "A lesson that
// survives the classroom"): the built page served under a deep sub-path with
// the README's strict Content-Security-Policy and its service worker allowed,
// in headless Chromium at a 1366x768 laptop's size. The first action is in
// view and a few Tab stops away; no serious or critical axe-core finding; no
// text under 12 px; a watched run shows each generation's champion for a full
// swim cycle and its slider replays any generation; a gallery click during a
// run takes the scene and says so; the path editor frames the path and drags
// a point by what the pointer moved on screen; two tabs, one saved run; after
// one visit it works with the network gone; a new version replaces the old
// and says so; with the storage full the run goes on and the page says it can
// no longer save. The phone's part is tests/browser/phone.test.mjs.
// Run after `vite build --mode test`: node --test tests/browser/lesson.test.mjs
import assert from 'node:assert/strict';
import { cpSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { after, before, describe, it } from 'node:test';
import { axeFindings, textUnder } from './audit.mjs';
import { openAdvanced, openPage, waiter } from './harness.mjs';
import { CSP } from './policy.mjs';
import { DIST } from './paths.mjs';

const MOUNT = '/school/room-7/evoswim/';
const WIDTH = 1366;
const HEIGHT = 768;
/** Watch mode shows a champion at least 2 s of simulated time: 40 steps of 0.05 s. */
const WATCH_STEPS = 40;

describe('a lesson at 1366x768 under a sub-path, offline included', () => {
  let server;
  let context;
  let page;
  let watch;
  let close;
  let tmp;
  const problems = [];

  before(async () => {
    tmp = mkdtempSync(join(tmpdir(), 'evoswim-lesson-'));
    ({ server, context, page, watch, close } = await openPage({
      width: WIDTH,
      height: HEIGHT,
      mount: MOUNT,
      headers: { 'content-security-policy': CSP },
      serviceWorkers: 'allow',
      problems,
      // Offline, the browser reports each request the page could not make; the page itself must say nothing wrong.
      consoleErrors: false,
      prepare: (browser) =>
        browser.context.addInitScript(() => {
          window.__violations = [];
          document.addEventListener('securitypolicyviolation', (e) => window.__violations.push(`${e.violatedDirective} ${e.blockedURI}`));
        }),
    }));
  });

  after(async () => {
    await close?.();
    if (tmp) rmSync(tmp, { recursive: true, force: true });
  });

  const hook = (name, ...args) => page.evaluate(([n, a]) => window.__evoswim[n](...a), [name, args]);
  const waitFor = (what, fn, arg, timeout) =>
    waiter(() => page, problems, {
      timeout: 90_000,
      state: async (p) => ({ showing: await p.evaluate(() => window.__evoswim?.showing()), evolution: await p.evaluate(() => ({ ...window.__evoswim?.evolution(), history: undefined, champion: undefined })) }),
    })(what, fn, arg, timeout);
  const ready = (p = page) => p.waitForFunction(() => (window.__evoswim?.steps() ?? 0) > 3 && !document.querySelector('[data-testid="evolve-start"]').disabled, null, { timeout: 90_000 });
  const active = () => page.evaluate(() => document.activeElement?.getAttribute('data-testid') ?? document.activeElement?.id ?? document.activeElement?.tagName);

  /** A tiny stage-1 run from the form; resolves when it is done. */
  async function evolve(p, { population = 6, generations = 2, steps = 60 } = {}) {
    await openAdvanced(p);
    await p.getByTestId('evolve-population').fill(String(population));
    await p.getByTestId('evolve-generations').fill(String(generations));
    await p.getByTestId('evolve-steps').fill(String(steps));
    await p.getByTestId('evolve-start').click();
  }

  it('shows the two steps first, each main button in view on load', async () => {
    await ready();
    for (const [testid, name] of [
      ['evolve-start', 'Evolve'],
      ['follow-start', 'Swim the path'],
      ['train-start', 'Train'],
    ]) {
      const box = await page.getByTestId(testid).boundingBox();
      assert.ok(box, `${testid} has no box`);
      assert.ok(box.x >= 0 && box.y >= 0 && box.x + box.width <= WIDTH && box.y + box.height <= HEIGHT, `${name} is not in view: ${JSON.stringify(box)}`);
      // Not covered by anything: the button itself is under its centre.
      const top = await page.evaluate(([x, y]) => document.elementFromPoint(x, y)?.closest('button')?.dataset.testid, [box.x + box.width / 2, box.y + box.height / 2]);
      assert.equal(top, testid, `${name} is covered`);
    }
    const headings = await page.locator('aside .step h2').allTextContents();
    assert.deepEqual(
      headings.map((h) => h.replace(/\s+/g, ' ').trim()),
      ['1 Evolve a swimmer', '2 Teach it to follow a path'],
    );
    for (const line of await page.locator('aside .step .step-line').allTextContents()) assert.ok(line.trim().length > 20, `a step's line: ${line}`);
    // The runs' settings wait, closed, below the steps.
    assert.equal(await page.getByTestId('advanced').evaluate((d) => d.open), false);
    assert.equal(await page.getByTestId('evolve-population').isVisible(), false);
    const stepsBottom = (await page.locator('#step-follow').boundingBox()).y;
    assert.ok((await page.getByTestId('advanced').boundingBox()).y > stepsBottom, 'Advanced settings comes after the steps');
    // Swim the path and Train come before the path's points; the creature select stays inside the panel.
    const points = await page.getByTestId('path-points').boundingBox();
    for (const id of ['follow-start', 'train-start']) assert.ok((await page.getByTestId(id).boundingBox()).y < points.y, `${id} is below the point list`);
    const panel = await page.locator('aside.panel').boundingBox();
    const select = await page.getByTestId('follow-creature').boundingBox();
    assert.ok(select.x >= panel.x && select.x + select.width <= panel.x + panel.width, `the creature select overflows the panel: ${JSON.stringify({ select, panel })}`);
  });

  it('puts the main actions a few Tab stops away, and the path’s points in one stop', async () => {
    // From the top of a fresh page, as a keyboard user meets it.
    await page.reload({ waitUntil: 'load' });
    await ready();
    const order = [];
    for (let i = 0; i < 30 && !order.includes('train-start'); i++) {
      await page.keyboard.press('Tab');
      order.push(await active());
    }
    const toEvolve = order.indexOf('evolve-start') + 1;
    const toTrain = order.indexOf('train-start') + 1;
    assert.ok(toEvolve > 0 && toEvolve <= 10, `Evolve is ${toEvolve} Tab presses away: ${order.join(', ')}`);
    assert.ok(toTrain > 0 && toTrain <= 16, `Train is ${toTrain} Tab presses away: ${order.join(', ')}`);
    assert.equal(order[0], 'skip-to-steps', 'the first stop skips to the steps');
    // The skip link: Enter, then one Tab to Evolve.
    await page.reload({ waitUntil: 'load' });
    await ready();
    await page.keyboard.press('Tab');
    assert.equal(await active(), 'skip-to-steps');
    assert.equal(await page.getByTestId('skip-to-steps').isVisible(), true, 'the skip link shows when focused');
    await page.keyboard.press('Enter');
    await page.keyboard.press('Tab');
    assert.equal(await active(), 'evolve-start');
    // The path's points: one Tab stop, the arrow keys move the selection.
    const points = page.locator('[data-testid="path-points"] button.point');
    const count = await points.count();
    assert.ok(count >= 2);
    assert.equal(await page.locator('[data-testid="path-points"] button.point[tabindex="0"]').count(), 1);
    await page.locator('[data-testid="path-points"] button.point[tabindex="0"]').focus();
    const s0 = await hook('selectedPoint');
    await page.keyboard.press('ArrowDown');
    assert.equal(await hook('selectedPoint'), s0 + 1);
    assert.equal(await page.evaluate(() => document.activeElement?.dataset.index), String(s0 + 1));
    await page.keyboard.press('End');
    assert.equal(await hook('selectedPoint'), count - 1);
    await page.keyboard.press('Home');
    assert.equal(await hook('selectedPoint'), 0);
    // Tab leaves the list at once: the next stop is the selected point's x.
    await page.keyboard.press('Tab');
    assert.equal(await active(), 'point-x');
  });

  it('has no serious or critical axe-core finding, and no text under 12 px', async () => {
    assert.deepEqual(await axeFindings(page), [], 'on load');
    await openAdvanced(page);
    assert.deepEqual(await axeFindings(page), [], 'with Advanced settings open');
    assert.deepEqual(await textUnder(page, 12), [], 'text under 12 px');
    await page.getByTestId('explain-toggle').click();
    await page.getByTestId('explain-teachers').locator('summary').click();
    assert.deepEqual(await axeFindings(page), [], 'with How it works open');
    assert.deepEqual(await textUnder(page, 12), [], 'text under 12 px in How it works');
    await page.getByTestId('explain-teachers').locator('summary').click();
    await page.keyboard.press('Escape');
    await page.getByTestId('advanced').locator('summary').click();
  });

  it('tells students first what they see and what to try; the model waits under "For teachers"', async () => {
    await page.getByTestId('explain-toggle').click();
    const panel = page.getByTestId('explain');
    await panel.waitFor({ state: 'visible' });
    const h3 = await panel.locator('h3').evaluateAll((hs) => hs.filter((h) => h.getClientRects().length > 0).map((h) => h.textContent.trim()));
    assert.deepEqual(h3.slice(0, 3), ['What you see', 'The two steps', 'What to try next']);
    const teachers = page.getByTestId('explain-teachers');
    assert.equal(await teachers.evaluate((d) => d.open), false, 'the teachers’ part starts folded');
    const students = await panel.evaluate((el) => {
      const copy = el.cloneNode(true);
      copy.querySelector('[data-testid="explain-teachers"]').remove();
      return copy.textContent;
    });
    const words = students.split(/\s+/).filter(Boolean).length;
    assert.ok(words < 700, `the students’ page has ${words} words`);
    for (const jargon of ['equation', 'reduced coordinates', 'Featherstone', '∫']) assert.ok(!students.includes(jargon), `the students’ page says "${jargon}"`);
    // A link to a teachers' section opens their part.
    await teachers.locator('summary').click();
    assert.ok((await teachers.textContent()).includes('(11)'));
    await page.keyboard.press('Escape');
    await panel.waitFor({ state: 'hidden' });
  });

  it('shows each generation’s champion for a full swim cycle, then replays any generation on the slider', async () => {
    assert.equal(await page.getByTestId('evolve-watch').isChecked(), true, 'watch mode is on by default');
    // In the page: the steps the scene had shown when each generation came.
    await page.evaluate(() => {
      window.__generations = [];
      let last = -1;
      const tick = () => {
        const g = window.__evoswim.evolution().generation;
        if (g !== last) {
          window.__generations.push([g, window.__evoswim.stepsShown(), window.__evoswim.showing().kind]);
          last = g;
        }
        if (window.__evoswim.evolution().phase !== 'done' || last < 5) requestAnimationFrame(tick);
      };
      tick();
    });
    await evolve(page, { population: 6, generations: 5, steps: 80 });
    await waitFor('the watched run ends', () => window.__evoswim.evolution().phase === 'done');
    const seen = await page.evaluate(() => window.__generations);
    const generations = seen.map(([g]) => g);
    for (let g = 1; g <= 5; g++) assert.ok(generations.includes(g), `generation ${g} was never shown: ${JSON.stringify(seen)}`);
    for (let i = 1; i < seen.length; i++) {
      const [g, shown, kind] = seen[i];
      const [g0, shown0] = seen[i - 1];
      if (g0 < 1) continue; // the first generation needs no champion before it
      if (g < 5) assert.equal(kind, 'run', `the run was not on show at generation ${g}`);
      assert.ok(shown - shown0 >= WATCH_STEPS, `generation ${g0}'s champion swam ${shown - shown0} steps before generation ${g} (${JSON.stringify(seen)})`);
    }
    // The slider: one champion per generation, any of them swims.
    const slider = page.getByTestId('evolve-replay');
    await slider.waitFor({ state: 'visible' });
    assert.equal(await slider.isEnabled(), true);
    assert.deepEqual([await slider.getAttribute('min'), await slider.getAttribute('max')], ['0', '4']);
    const final = (await hook('evolution')).champion;
    await slider.focus();
    await page.keyboard.press('Home');
    await waitFor('generation 0’s champion swims', () => {
      const s = window.__evoswim.showing();
      const g = JSON.parse(window.__evoswim.genome() ?? '{}').provenance?.generation;
      return s.kind === 'champion' && s.generation === 0 && g === 0 && window.__evoswim.steps() > 3;
    });
    assert.equal(await page.getByTestId('evolve-replay-value').textContent(), '1');
    assert.match((await page.getByTestId('creature-note').textContent()) ?? '', /champion after generation 1\b/);
    await page.keyboard.press('End');
    await waitFor('the last champion swims', (c) => window.__evoswim.showing().generation === 4 && window.__evoswim.genome() === c, final);
    assert.deepEqual(await page.evaluate(() => window.__violations), []);
  });

  it('lets a gallery click take the scene during a run, says so, and shows the run again', async () => {
    await evolve(page, { population: 6, generations: 6, steps: 80 });
    await waitFor('the run is under way and shown', () => window.__evoswim.evolution().generation >= 1 && window.__evoswim.showing().kind === 'run');
    // Hold the run at a generation boundary (the scene paused, watch mode waits), so it is surely under way.
    await page.getByTestId('pause').click();
    await waitFor('the run holds', () => window.__evoswim.evolution().watching !== null);
    const now = await page.evaluate(() => {
      document.querySelector('[data-testid="gallery-item"][data-id="swimmer-seed1"]').click();
      return {
        phase: window.__evoswim.evolution().phase,
        showing: window.__evoswim.showing().kind,
        status: document.querySelector('[data-testid="evolve-status"]').textContent,
        showRun: !document.getElementById('evolve-show-run-box').hidden,
      };
    });
    assert.equal(now.phase, 'running', 'the run was under way at the click');
    assert.equal(now.showing, 'swimming', 'the click took the scene');
    assert.match(now.status, /scene shows another creature|Evaluating|Watching/);
    assert.equal(now.showRun, true, 'the panel offers to show the run again');
    // The scene stays paused: the run, no longer shown, goes on without waiting for it. The moment
    // a later generation is reported (the run still under way), "Show the run's champion" is pressed
    // in the same task, so the run cannot end between seeing the button and pressing it.
    const held = (await hook('evolution')).generation;
    const back = await page.evaluate(
      (from) =>
        new Promise((resolve) => {
          const status = document.querySelector('[data-testid="evolve-status"]');
          const box = document.getElementById('evolve-show-run-box');
          const press = () => {
            const e = window.__evoswim.evolution();
            if (e.phase !== 'running' || e.generation <= from || box.hidden) return false;
            document.querySelector('[data-testid="evolve-show-run"]').click();
            resolve({ generation: e.generation, showing: window.__evoswim.showing().kind, gallery: window.__evoswim.gallery() });
            return true;
          };
          if (press()) return;
          const seen = new MutationObserver(() => press() && seen.disconnect());
          seen.observe(status, { childList: true, characterData: true, subtree: true });
        }),
      held,
    );
    assert.ok(back.generation > held, 'the run went on while the gallery creature was shown');
    assert.equal(back.gallery, 'swimmer-seed1', 'the gallery creature had the scene until then');
    assert.equal(back.showing, 'run', 'the button shows the run again');
    // Shown again with the scene paused, the run waits in watch mode for its champion to swim.
    await waitFor('the shown run holds again', () => window.__evoswim.evolution().watching !== null && window.__evoswim.showing().kind === 'run');
    await page.getByTestId('pause').click();
    await waitFor('the run ends', () => window.__evoswim.evolution().phase === 'done');
  });

  it('frames a path when it loads, keeps its handles small, and drags a point by what the pointer moved', async () => {
    await page.getByTestId('path-preset').selectOption('spiral');
    await waitFor('the spiral loads, framed', () => window.__evoswim.path().length === 49 && window.__evoswim.framed());
    const n = (await hook('path')).length;
    const canvas = await page.getByTestId('scene').boundingBox();
    const onScreen = [];
    for (let i = 0; i < n; i++) onScreen.push(await hook('handle', i));
    const inside = onScreen.filter((h) => h && h.x >= canvas.x && h.x <= canvas.x + canvas.width && h.y >= canvas.y && h.y <= canvas.y + canvas.height);
    assert.equal(inside.length, n, `only ${inside.length} of ${n} points are in view after the fit`);
    for (const h of onScreen) assert.ok(h.radius >= 4 && h.radius <= 12, `a handle's radius on screen is ${h.radius} px`);
    // Drag a point 120 px to the right on screen: it is drawn 120 px to the right, whatever the camera.
    // (A point whose handle nothing covers, with room to its right.)
    const i = await page.evaluate((count) => {
      const canvas = document.querySelector('[data-testid="scene"]');
      const r = canvas.getBoundingClientRect();
      for (let k = 5; k < count; k++) {
        const h = window.__evoswim.handle(k);
        if (h && h.x + 140 < r.right && document.elementFromPoint(h.x, h.y) === canvas && document.elementFromPoint(h.x + 120, h.y) === canvas) return k;
      }
      return -1;
    }, n);
    assert.ok(i >= 0, 'no handle to drag');
    const a = await hook('handle', i);
    await page.mouse.move(a.x, a.y);
    await page.mouse.down();
    for (let k = 1; k <= 6; k++) await page.mouse.move(a.x + 20 * k, a.y, { steps: 1 });
    await page.mouse.up();
    assert.equal(await hook('selectedPoint'), i);
    const b = await hook('handle', i);
    assert.ok(Math.abs(b.x - (a.x + 120)) < 2 && Math.abs(b.y - a.y) < 2, `the point moved from ${a.x},${a.y} to ${b.x},${b.y}`);
    // Fit view again frames it all.
    await page.getByTestId('path-fit').click();
    assert.equal(await hook('framed'), true);
  });

  it('keeps one saved run between two tabs: the second says so, saves nothing, and takes over when the first closes', async () => {
    const owner = page;
    assert.equal(await hook('owner'), 'owner');
    const readSaved = (p) =>
      p.evaluate(
        () =>
          new Promise((resolve, reject) => {
            const open = indexedDB.open('evoswim', 1);
            open.onerror = () => reject(open.error);
            open.onsuccess = () => {
              const get = open.result.transaction('runs').objectStore('runs').get('stage1');
              get.onsuccess = () => {
                const r = get.result;
                open.result.close();
                resolve(r ? { savedAt: r.savedAt, generation: r.generation, population: r.settings.population } : null);
              };
              get.onerror = () => reject(get.error);
            };
          }),
      );
    const before = await readSaved(owner);
    assert.ok(before, 'the first tab saved its run');
    const second = await context.newPage();
    watch(second);
    await second.goto(server.url, { waitUntil: 'load' });
    await ready(second);
    assert.equal(await second.evaluate(() => window.__evoswim.owner()), 'elsewhere');
    assert.match((await second.getByTestId('evolve-status').textContent()) ?? '', /Another evoswim tab keeps the saved runs/);
    assert.equal(await second.getByTestId('evolve-resume').isVisible(), false, 'the second tab offers nothing to resume');
    await evolve(second, { population: 5, generations: 2, steps: 40 });
    await second.waitForFunction(() => window.__evoswim.evolution().phase === 'done', null, { timeout: 90_000 });
    assert.equal((await second.evaluate(() => window.__evoswim.evolution())).saving, 'elsewhere');
    assert.match((await second.getByTestId('evolve-status').textContent()) ?? '', /Not saved: another evoswim tab keeps the saved runs/);
    assert.deepEqual(await readSaved(owner), before, 'the second tab wrote over the saved run');
    // The first tab closes: the second now keeps the saved runs.
    await owner.close();
    await second.waitForFunction(() => window.__evoswim.owner() === 'owner', null, { timeout: 30_000 });
    page = second;
  });

  it('after one visit, evolves, trains and loads every preset with the network gone, and reloads', async () => {
    await waitFor('the page is saved for offline use', () => {
      const o = window.__evoswim.offline();
      return o.registered && o.ready && o.controlled;
    });
    // A fresh page, online; then the Wi-Fi drops before anything else is used: its workers start from the cache.
    await page.reload({ waitUntil: 'load' });
    await ready();
    const served = server.requests.length;
    server.setOffline(true);
    await context.setOffline(true);
    try {
      await waitFor('the page says it is offline', () => /Offline: the page goes on/.test(document.querySelector('[data-testid="notices"]').textContent));
      await evolve(page, { population: 5, generations: 2, steps: 40 });
      await waitFor('evolution ends offline', () => window.__evoswim.evolution().phase === 'done');
      for (const [k, v] of Object.entries({ population: 4, generations: 2, steps: 60 })) await page.getByTestId(`train-${k}`).fill(String(v));
      await page.getByTestId('follow-creature').selectOption('creatures/swimmer-seed2.json');
      await page.getByTestId('train-start').click();
      await waitFor('training ends offline', () => window.__evoswim.training().phase === 'done');
      for (const [preset, points] of [
        ['spiral', 49],
        ['heart', 61],
        ['s-curve', 41],
      ]) {
        await page.getByTestId('path-preset').selectOption(preset);
        await waitFor(`${preset} loads offline`, (k) => window.__evoswim.path().length === k, points);
      }
      for (const id of ['swimmer-seed1', 's-curve-follower', 'reference']) {
        await page.locator(`[data-testid="gallery-item"][data-id="${id}"]`).click();
        await waitFor(`${id} shows offline`, (g) => window.__evoswim.gallery() === g && window.__evoswim.steps() > 2, id);
      }
      assert.equal(await hook('error'), '', 'the page reported a problem offline');
      // A reload with no network: the page, and a run, from the cache.
      await page.reload({ waitUntil: 'load' });
      await ready();
      assert.equal(await page.evaluate(() => navigator.onLine), false);
      await evolve(page, { population: 5, generations: 2, steps: 40 });
      await waitFor('evolution ends after an offline reload', () => window.__evoswim.evolution().phase === 'done');
      assert.equal(await hook('error'), '', 'the page reported a problem after an offline reload');
      // Nothing reached the server meanwhile (each attempt, had there been one, was dropped).
      assert.deepEqual(
        server.requests.slice(served).filter(([status]) => status !== 0),
        [],
      );
    } finally {
      server.setOffline(false);
      await context.setOffline(false);
    }
    assert.deepEqual(await page.evaluate(() => window.__violations), []);
  });

  it('replaces the old version with a new one as a whole, and says so', async () => {
    // Version 2: another index.html, and a service worker that knows it.
    const v2 = join(tmp, 'v2');
    cpSync(DIST, v2, { recursive: true });
    const html = readFileSync(join(v2, 'index.html'), 'utf8');
    writeFileSync(join(v2, 'index.html'), html.replace('<head>', '<head>\n    <meta name="evoswim-build" content="v2" />'));
    const sw = readFileSync(join(v2, 'sw.js'), 'utf8');
    const swV2 = sw.replace(/(\{url:"index\.html",revision:")[^"]+"/, '$1v2-test"');
    assert.notEqual(swV2, sw, 'the test could not mark index.html as changed in sw.js');
    writeFileSync(join(v2, 'sw.js'), swV2);
    server.setRoot(v2);
    await page.reload({ waitUntil: 'load' });
    await ready();
    // Still the old version, whole, until the button: the new one waits.
    await waitFor('the new version is offered', () => window.__evoswim.offline().updateWaiting);
    assert.equal(await page.locator('meta[name="evoswim-build"]').count(), 0, 'the new page showed before the update');
    assert.match((await page.getByTestId('notices').textContent()) ?? '', /A new version of evoswim is ready/);
    await Promise.all([page.waitForEvent('load', { timeout: 60_000 }), page.getByTestId('update-now').click()]);
    await ready();
    assert.equal(await page.locator('meta[name="evoswim-build"]').getAttribute('content'), 'v2');
    assert.match((await page.getByTestId('notices').textContent()) ?? '', /updated to its new version/);
    // No stale mix: the cache holds one index.html, the new one.
    const entries = await page.evaluate(async () => {
      const out = [];
      for (const name of await caches.keys()) for (const req of await (await caches.open(name)).keys()) if (/index\.html/.test(req.url)) out.push(req.url);
      return out;
    });
    assert.equal(entries.length, 1, `index.html entries cached: ${entries.join(', ')}`);
    assert.match(entries[0], /v2-test/);
  });
});

// The browser's storage full: set before the page first opens its database (Chromium's IndexedDB keeps, for
// a database already open, the room it saw left when it looked last, so a quota lowered later is not seen at once).
describe('a lesson with the browser’s storage full', () => {
  let page;
  let close;
  const problems = [];

  before(async () => {
    ({ page, close } = await openPage({
      width: WIDTH,
      height: HEIGHT,
      mount: MOUNT,
      problems,
      prepare: async (browser, server) => {
        const cdp = await browser.context.newCDPSession(browser.page);
        await cdp.send('Storage.overrideQuotaForOrigin', { origin: new URL(server.url).origin, quotaSize: 1 });
      },
    }));
    await page.waitForFunction(() => (window.__evoswim?.steps() ?? 0) > 3 && !document.querySelector('[data-testid="evolve-start"]').disabled, null, { timeout: 90_000 });
  });

  after(() => close?.());

  const waitFor = waiter(() => page, problems, { timeout: 90_000, state: async (p) => ({ evolution: await p.evaluate(() => ({ ...window.__evoswim.evolution(), history: undefined, champion: undefined })) }) });

  it('goes on with the run, and says it can no longer save', async () => {
    await openAdvanced(page);
    for (const [k, v] of Object.entries({ population: 5, generations: 3, steps: 40 })) await page.getByTestId(`evolve-${k}`).fill(String(v));
    await page.getByTestId('evolve-start').click();
    await waitFor('the run ends though nothing can be saved', () => window.__evoswim.evolution().phase === 'done');
    // The last save's failure may come after the run's end: wait for it.
    await waitFor('the page knows it cannot save', () => window.__evoswim.evolution().saving === 'full');
    const v = await page.evaluate(() => window.__evoswim.evolution());
    assert.equal(v.history.length, 3);
    assert.equal(v.saved, null, 'nothing was saved');
    assert.match(await page.evaluate(() => window.__evoswim.error()), /storage is full: the run goes on, but this page can no longer save it/);
    assert.match((await page.getByTestId('evolve-status').textContent()) ?? '', /Not saved: the browser's storage is full/);
    // The page goes on: the champion swims, and the slider replays the run.
    await waitFor('the champion swims', () => window.__evoswim.showing().kind === 'champion' && window.__evoswim.steps() > 3);
    assert.equal(await page.getByTestId('evolve-replay').isEnabled(), true);
    assert.deepEqual(problems, []);
  });
});
