// Share links in the built page (dist/), in headless Chromium: Share link puts
// the creature (and, when following, its path) in the URL's hash, shows it in a
// labelled read-only field and copies it; opening the link shows that creature
// at once, swimming as the native CLI does; broken and hostile links (bad
// base64, a decompression bomb, not JSON, schema failures, huge arrays, a path
// that cannot be followed, a body the core refuses) are explained in `error`,
// quickly, and the page goes on with the gallery's creature and still evolves.
// Run after `vite build` and `cargo build --release`: node --test tests/browser/
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { after, before, describe, it } from 'node:test';
import { deflateRawSync } from 'node:zlib';
import { openAdvanced, openPage, waiter } from './harness.mjs';
import { ROOT, NATIVE } from './paths.mjs';

const publicFile = (p) => join(ROOT, 'public', p);
const read = (p) => readFileSync(publicFile(p), 'utf8');
const MANIFEST = JSON.parse(read('gallery.json'));
const canonical = (text) => JSON.stringify(JSON.parse(text));
/** A link's part as another implementation writes it: raw deflate, base64url. */
const pack = (text) => deflateRawSync(Buffer.isBuffer(text) ? text : Buffer.from(text), { level: 9 }).toString('base64url');

describe('share links in Chromium', () => {
  let server;
  let context;
  let page;
  let watch;
  let close;
  const problems = [];

  before(async () => {
    ({ server, context, page, watch, close } = await openPage({
      width: 1100,
      height: 700,
      problems,
      prepare: (browser, srv) => browser.context.grantPermissions(['clipboard-read', 'clipboard-write'], { origin: new URL(srv.url).origin }),
    }));
  });

  after(() => close?.());

  const hook = (p, name) => p.evaluate((n) => window.__evoswim[n](), name);
  const errorOf = async (p) => ((await p.getByTestId('error').isVisible()) ? ((await p.getByTestId('error').textContent()) ?? '') : '');

  /** Waits for `fn` in page `p`; on a time-out says what it showed. */
  const waitFor = (p, what, fn, arg, timeout) =>
    waiter(() => p, problems, { polling: 50, state: async () => ({ note: await p.getByTestId('creature-note').textContent() }) })(what, fn, arg, timeout);

  async function choose(id) {
    const item = MANIFEST.items.find((i) => i.id === id);
    await page.getByRole('button', { name: item.name, exact: true }).click();
    await waitFor(page, `${id} shown`, (g) => window.__evoswim.gallery() === g && window.__evoswim.steps() >= 2, id);
    return item;
  }

  /** Share link: the link shown in the field (and copied). */
  async function share() {
    await page.getByTestId('share-link').click();
    const field = page.getByLabel('link to this creature');
    await waitFor(page, 'the link is shown', () => document.querySelector('[data-testid="share-link-url"]').value !== '');
    assert.equal(await field.getAttribute('data-testid'), 'share-link-url');
    assert.equal(await field.getAttribute('readonly'), '');
    return field.inputValue();
  }

  async function open(link) {
    const p = await context.newPage();
    watch(p);
    await p.goto(link, { waitUntil: 'load' });
    return p;
  }

  it('makes a link to a follower and its path, copies it, and the link opens that creature on that path', async () => {
    const item = await choose('s-curve-follower');
    const link = await share();
    const url = new URL(link);
    assert.equal(`${url.origin}${url.pathname}`, server.url, 'the link points at the page, under its sub-path');
    assert.match(url.hash, /^#g=[A-Za-z0-9_-]+&p=[A-Za-z0-9_-]+$/);
    assert.match((await page.getByTestId('genome-status').textContent()) ?? '', /copied to the clipboard/);
    assert.equal(await page.evaluate(() => navigator.clipboard.readText()), link);

    const other = await open(link);
    try {
      await waitFor(other, 'the linked creature swims', () => window.__evoswim.steps() >= 10);
      assert.equal(canonical(await hook(other, 'genome')), canonical(read(item.file)));
      assert.equal(await hook(other, 'mode'), 'follow');
      assert.deepEqual(await hook(other, 'path'), JSON.parse(read(item.path)).points);
      assert.equal(await errorOf(other), '');
      assert.match((await other.getByTestId('creature-note').textContent()) ?? '', /share link/i);
      // It is the shipped follower, so the gallery marks it.
      assert.equal(await hook(other, 'gallery'), 's-curve-follower');
    } finally {
      await other.close();
    }
    // The payload lives in the hash: the server never saw it.
    assert.deepEqual(
      server.requests.filter(([, p]) => p.includes('g=')),
      [],
    );
  });

  it("opens a swimmer's link at once, and it swims as `evoswim swim` does", async () => {
    const item = await choose('swimmer-seed2');
    const link = await share();
    assert.match(new URL(link).hash, /^#g=[A-Za-z0-9_-]+$/, 'a straight swimmer carries no path');
    const other = await open(link);
    try {
      await waitFor(other, 'the linked creature swims', () => window.__evoswim.steps() >= 20);
      assert.equal(await hook(other, 'mode'), 'swim');
      assert.equal(canonical(await hook(other, 'genome')), canonical(read(item.file)));
      await other.getByTestId('pause').click();
      await waitFor(other, 'no frame request in flight', () => !window.__evoswim.inFlight());
      const steps = await hook(other, 'steps');
      const m = await hook(other, 'measured');
      assert.equal(m.steps, steps);
      assert.ok(existsSync(NATIVE), `${NATIVE} is missing: run \`cargo build --release\``);
      const cli = JSON.parse(execFileSync(NATIVE, ['swim', '--creature', publicFile(item.file), '--steps', String(steps), '--quiet'], { encoding: 'utf8' }));
      assert.equal(cli.distance, m.distance);
      assert.equal(cli.fitness, m.fitness);
    } finally {
      await other.close();
    }
  });

  it('refuses broken and hostile links in one line, quickly, and goes on with the gallery creature; evolution still starts', async () => {
    const good = JSON.parse(read('creatures/swimmer-seed1.json'));
    const variant = (f) => {
      const g = structuredClone(good);
      f(g);
      return JSON.stringify(g);
    };
    const g = pack(read('creatures/swimmer-seed1.json'));
    // The first on load: the page falls back to the gallery's default.
    const other = await open(`${server.url}#g=abc*def`);
    try {
      await waitFor(other, 'the gallery creature swims', (id) => window.__evoswim.gallery() === id && window.__evoswim.steps() >= 5, MANIFEST.default);
      assert.equal(await errorOf(other), 'share link: the genome (g) is not base64url (character "*" at 3)');
      const shown = await hook(other, 'genome');

      const cases = [
        ['a decompression bomb', `g=${pack(Buffer.alloc(16 * 1024 * 1024, 0x20))}`, /^share link: the genome \(g\) inflates to more than 1048576 bytes$/],
        ['a cut-short stream', `g=${g.slice(0, 200)}`, /^share link: the genome \(g\) does not inflate/],
        ['not JSON', `g=${pack('{"format": "evoswim-genome", "nodes": [')}`, /^share link: the genome \(g\) is not JSON \(/],
        ['a schema failure', `g=${pack(variant((x) => (x.nodes[0].radius = 0.9)))}`, /^share link: the genome: \/nodes\/0\/radius must be <= 0\.4$/],
        ['a future version', `g=${pack(variant((x) => (x.version = 2)))}`, /^share link: the genome: version 2 is not supported; this page reads genome version 1$/],
        ['huge arrays', `g=${pack(variant((x) => (x.nodes = new Array(200_000).fill(0))))}`, /^share link: the genome: \/nodes must NOT have more than 32 items$/],
        ['a missing node', `g=${pack(variant((x) => (x.edges[0].to = 31)))}`, new RegExp(`^share link: edges\\[0\\]\\.to: refers to node 31 but there are only ${good.nodes.length} nodes$`)],
        ['a one-point path', `g=${g}&p=${pack('{"format":"evoswim-path","version":1,"points":[[0,0,0]]}')}`, /^share link: the path: \/points must NOT have fewer than 2 items$/],
        ['no genome', 'p=abcd', null],
      ];
      for (const [what, hash, expected] of cases) {
        const s0 = await hook(other, 'steps');
        await other.evaluate(() => {
          const e = document.querySelector('[data-testid="error"]');
          e.hidden = true;
          e.textContent = '';
        });
        const t0 = Date.now();
        await other.evaluate((h) => {
          location.hash = h;
        }, hash);
        if (expected === null) {
          // Not a share link at all: nothing happens, while the page goes on.
          await waitFor(other, `the page goes on after ${what}`, (s) => window.__evoswim.steps() >= s + 10, s0);
          assert.equal(await errorOf(other), '', what);
        } else {
          await waitFor(other, `${what} refused`, () => !document.querySelector('[data-testid="error"]').hidden, undefined, 20_000);
          const text = await errorOf(other);
          assert.match(text, expected, `${what}: ${text}`);
          assert.doesNotMatch(text, /\n/);
          assert.ok(Date.now() - t0 < 10_000, `${what} took ${Date.now() - t0} ms`);
        }
        // The page answers at once and the creature shown goes on.
        assert.equal(await other.evaluate(() => 1 + 1), 2);
        assert.equal(await hook(other, 'genome'), shown, `${what} replaced the creature shown`);
        await waitFor(other, `still swimming after ${what}`, (s) => window.__evoswim.steps() >= s + 3, s0);
      }

      await waitFor(other, 'Evolve is enabled', () => !document.querySelector('[data-testid="evolve-start"]').disabled);
      await openAdvanced(other);
      await other.getByLabel('population', { exact: true }).fill('6');
      await other.getByLabel('generations', { exact: true }).fill('3');
      await other.getByLabel('steps per evaluation', { exact: true }).fill('20');
      await other.getByTestId('evolve-start').click();
      await waitFor(other, 'generation 1', () => Number(document.querySelector('[data-testid="generation"]').textContent) >= 1, undefined, 120_000);
    } finally {
      await other.close();
    }
    assert.deepEqual(problems, []);
  });
});
