// Argument parsing for the Node command lines over the WebAssembly build
// (swim-wasm.mjs and friends), with the native `evoswim` CLI's rules, ranges and
// wording (cli/src/args.rs).

export const MAX_STEPS = 1_000_000;
export const MIN_DT = 1e-4;
export const MAX_DT = 0.2;

/** A bad argument: printed as `error: <what>: <message>`, exit 2. */
export class UsageError extends Error {
  constructor(what, message) {
    super(message);
    this.what = what;
  }
}

/**
 * Splits `--flag value` / `--flag=value` pairs into a Map. `spec` names each flag
 * the command accepts that takes a value; `switches` those that take none (their
 * value in the Map is `true`).
 */
export function parseFlags(argv, spec, switches = []) {
  const out = new Map();
  for (let i = 0; i < argv.length; i++) {
    const arg = argv[i];
    const eq = arg.startsWith('--') ? arg.indexOf('=') : -1;
    const name = eq < 0 ? arg : arg.slice(0, eq);
    if (switches.includes(name) && eq < 0) {
      out.set(name, true);
      continue;
    }
    if (!spec.includes(name)) throw new UsageError(name, name.startsWith('-') ? 'unknown option' : 'unexpected argument');
    let value;
    if (eq >= 0) {
      value = arg.slice(eq + 1);
    } else {
      if (i + 1 >= argv.length) throw new UsageError(name, 'needs a value');
      value = argv[++i];
    }
    if (out.has(name)) throw new UsageError(name, 'given twice');
    out.set(name, value);
  }
  return out;
}

/** `--steps`: a whole number in [1, 1000000]. */
export function parseSteps(text, what = '--steps') {
  // Rust's u64 parse: ASCII digits with an optional '+'.
  if (!/^\+?[0-9]+$/.test(text)) throw new UsageError(what, `${JSON.stringify(text)} is not a whole number >= 0`);
  const n = BigInt(text);
  if (n < 1n || n > BigInt(MAX_STEPS)) throw new UsageError(what, `${n} is out of range [1, ${MAX_STEPS}]`);
  return Number(n);
}

/** `--dt`: a finite number of seconds in [0.0001, 0.2], as f32. */
export function parseDt(text, what = '--dt') {
  // Rust's f32 parse: a decimal or "inf"/"nan", no surrounding spaces, no hex.
  if (!/^[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?$/.test(text)) {
    if (/^[+-]?(?:inf|infinity|nan)$/i.test(text)) throw new UsageError(what, `${text} is not finite`);
    throw new UsageError(what, `${JSON.stringify(text)} is not a number`);
  }
  const x = Math.fround(Number(text));
  if (!Number.isFinite(x)) throw new UsageError(what, `${text} is not finite`);
  if (x < Math.fround(MIN_DT) || x > Math.fround(MAX_DT)) throw new UsageError(what, `${text} is out of range [${MIN_DT}, ${MAX_DT}]`);
  return x;
}

/** Flag `name` of `flags` as a whole number in [min, max]; `fallback` when it is not given. */
export function wholeFlag(flags, name, fallback, [min, max] = [1, Number.MAX_SAFE_INTEGER]) {
  const text = flags.get(name);
  if (text === undefined) return fallback;
  if (!/^\+?[0-9]+$/.test(text) || Number(text) < min || Number(text) > max) throw new UsageError(name, `${JSON.stringify(text)} is not a whole number in [${min}, ${max}]`);
  return Number(text);
}

/** One line, whatever the message held. */
/**
 * `--substeps K` and `--physics adaptive|rosenbrock|fixed|paper`, as the native CLI takes
 * them, as sim-core `PhysicsSettings` JSON text; undefined for the default.
 */
export function physicsJson(flags) {
  const p = {};
  if (flags.has('--physics')) {
    const name = flags.get('--physics');
    if (!['adaptive', 'rosenbrock', 'fixed', 'paper'].includes(name)) throw new UsageError('--physics', `must be adaptive, rosenbrock, fixed or paper, not ${JSON.stringify(name)}`);
    p.integrator = name;
  }
  if (flags.has('--substeps')) {
    p.substeps = wholeFlag(flags, '--substeps', 1, [1, 1000]);
    if (p.integrator === undefined || p.integrator === 'adaptive') p.integrator = 'fixed';
  }
  return Object.keys(p).length === 0 ? undefined : JSON.stringify(p);
}

export function oneLine(message) {
  return String(message).replace(/\s*[\r\n]+\s*/g, ' ').trim();
}

/**
 * Runs a command's `main` the contract's way: a UsageError is one `error:` line
 * naming the file or flag, exit 2; any other failure one `error:` line, exit 1.
 */
export function runCli(main) {
  main(process.argv.slice(2)).then(
    (code) => {
      process.exitCode = code ?? 0;
    },
    (e) => {
      if (e instanceof UsageError) {
        process.stderr.write(`error: ${oneLine(e.what)}: ${oneLine(e.message)}\n`);
        process.exitCode = 2;
      } else {
        process.stderr.write(`error: ${oneLine(e?.message ?? e)}\n`);
        process.exitCode = 1;
      }
    },
  );
}
