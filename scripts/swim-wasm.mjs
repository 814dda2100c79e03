#!/usr/bin/env node
// `evoswim swim` through the WebAssembly build under Node:
//   npm run --silent swim:wasm -- --creature FILE [--steps 500] [--dt 0.05] [--substeps K] [--physics NAME]
// Prints the JSON swim_json returns, exactly, plus a newline: the same bytes as the
// native CLI. Bad input: one line `error: <file or flag>: <message>` on stderr, exit 2.
import { UsageError, runCli, parseDt, parseFlags, parseSteps, physicsJson } from './lib/args.mjs';
import { loadPkg } from './lib/wasm-node.mjs';
import { readCreature } from './lib/files.mjs';

const USAGE = 'usage: npm run --silent swim:wasm -- --creature FILE [--steps N] [--dt X] [--substeps K] [--physics adaptive|rosenbrock|fixed|paper] [--quiet]\n';

async function main(argv) {
  if (argv.includes('--help') || argv.includes('-h')) {
    process.stdout.write(USAGE);
    return 0;
  }
  // --quiet is accepted as the native CLI does; this command prints no progress anyway.
  const flags = parseFlags(argv, ['--creature', '--steps', '--dt', '--substeps', '--physics'], ['--quiet']);
  const file = flags.get('--creature');
  if (file === undefined) throw new UsageError('--creature', 'required');
  const steps = flags.has('--steps') ? parseSteps(flags.get('--steps')) : 500;
  const dt = flags.has('--dt') ? parseDt(flags.get('--dt')) : 0.05;
  const physics = physicsJson(flags);
  const text = readCreature(file);
  const pkg = await loadPkg();
  let json;
  try {
    json = pkg.swim_json(text, steps, dt, physics);
  } catch (e) {
    throw new UsageError(file, e instanceof Error ? e.message : String(e));
  }
  process.stdout.write(`${json}\n`);
  return 0;
}

runCli(main);
