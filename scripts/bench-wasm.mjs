#!/usr/bin/env node
// The `bench` command for the WebAssembly build under Node (contract):
//   npm run --silent bench -- [--creature FILE] [--evals N] [--steps N] [--substeps K] [--physics NAME]
// Times whole evaluations (500 steps, dt 0.05) of one creature, each in a fresh
// world, after a warm-up of at least 1 s (fresh instances run slower at first), and prints the
// `evoswim bench` fields as one JSON object on the last line of stdout.
import { UsageError, runCli, parseFlags, parseSteps, physicsJson } from './lib/args.mjs';
import { readCreature } from './lib/files.mjs';
import { loadPkg } from './lib/wasm-node.mjs';

async function main(argv) {
  const flags = parseFlags(argv, ['--creature', '--evals', '--steps', '--threads', '--substeps', '--physics'], ['--quiet']);
  const physics = physicsJson(flags);
  const file = flags.get('--creature') ?? 'public/creatures/reference.json';
  const evals = flags.has('--evals') ? parseSteps(flags.get('--evals'), '--evals') : 20;
  const steps = flags.has('--steps') ? parseSteps(flags.get('--steps')) : 500;
  if (flags.has('--threads') && flags.get('--threads') !== '1') {
    throw new UsageError('--threads', 'Node runs the wasm build on one thread; use the page for workers');
  }
  const text = readCreature(file);
  const pkg = await loadPkg();
  let report;
  try {
    report = JSON.parse(pkg.swim_json(text, steps, 0.05, physics));
  } catch (e) {
    throw new UsageError(file, e instanceof Error ? e.message : String(e));
  }
  // Warm up until V8 has tiered the module up to its optimising compiler: at least
  // 5 runs and 1 s (measured: 5 runs alone left the first timed runs ~25% slower).
  const warmStart = performance.now();
  for (let i = 0; i < 5 || performance.now() - warmStart < 1000; i++) pkg.swim_json(text, steps, 0.05, physics);
  const start = performance.now();
  for (let i = 0; i < evals; i++) pkg.swim_json(text, steps, 0.05, physics);
  const seconds = (performance.now() - start) / 1000;
  const totalSteps = evals * report.steps;
  process.stdout.write(
    `${JSON.stringify({
      creature: file,
      build: 'wasm (node)',
      micros_per_step: (seconds * 1e6) / totalSteps,
      micros_per_physics_step: (seconds * 1e6) / (totalSteps * report.substeps),
      substeps: report.substeps,
      integrator: report.integrator,
      steps_per_second: totalSteps / seconds,
      evals_per_second: evals / seconds,
      evals,
      steps: report.steps,
      seconds,
      body_parts: report.body_parts,
      dofs: report.dofs,
      threads: 1,
    })}\n`,
  );
}

runCli(main);
