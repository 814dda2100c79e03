import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { ADD_STEP, MAX_COORD, MAX_POINTS, PRESETS, PathModel, SNAP, parsePath, readCoordinate } from '../../web/src/client/path-model';

const root = new URL('../../', import.meta.url);

describe('the path editor model', () => {
  it('loads every shipped preset, and writes back what it read', () => {
    for (const name of PRESETS) {
      const text = readFileSync(new URL(`public/paths/${name}.json`, root), 'utf8');
      const m = new PathModel();
      m.load(text);
      expect(m.length).toBeGreaterThanOrEqual(2);
      expect(m.points[0]).toEqual([0, 0, 0]);
      expect(m.problem()).toBeNull();
      expect(parsePath(m.toJson()).points).toEqual(parsePath(text).points);
    }
  });

  it('adds after the selected point, along the last segment, or between two points', () => {
    const m = new PathModel([
      [0, 0, 0],
      [1, 0, 0],
    ]);
    m.select(1);
    expect(m.add()).toBe(2);
    expect(m.points[2]).toEqual([1 + ADD_STEP, 0, 0]);
    m.select(0);
    expect(m.add()).toBe(1);
    expect(m.points[1]).toEqual([0.5, 0, 0]);
    expect(m.length).toBe(4);
    expect(m.problem()).toBeNull();
    // From nothing: the origin, then one step along +x.
    const e = new PathModel();
    e.add();
    e.add();
    expect(e.points).toEqual([
      [0, 0, 0],
      [ADD_STEP, 0, 0],
    ]);
  });

  it('moves points, ignoring non-finite coordinates and clamping far ones', () => {
    const m = new PathModel([
      [0, 0, 0],
      [1, 0, 0],
    ]);
    expect(m.move(1, [2, Number.NaN, 3])).toBe(true);
    expect(m.points[1]).toEqual([2, 0, 3]);
    expect(m.move(5, [1, 1, 1])).toBe(false);
    m.move(0, [1e9, -1e9, 0]);
    expect(m.points[0]).toEqual([MAX_COORD, -MAX_COORD, 0]);
    expect(() => parsePath(m.toJson())).not.toThrow();
  });

  it('deletes the selected point and selects the one before', () => {
    const m = new PathModel([
      [0, 0, 0],
      [1, 0, 0],
      [2, 0, 0],
    ]);
    m.select(2);
    expect(m.remove()).toBe(true);
    expect(m.selected).toBe(1);
    expect(m.points).toEqual([
      [0, 0, 0],
      [1, 0, 0],
    ]);
    expect(m.problem()).toBeNull();
  });

  it('a path of fewer than 2 points cannot be followed, and says why', () => {
    const m = new PathModel([
      [0, 0, 0],
      [1, 0, 0],
    ]);
    m.remove();
    expect(m.length).toBe(1);
    expect(m.problem()).toMatch(/1 point; it needs at least 2/);
    expect(() => m.toJson()).toThrow(/at least 2/);
    m.remove();
    expect(m.selected).toBe(-1);
    expect(m.remove()).toBe(false);
    expect(m.problem()).toMatch(/0 points/);
    const still = new PathModel([
      [1, 1, 1],
      [1, 1, 1],
    ]);
    expect(still.problem()).toMatch(/no length/);
  });

  it('rejects bad path JSON in one line and keeps what it had', () => {
    const m = new PathModel([
      [0, 0, 0],
      [1, 0, 0],
    ]);
    expect(() => m.load('{')).toThrow(/^path: not JSON/);
    expect(() => m.load('{"format":"evoswim-path","version":1,"points":[[0,0,0]]}')).toThrow(/needs at least 2/);
    expect(() => m.load('{"format":"evoswim-path","version":1,"points":[[0,0,0],[1,"a",0]]}')).toThrow(/points\[1\]/);
    expect(() => m.load('{"format":"x","version":1,"points":[]}')).toThrow(/format/);
    expect(() => m.load('{"format":"evoswim-path","version":1,"points":[[0,0,0],[0,20000,0]]}')).toThrow(/^path: points\[1\] has a coordinate beyond ±10000 m$/);
    expect(m.length).toBe(2);
  });

  it('takes every coordinate the path schema allows, and no more, as the core does', () => {
    const schema = JSON.parse(readFileSync(new URL('public/schema/path.schema.json', root), 'utf8'));
    const item = schema.properties.points.items.items;
    expect([item.minimum, item.maximum]).toEqual([-MAX_COORD, MAX_COORD]);
    const core = readFileSync(new URL('sim-core/src/tasks/path.rs', root), 'utf8');
    expect(schema.properties.points.maxItems).toBe(MAX_POINTS);
    expect(() => parsePath(JSON.stringify({ format: 'evoswim-path', version: 1, points: Array(MAX_POINTS + 1).fill([0, 0, 0]) }))).toThrow(/^path: 10001 points; at most 10000$/);
    expect(MAX_COORD).toBe(10_000);
    expect(MAX_POINTS).toBe(10_000);
    expect(core).toContain('pub const MAX_POINTS: usize = 10_000;');
    expect(core).toContain('pub const MAX_COORDINATE: f32 = 10_000.0;');
    const far = parsePath(`{"format":"evoswim-path","version":1,"points":[[0,0,0],[${MAX_COORD},${-MAX_COORD},1]]}`);
    expect(new PathModel(far.points).points[1]).toEqual([MAX_COORD, -MAX_COORD, 1]);
  });
});

