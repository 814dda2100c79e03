#!/usr/bin/env node
// `npm run bench:longtasks -- [--seconds 20] [--workers N] [--pauses 5]`: how
// long the page's main thread is blocked while stage 1 evolves and while
// stage 2 trains, and how fast Pause answers, in the test build (dist-test/)
// in headless Chromium at a 1366x768 laptop's size (FPS_VIEWPORT or
// LONGTASKS_VIEWPORT=WxH for another). A benchmark, never a test: the figures
// depend on the machine, and headless Chromium draws WebGL in software
// (SwiftShader) on the same cores as the workers.
//
// Long tasks are the browser's own `longtask` entries (main-thread tasks over
// 50 ms). Pause's answer is timed from the click's input event to the next
// animation frame after the button shows the pause ("ack": what a person sees),
// and to the run being paused with its workers idle ("paused"). Prints one JSON
// object on stdout; progress on stderr.
//   node scripts/bench-longtasks.mjs [--seconds 20] [--workers N] [--pauses 5]
import { openAdvanced, openPage } from '../tests/browser/harness.mjs';
import { parseFlags, runCli, wholeFlag } from './lib/args.mjs';

const say = (text) => process.stderr.write(`bench:longtasks: ${text}\n`);

/** The long tasks recorded since `from` (ms, the page's clock): count, over 50/100/200 ms, the longest. */
function summary(entries, from, to) {
  const d = entries.filter(([start]) => start >= from && start <= to).map(([, duration]) => duration);
  return {
    long_tasks: d.length,
    over_100_ms: d.filter((x) => x > 100).length,
    over_200_ms: d.filter((x) => x > 200).length,
    longest_task_ms: d.length ? Math.max(...d) : 0,
  };
}

const median = (xs) => {
  const s = [...xs].sort((a, b) => a - b);
  return s.length ? s[Math.floor(s.length / 2)] : null;
};

