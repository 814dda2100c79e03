// Where the browser tests find what they test: the repository, the built
// page with its test hooks (`vite build --mode test` writes dist-test/; the
// production page in dist/ has none), and the native CLI (`cargo build
// --release`; EVOSWIM_NATIVE or CARGO_TARGET_DIR point elsewhere).
import { join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

export const ROOT = fileURLToPath(new URL('../../', import.meta.url));
/** The test build the browser tests serve. */
export const DIST = join(ROOT, 'dist-test');
/** The production build (`npm run build`). */
export const PRODUCTION_DIST = join(ROOT, 'dist');
export const NATIVE =
  process.env.EVOSWIM_NATIVE ??
  (process.env.CARGO_TARGET_DIR ? resolve(ROOT, process.env.CARGO_TARGET_DIR, 'release', 'evoswim') : join(ROOT, 'target', 'release', 'evoswim'));
