#!/usr/bin/env node
// `npm test`'s Python step: pytest over the package `evoswim` (sim-py/tests),
// against the `evoswim` binary of `cargo build --release`, with a real Ray.
// The environment is made (or the wheel rebuilt) first by scripts/py.mjs, with
// the network; the tests then run in a private network namespace that holds
// only `lo` (`unshare --net`, then `ip link set lo up`), so that every Ray node
// is 127.0.0.1 and nothing listens beyond this machine (Ray would otherwise
// move a 127.0.0.1 node to the machine's own interface address). Bounded: the
// whole run is stopped after EVOSWIM_PY_TEST_TIMEOUT seconds (default 900).
// Fails on pytest's exit 5 (no tests collected) as on any other.
import { spawn, spawnSync } from 'node:child_process';
import { join } from 'node:path';
import { ROOT, childEnv, targetDir, which } from './lib/proc.mjs';

const say = (m) => process.stderr.write(`py-test: ${m}\n`);
const ready = spawnSync(process.execPath, ['scripts/py.mjs', '-c', 'import evoswim, evoswim.ray'], { cwd: ROOT, stdio: 'inherit', env: childEnv() });
if (ready.status !== 0) {
  say('error: the Python environment could not be made');
  process.exit(1);
}
if (!which('unshare') || !which('ip')) {
  say('error: needs `unshare` and `ip` (util-linux, iproute2) for a loopback-only network namespace');
  process.exit(1);
}
const root = process.getuid?.() === 0;
const python = join(ROOT, '.venv', 'bin', 'python');
const pytest = [python, '-m', 'pytest', 'sim-py/tests', '-p', 'no:cacheprovider', '-v', ...process.argv.slice(2)];
const inner = `ip link set lo up && exec ${pytest.map((a) => `'${a}'`).join(' ')}`;
const args = [...(root ? [] : ['--map-root-user']), '--net', 'sh', '-c', inner];
const env = childEnv({ EVOSWIM_BIN: join(targetDir(), 'release', 'evoswim'), RAY_USAGE_STATS_ENABLED: '0', PYTHONDONTWRITEBYTECODE: '1' });
const child = spawn('unshare', args, { cwd: ROOT, stdio: 'inherit', env, detached: true });
const limit = Number(process.env.EVOSWIM_PY_TEST_TIMEOUT ?? 900);
const timer = setTimeout(() => {
  say(`error: still running after ${limit} s; stopping it`);
  try {
    process.kill(-child.pid, 'SIGKILL');
  } catch {
    // already gone
  }
}, limit * 1000);
child.on('close', (code, signal) => {
  clearTimeout(timer);
  if (code === 5) say('error: pytest collected no tests (exit 5)');
  else if (code !== 0) say(`error: pytest failed (${signal ? `signal ${signal}` : `exit ${code}`})`);
  process.exit(code === 0 ? 0 : 1);
});
