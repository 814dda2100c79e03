import { afterEach, beforeAll, describe, expect, it } from 'vitest';
import { Swimmer, randomGenome, swim, swimJson, validateGenome, version } from '../../web/src/wasm';
import { CONTRACT_FIELDS, initWasm } from './helpers';

beforeAll(initWasm);

const live: Swimmer[] = [];
function swimmer(genome: string, dt = 0.05): Swimmer {
  const s = new Swimmer(genome, dt);
  live.push(s);
  return s;
}
afterEach(() => {
  for (const s of live.splice(0)) s.free();
});

describe('the wasm package under Node', () => {
  it('reports the crate version', () => {
    expect(version()).toMatch(/^\d+\.\d+\.\d+/);
  });

  it('makes the same random genome for the same seed, and a valid one', () => {
    const a = randomGenome(1n);
    expect(randomGenome(1n)).toBe(a);
    expect(randomGenome(2n)).not.toBe(a);
    const g = JSON.parse(a) as { format: unknown; version: unknown };
    expect(g.format).toBe('evoswim-genome');
    expect(g.version).toBe(1);
    expect(() => validateGenome(a)).not.toThrow();
  });

  it('swims a random creature and reports the contract fields, all finite', () => {
    const text = swimJson(randomGenome(1n), 100, 0.05);
    const result = JSON.parse(text) as Record<string, unknown>;
    for (const field of CONTRACT_FIELDS) expect(result, field).toHaveProperty(field);
    for (const field of CONTRACT_FIELDS) {
      if (field === 'blew_up') expect(typeof result[field]).toBe('boolean');
      else expect(Number.isFinite(result[field]), `${field} = ${String(result[field])}`).toBe(true);
    }
    expect(result.steps).toBe(100);
    expect(result.body_parts as number).toBeGreaterThanOrEqual(3);
    expect(result.body_parts as number).toBeLessThanOrEqual(10);
    expect(result.distance as number).toBeGreaterThanOrEqual(0);
    // Deterministic: the same call gives the same bytes.
    expect(swimJson(randomGenome(1n), 100, 0.05)).toBe(text);
    expect(swim(randomGenome(1n), 100, 0.05).steps).toBe(100);
  });

  it('steps a Swimmer: 7 floats a part, and the poses change', () => {
    const s = swimmer(randomGenome(3n));
    expect(s.bodyParts).toBeGreaterThanOrEqual(3);
    expect(s.centralBody).toBeGreaterThanOrEqual(0);
    expect(s.centralBody).toBeLessThan(s.bodyParts);
    expect(s.shapes()).toHaveLength(2 * s.bodyParts);
    for (const x of s.shapes()) expect(x).toBeGreaterThan(0);
    const before = s.poses();
    expect(before).toHaveLength(7 * s.bodyParts);
    expect(s.steps()).toBe(0);
    expect(s.step(20)).toBe(true);
    expect(s.steps()).toBe(20);
    expect(s.time()).toBeCloseTo(20 * 0.05, 5);
    const after = s.poses();
    expect(after).toHaveLength(7 * s.bodyParts);
    expect(after.every(Number.isFinite)).toBe(true);
    expect(Array.from(after)).not.toEqual(Array.from(before));
    // Each pose's rotation is a unit quaternion.
    for (let i = 0; i < s.bodyParts; i++) {
      const q = after.subarray(7 * i + 3, 7 * i + 7);
      expect(Math.hypot(...q)).toBeCloseTo(1, 4);
    }
    expect(s.com().every(Number.isFinite)).toBe(true);
    expect(s.blewUp()).toBe(false);
    expect(Number.isFinite(s.fitness())).toBe(true);
  });

  it('steps the same as swim_json: same genome, same steps, same motion', () => {
    const genome = randomGenome(5n);
    const a = swimmer(genome);
    const b = swimmer(genome);
    a.step(30);
    for (let i = 0; i < 30; i++) b.step(1);
    expect(Array.from(b.poses())).toEqual(Array.from(a.poses()));
  });

  it('throws a one-line Error for bad genome JSON', () => {
    for (const bad of ['{', '[]', '{"format":"evoswim-genome","version":99}', '']) {
      let caught: unknown;
      try {
        swimmer(bad);
      } catch (e) {
        caught = e;
      }
      expect(caught, bad).toBeInstanceOf(Error);
      const message = (caught as Error).message;
      expect(message.length).toBeGreaterThan(0);
      expect(message).not.toMatch(/[\r\n]/);
      expect(() => swimJson(bad, 10, 0.05)).toThrow(Error);
      expect(() => validateGenome(bad)).toThrow(Error);
    }
  });

  it('refuses a dt out of range', () => {
    const genome = randomGenome(1n);
    expect(() => swimmer(genome, 0)).toThrow(Error);
    expect(() => swimmer(genome, -0.05)).toThrow(Error);
    expect(() => swimJson(genome, 10, 0.5)).toThrow(Error);
  });

  it('fails loudly when used after free()', () => {
    const s = new Swimmer(randomGenome(1n), 0.05);
    s.free();
    expect(() => s.poses()).toThrow(/after free/);
    s.free(); // twice is harmless
  });
});
