// The pace measurement (web/src/worker/pace.ts) with a fake wasm module and a
// fake clock: what it evaluates, what it times, and what it answers.
import { describe, expect, it } from 'vitest';
import { measurePace, PACE_BUDGET_MS, PACE_MIN_EVALUATIONS, type PaceDeps } from '../../web/src/worker/pace';
import type { PaceMeasureMessage } from '../../web/src/shared/protocol';

/** A fake module whose evaluation of genome `g<i>` takes `costs[i]` ms a step on the fake clock. */
function fake(costs: number[]) {
  let t = 0;
  const calls: { genome: string; steps: number; dt: number; cull: number | null }[] = [];
  const made: string[] = [];
  const deps: PaceDeps = {
    individuals: (settingsJson) => {
      made.push(settingsJson);
      return { genomes: costs.map((_, i) => `g${i}`), settingsJson: JSON.stringify({ ...JSON.parse(settingsJson), dt: 0.05 }) };
    },
    evaluate: (genome, steps, dt, cull) => {
      calls.push({ genome, steps, dt, cull });
      t += costs[Number(genome.slice(1))]! * steps;
      return '{}';
    },
    brains: (settingsJson) => {
      made.push(settingsJson);
      return { context: 'ctx', weights: costs.map((c) => new Float32Array([c])) };
    },
    evaluateBrain: (_context, weights) => {
      t += weights[0]! * (JSON.parse(made.at(-1)!) as { steps: number }).steps;
      return '{}';
    },
    now: () => t,
  };
  return { deps, calls, made };
}

const MSG: PaceMeasureMessage = { type: 'pace-measure', id: 7, stage: 'evolve', settings: JSON.stringify({ seed: 3, population: 40, generations: 40, steps: 500, phase_shift: false }), steps: 200 };

describe('measurePace', () => {
  it('times the run’s own first individuals for the steps asked, after an untimed warm-up, and answers their mean pace', () => {
    // 1 ms a step: 200 ms an evaluation. The first (6 s) is the warm-up and is not counted; then
    // g1, g2, g3 are timed (1.2 s, past the budget once the minimum is done).
    const costs = Array.from({ length: 24 }, () => 1);
    costs[0] = 30;
    costs[3] = 4; // a heavy body among the timed ones: counted
    const { deps, calls, made } = fake(costs);
    const answer = measurePace(deps, MSG);
    expect(answer).toEqual({ type: 'pace-measured', id: 7, secondsPerStep: expect.closeTo((1 + 1 + 4) / 3 / 1000, 12), evaluations: 3 });
    expect(JSON.parse(made[0]!)).toEqual({ seed: 3, population: 24, generations: 1, steps: 200, phase_shift: false });
    expect(calls.every((c) => c.steps === 200 && c.dt === 0.05 && c.cull === null)).toBe(true);
    expect(calls.map((c) => c.genome)).toEqual(['g0', 'g1', 'g2', 'g3']);
    const timed = answer.type === 'pace-measured' ? answer.evaluations : 0;
    expect(timed).toBeGreaterThanOrEqual(PACE_MIN_EVALUATIONS);
    expect(calls.length - timed).toBe(1);
  });

  it('times at least the minimum, however slow', () => {
    const { deps } = fake(Array.from({ length: 24 }, () => PACE_BUDGET_MS));
    const answer = measurePace(deps, MSG);
    expect(answer.type === 'pace-measured' && answer.evaluations).toBe(PACE_MIN_EVALUATIONS);
  });

  it('times stage 2’s brains of the creature on the path', () => {
    const { deps, made } = fake(Array.from({ length: 24 }, () => 2));
    const answer = measurePace(deps, { ...MSG, stage: 'train', genome: '{}', path: '{}', steps: 100 });
    expect(answer).toMatchObject({ type: 'pace-measured', id: 7, secondsPerStep: 2e-3 });
    expect(JSON.parse(made[0]!)).toMatchObject({ population: 24, generations: 1, steps: 100 });
  });

  it('answers a failure in one line', () => {
    const { deps } = fake([1]);
    expect(measurePace(deps, { ...MSG, stage: 'train' })).toEqual({ type: 'pace-error', id: 7, message: 'stage 2 needs a creature and a path' });
    expect(measurePace({ ...deps, individuals: () => { throw new Error('settings: population\nout of range'); } }, MSG)).toEqual({ type: 'pace-error', id: 7, message: 'settings: population out of range' });
  });
});

describe('measurePace’s warm-up', () => {
  it('warms up for PACE_WARM_UP_MS before timing, on quick evaluations', async () => {
    const { PACE_WARM_UP_MS } = await import('../../web/src/worker/pace');
    // 0.25 ms a step: 50 ms an evaluation; 5 warm the engine up (250 ms), then 16 are timed (800 ms).
    const { deps, calls } = fake(Array.from({ length: 24 }, () => 0.25));
    const answer = measurePace(deps, MSG);
    expect(PACE_WARM_UP_MS).toBe(250);
    expect(answer).toEqual({ type: 'pace-measured', id: 7, secondsPerStep: expect.closeTo(0.25e-3, 12), evaluations: 16 });
    expect(calls.length).toBe(21);
  });
});
