// A vite plugin: the page's JSON Schema checks (public/schema/*.schema.json),
// compiled by Ajv when the page is built instead of in the browser. Ajv compiles
// a schema by `new Function`, which a host's Content-Security-Policy without
// 'unsafe-eval' forbids; compiled here, the page needs no eval and imports its
// genomes and paths under `script-src 'self' 'wasm-unsafe-eval'`
// (tests/browser/csp.test.mjs). The page imports `virtual:schema-validators`.
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { join } from 'node:path';
import type { Plugin } from 'vite';

const ID = 'virtual:schema-validators';
const RESOLVED = `\0${ID}`;
/** The schemas, by the name the page imports each validator under. */
const SCHEMAS = { genome: 'genome.schema.json', path: 'path.schema.json' } as const;

const require = createRequire(import.meta.url);

/** The ES module source of one validating function per schema. */
export function validatorSource(schemaDir: string): string {
  const Ajv2020 = require('ajv/dist/2020.js').default;
  const standaloneCode = require('ajv/dist/standalone/index.js').default;
  const ucs2length: { default: ((s: string) => number) & { code: string } } = require('ajv/dist/runtime/ucs2length.js');
  // allErrors off: the first error is the one the page shows, and the check stops there;
  // verbose: the error carries the value, to tell Infinity (1e999) from a wrong type.
  const ajv = new Ajv2020({ allErrors: false, strict: true, verbose: true, code: { source: true, esm: true } });
  for (const [name, file] of Object.entries(SCHEMAS)) ajv.addSchema(JSON.parse(readFileSync(join(schemaDir, file), 'utf8')), name);
  const names = Object.fromEntries(Object.keys(SCHEMAS).map((n) => [n, n]));
  // The one runtime helper the schemas use (string lengths in code points), inlined: a browser module has no require.
  let code: string = standaloneCode(ajv, names).split(ucs2length.default.code).join(`(${ucs2length.default.toString()})`);
  if (/\brequire\(/.test(code)) throw new Error(`schema-validators: the compiled schemas need another Ajv runtime helper: ${code.match(/require\([^)]*\)/)?.[0]}`);
  code = code.replace(/^"use strict";/, '');
  return `// Compiled from public/schema/ by web/build/schema-validators.ts.\n${code}\n`;
}

/** Serves `virtual:schema-validators`, rebuilt when a schema file changes. */
export function schemaValidators(schemaDir: string): Plugin {
  return {
    name: 'evoswim-schema-validators',
    resolveId(id) {
      return id === ID ? RESOLVED : null;
    },
    load(id) {
      if (id !== RESOLVED) return null;
      for (const file of Object.values(SCHEMAS)) this.addWatchFile(join(schemaDir, file));
      return validatorSource(schemaDir);
    },
  };
}
