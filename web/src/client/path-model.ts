// The path editor's model, apart from the DOM and three.js: a list of points,
// one of them selected, and the path JSON in and out (public/schema/path.schema.json).
// Pure, tested in tests/web/path-model.test.ts.
import type { Vec3 } from '../shared/protocol';

export const PATH_FORMAT = 'evoswim-path';
export const PATH_VERSION = 1;
/** A path needs at least this many points to be swum or trained on. */
export const MIN_POINTS = 2;
/** A path has at most this many points: the path schema's bound and the core's (`path::MAX_POINTS`). */
export const MAX_POINTS = 10_000;
/** Coordinates lie within ±this many metres: the path schema's bound and the core's (`path::MAX_COORDINATE`). */
export const MAX_COORD = 10_000;
/** A new point goes this far beyond the last, along the last segment. */
export const ADD_STEP = 2;

/** The shipped paths (public/paths/<name>.json), in the order the select shows them. */
export const PRESETS = ['s-curve', 'spiral', 'heart'] as const;
export type Preset = (typeof PRESETS)[number];

/** A last point this close to the first (m) snaps onto it: the loop is closed. */
export const SNAP = 0.5;

/**
 * What a typed coordinate sets, and why it is not what was typed: `raw` as the
 * field holds it (a number field holds '' for what is not a number), `old` the
 * value in use. Not a number: the old value stays; beyond the bound (1e9, 1e400):
 * the bound. `note` says which, in one line; null when the typed value is used.
 */
export function readCoordinate(raw: string, old: number, axis: string): { value: number; note: string | null } {
  const t = raw.trim();
  const v = Number(t);
  if (t === '' || Number.isNaN(v)) return { value: old, note: `${axis}: not a number; kept ${old}.` };
  if (Math.abs(v) > MAX_COORD) {
    const c = clampCoord(v);
    return { value: c, note: `${axis}: ${t} is beyond ±${MAX_COORD} m, the bound of a path; set to ${c}.` };
  }
  return { value: v, note: null };
}

function clampCoord(x: number): number {
  return Math.max(-MAX_COORD, Math.min(MAX_COORD, x));
}

function finitePoint(p: unknown): p is Vec3 {
  return Array.isArray(p) && p.length === 3 && p.every((x) => typeof x === 'number' && Number.isFinite(x));
}

/** Reads path JSON text; throws one line naming what is wrong. */
export function parsePath(text: string): { name: string | null; points: Vec3[] } {
  let v: unknown;
  try {
    v = JSON.parse(text);
  } catch (e) {
    throw new Error(`path: not JSON (${(e as Error).message})`);
  }
  if (typeof v !== 'object' || v === null) throw new Error('path: not a JSON object');
  const o = v as { format?: unknown; version?: unknown; points?: unknown; name?: unknown };
  if (o.format !== PATH_FORMAT) throw new Error(`path: format is ${JSON.stringify(o.format)}, not "${PATH_FORMAT}"`);
  if (o.version !== PATH_VERSION) throw new Error(`path: version is ${JSON.stringify(o.version)}, not ${PATH_VERSION}`);
  if (!Array.isArray(o.points)) throw new Error('path: points is not an array');
  if (o.points.length > MAX_POINTS) throw new Error(`path: ${o.points.length} points; at most ${MAX_POINTS}`);
  const points: Vec3[] = [];
  o.points.forEach((p, i) => {
    if (!finitePoint(p)) throw new Error(`path: points[${i}] is not [x, y, z] of finite numbers`);
    if (p.some((x) => Math.abs(x) > MAX_COORD)) throw new Error(`path: points[${i}] has a coordinate beyond ±${MAX_COORD} m`);
    points.push([p[0], p[1], p[2]]);
  });
  if (points.length < MIN_POINTS) throw new Error(`path: ${points.length} point${points.length === 1 ? '' : 's'}; a path needs at least ${MIN_POINTS}`);
  return { name: typeof o.name === 'string' ? o.name : null, points };
}

export class PathModel {
  #points: Vec3[] = [];
  #selected = -1;
  name: string | null = null;

  constructor(points: readonly Vec3[] = []) {
    this.setPoints(points);
  }

  /** A copy of the points. */
  get points(): Vec3[] {
    return this.#points.map((p) => [p[0], p[1], p[2]]);
  }

  get length(): number {
    return this.#points.length;
  }

  /** The selected point's index, or -1. */
  get selected(): number {
    return this.#selected;
  }

  setPoints(points: readonly Vec3[], name: string | null = null): void {
    this.#points = points.filter(finitePoint).map((p) => [clampCoord(p[0]), clampCoord(p[1]), clampCoord(p[2])]);
    this.#selected = this.#points.length ? 0 : -1;
    this.name = name;
  }

  /** Loads path JSON (throws one line, leaving the model as it was). */
  load(text: string): void {
    const { name, points } = parsePath(text);
    this.setPoints(points, name);
  }

