// The WebAssembly build must print the native CLI's JSON bit for bit.
import { execFileSync, spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { randomGenome } from '../../web/src/wasm';
import { CONTRACT_FIELDS, NATIVE, REFERENCE, ROOT, SWIM_WASM, initWasm } from './helpers';

let dir: string;
let random: string;

beforeAll(() => {
  initWasm();
  dir = mkdtempSync(join(tmpdir(), 'evoswim-cross-'));
  random = join(dir, 'random-7.json');
  writeFileSync(random, randomGenome(7n));
  // The shipped benchmark creature: without it this check would quietly compare something else.
  if (!existsSync(REFERENCE)) throw new Error(`${REFERENCE} is missing: the cross-check swims the shipped reference creature`);
});

afterAll(() => {
  rmSync(dir, { recursive: true, force: true });
});

function native(args: string[]): string {
  if (!existsSync(NATIVE)) throw new Error(`${NATIVE} is missing: run \`cargo build --release\``);
  return execFileSync(NATIVE, args, { cwd: ROOT, encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'] });
}

function viaWasm(args: string[]) {
  return spawnSync(process.execPath, [SWIM_WASM, ...args], { cwd: ROOT, encoding: 'utf8' });
}

describe('swim: native CLI and wasm under Node', () => {
  for (const [label, steps, dt] of [
    ['200 steps', '200', null],
    ['50 steps at dt 0.02', '50', '0.02'],
  ] as const) {
    it(`print the same bytes (${label})`, () => {
      for (const file of [REFERENCE, random]) {
        const args = ['--creature', file, '--steps', steps, ...(dt ? ['--dt', dt] : [])];
        const expected = native(['swim', ...args]);
        const got = viaWasm(args);
        expect(got.stderr).toBe('');
        expect(got.status).toBe(0);
        expect(got.stdout).toBe(expected);
        const result = JSON.parse(got.stdout) as Record<string, unknown>;
        for (const field of CONTRACT_FIELDS) expect(result).toHaveProperty(field);
        expect(result.steps).toBe(Number(steps));
      }
    });
  }

  it('uses 500 steps by default', () => {
    const got = viaWasm(['--creature', random]);
    expect(got.status).toBe(0);
    expect((JSON.parse(got.stdout) as { steps: number }).steps).toBe(500);
  });
});

describe('swim:wasm bad input: exit 2, one line starting with error:', () => {
  const cases: [string, () => string[], RegExp][] = [
    ['invalid JSON', () => ['--creature', writeTemp('bad.json', '{"format": ')], /bad\.json/],
    ['a missing file', () => ['--creature', join(dir, 'nope.json')], /nope\.json/],
    ['no --creature', () => [], /--creature/],
    ['a bad step count', () => ['--creature', random, '--steps', 'ten'], /--steps/],
    ['zero steps', () => ['--creature', random, '--steps', '0'], /--steps/],
    ['too many steps', () => ['--creature', random, '--steps', '1000001'], /--steps/],
    ['dt out of range', () => ['--creature', random, '--dt', '0.5'], /--dt/],
    ['dt not a number', () => ['--creature', random, '--dt', 'NaN'], /--dt/],
    ['dt too small', () => ['--creature', random, '--dt', '0.00001'], /--dt/],
    ['dt infinite', () => ['--creature', random, '--dt', 'inf'], /--dt/],
    ['a flag without its value', () => ['--creature'], /--creature/],
    ['a flag given twice', () => ['--creature', random, '--steps', '5', '--steps', '6'], /--steps/],
    ['an unknown flag', () => ['--creature', random, '--bogus', '1'], /--bogus/],
    ['a stray argument', () => ['--creature', random, 'extra'], /extra/],
    ['a file over 1 MiB', () => ['--creature', writeTemp('huge.json', ' '.repeat(1024 * 1024 + 1))], /huge\.json/],
  ];
  for (const [label, args, names] of cases) {
    it(label, () => {
      const got = viaWasm(args());
      expect(got.status).toBe(2);
      expect(got.stdout).toBe('');
      const lines = got.stderr.split('\n').filter((l) => l !== '');
      expect(lines).toHaveLength(1);
      expect(lines[0]).toMatch(/^error: /);
      expect(lines[0]).toMatch(names);
    });
  }
});

function writeTemp(name: string, text: string): string {
  const file = join(dir, name);
  writeFileSync(file, text);
  return file;
}

describe('follow and bench: native CLI and wasm under Node', () => {
  const FOLLOW_WASM = join(ROOT, 'scripts', 'follow-wasm.mjs');
  const BENCH_WASM = join(ROOT, 'scripts', 'bench-wasm.mjs');
  const swimmer = join(ROOT, 'public', 'creatures', 'swimmer-seed2.json');

  for (const path of ['s-curve', 'heart']) {
    it(`prints the same follow JSON on ${path}`, () => {
      const file = join(ROOT, 'public', 'paths', `${path}.json`);
      const args = ['--creature', swimmer, '--path', file, '--steps', '150'];
      const want = native(['follow', ...args]);
      const got = spawnSync(process.execPath, [FOLLOW_WASM, ...args], { cwd: ROOT, encoding: 'utf8' });
      expect(got.status, got.stderr).toBe(0);
      expect(got.stdout).toBe(want);
      const r = JSON.parse(got.stdout);
      for (const k of ['mean_dmin', 'max_dmin', 'progress', 'mean_path_speed', 'heading_failure', 'blew_up', 'steps', 'body_length']) {
        expect(r).toHaveProperty(k);
      }
    });
  }

  // The shapes people draw, followed to their end by the shipped follower: the
  // reached arc, the branch and the target are the same bits natively and in wasm.
  for (const shape of ['eight-at-start', 'square']) {
    it(`prints the same follow JSON on ${shape}, to its end`, () => {
      const file = join(ROOT, 'tests', 'fixtures', 'paths', `${shape}.json`);
      const follower = join(ROOT, 'public', 'creatures', 's-curve-follower.json');
      const args = ['--creature', follower, '--path', file];
      const want = native(['follow', ...args]);
      const got = spawnSync(process.execPath, [FOLLOW_WASM, ...args], { cwd: ROOT, encoding: 'utf8' });
      expect(got.status, got.stderr).toBe(0);
      expect(got.stdout).toBe(want);
      const r = JSON.parse(got.stdout);
      // It swam there: the follow ran until the end was reached, not a few steps.
      expect(r.progress).toBeGreaterThan(0.999);
      expect(r.steps).toBeGreaterThan(1000);
    });
  }

  it('refuses a bad path with one error line and exit 2', () => {
    const bad = join(dir, 'bad-path.json');
    writeFileSync(bad, '{"format":"evoswim-path","version":1,"points":[[0,0,0]]}');
    const got = spawnSync(process.execPath, [FOLLOW_WASM, '--creature', swimmer, '--path', bad], { cwd: ROOT, encoding: 'utf8' });
    expect(got.status).toBe(2);
    expect(got.stderr.trim().split('\n')).toHaveLength(1);
    expect(got.stderr).toMatch(/^error: .*points/);
  });

  it('bench prints the contract fields on its last line', () => {
    const got = spawnSync(process.execPath, [BENCH_WASM, '--evals', '2', '--steps', '50'], { cwd: ROOT, encoding: 'utf8' });
    expect(got.status, got.stderr).toBe(0);
    const last = JSON.parse(got.stdout.trim().split('\n').pop() ?? '{}');
    for (const k of ['micros_per_step', 'steps_per_second', 'evals_per_second', 'body_parts', 'dofs', 'threads']) {
      expect(Number.isFinite(last[k])).toBe(true);
    }
    expect(last.body_parts).toBe(5);
  });
});
