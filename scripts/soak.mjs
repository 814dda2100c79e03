#!/usr/bin/env node
// `npm run soak`: a long stage-1 run in the built page (dist/) in headless
// Chromium, to see that memory stays flat. It evolves a small population for
// many generations with 2 workers and samples, early and at the end, the wasm
// memory of the coordinator and of each evaluation worker (reported in the
// coordinator's snapshots) and the page's JavaScript heap after a garbage
// collection (Chrome DevTools Protocol). Prints one JSON object.
//   node scripts/soak.mjs [--generations 1000] [--population 10] [--steps 20] [--workers 2] [--seed 1]
// Run `npm run build` first.
import { openAdvanced, openPage } from '../tests/browser/harness.mjs';
import { parseFlags, runCli, wholeFlag } from './lib/args.mjs';
import { RUN_FLAGS } from './lib/page-run.mjs';

const DEFAULTS = { generations: 1000, population: 10, steps: 20, workers: 2, seed: 1 };

runCli(async (argv) => {
  const flags = parseFlags(argv, Object.keys(DEFAULTS).map((k) => `--${k}`));
  const o = Object.fromEntries(Object.entries(DEFAULTS).map(([k, v]) => [k, wholeFlag(flags, `--${k}`, v, RUN_FLAGS[`--${k}`])]));
  const { browser, page, close } = await openPage({ query: `?workers=${o.workers}&watch=0`, consoleErrors: false });
  try {
    const cdp = await browser.context.newCDPSession(page);
    await page.waitForFunction(() => !document.querySelector('[data-testid="evolve-start"]').disabled, null, { timeout: 60_000 });
    await openAdvanced(page);
    for (const k of ['seed', 'population', 'generations', 'steps']) await page.getByTestId(`evolve-${k}`).fill(String(o[k]));

    const heap = async () => {
      await cdp.send('HeapProfiler.collectGarbage');
      const { usedSize } = await cdp.send('Runtime.getHeapUsage');
      return usedSize;
    };
    const sample = async (label) => {
      const v = await page.evaluate(() => window.__evoswim.evolution());
      return { label, generation: v.generation, wasm: v.memory, pageHeapBytes: await heap() };
    };

    const started = Date.now();
    await page.getByTestId('evolve-start').click();
    const early = Math.min(10, o.generations - 1);
    await page.waitForFunction((g) => window.__evoswim.evolution().generation >= g, early, { timeout: 0, polling: 200 });
    const first = await sample('early');
    await page.waitForFunction(() => window.__evoswim.evolution().phase === 'done', null, { timeout: 0, polling: 500 });
    const last = await sample('end');
    const mib = (b) => Math.round((b / 2 ** 20) * 100) / 100;
    const growth = (a, b) => (a && b ? mib(b - a) : null);
    const result = {
      settings: o,
      seconds: (Date.now() - started) / 1000,
      samples: [first, last],
      growthMiB: {
        pageHeap: growth(first.pageHeapBytes, last.pageHeapBytes),
        coordinatorWasm: growth(first.wasm?.coordinator, last.wasm?.coordinator),
        workerWasm: (last.wasm?.workers ?? []).map((b, i) => growth(first.wasm?.workers[i], b)),
      },
    };
    process.stdout.write(`${JSON.stringify(result, null, 2)}\n`);
    return 0;
  } finally {
    await close();
  }
});
