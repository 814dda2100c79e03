// Shared set-up for the tests of the WebAssembly package under Node.
import { existsSync, readFileSync } from 'node:fs';
import { resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { initNode } from '../../web/src/wasm';

export const ROOT = fileURLToPath(new URL('../../', import.meta.url));
export const PKG_WASM = fileURLToPath(new URL('../../web/pkg/sim_wasm_bg.wasm', import.meta.url));
export const REFERENCE = fileURLToPath(new URL('../../public/creatures/reference.json', import.meta.url));
/** The native CLI (`cargo build --release`); EVOSWIM_NATIVE overrides it. */
export const NATIVE =
  process.env.EVOSWIM_NATIVE ??
  (process.env.CARGO_TARGET_DIR
    ? resolve(ROOT, process.env.CARGO_TARGET_DIR, 'release', 'evoswim')
    : fileURLToPath(new URL('../../target/release/evoswim', import.meta.url)));
export const SWIM_WASM = fileURLToPath(new URL('../../scripts/swim-wasm.mjs', import.meta.url));

let ready = false;

/** Instantiates web/pkg once per test file; fails with a hint when it is not built. */
export function initWasm(): void {
  if (ready) return;
  if (!existsSync(PKG_WASM)) throw new Error(`${PKG_WASM} is missing: run \`npm run build:wasm\``);
  initNode(readFileSync(PKG_WASM));
  ready = true;
}

export const CONTRACT_FIELDS = ['distance', 'fitness', 'mean_speed', 'body_length', 'body_parts', 'dofs', 'blew_up', 'steps'] as const;
