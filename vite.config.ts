import { fileURLToPath } from 'node:url';
import { defineConfig } from 'vite';
import { VitePWA } from 'vite-plugin-pwa';
import { schemaValidators } from './web/build/schema-validators';

// The page lives in web/; public/ (creatures, paths, schemas, icons) is copied as is.
// base './' makes every URL relative, so dist/ works under any sub-path.
//
// `vite build` (production, `npm run build`) writes dist/. `vite build --mode test`
// writes the same page with the test hooks (`window.__evoswim`, web/src/client/test-hooks.ts)
// to dist-test/, which the browser tests and the page benchmarks serve.
export default defineConfig(({ mode }) => ({
  root: 'web',
  plugins: [
    schemaValidators(fileURLToPath(new URL('./public/schema/', import.meta.url))),
    // Offline and installable: Workbox precaches every file of the build (web/src/client/offline.ts registers it).
    VitePWA({
      // Registered by offline.ts (no inline script: the strict Content-Security-Policy holds).
      injectRegister: false,
      // A new version waits until the page's "Update now" (or every tab closed), so no tab mixes two versions.
      registerType: 'prompt',
      manifest: {
        name: 'evoswim: evolved swimming creatures',
        short_name: 'evoswim',
        description: 'Swimming creatures evolved by a genetic algorithm, simulated in your browser.',
        start_url: './',
        scope: './',
        display: 'standalone',
        background_color: '#06233b',
        theme_color: '#041a2b',
        icons: [
          { src: 'icons/icon-192.png', sizes: '192x192', type: 'image/png' },
          { src: 'icons/icon-512.png', sizes: '512x512', type: 'image/png' },
          { src: 'icons/icon-512.png', sizes: '512x512', type: 'image/png', purpose: 'maskable' },
          { src: 'icons/icon.svg', sizes: 'any', type: 'image/svg+xml' },
        ],
      },
      workbox: {
        // Every file the page uses: scripts, workers, the wasm module, creatures, paths, schemas, icons.
        globPatterns: ['**/*.{html,js,css,wasm,json,svg,png,webmanifest}'],
        maximumFileSizeToCacheInBytes: 8 * 1024 * 1024,
        // The page's own address with any query (?seed=...) is the cached page.
        navigateFallback: 'index.html',
        // The first visit's page is controlled at once, so its workers load from the cache once the network drops.
        clientsClaim: true,
        cleanupOutdatedCaches: true,
      },
    }),
  ],
  publicDir: '../public',
  base: './',
  build: {
    outDir: mode === 'test' ? '../dist-test' : '../dist',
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
}));
