import { fileURLToPath } from 'node:url';
import { defineConfig } from 'vite';
import { schemaValidators } from './web/build/schema-validators';

// The page lives in web/; public/ (creatures, paths, schemas) is copied as is.
// base './' makes every URL relative, so dist/ works under any sub-path.
export default defineConfig({
  root: 'web',
  plugins: [schemaValidators(fileURLToPath(new URL('./public/schema/', import.meta.url)))],
  publicDir: '../public',
  base: './',
  build: {
    outDir: '../dist',
    emptyOutDir: true,
    target: 'es2022',
    // three.js alone is over vite's 500 kB warning; the wasm module is separate.
    chunkSizeWarningLimit: 1000,
  },
  worker: {
    format: 'es',
  },
  server: {
    host: '127.0.0.1',
  },
  preview: {
    host: '127.0.0.1',
  },
});