  select(i: number): void {
    if (Number.isInteger(i) && i >= 0 && i < this.#points.length) this.#selected = i;
  }

  /**
   * Adds a point after the selected one (after the last when none is), one
   * `ADD_STEP` on along the segment that leads to it (or +x), and selects it.
   */
  add(): number {
    const n = this.#points.length;
    const at = this.#selected >= 0 ? this.#selected : n - 1;
    let p: Vec3 = [0, 0, 0];
    const a = this.#points[at];
    if (a) {
      const prev = this.#points[at - 1];
      let d: Vec3 = [ADD_STEP, 0, 0];
      if (prev) {
        const v: Vec3 = [a[0] - prev[0], a[1] - prev[1], a[2] - prev[2]];
        const len = Math.hypot(...v);
        if (len > 1e-9) d = [(v[0] / len) * ADD_STEP, (v[1] / len) * ADD_STEP, (v[2] / len) * ADD_STEP];
      }
      p = [a[0] + d[0], a[1] + d[1], a[2] + d[2]];
    }
    const next = this.#points[at + 1];
    // Between two points: the midpoint, so the path does not fold back.
    if (a && next) p = [(a[0] + next[0]) / 2, (a[1] + next[1]) / 2, (a[2] + next[2]) / 2];
    this.#points.splice(at + 1, 0, [clampCoord(p[0]), clampCoord(p[1]), clampCoord(p[2])]);
    this.#selected = at + 1;
    this.name = null;
    return this.#selected;
  }

  /** Moves point `i` (non-finite coordinates are ignored); false when there is no such point. */
  move(i: number, p: Vec3): boolean {
    const q = this.#points[i];
    if (!q) return false;
    for (let k = 0; k < 3; k++) {
      const x = p[k] ?? NaN;
      if (Number.isFinite(x)) q[k] = clampCoord(x);
    }
    this.name = null;
    return true;
  }

  /** True when the path ends where it starts (a loop): its last point is its first. */
  get closed(): boolean {
    const n = this.#points.length;
    const a = this.#points[0];
    const b = this.#points[n - 1];
    return n >= 3 && !!a && !!b && a[0] === b[0] && a[1] === b[1] && a[2] === b[2];
  }

  /**
   * Snaps the last point onto the first when it lies within `SNAP` of it (a path
   * of 3 points or more); true when it did.
   */
  snapEnd(): boolean {
    const n = this.#points.length;
    const a = this.#points[0];
    const b = this.#points[n - 1];
    if (n < 3 || !a || !b || this.closed) return false;
    if (Math.hypot(b[0] - a[0], b[1] - a[1], b[2] - a[2]) > SNAP) return false;
    this.#points[n - 1] = [a[0], a[1], a[2]];
    this.name = null;
    return true;
  }

  /**
   * Closes the loop: the last point snaps onto the first if it is near it, else a
   * last point is added on the first (and selected). False for fewer than 3 points
   * (a loop of 2 would go there and back) or a loop already closed.
   */
  close(): boolean {
    const n = this.#points.length;
    const a = this.#points[0];
    if (n < 3 || !a || this.closed) return false;
    if (!this.snapEnd()) {
      this.#points.push([a[0], a[1], a[2]]);
      this.name = null;
    }
    this.#selected = this.#points.length - 1;
    return true;
  }

  /** Deletes point `i` (default the selected); the one before it is selected. */
  remove(i: number = this.#selected): boolean {
    if (!(i >= 0 && i < this.#points.length)) return false;
    this.#points.splice(i, 1);
    this.#selected = this.#points.length === 0 ? -1 : Math.max(0, Math.min(i - 1 < 0 ? 0 : i - 1, this.#points.length - 1));
    this.name = null;
    return true;
  }

  /** Why this path cannot be swum or trained on, or null when it can. */
  problem(): string | null {
    const n = this.#points.length;
    if (n < MIN_POINTS) return `The path has ${n} point${n === 1 ? '' : 's'}; it needs at least ${MIN_POINTS} to be followed (add a point or choose a preset).`;
    let length = 0;
    for (let i = 1; i < n; i++) {
      const a = this.#points[i - 1];
      const b = this.#points[i];
      if (a && b) length += Math.hypot(b[0] - a[0], b[1] - a[1], b[2] - a[2]);
    }
    if (!(length > 1e-6)) return 'The path has no length: its points all lie in one place.';
    return null;
  }

  /** Path JSON (the schema's format), or throws `problem()`. */
  toJson(): string {
    const why = this.problem();
    if (why) throw new Error(why);
    const out: { format: string; version: number; name?: string; points: Vec3[] } = { format: PATH_FORMAT, version: PATH_VERSION, points: this.points };
    if (this.name) out.name = this.name;
    return JSON.stringify(out);
  }
}
