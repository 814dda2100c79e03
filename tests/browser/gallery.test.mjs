// The gallery and the genome's ways in and out of the built page (dist/), in
// headless Chromium: a shipped creature swims on load; choosing another shows
// it (a follower on its path); the controls are reachable by Tab and labelled;
// Export at a known step gives a file that the native `evoswim swim` swims to
// the same distance and fitness, bit for bit; Import of that file gives the same
// creature and swim; broken files are explained in one line while the creature
// shown goes on and evolution still starts. Saves a screenshot of the page in
// test-results/, or where EVOSWIM_SCREENSHOT says (`npm run screenshot` renews
// the README's docs/screenshot.png that way), so a test run leaves the clone as
// it was.
// Run after `vite build` and `cargo build --release`: node --test tests/browser/
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { existsSync, mkdirSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { after, before, describe, it } from 'node:test';
import { PNG } from 'pngjs';
import { openAdvanced, openPage, waiter } from './harness.mjs';
import { ROOT, NATIVE } from './paths.mjs';

const SCREENSHOT = process.env.EVOSWIM_SCREENSHOT ? resolve(ROOT, process.env.EVOSWIM_SCREENSHOT) : join(ROOT, 'test-results', 'screenshot.png');
const read = (p) => readFileSync(join(ROOT, 'public', p), 'utf8');
const MANIFEST = JSON.parse(read('gallery.json'));
const canonical = (text) => JSON.stringify(JSON.parse(text));
const withoutProvenance = (text) => {
  const g = JSON.parse(text);
  delete g.provenance;
  return JSON.stringify(g);
};

/** `evoswim swim` of a genome file for `steps` steps: its JSON. */
function nativeSwim(file, steps) {
  assert.ok(existsSync(NATIVE), `${NATIVE} is missing: run \`cargo build --release\``);
  return JSON.parse(execFileSync(NATIVE, ['swim', '--creature', file, '--steps', String(steps), '--quiet'], { encoding: 'utf8' }));
}

describe('the gallery, export and import in Chromium', () => {
  let server;
  let page;
  let close;
  let tmp;
  const problems = [];

  before(async () => {
    tmp = mkdtempSync(join(tmpdir(), 'evoswim-gallery-'));
    ({ server, page, close } = await openPage({ width: 1280, height: 800, problems, failedRequests: true }));
  });

  after(async () => {
    await close?.();
    if (tmp) rmSync(tmp, { recursive: true, force: true });
  });

  const hook = (name) => page.evaluate((n) => window.__evoswim[n](), name);
  const measured = () => hook('measured');
  const errorText = async () => ((await page.getByTestId('error').isVisible()) ? ((await page.getByTestId('error').textContent()) ?? '') : '');

  /** Waits for `fn` in the page; on a time-out says what the page showed. */
  const waitFor = waiter(() => page, problems, {
    polling: 50,
    state: async (p) => {
      const m = await measured();
      return { measured: { ...m, genome: m?.genome?.slice?.(0, 60) }, note: await p.getByTestId('creature-note').textContent() };
    },
  });

  const waitSteps = (n, timeout) => waitFor(`${n} steps`, (k) => (window.__evoswim?.steps() ?? 0) >= k, n, timeout);

  /** The gallery item buttons' ids and whether each is pressed. */
  const marks = () =>
    page.$$eval('[data-testid="gallery-item"]', (bs) => bs.map((b) => [b.dataset.id, b.getAttribute('aria-pressed')]));

  /** Shows gallery item `id` by clicking it, and waits until it is the creature shown and has swum a little. */
  async function choose(id) {
    const item = MANIFEST.items.find((i) => i.id === id);
    await page.getByRole('button', { name: item.name, exact: true }).click();
    await waitFor(`${id} shown`, (g) => window.__evoswim.gallery() === g && window.__evoswim.steps() >= 3, id);
    return item;
  }

  /** Pauses the page and waits until no request in flight can change the step count. */
  async function pauseAt(minSteps) {
    await waitSteps(minSteps);
    await page.getByTestId('pause').click();
    assert.equal(await page.getByTestId('pause').getAttribute('aria-pressed'), 'true');
    await waitFor('no frame request in flight', () => !window.__evoswim.inFlight());
    return hook('steps');
  }

  async function play() {
    if ((await page.getByTestId('pause').getAttribute('aria-pressed')) === 'true') await page.getByTestId('pause').click();
  }

  it('shows a shipped creature swimming on load, from files served under /evoswim/', async () => {
    await waitSteps(3);
    const gallery = page.getByTestId('gallery');
    assert.equal(await gallery.isVisible(), true);
    const items = page.getByTestId('gallery-item');
    assert.equal(await items.count(), MANIFEST.items.length);
    // The default creature, marked as the one shown, and nothing else marked.
    assert.equal(await hook('gallery'), MANIFEST.default);
    assert.deepEqual(
      await marks(),
      MANIFEST.items.map((i) => [i.id, String(i.id === MANIFEST.default)]),
    );
    const item = MANIFEST.items.find((i) => i.id === MANIFEST.default);
    assert.equal(canonical(await hook('genome')), canonical(read(item.file)));
    assert.match((await page.getByTestId('creature-note').textContent()) ?? '', new RegExp(item.name));
    // Each item says how it was made: the command from its file's provenance, and its seed.
    for (const i of MANIFEST.items) {
      const text = (await page.locator(`[data-testid="gallery-item"][data-id="${i.id}"]`).textContent()) ?? '';
      assert.ok(text.includes(i.made_by), `${i.id}: ${text}`);
      assert.match(text, /seed \d+/);
    }
    // It swims: steps advance and the centre of mass moves.
    const c0 = await hook('com');
    const s0 = await hook('steps');
    await waitSteps(s0 + 20);
    const c1 = await hook('com');
    assert.ok(Math.hypot(c1[0] - c0[0], c1[1] - c0[1], c1[2] - c0[2]) > 1e-3, `com ${c0} -> ${c1}`);
    assert.equal(await errorText(), '');
    // Every file came from under the sub-path, and was served.
    const resources = await page.evaluate(() => performance.getEntriesByType('resource').map((r) => r.name));
    assert.ok(resources.some((r) => r.endsWith('/gallery.json')));
    for (const r of resources) assert.ok(r.startsWith(server.url) || r.startsWith('blob:') || r.startsWith('data:'), `${r} is not under ${server.url}`);
    assert.ok(server.requests.length > 5);
    assert.deepEqual(
      server.requests.filter(([status, path]) => status !== 200 || !path.startsWith('/evoswim/')),
      [],
    );
    assert.ok(server.requests.some(([, p]) => /^\/evoswim\/assets\/.+\.js$/.test(p)));
    assert.ok(server.requests.some(([, p]) => /^\/evoswim\/assets\/.+\.wasm$/.test(p)));
    assert.deepEqual(problems, []);
  });

  it('saves a screenshot of the page, the scene drawn in it', async () => {
    await waitSteps((await hook('steps')) + 30); // a second or two more of swimming
    // As a person would before a picture: the notices dismissed.
    for (const b of await page.locator('.notice-dismiss').all()) await b.click();
    await page.getByTestId('notices').waitFor({ state: 'hidden' });
    // The notices gone, the scene grows and its canvas is cleared until the next
    // frame: wait for two frames drawn at the new size before the picture.
    const frames = await hook('frames');
    await waitFor('two frames drawn since', (f) => window.__evoswim.frames() >= f + 2, frames);
    mkdirSync(dirname(SCREENSHOT), { recursive: true });
    writeFileSync(SCREENSHOT, await page.screenshot());
    const png = PNG.sync.read(readFileSync(SCREENSHOT));
    const viewport = page.viewportSize();
    assert.deepEqual([png.width, png.height], [viewport.width, viewport.height]);
    // The scene's canvas, as saved: shaded water (blue) and a lit creature in it
    // (orange and yellow, scene.ts's BODY and CENTRAL), not one flat colour.
    const box = await page.locator('#scene').boundingBox();
    const colours = new Set();
    let warm = 0;
    for (let y = Math.ceil(box.y); y < Math.min(png.height, box.y + box.height); y += 4) {
      for (let x = Math.ceil(box.x); x < Math.min(png.width, box.x + box.width); x += 4) {
        const i = 4 * (y * png.width + x);
        const [r, g, b] = [png.data[i], png.data[i + 1], png.data[i + 2]];
        colours.add((r << 16) | (g << 8) | b);
        if (r > b + 60) warm += 1;
      }
    }
    assert.ok(colours.size > 50, `the scene in the screenshot has only ${colours.size} colours`);
    assert.ok(warm >= 20, `the creature is not in the screenshot: ${warm} warm pixels in the scene`);
  });

  it('reaches every new control by Tab, each with a name', async () => {
    await page.locator('body').focus();
    await page.evaluate(() => document.activeElement?.blur());
    const seen = [];
    for (let i = 0; i < 25; i++) {
      await page.keyboard.press('Tab');
      seen.push(await page.evaluate(() => document.activeElement?.getAttribute('data-testid') ?? document.activeElement?.id ?? ''));
    }
    for (const id of ['gallery-item', 'export-genome', 'share-link', 'import-genome', 'follow-camera']) assert.ok(seen.includes(id), `${id} not reached by Tab: ${seen.join(', ')}`);
    // The gallery is one Tab stop; the arrow keys move along it, End to the last.
    assert.equal(seen.filter((s) => s === 'gallery-item').length, 1);
    const stop = page.locator('[data-testid="gallery-item"][tabindex="0"]');
    assert.equal(await stop.count(), 1, 'one gallery item is the Tab stop');
    await stop.focus();
    const at = () => page.evaluate(() => document.activeElement?.dataset.id);
    const ids = MANIFEST.items.map((i) => i.id);
    const start = ids.indexOf(await at());
    if (start < ids.length - 1) {
      await page.keyboard.press('ArrowRight');
      assert.equal(await at(), ids[start + 1]);
    }
    await page.keyboard.press('End');
    assert.equal(await at(), ids[ids.length - 1]);
    await page.keyboard.press('Home');
    assert.equal(await at(), ids[0]);
    // Names: buttons by their text, the file input and the toggle by their labels.
    for (const i of MANIFEST.items) assert.equal(await page.getByRole('button', { name: i.name, exact: true }).count(), 1);
    assert.equal(await page.getByRole('button', { name: 'Export genome' }).getAttribute('data-testid'), 'export-genome');
    assert.equal(await page.getByRole('button', { name: 'Share link' }).getAttribute('data-testid'), 'share-link');
    assert.equal(await page.getByLabel('Import genome').getAttribute('data-testid'), 'import-genome');
    assert.equal(await page.getByLabel('Import genome').getAttribute('type'), 'file');
    assert.equal(await page.getByLabel('follow camera').isChecked(), true);
  });

  it('shows the item chosen (by keyboard too), and a follower on its path', async () => {
    const seed1 = MANIFEST.items.find((i) => i.id === 'swimmer-seed1');
    await page.getByRole('button', { name: seed1.name, exact: true }).focus();
    await page.keyboard.press('Enter');
    await waitFor('swimmer-seed1 shown', () => window.__evoswim.gallery() === 'swimmer-seed1' && window.__evoswim.steps() >= 3);
    assert.equal(canonical(await hook('genome')), canonical(read(seed1.file)));
    assert.equal(await hook('mode'), 'swim');
    assert.deepEqual(
      (await marks()).filter(([, p]) => p === 'true'),
      [['swimmer-seed1', 'true']],
    );
    assert.equal(await page.locator('[data-testid="gallery-item"][aria-current="true"]').getAttribute('data-id'), 'swimmer-seed1');

    const follower = await choose('s-curve-follower');
    assert.equal(await hook('mode'), 'follow');
    assert.equal(canonical(await hook('genome')), canonical(read(follower.file)));
    assert.deepEqual(await hook('path'), JSON.parse(read(follower.path)).points);
    assert.equal(await page.getByTestId('path-preset').inputValue(), 's-curve');
    assert.ok((await hook('target')) !== null, 'a follower has a target point');
    const s = await hook('steps');
    await waitSteps(s + 10);
    assert.equal(await errorText(), '');
    // Step 2's creature is the one the gallery chose: "Swim the path" swims it, brain on.
    assert.equal(await page.getByTestId('follow-creature').inputValue(), follower.file);
    await page.getByTestId('follow-start').click();
    await waitFor('the follower swims the path again', () => window.__evoswim.mode() === 'follow' && /^s-curve-follower .*following the path\./.test(window.__evoswim.showing().note ?? '') && window.__evoswim.target() !== null);
    assert.equal(canonical(await hook('genome')), canonical(read(follower.file)));
    // And a swimmer chosen in the gallery is the one step 2 uses next.
    await choose('swimmer-seed1');
    assert.equal(await page.getByTestId('follow-creature').inputValue(), seed1.file);
    await choose('s-curve-follower');
  });

  it('holds the camera still with "follow camera" off, and follows the creature with it on', async () => {
    const moved = (a, b) => Math.hypot(b[0] - a[0], b[1] - a[1], b[2] - a[2]);
    const toggle = page.getByLabel('follow camera');
    await toggle.focus();
    await page.keyboard.press('Space');
    assert.equal(await toggle.isChecked(), false);
    // The camera's easing has settled once two frames in a row leave it where it is.
    const still = () =>
      page.evaluate(
        () =>
          new Promise((resolve) => {
            let last = window.__evoswim.camera().join();
            const tick = () => {
              const now = window.__evoswim.camera().join();
              if (now === last) resolve(window.__evoswim.camera());
              else {
                last = now;
                requestAnimationFrame(tick);
              }
            };
            requestAnimationFrame(tick);
          }),
      );
    const cam0 = await still();
    const com0 = await hook('com');
    await waitFor('the follower swims on', (c) => {
      const d = window.__evoswim.com();
      return Math.hypot(d[0] - c[0], d[1] - c[1], d[2] - c[2]) > 0.1;
    }, com0);
    assert.ok(moved(cam0, await hook('camera')) < 1e-6, 'the camera moved with follow camera off');
    await page.keyboard.press('Space');
    assert.equal(await toggle.isChecked(), true);
    const cam1 = await hook('camera');
    await waitFor('the camera follows', (c) => {
      const d = window.__evoswim.camera();
      return Math.hypot(d[0] - c[0], d[1] - c[1], d[2] - c[2]) > 0.05;
    }, cam1);
  });

  let exported = null;

  it('exports the genome at a known step; the native CLI swims it to the same distance and fitness', async () => {
    await choose('swimmer-seed8');
    const steps = await pauseAt(30);
    const m = await measured();
    assert.equal(m.steps, steps);
    assert.equal(m.mode, 'swim');
    assert.equal(m.blewUp, false);
    assert.ok(m.distance > 0 && Number.isFinite(m.fitness));
    // The HUD shows the same numbers, rounded.
    assert.equal(await page.getByTestId('steps').textContent(), String(steps));
    assert.equal(await page.getByTestId('distance').textContent(), m.distance.toFixed(2));
    assert.equal(await page.getByTestId('fitness').textContent(), m.fitness.toFixed(2));

    const [download] = await Promise.all([page.waitForEvent('download'), page.getByTestId('export-genome').click()]);
    const file = join(tmp, download.suggestedFilename());
    assert.match(download.suggestedFilename(), /^evoswim-swimmer-seed8-\d+-steps\.json$/);
    await download.saveAs(file);
    const text = readFileSync(file, 'utf8');
    assert.doesNotMatch(text, /NaN|Infinity/);
    const g = JSON.parse(text);
    assert.equal(withoutProvenance(text), withoutProvenance(read('creatures/swimmer-seed8.json')));
    // The provenance keeps how it was made and adds what the page measured.
    assert.equal(g.provenance.made_by, 'evoswim evolve --seed 8 --population 100 --generations 100 --steps 500');
    assert.equal(g.provenance.seed, 8);
    assert.deepEqual(g.provenance.page.measured, { mode: 'swim', steps, dt: 0.05, distance: m.distance, fitness: m.fitness, blew_up: false, drag: 'consistent' });
    assert.equal(g.provenance.page.source, 'gallery: swimmer-seed8');
    assert.equal(g.provenance.page.check_with, `evoswim swim --creature FILE --steps ${steps} --dt 0.05`);

    // The native CLI, at the page's step count: the same doubles.
    const cli = nativeSwim(file, steps);
    assert.equal(cli.steps, steps);
    assert.equal(cli.distance, m.distance, `distance: CLI ${cli.distance}, page ${m.distance}`);
    assert.equal(cli.fitness, m.fitness, `fitness: CLI ${cli.fitness}, page ${m.fitness}`);
    assert.equal(cli.blew_up, false);
    exported = { file, text, steps };
    await play();
  });

  it('imports the exported file: the same creature, and the same swim', async () => {
    assert.ok(exported, 'the export test ran first');
    await page.getByTestId('import-genome').setInputFiles(exported.file);
    await waitFor('the import is shown', (t) => window.__evoswim.genome() === t, exported.text);
    assert.equal(withoutProvenance(await hook('genome')), withoutProvenance(read('creatures/swimmer-seed8.json')));
    assert.equal(await errorText(), '');
    assert.match((await page.getByTestId('creature-note').textContent()) ?? '', /Imported evoswim-swimmer-seed8-\d+-steps\.json/);
    // It carries the page's provenance, so it is not the gallery's file: nothing is marked.
    assert.equal(await hook('gallery'), null);
    assert.deepEqual((await marks()).filter(([, p]) => p === 'true'), []);
    const steps = await pauseAt(exported.steps + 5);
    const m = await measured();
    const cli = nativeSwim(exported.file, steps);
    assert.equal(cli.distance, m.distance);
    assert.equal(cli.fitness, m.fitness);
    await play();
  });

  it('explains each broken file in one line; the creature shown goes on, and evolution still starts', async () => {
    await choose('swimmer-seed2');
    const shown = await hook('genome');
    const good = JSON.parse(read('creatures/swimmer-seed1.json'));
    const variant = (f) => {
      const g = structuredClone(good);
      f(g);
      return JSON.stringify(g, null, 2);
    };
    const cases = [
      ['truncated.json', read('creatures/swimmer-seed1.json').slice(0, 700), /^truncated\.json: not valid JSON \(.+\)$/],
      ['radius.json', variant((g) => (g.nodes[0].radius = 0)).replace('"radius": 0,', '"radius": 1e999,'), /^radius\.json: \/nodes\/0\/radius must be a finite number/],
      ['too-wide.json', variant((g) => (g.nodes[0].radius = 0.9)), /^too-wide\.json: \/nodes\/0\/radius must be <= 0\.4$/],
      ['future.json', variant((g) => (g.version = 2)), /^future\.json: version 2 is not supported; this page reads genome version 1$/],
      ['missing-node.json', variant((g) => (g.edges[0].to = 31)), new RegExp(`^missing-node\\.json: edges\\[0\\]\\.to: refers to node 31 but there are only ${good.nodes.length} nodes$`)],
      ['random.bin', Buffer.from(Array.from({ length: 4096 }, (_, i) => (i * 2654435761) >>> 24)), /^random\.bin: not valid JSON/],
      ['big.json', Buffer.alloc(1024 * 1024 + 10, 0x20), /^big\.json: 1\.00 MiB is too big for a genome \(at most 1\.00 MiB\)$/],
    ];
    for (const [name, body, expected] of cases) {
      const s0 = await hook('steps');
      await page.getByTestId('import-genome').setInputFiles({ name, mimeType: 'application/json', buffer: Buffer.from(body) });
      await waitFor(`${name} refused`, () => document.querySelector('[data-testid="error"]').hidden === false);
      const text = await errorText();
      assert.match(text, expected, `${name}: ${text}`);
      assert.doesNotMatch(text, /\n/);
      assert.equal(await page.getByTestId('error').getAttribute('role'), 'alert');
      // The creature shown goes on swimming, not restarted.
      assert.equal(await hook('genome'), shown, `${name} replaced the creature`);
      await waitSteps(s0 + 3);
      assert.ok((await hook('steps')) >= s0);
      assert.equal(await hook('gallery'), 'swimmer-seed2');
      await page.evaluate(() => {
        const e = document.querySelector('[data-testid="error"]');
        e.hidden = true;
        e.textContent = '';
      });
    }
    // Evolution still starts and goes on.
    await waitFor('Evolve is enabled', () => !document.querySelector('[data-testid="evolve-start"]').disabled);
    await openAdvanced(page);
    await page.getByLabel('population', { exact: true }).fill('6');
    await page.getByLabel('generations', { exact: true }).fill('3');
    await page.getByLabel('steps per evaluation', { exact: true }).fill('20');
    await page.getByTestId('evolve-start').click();
    await waitFor('generation 1', () => Number(document.querySelector('[data-testid="generation"]').textContent) >= 1, undefined, 120_000);
    assert.deepEqual(problems, []);
  });
});
