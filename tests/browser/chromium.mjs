// Launching Debian's chromium headless through playwright-core, for the browser
// tests and the page benchmark (scripts/bench-evolve-page.mjs).
import { execFileSync } from 'node:child_process';
import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { chromium } from 'playwright-core';

export function chromiumPath() {
  if (process.env.CHROMIUM_PATH) return process.env.CHROMIUM_PATH;
  try {
    return execFileSync('sh', ['-c', 'command -v chromium || command -v chromium-browser'], { encoding: 'utf8' }).trim();
  } catch {
    throw new Error('chromium not found: run `node scripts/setup.mjs --browser` (or set CHROMIUM_PATH)');
  }
}

/** Software WebGL (SwiftShader) without a GPU, and no traffic of chromium's own. */
export const CHROMIUM_ARGS = [
  '--no-sandbox',
  '--disable-gpu',
  '--disable-quic',
  '--no-first-run',
  '--disable-background-networking',
  '--disable-component-update',
  '--disable-sync',
  '--use-angle=swiftshader',
  '--enable-unsafe-swiftshader',
];

/**
 * A headless chromium with a fresh profile (IndexedDB included) that lasts until
 * `close()`: resolves to `{ context, page, close }`. Service workers are blocked
 * unless `serviceWorkers` is 'allow': a test that routes or blocks requests
 * must see them, not the worker's cache (the offline tests allow it).
 * `touch`: a phone (touch events, a mobile viewport).
 */
export async function launch({ width = 960, height = 640, serviceWorkers = 'block', touch = false } = {}) {
  const profile = mkdtempSync(join(tmpdir(), 'evoswim-chromium-'));
  let context;
  try {
    context = await chromium.launchPersistentContext(profile, {
      executablePath: chromiumPath(),
      headless: true,
      viewport: { width, height },
      serviceWorkers,
      ...(touch ? { hasTouch: true, isMobile: true, deviceScaleFactor: 2 } : {}),
      args: CHROMIUM_ARGS,
    });
  } catch (e) {
    rmSync(profile, { recursive: true, force: true });
    throw e;
  }
  const page = context.pages()[0] ?? (await context.newPage());
  return {
    context,
    page,
    close: async () => {
      await context.close().catch(() => {});
      rmSync(profile, { recursive: true, force: true });
    },
  };
}
