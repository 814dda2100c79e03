#!/usr/bin/env node
// `evoswim follow` through the WebAssembly build under Node (contract):
//   npm run --silent follow:wasm -- --creature FILE --path FILE [--steps N] [--substeps K] [--physics NAME]
// Prints the same JSON as the native command, bit for bit. Bad input: one line
// `error: <file or flag>: <message>` on stderr, exit 2.
import { UsageError, runCli, parseFlags, parseSteps, physicsJson } from './lib/args.mjs';
import { readCreature } from './lib/files.mjs';
import { loadPkg } from './lib/wasm-node.mjs';

async function main(argv) {
  const flags = parseFlags(argv, ['--creature', '--path', '--steps', '--substeps', '--physics'], ['--quiet']);
  const creature = flags.get('--creature');
  if (creature === undefined) throw new UsageError('--creature', 'required');
  const path = flags.get('--path');
  if (path === undefined) throw new UsageError('--path', 'required');
  const steps = flags.has('--steps') ? parseSteps(flags.get('--steps')) : undefined;
  const physics = physicsJson(flags);
  const genome = readCreature(creature);
  const pathText = readCreature(path);
  const pkg = await loadPkg();
  try {
    pkg.validate_genome_json(genome);
  } catch (e) {
    throw new UsageError(creature, e instanceof Error ? e.message : String(e));
  }
  let json;
  try {
    json = pkg.follow_json(genome, pathText, steps, physics);
  } catch (e) {
    throw new UsageError(path, e instanceof Error ? e.message : String(e));
  }
  process.stdout.write(`${json}\n`);
}

runCli(main);
