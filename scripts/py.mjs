#!/usr/bin/env node
// `npm run --silent py -- ARGS`: runs `python ARGS` in the project's own Python
// environment, `.venv/` (gitignored), making and filling it first when it is
// missing: Python 3.9 or newer, the pinned ray, numpy, pytest, tqdm and maturin,
// and the package `evoswim` built from the tree (sim-py/, with maturin). The
// package is built again whenever the sources it is made of change (a hash of
// them is kept in `.venv/evoswim-sources`). What this script says goes to
// stderr, so stdout is Python's alone; Python's exit code is this script's.
//   EVOSWIM_PYTHON   the interpreter to make the environment with (default: python3)
import { spawnSync } from 'node:child_process';
import { createHash } from 'node:crypto';
import { existsSync, mkdirSync, readdirSync, readFileSync, rmSync, statSync, writeFileSync } from 'node:fs';
import { join, relative } from 'node:path';
import { ROOT, childEnv } from './lib/proc.mjs';

const VENV = join(ROOT, '.venv');
const PY = join(VENV, 'bin', 'python');
const STAMP = join(VENV, 'evoswim-sources');
// Checked on PyPI (`pip index versions NAME`) when pinned.
const PACKAGES = ['ray==2.61.0', 'numpy==2.4.6', 'pytest==9.2.0', 'tqdm==4.70.2', 'maturin==1.16.0'];

const say = (m) => process.stderr.write(`py: ${m}\n`);

function run(cmd, args, env = {}) {
  const r = spawnSync(cmd, args, { cwd: ROOT, stdio: ['ignore', 2, 2], env: childEnv(env) });
  if (r.error) throw new Error(`${cmd}: ${r.error.message}`);
  if (r.status !== 0) throw new Error(`\`${[cmd, ...args].join(' ')}\` failed (exit ${r.status ?? r.signal})`);
}

/** Every file the wheel is made of, hashed: a change to any builds it again. */
function sourcesHash() {
  const h = createHash('sha256');
  const walk = (dir) => {
    for (const name of readdirSync(dir).sort()) {
      if (name === '__pycache__' || name.endsWith('.so')) continue;
      const p = join(dir, name);
      if (statSync(p).isDirectory()) walk(p);
      else h.update(relative(ROOT, p)).update('\0').update(readFileSync(p)).update('\0');
    }
  };
  for (const d of ['sim-py/src', 'sim-py/python', 'sim-core/src']) walk(join(ROOT, d));
  for (const f of ['sim-py/Cargo.toml', 'sim-py/pyproject.toml', 'sim-core/Cargo.toml', 'Cargo.toml', 'Cargo.lock', 'cli/src/args.rs', 'cli/src/files.rs']) {
    h.update(f).update('\0').update(readFileSync(join(ROOT, f))).update('\0');
  }
  return h.digest('hex');
}

function ensure() {
  if (!existsSync(PY)) {
    const base = process.env.EVOSWIM_PYTHON ?? 'python3';
    say(`making ${relative(ROOT, VENV)}/ with ${base}`);
    rmSync(VENV, { recursive: true, force: true });
    run(base, ['-c', 'import sys; assert sys.version_info >= (3, 9), "evoswim needs Python 3.9 or newer"']);
    run(base, ['-m', 'venv', VENV]);
    run(PY, ['-m', 'pip', 'install', '--quiet', '--disable-pip-version-check', ...PACKAGES]);
  }
  const hash = sourcesHash();
  if (existsSync(STAMP) && readFileSync(STAMP, 'utf8') === hash) return;
  say('building the evoswim wheel from the tree (maturin)');
  const t0 = Date.now();
  const wheels = join(VENV, 'wheels');
  rmSync(wheels, { recursive: true, force: true });
  mkdirSync(wheels, { recursive: true });
  run(join(VENV, 'bin', 'maturin'), ['build', '-m', 'sim-py/Cargo.toml', '--profile', 'py-release', '--out', wheels], {
    VIRTUAL_ENV: VENV,
  });
  const wheel = readdirSync(wheels).find((f) => f.endsWith('.whl'));
  if (!wheel) throw new Error(`maturin wrote no wheel in ${wheels}`);
  run(PY, ['-m', 'pip', 'install', '--quiet', '--disable-pip-version-check', '--force-reinstall', '--no-deps', join(wheels, wheel)]);
  writeFileSync(STAMP, hash);
  say(`built and installed ${wheel} in ${((Date.now() - t0) / 1000).toFixed(0)} s`);
}

try {
  ensure();
} catch (e) {
  say(`error: ${e.message}`);
  process.exit(1);
}
const r = spawnSync(PY, process.argv.slice(2), { stdio: 'inherit', env: childEnv() });
if (r.error) {
  say(`error: ${r.error.message}`);
  process.exit(1);
}
process.exit(r.status ?? 128 + 1);
