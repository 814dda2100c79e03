#!/usr/bin/env node
// Writes the shipped paths in public/paths/ (the paper's Figure 13: a twisted S to
// train on, a spiral and a heart to test on; and a level S, a second training path). Each starts at the origin; each is
// about 30 m long, about a minute of swimming for a stage-1 creature. y is up, as the
// page draws it (the water has no gravity: up is only how a path is shown), and each
// description says how the path looks so.
//   node scripts/make-paths.mjs
import { writeFileSync } from 'node:fs';

const round = (x) => Math.round(x * 1000) / 1000;
function write(name, description, pts) {
  const [x0, y0, z0] = pts[0];
  const points = pts.map(([x, y, z]) => [round(x - x0), round(y - y0), round(z - z0)]);
  const file = {
    format: 'evoswim-path',
    version: 1,
    name,
    points,
    provenance: { made_by: 'node scripts/make-paths.mjs', description },
  };
  // One point a line, so the file reads (and diffs) as a list of points.
  const text = JSON.stringify(file, null, 2).replace(/\[\s*(-?[\d.e+-]+),\s*(-?[\d.e+-]+),\s*(-?[\d.e+-]+)\s*\]/g, '[$1, $2, $3]');
  writeFileSync(`public/paths/${name}.json`, `${text}\n`);
  let len = 0;
  for (let i = 1; i < points.length; i++) len += Math.hypot(...points[i].map((v, k) => v - points[i - 1][k]));
  console.log(`${name}: ${points.length} points, ${len.toFixed(1)} m`);
}

const range = (n, f) => Array.from({ length: n + 1 }, (_, i) => f(i / n));

write(
  's-curve',
  'A twisted S: two opposite bends up and down in the upright x-y plane (y is up), swinging out and back in z, towards the viewer.',
  range(40, (u) => [24 * u, 5 * Math.sin(2 * Math.PI * u), 2.5 * Math.sin(Math.PI * u)]),
);
write(
  'spiral',
  'A helix of radius 4 m about a level axis (z; y is up), advancing 2.5 m a turn, 1.2 turns: a coil lying on its side.',
  range(48, (u) => {
    const a = 1.2 * 2 * Math.PI * u;
    return [4 * Math.sin(a), 4 * (1 - Math.cos(a)), 2.5 * (a / (2 * Math.PI))];
  }),
);
write(
  'heart',
  'The classic heart curve, 0.32 m a unit, standing upright in the x-y plane (y is up), open at its top cusp.',
  range(60, (u) => {
    const t = 0.25 + (2 * Math.PI - 0.5) * u;
    const x = 16 * Math.sin(t) ** 3;
    const y = 13 * Math.cos(t) - 5 * Math.cos(2 * t) - 2 * Math.cos(3 * t) - Math.cos(4 * t);
    return [0.32 * x, 0.32 * y, 0];
  }),
);
write(
  'level-s',
  'A training path for the several-paths remedy: an S lying level in the x-z plane (y is up), bending left, then right, rising 1.5 m in y and falling again.',
  range(40, (u) => [24 * u, 1.5 * Math.sin(Math.PI * u), 5 * Math.sin(2 * Math.PI * u)]),
);