runCli(async (argv) => {
  const flags = parseFlags(argv, ['--seconds', '--workers', '--pauses']);
  const seconds = wholeFlag(flags, '--seconds', 20, [1, 3600]);
  const workers = wholeFlag(flags, '--workers', null, [1, 16]);
  const pauses = wholeFlag(flags, '--pauses', 5, [1, 100]);
  const [width, height] = (process.env.LONGTASKS_VIEWPORT ?? '1366x768').split('x').map(Number);
  const query = new URLSearchParams({ watch: '0', seed: '1', population: '100', generations: '100000', steps: '500' });
  if (workers !== null) query.set('workers', String(workers));
  const problems = [];
  const { page, close } = await openPage({
    width,
    height,
    query: `?${query}`,
    problems,
    consoleErrors: false,
    prepare: (browser) =>
      browser.page.addInitScript(() => {
        window.__longtasks = [];
        new PerformanceObserver((list) => {
          for (const e of list.getEntries()) window.__longtasks.push([e.startTime, e.duration]);
        }).observe({ type: 'longtask', buffered: true });
      }),
  });
  const now = () => page.evaluate(() => performance.now());
  const tasks = () => page.evaluate(() => window.__longtasks);
  try {
    await page.waitForFunction(() => window.__evoswim.steps() > 20 && !document.querySelector('[data-testid="evolve-start"]').disabled, null, { timeout: 90_000 });
    const setup = {
      viewport: `${width}x${height}`,
      hardware_concurrency: await page.evaluate(() => navigator.hardwareConcurrency),
      workers: Number(await page.getByTestId('workers').textContent()),
      software_webgl: await page.evaluate(() => window.__evoswim.software()),
    };
    say(`${JSON.stringify(setup)}`);

    // Idle: the scene alone.
    const idle0 = await now();
    await page.waitForTimeout(5000);
    const idle = summary(await tasks(), idle0, await now());
    say(`idle: ${JSON.stringify(idle)}`);

    // Stage 1 at full speed (the paper's population and steps), with its chart, saves and champions.
    await page.getByTestId('evolve-start').click();
    await page.waitForFunction(() => window.__evoswim.evolution().phase === 'running', null, { timeout: 60_000 });
    const e0 = await now();
    await page.waitForTimeout(seconds * 1000);
    const evolving = { ...summary(await tasks(), e0, await now()), generations: (await page.evaluate(() => window.__evoswim.evolution())).generation };
    say(`evolving: ${JSON.stringify(evolving)}`);

    // Pause and continue, through real clicks: the answer on screen, and the run idle.
    await page.evaluate(() => {
      window.__pauseTimes = [];
      const b = document.querySelector('[data-testid="evolve-pause"]');
      b.addEventListener(
        'click',
        (e) => {
          const t0 = e.timeStamp;
          const pausing = b.getAttribute('aria-pressed') === 'false';
          const record = { pausing, ack: null, paused: null };
          window.__pauseTimes.push(record);
          const frame = () => {
            const t = performance.now();
            if (record.ack === null && b.getAttribute('aria-pressed') === String(pausing)) record.ack = t - t0;
            const phase = window.__evoswim.evolution().phase;
            if (pausing && phase === 'paused') record.paused = t - t0;
            if (record.ack === null || (pausing && record.paused === null)) requestAnimationFrame(frame);
          };
          requestAnimationFrame(frame);
        },
        { capture: true },
      );
    });
    const box = await page.getByTestId('evolve-pause').boundingBox();
    for (let i = 0; i < 2 * pauses; i++) {
      await page.mouse.click(box.x + box.width / 2, box.y + box.height / 2);
      const pausing = i % 2 === 0;
      await page.waitForFunction(
        ([k, p]) => {
          const r = window.__pauseTimes[k];
          return r && r.ack !== null && (!p || r.paused !== null);
        },
        [i, pausing],
        { timeout: 60_000 },
      );
      // Let the run go a moment between a continue and the next pause.
      if (!pausing) await page.waitForFunction((g) => window.__evoswim.evolution().generation > g, (await page.evaluate(() => window.__evoswim.evolution())).generation, { timeout: 60_000 });
    }
    const times = await page.evaluate(() => window.__pauseTimes);
    const ack = times.filter((t) => t.pausing).map((t) => Math.round(t.ack));
    const paused = times.filter((t) => t.pausing).map((t) => Math.round(t.paused));
    const pause = { clicks: pauses, ack_ms: ack, ack_ms_max: Math.max(...ack), paused_ms: paused, paused_ms_median: median(paused), continue_ack_ms_max: Math.round(Math.max(...times.filter((t) => !t.pausing).map((t) => t.ack))) };
    say(`pause: ${JSON.stringify(pause)}`);
    await page.getByTestId('evolve-pause').click(); // paused: the last click continued; stop the CPU use
    await page.waitForFunction(() => window.__evoswim.evolution().phase === 'paused', null, { timeout: 60_000 });

    // Stage 2 at population 60 and 800 steps (the page's defaults until issue 18, so that
    // the figures in BENCHMARKS.md compare), following the path.
    await openAdvanced(page);
    await page.getByTestId('train-population').fill('60');
    await page.getByTestId('train-steps').fill('800');
    await page.getByTestId('train-generations').fill('100000');
    await page.getByTestId('train-start').click();
    await page.waitForFunction(() => window.__evoswim.training().phase === 'running', null, { timeout: 60_000 });
    const t0 = await now();
    await page.waitForTimeout(seconds * 1000);
    const training = { ...summary(await tasks(), t0, await now()), generations: (await page.evaluate(() => window.__evoswim.training())).generation };
    say(`training: ${JSON.stringify(training)}`);
    await page.getByTestId('train-stop').click();

    if (problems.length) throw new Error(problems.join('; '));
    process.stdout.write(`${JSON.stringify({ ...setup, seconds, idle, evolving, pause, training }, null, 2)}\n`);
    return 0;
  } finally {
    await close();
  }
});
