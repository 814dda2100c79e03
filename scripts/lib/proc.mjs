// Small process helpers shared by the scripts. Node built-ins only: these run on a
// fresh clone before `npm ci`.
import { spawnSync } from 'node:child_process';
import { existsSync } from 'node:fs';
import { homedir } from 'node:os';
import { delimiter, dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

/** The repository root (this file is scripts/lib/proc.mjs). */
export const ROOT = resolve(dirname(fileURLToPath(import.meta.url)), '..', '..');

/** The environment for child processes: cargo's bin folder on PATH, where `cargo install` puts tools. */
export function childEnv(extra = {}) {
  const cargoBin = join(process.env.CARGO_HOME ?? join(homedir(), '.cargo'), 'bin');
  const path = process.env.PATH ?? '';
  const parts = path.split(delimiter);
  const env = { ...process.env, ...extra };
  if (existsSync(cargoBin) && !parts.includes(cargoBin)) env.PATH = [cargoBin, ...parts].join(delimiter);
  return env;
}

/** Prints one progress line, prefixed with the script's name. */
export function say(tag, message) {
  process.stdout.write(`${tag}: ${message}\n`);
}

/** Runs a command with inherited stdio; throws (with the command line) when it fails. */
export function run(cmd, args, opts = {}) {
  const r = spawnSync(cmd, args, { cwd: ROOT, stdio: 'inherit', ...opts, env: childEnv(opts.env) });
  if (r.error) throw new Error(`${cmd}: ${r.error.message}`);
  if (r.status !== 0) {
    const how = r.signal ? `signal ${r.signal}` : `exit ${r.status}`;
    throw new Error(`\`${[cmd, ...args].join(' ')}\` failed (${how})`);
  }
}

/** Runs a command and returns its stdout, or null when it cannot be run or fails. */
export function capture(cmd, args, opts = {}) {
  const r = spawnSync(cmd, args, { cwd: ROOT, encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'], ...opts, env: childEnv(opts.env) });
  if (r.error || r.status !== 0) return null;
  return r.stdout;
}

/** Where an executable is on PATH (with cargo's bin folder), or null. */
export function which(name) {
  const out = capture('sh', ['-c', `command -v ${name}`]);
  return out ? out.trim() || null : null;
}

/** cargo's target directory (honours CARGO_TARGET_DIR and .cargo/config). */
export function targetDir() {
  const out = capture('cargo', ['metadata', '--format-version', '1', '--no-deps']);
  if (out) {
    try {
      const dir = JSON.parse(out).target_directory;
      if (typeof dir === 'string' && dir) return dir;
    } catch {
      // fall through to the default
    }
  }
  return process.env.CARGO_TARGET_DIR ? resolve(ROOT, process.env.CARGO_TARGET_DIR) : join(ROOT, 'target');
}
