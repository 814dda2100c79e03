#!/usr/bin/env node
// `npm test`: every check, in order, stopping at the first failure.
//   setup --browser, cargo test, cargo build --release (the native CLI the
//   cross-checks run), the Python package's pytest (with a local Ray cluster), build-wasm, tsc, vitest (tests/web, tests/wasm),
//   vite build, the browser tests (tests/browser) against dist/.
// The output of each step is passed through as it comes and read for the test
// counts of cargo, vitest and node --test, added up on the closing line.
// `node scripts/test.mjs --from vitest` starts at a later step (for working on one part).
import { spawn } from 'node:child_process';
import { join } from 'node:path';
import { ROOT, childEnv } from './lib/proc.mjs';

const bin = (name) => join(ROOT, 'node_modules', '.bin', name);
const node = process.execPath;

const STEPS = [
  ['setup', node, ['scripts/setup.mjs', '--browser']],
  ['cargo test', 'cargo', ['test', '--workspace']],
  ['cargo build', 'cargo', ['build', '--release']],
  ['python', node, ['scripts/py-test.mjs']],
  ['build-wasm', node, ['scripts/build-wasm.mjs']],
  ['typecheck', bin('tsc'), ['--noEmit', '-p', 'tsconfig.json']],
  ['vitest', bin('vitest'), ['run']],
  ['vite build', bin('vite'), ['build']],
  ['vite build --mode test', bin('vite'), ['build', '--mode', 'test']],
  ['browser', node, ['--test', '--test-reporter=spec', '--test-concurrency=1', 'tests/browser/']],
];

/** Runs one step, echoing its output; resolves to { code, text } (text without colour codes). */
function runStep(cmd, args) {
  return new Promise((resolve) => {
    const chunks = [];
    const child = spawn(cmd, args, { cwd: ROOT, env: childEnv(), stdio: ['ignore', 'pipe', 'pipe'] });
    child.stdout.on('data', (c) => {
      process.stdout.write(c);
      chunks.push(c);
    });
    child.stderr.on('data', (c) => {
      process.stderr.write(c);
      chunks.push(c);
    });
    child.on('error', (e) => resolve({ code: -1, text: `${cmd}: ${e.message}` }));
    child.on('close', (code, signal) => {
      const text = Buffer.concat(chunks).toString('utf8').replace(/\x1b\[[0-9;]*[A-Za-z]/g, '');
      resolve({ code: code ?? (signal ? 128 : -1), text });
    });
  });
}

/** Tests passed and failed, from the closing lines of cargo test, vitest and node --test. */
function countTests(text) {
  let passed = 0;
  let failed = 0;
  for (const m of text.matchAll(/^test result: \w+\. (\d+) passed; (\d+) failed/gm)) {
    passed += Number(m[1]);
    failed += Number(m[2]);
  }
  const vitest = /^\s*Tests\s+(.+)$/m.exec(text);
  if (vitest) {
    passed += Number(/(\d+) passed/.exec(vitest[1])?.[1] ?? 0);
    failed += Number(/(\d+) failed/.exec(vitest[1])?.[1] ?? 0);
  }
  // pytest's closing line: "==== 1 failed, 12 passed in 40.1s ====".
  for (const m of text.matchAll(/^=+ (.*\b(?:passed|failed)\b.*) in [\d.]+s/gm)) {
    passed += Number(/(\d+) passed/.exec(m[1])?.[1] ?? 0);
    failed += Number(/(\d+) failed/.exec(m[1])?.[1] ?? 0);
  }
  const nodePass = /^ℹ pass (\d+)$/m.exec(text);
  const nodeFail = /^ℹ fail (\d+)$/m.exec(text);
  if (nodePass) passed += Number(nodePass[1]);
  if (nodeFail) failed += Number(nodeFail[1]);
  return { passed, failed };
}

const fromIndex = process.argv.indexOf('--from');
const from = fromIndex >= 0 ? process.argv[fromIndex + 1] : STEPS[0][0];
const first = STEPS.findIndex(([name]) => name === from);
if (first < 0) {
  process.stderr.write(`test: error: --from: no step ${JSON.stringify(from)}; steps: ${STEPS.map(([n]) => n).join(', ')}\n`);
  process.exit(2);
}

const started = Date.now();
const tests = { passed: 0, failed: 0 };
let stepsPassed = 0;
let failedStep = null;
for (const [name, cmd, args] of STEPS.slice(first)) {
  const t0 = Date.now();
  process.stdout.write(`\n=== ${name}: ${[cmd === node ? 'node' : cmd.replace(`${ROOT}/`, ''), ...args].join(' ')}\n`);
  const { code, text } = await runStep(cmd, args);
  const counted = countTests(text);
  tests.passed += counted.passed;
  tests.failed += counted.failed;
  const seconds = ((Date.now() - t0) / 1000).toFixed(1);
  if (code !== 0) {
    failedStep = name;
    process.stderr.write(`=== ${name}: FAILED (exit ${code}, ${seconds} s)\n`);
    break;
  }
  stepsPassed++;
  const note = counted.passed + counted.failed > 0 ? `, ${counted.passed} tests passed` : '';
  process.stdout.write(`=== ${name}: ok (${seconds} s${note})\n`);
}

const notRun = STEPS.length - first - stepsPassed - (failedStep ? 1 : 0);
process.stdout.write(`\nnpm test: ${((Date.now() - started) / 1000).toFixed(0)} s; `);
process.stdout.write(`${stepsPassed} of ${STEPS.length - first} steps passed`);
if (failedStep) process.stdout.write(`; failed at "${failedStep}", ${notRun} not run`);
if (first > 0) process.stdout.write(`; started at "${from}"`);
process.stdout.write('\n');
// A failed step with no failed test (a build, tsc) still counts as a failure.
const failures = tests.failed || (failedStep ? 1 : 0);
process.stdout.write(`tests: ${tests.passed} passed, ${failures} failed\n`);
process.exit(failedStep ? 1 : 0);
