#!/usr/bin/env node
// Installs what is missing, quickly when nothing is: node_modules (npm ci), the
// wasm32 rustup target, the wasm-bindgen CLI at the exact version of the crate in
// Cargo.lock and, with --browser, Debian's chromium for the browser tests.
// Node built-ins only: this runs on a fresh clone before node_modules exists.
import { existsSync, readFileSync, statSync } from 'node:fs';
import { join } from 'node:path';
import { ROOT, capture, run, say, which } from './lib/proc.mjs';

const TAG = 'setup';
const WASM_TARGET = 'wasm32-unknown-unknown';

/** The version of `[[package]] name = "<name>"` in Cargo.lock, or null. */
function lockedCrateVersion(lockText, name) {
  for (const block of lockText.split(/^\[\[package\]\]\s*$/m)) {
    const n = /^name = "([^"]+)"\s*$/m.exec(block);
    const v = /^version = "([^"]+)"\s*$/m.exec(block);
    if (n && v && n[1] === name) return v[1];
  }
  return null;
}

function mtime(path) {
  try {
    return statSync(path).mtimeMs;
  } catch {
    return null;
  }
}

function nodeModules() {
  const lock = join(ROOT, 'package-lock.json');
  // npm writes node_modules/.package-lock.json at the end of every install.
  const installed = mtime(join(ROOT, 'node_modules', '.package-lock.json'));
  const locked = mtime(lock);
  if (installed !== null && (locked === null || installed >= locked)) {
    say(TAG, 'node_modules up to date');
    return;
  }
  const npm = process.platform === 'win32' ? 'npm.cmd' : 'npm';
  const args = locked === null ? ['install', '--no-audit', '--no-fund'] : ['ci', '--no-audit', '--no-fund'];
  say(TAG, `npm ${args[0]} (node_modules ${installed === null ? 'missing' : 'older than package-lock.json'})`);
  run(npm, args);
}

function rustTarget() {
  if (!which('cargo')) throw new Error('cargo not found: install Rust (https://rustup.rs) and run again');
  const installed = capture('rustup', ['target', 'list', '--installed']);
  if (installed === null) {
    say(TAG, `rustup not found; assuming the ${WASM_TARGET} target is installed`);
    return;
  }
  if (installed.split(/\s+/).includes(WASM_TARGET)) {
    say(TAG, `rust target ${WASM_TARGET} installed`);
    return;
  }
  say(TAG, `rustup target add ${WASM_TARGET}`);
  run('rustup', ['target', 'add', WASM_TARGET]);
}

function wasmBindgen() {
  const lockPath = join(ROOT, 'Cargo.lock');
  if (!existsSync(lockPath)) throw new Error('Cargo.lock not found: cannot tell which wasm-bindgen to use');
  const want = lockedCrateVersion(readFileSync(lockPath, 'utf8'), 'wasm-bindgen');
  if (!want) throw new Error('Cargo.lock has no wasm-bindgen package');
  const out = capture('wasm-bindgen', ['--version']);
  const have = out ? out.trim().split(/\s+/).pop() : null;
  if (have === want) {
    say(TAG, `wasm-bindgen ${have} installed`);
    return;
  }
  say(TAG, `cargo install wasm-bindgen-cli --version ${want} (have ${have ?? 'none'}; takes a few minutes)`);
  // Not --locked: one of the CLI's pinned dependencies is not served by the registry here.
  run('cargo', ['install', 'wasm-bindgen-cli', '--version', want]);
}

function chromium() {
  const found = process.env.CHROMIUM_PATH || which('chromium');
  if (found) {
    say(TAG, `chromium at ${found}`);
    return;
  }
  if (!which('apt-get')) throw new Error('chromium not found and apt-get unavailable: install chromium or set CHROMIUM_PATH');
  say(TAG, 'apt-get install chromium');
  const env = { DEBIAN_FRONTEND: 'noninteractive' };
  run('apt-get', ['update'], { env });
  run('apt-get', ['install', '-y', 'chromium'], { env });
  if (!which('chromium')) throw new Error('chromium still not on PATH after apt-get install');
}

function main(argv) {
  const browser = argv.includes('--browser');
  nodeModules();
  rustTarget();
  wasmBindgen();
  if (browser) chromium();
}

try {
  main(process.argv.slice(2));
} catch (e) {
  process.stderr.write(`${TAG}: error: ${e.message}\n`);
  process.exit(1);
}
