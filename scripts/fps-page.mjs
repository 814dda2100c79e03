#!/usr/bin/env node
// `npm run bench:fps:page`: frames a second the built page (dist-test/) draws
// one swimming creature, idle and while stage 1 evolves in the workers, in
// headless Chromium: the animation frames, and the new pictures of the scene
// among them (a frame skips one while the GPU is still busy with the last),
// over a window of wall time (a benchmark, never a test). Headless Chromium draws WebGL in
// software (SwiftShader) on the same cores as the workers, so a real GPU
// does better. Prints one JSON object.
//   node scripts/fps-page.mjs [--seconds 5] [--workers 2]
import { openAdvanced, openPage } from '../tests/browser/harness.mjs';
import { parseFlags, runCli, wholeFlag } from './lib/args.mjs';

runCli(async (argv) => {
  const flags = parseFlags(argv, ['--seconds', '--workers']);
  const seconds = wholeFlag(flags, '--seconds', 5);
  const workers = wholeFlag(flags, '--workers', 2);
  const [width, height] = (process.env.FPS_VIEWPORT ?? '1280x800').split('x').map(Number);
  const { page, close } = await openPage({ width, height, query: `?workers=${workers}&watch=0`, consoleErrors: false });
  try {
    await page.waitForFunction(() => window.__evoswim.steps() > 20, null, { timeout: 60_000 });
    const fps = () =>
      page.evaluate(
        (ms) =>
          new Promise((resolve) => {
            let frames = 0;
            const start = performance.now();
            const shown0 = window.__evoswim.shownFrames();
            const tick = (now) => {
              frames++;
              if (now - start < ms) requestAnimationFrame(tick);
              else resolve({ frames: (frames * 1000) / (now - start), shown: ((window.__evoswim.shownFrames() - shown0) * 1000) / (now - start) });
            };
            requestAnimationFrame(tick);
          }),
        seconds * 1000,
      );
    const idle = await fps();
    await openAdvanced(page);
    for (const [k, v] of Object.entries({ seed: 1, population: 100, generations: 100, steps: 500 })) await page.getByTestId(`evolve-${k}`).fill(String(v));
    await page.getByTestId('evolve-start').click();
    await page.waitForFunction(() => window.__evoswim.evolution().phase === 'running', null, { timeout: 60_000 });
    const evolving = await fps();
    const steps = await page.evaluate(() => window.__evoswim.steps());
    process.stdout.write(`${JSON.stringify({ seconds, workers, fps_idle: Math.round(idle.frames * 10) / 10, fps_evolving: Math.round(evolving.frames * 10) / 10, scene_fps_idle: Math.round(idle.shown * 10) / 10, scene_fps_evolving: Math.round(evolving.shown * 10) / 10, steps_shown: steps })}\n`);
    return 0;
  } finally {
    await close();
  }
});
