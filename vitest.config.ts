import { fileURLToPath } from 'node:url';
import { defineConfig } from 'vitest/config';
import { schemaValidators } from './web/build/schema-validators';

// Unit tests (tests/web) and the wasm package under Node (tests/wasm). The browser
// tests (tests/browser) run separately against dist/ with node --test.
export default defineConfig({
  plugins: [schemaValidators(fileURLToPath(new URL('./public/schema/', import.meta.url)))],
  test: {
    include: ['tests/web/**/*.test.ts', 'tests/wasm/**/*.test.ts'],
    environment: 'node',
    testTimeout: 60_000,
    hookTimeout: 60_000,
    // The wasm cross-checks spawn the native CLI and Node; two cores only.
    fileParallelism: false,
  },
});
