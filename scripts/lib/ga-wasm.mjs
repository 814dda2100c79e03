// Stage 1 and stage 2 run start to end in the WebAssembly build under Node, in
// one thread: ask, evaluate each individual in index order, tell. What the
// page's workers do, without workers (tests/browser/determinism.test.mjs
// compares it with the native CLI and with the page).
import { loadPkg } from './wasm-node.mjs';

/** `evoswim evolve` in wasm: `{ history, champion }` (parsed history, champion genome JSON text). */
export async function evolveWasm(settings) {
  const pkg = await loadPkg();
  const evo = new pkg.Evolution(JSON.stringify(settings));
  try {
    const { steps, dt } = JSON.parse(evo.settings_json());
    while (!evo.is_done()) {
      const cull = evo.cull_threshold();
      const items = JSON.parse(evo.ask_json());
      const told = items.map(({ index, genome }) => `{"index":${index},"evaluation":${pkg.evaluate_json(genome, steps, dt, cull)}}`);
      evo.tell_json(`[${told.join(',')}]`);
    }
    return { history: JSON.parse(evo.history_json()), champion: evo.champion_genome_json() ?? null };
  } finally {
    evo.free();
  }
}

/** `evoswim train` in wasm: `{ history, champion }`. */
export async function trainWasm(settings, genome, path) {
  const pkg = await loadPkg();
  const training = new pkg.Training(JSON.stringify(settings), genome, path);
  try {
    while (!training.is_done()) {
      const context = training.context_json();
      const indices = JSON.parse(training.ask_json());
      const told = indices.map((i) => `{"index":${i},"report":${pkg.evaluate_brain(context, training.weights(i))}}`);
      training.tell_json(`[${told.join(',')}]`);
    }
    return { history: JSON.parse(training.history_json()), champion: training.champion_genome_json() ?? null };
  } finally {
    training.free();
  }
}
