#!/usr/bin/env node
// Writes tests/fixtures/paths/: the shapes people draw when asked for a path
// (figure eights, a circle, a square, a zigzag, a there-and-back, a curl that
// crosses itself, a spiral over its own start), each from the origin, for the
// tests of progress along a path (sim-core/tests/shapes.rs, cli/tests/).
// y is up, as in the page.
//   node scripts/make-shapes.mjs
import { writeFileSync, mkdirSync } from 'node:fs';

const dir = 'tests/fixtures/paths';
mkdirSync(dir, { recursive: true });
const round = (x) => Math.round(x * 1000) / 1000;
function write(name, description, pts) {
  const [x0, y0, z0] = pts[0];
  const points = pts.map(([x, y, z]) => [round(x - x0), round(y - y0), round(z - z0)]);
  const file = { format: 'evoswim-path', version: 1, name, points, provenance: { made_by: 'node scripts/make-shapes.mjs', description } };
  const text = JSON.stringify(file, null, 2).replace(/\[\s*(-?[\d.e+-]+),\s*(-?[\d.e+-]+),\s*(-?[\d.e+-]+)\s*\]/g, '[$1, $2, $3]');
  writeFileSync(`${dir}/${name}.json`, `${text}\n`);
  let len = 0;
  for (let i = 1; i < points.length; i++) len += Math.hypot(...points[i].map((v, k) => v - points[i - 1][k]));
  console.log(`${name}: ${points.length} points, ${len.toFixed(1)} m`);
}
const range = (n, f) => Array.from({ length: n + 1 }, (_, i) => f(i / n));
const TAU = 2 * Math.PI;

// Gerono's lemniscate x = a sin t, y = a sin t cos t: crossing at t = 0, pi, 2 pi.
write('eight-at-start', 'A figure eight whose crossing, start and end are one point.',
  range(64, (u) => { const t = TAU * u; return [5.5 * Math.sin(t), 0, 5.5 * Math.sin(t) * Math.cos(t)]; }));
write('eight-off-start', 'A figure eight that starts at the far end of a lobe and passes its crossing twice.',
  range(64, (u) => { const t = Math.PI / 2 + TAU * u; return [5.5 * Math.sin(t), 0, 5.5 * Math.sin(t) * Math.cos(t)]; }));
write('circle', 'A closed circle of radius 5 m, its last point on its first.',
  range(48, (u) => { const t = TAU * u; return [5 * Math.sin(t), 0, 5 * (1 - Math.cos(t))]; }));
write('square', 'A closed square of side 8 m with right-angle corners.',
  [[0, 0, 0], [8, 0, 0], [8, 0, 8], [0, 0, 8], [0, 0, 0]]);
write('zigzag', 'Twelve points x = 2i, y = +-2: sharp turns of about 127 degrees.',
  Array.from({ length: 12 }, (_, i) => [2 * i, i % 2 === 0 ? 2 : -2, 0]));
write('there-and-back', '15 m out along x and back the same way to the start.',
  [[0, 0, 0], [15, 0, 0], [0, 0, 0]]);
// A prolate cycloid x = a t - b sin t, z = b (1 - cos t) with b > a: one loop that crosses itself.
write('curl', 'A line with one loop in it that crosses itself.',
  range(64, (u) => { const t = -Math.PI + 3 * Math.PI * u; return [1.4 * t - 3.2 * Math.sin(t), 0, 3.2 * (1 - Math.cos(t))]; }));
write('spiral-over-start', 'A helix of radius 3 m climbing 1.5 m a turn, two turns: each turn passes over the last.',
  range(64, (u) => { const a = 2 * TAU * u; return [3 * Math.sin(a), 1.5 * (a / TAU), 3 * (1 - Math.cos(a))]; }));
