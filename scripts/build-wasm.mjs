#!/usr/bin/env node
// Builds the WebAssembly package the page and the Node tests load:
//   cargo build -p sim-wasm --release --target wasm32-unknown-unknown
//   wasm-bindgen --target web --out-dir web/pkg target/.../sim_wasm.wasm
// cargo is incremental, so it always runs; wasm-bindgen runs only when the module
// it reads is newer than the package it writes. Node built-ins only.
import { existsSync, statSync } from 'node:fs';
import { join } from 'node:path';
import { ROOT, run, say, targetDir } from './lib/proc.mjs';

const TAG = 'build-wasm';
const TARGET = 'wasm32-unknown-unknown';
const outDir = join(ROOT, 'web', 'pkg');
const outputs = ['sim_wasm.js', 'sim_wasm.d.ts', 'sim_wasm_bg.wasm'].map((f) => join(outDir, f));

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
  }
} catch (e) {
  process.stderr.write(`${TAG}: error: ${e.message}\n`);
  process.exit(1);
}
