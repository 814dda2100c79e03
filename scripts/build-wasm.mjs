#!/usr/bin/env node
// Builds the WebAssembly package the page and the Node tests load:
//   cargo build -p sim-wasm --release --target wasm32-unknown-unknown
//   wasm-bindgen --target web --out-dir web/pkg target/.../sim_wasm.wasm
//   wasm-opt -O3 web/pkg/sim_wasm_bg.wasm (npm's binaryen, pinned in package.json)
// cargo is incremental, so it always runs; wasm-bindgen and wasm-opt run only
// when the module cargo wrote is newer than the package. wasm-opt keeps IEEE
// arithmetic, so results stay bit-identical to native (the cross-check tests
// guard it); it makes the module 15% smaller (BENCHMARKS.md). Debian's
// binaryen 108 writes modules that fail to load: only npm's is used.
import { existsSync, rmSync, statSync } from 'node:fs';
import { join } from 'node:path';
import { ROOT, run, say, targetDir } from './lib/proc.mjs';

const TAG = 'build-wasm';
const TARGET = 'wasm32-unknown-unknown';
const outDir = join(ROOT, 'web', 'pkg');
const outputs = ['sim_wasm.js', 'sim_wasm.d.ts', 'sim_wasm_bg.wasm'].map((f) => join(outDir, f));
const WASM_OPT = join(ROOT, 'node_modules', '.bin', 'wasm-opt');
/** The features rustc's wasm32 target and our `+simd128` use; binaryen must allow each. */
const FEATURES = ['simd', 'bulk-memory', 'nontrapping-float-to-int', 'sign-ext', 'mutable-globals', 'reference-types', 'multivalue'];

function mtime(path) {
  return existsSync(path) ? statSync(path).mtimeMs : null;
}

try {
  say(TAG, `cargo build -p sim-wasm --release --target ${TARGET}`);
  run('cargo', ['build', '-p', 'sim-wasm', '--release', '--target', TARGET]);
  const wasm = join(targetDir(), TARGET, 'release', 'sim_wasm.wasm');
  const built = mtime(wasm);
  if (built === null) throw new Error(`cargo did not write ${wasm}`);
  const oldest = Math.min(...outputs.map((f) => mtime(f) ?? -Infinity));
  if (oldest >= built) {
    say(TAG, 'web/pkg up to date');
  } else {
    say(TAG, 'wasm-bindgen --target web --out-dir web/pkg');
    run('wasm-bindgen', ['--target', 'web', '--out-dir', outDir, wasm]);
    if (!existsSync(WASM_OPT)) throw new Error(`${WASM_OPT} is missing: run \`npm ci\` (binaryen is a dev dependency)`);
    const module = join(outDir, 'sim_wasm_bg.wasm');
    say(TAG, 'wasm-opt -O3 web/pkg/sim_wasm_bg.wasm');
    try {
      run(WASM_OPT, ['-O3', ...FEATURES.map((f) => `--enable-${f}`), module, '-o', module]);
    } catch (e) {
      rmSync(module, { force: true }); // so that the next build does not take the package as up to date
      throw e;
    }
  }
} catch (e) {
  process.stderr.write(`${TAG}: error: ${e.message}\n`);
  process.exit(1);
}
