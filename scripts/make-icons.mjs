#!/usr/bin/env node
// Writes the page's icons (public/icons/): icon.svg and the PNGs the web app
// manifest names (192 and 512 px, full-bleed so they also serve as maskable
// icons). A swimmer of four capsules, its central body brighter, on the
// water's blue. Plain Node and pngjs: `node scripts/make-icons.mjs`.
import { mkdirSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { PNG } from 'pngjs';
import { ROOT } from './lib/proc.mjs';

const BG_TOP = [0x1d, 0x6a, 0x93];
const BG_BOTTOM = [0x04, 0x1a, 0x2c];
/** Capsules in a unit square: [ax, ay, bx, by, radius, colour]; all within the maskable safe zone (radius 0.4 about the centre). */
const PARTS = [
  [0.2, 0.36, 0.36, 0.5, 0.055, [0xd9, 0x77, 0x3f]],
  [0.62, 0.5, 0.8, 0.62, 0.055, [0xd9, 0x77, 0x3f]],
  [0.5, 0.54, 0.56, 0.72, 0.05, [0xd9, 0x77, 0x3f]],
  [0.38, 0.5, 0.62, 0.5, 0.1, [0xff, 0xd3, 0x4d]],
];
const BUBBLES = [
  [0.72, 0.3, 0.03],
  [0.8, 0.22, 0.02],
  [0.66, 0.2, 0.015],
];

function segmentDistance(px, py, ax, ay, bx, by) {
  const dx = bx - ax;
  const dy = by - ay;
  const t = Math.max(0, Math.min(1, ((px - ax) * dx + (py - ay) * dy) / (dx * dx + dy * dy || 1)));
  return Math.hypot(px - ax - t * dx, py - ay - t * dy);
}

function png(size) {
  const img = new PNG({ width: size, height: size });
  for (let y = 0; y < size; y++) {
    for (let x = 0; x < size; x++) {
      const u = (x + 0.5) / size;
      const v = (y + 0.5) / size;
      let c = BG_TOP.map((t, k) => t + (BG_BOTTOM[k] - t) * v);
      for (const [cx, cy, r] of BUBBLES) {
        const d = (Math.hypot(u - cx, v - cy) - r) * size;
        const ring = Math.max(0, Math.min(1, 0.5 - Math.abs(d + 1.5 * (size / 512))));
        c = c.map((ck) => ck + (0xcf - ck) * 0.8 * ring);
      }
      for (const [ax, ay, bx, by, r, colour] of PARTS) {
        const d = (segmentDistance(u, v, ax, ay, bx, by) - r) * size;
        const a = Math.max(0, Math.min(1, 0.5 - d));
        c = c.map((ck, k) => ck + (colour[k] - ck) * a);
      }
      const i = 4 * (y * size + x);
      img.data[i] = Math.round(c[0]);
      img.data[i + 1] = Math.round(c[1]);
      img.data[i + 2] = Math.round(c[2]);
      img.data[i + 3] = 255;
    }
  }
  return PNG.sync.write(img);
}

function svg() {
  const hex = (c) => `#${c.map((k) => k.toString(16).padStart(2, '0')).join('')}`;
  const lines = PARTS.map(([ax, ay, bx, by, r, colour]) => `  <line x1="${ax * 512}" y1="${ay * 512}" x2="${bx * 512}" y2="${by * 512}" stroke="${hex(colour)}" stroke-width="${2 * r * 512}" stroke-linecap="round"/>`);
  const bubbles = BUBBLES.map(([cx, cy, r]) => `  <circle cx="${cx * 512}" cy="${cy * 512}" r="${r * 512}" fill="none" stroke="#cfefff" stroke-opacity="0.8" stroke-width="3"/>`);
  return `<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 512 512">
  <defs><linearGradient id="w" x1="0" y1="0" x2="0" y2="1"><stop offset="0" stop-color="${hex(BG_TOP)}"/><stop offset="1" stop-color="${hex(BG_BOTTOM)}"/></linearGradient></defs>
  <rect width="512" height="512" rx="96" fill="url(#w)"/>
${[...bubbles, ...lines].join('\n')}
</svg>
`;
}

const dir = join(ROOT, 'public', 'icons');
mkdirSync(dir, { recursive: true });
writeFileSync(join(dir, 'icon.svg'), svg());
for (const size of [192, 512]) writeFileSync(join(dir, `icon-${size}.png`), png(size));
process.stdout.write(`make-icons: wrote ${dir}/icon.svg, icon-192.png, icon-512.png\n`);
