// Loads web/pkg (the web-target wasm-bindgen package) synchronously under Node.
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { ROOT } from './proc.mjs';

/** The initialised package's exports; throws when web/pkg has not been built. */
export async function loadPkg() {
  const dir = join(ROOT, 'web', 'pkg');
  const js = join(dir, 'sim_wasm.js');
  const wasm = join(dir, 'sim_wasm_bg.wasm');
  if (!existsSync(js) || !existsSync(wasm)) throw new Error('web/pkg is missing: run `npm run build:wasm` first');
  const pkg = await import(pathToFileURL(js).href);
  pkg.initSync({ module: readFileSync(wasm) });
  return pkg;
}