describe('typed coordinates show the value in use', () => {
  it('keeps the old value for what is not a number, and says so', () => {
    expect(readCoordinate('', 3.5, 'x')).toEqual({ value: 3.5, note: 'x: not a number; kept 3.5.' });
    expect(readCoordinate('abc', -1, 'y')).toEqual({ value: -1, note: 'y: not a number; kept -1.' });
  });
  it('sets the bound for a value beyond it, and says so', () => {
    expect(readCoordinate('1e9', 0, 'x')).toEqual({ value: MAX_COORD, note: `x: 1e9 is beyond ±${MAX_COORD} m, the bound of a path; set to ${MAX_COORD}.` });
    expect(readCoordinate('1e400', 0, 'z').value).toBe(MAX_COORD);
    expect(readCoordinate('-1e400', 0, 'z').value).toBe(-MAX_COORD);
    expect(readCoordinate('-1e400', 0, 'z').note).toContain('set to -10000');
  });
  it('uses a number within the bound as it is, without a word', () => {
    expect(readCoordinate(' 2.25 ', 0, 'x')).toEqual({ value: 2.25, note: null });
  });
});

describe('closing a loop', () => {
  it('adds a last point on the first, or snaps a near one onto it', () => {
    const far = new PathModel([[0, 0, 0], [4, 0, 0], [4, 4, 0]]);
    expect(far.closed).toBe(false);
    expect(far.close()).toBe(true);
    expect(far.points).toEqual([[0, 0, 0], [4, 0, 0], [4, 4, 0], [0, 0, 0]]);
    expect(far.closed).toBe(true);
    expect(far.selected).toBe(3);
    expect(far.close()).toBe(false);
    const near = new PathModel([[0, 0, 0], [4, 0, 0], [4, 4, 0], [0.3, 0.2, 0]]);
    expect(near.close()).toBe(true);
    expect(near.points).toEqual([[0, 0, 0], [4, 0, 0], [4, 4, 0], [0, 0, 0]]);
  });
  it('snaps a last point moved within SNAP of the first, and only then', () => {
    const m = new PathModel([[0, 0, 0], [4, 0, 0], [4, 4, 0], [2, 2, 0]]);
    expect(m.snapEnd()).toBe(false);
    m.move(3, [SNAP * 0.9, 0, 0]);
    expect(m.snapEnd()).toBe(true);
    expect(m.points[3]).toEqual([0, 0, 0]);
    // Two points cannot make a loop (it would go there and back).
    const two = new PathModel([[0, 0, 0], [0.1, 0, 0]]);
    expect(two.snapEnd()).toBe(false);
    expect(two.close()).toBe(false);
  });
});
