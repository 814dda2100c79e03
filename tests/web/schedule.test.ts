import { describe, expect, it } from 'vitest';
import { DEPTH, GenerationSchedule, MAX_BATCH, batchSize } from '../../web/src/worker/schedule';

const items = (indices: number[]) => indices.map((index) => ({ index, genome: `g${index}` }));

describe('batch sizes', () => {
  it('are between 1 and MAX_BATCH, none when nothing waits', () => {
    expect(batchSize(0, 2)).toBe(0);
    expect(batchSize(-3, 2)).toBe(0);
    expect(batchSize(1, 2)).toBe(1);
    expect(batchSize(10_000, 1)).toBe(MAX_BATCH);
    expect(batchSize(10_000, 0)).toBe(MAX_BATCH); // no worker counted: as if one
  });

  it('shrink toward the end of a generation, so the last ones spread over the workers', () => {
    const sizes = [80, 40, 16, 8, 3].map((w) => batchSize(w, 2));
    expect(sizes).toEqual([...sizes].sort((a, b) => b - a));
    expect(batchSize(2 * DEPTH * 2, 2)).toBe(1);
    expect(batchSize(80, 2)).toBe(MAX_BATCH);
  });
});

describe('a generation schedule', () => {
  it('hands out in index order, and no more than is left', () => {
    const s = new GenerationSchedule(items([3, 5, 8]));
    expect(s.take(2).map((i) => i.index)).toEqual([3, 5]);
    expect(s.take(10).map((i) => i.index)).toEqual([8]);
    expect(s.take(10)).toEqual([]);
    expect(s.take(0)).toEqual([]);
    expect([s.total, s.waiting, s.outstanding, s.done]).toEqual([3, 0, 3, 0]);
  });

  it('takes results in any order, each once, and only for what is out', () => {
    const s = new GenerationSchedule(items([0, 1, 2, 3]));
    s.take(3);
    expect(s.settle([2, 0])).toEqual([2, 0]);
    expect(s.settle([2, 3, 7, 1, 1])).toEqual([1]); // 2 is back already, 3 not out, 7 unknown, 1 twice
    expect(s.finished).toBe(false);
    s.take(1);
    expect(s.settle([3])).toEqual([3]);
    expect(s.finished).toBe(true);
    expect([s.done, s.outstanding, s.waiting]).toEqual([4, 0, 0]);
  });

  it('puts given-back work first in line, once', () => {
    const s = new GenerationSchedule(items([0, 1, 2, 3, 4]));
    s.take(2);
    s.giveBack([1, 1, 4]); // 4 is not out: ignored
    expect(s.outstanding).toBe(1);
    expect(s.take(3).map((i) => i.index)).toEqual([1, 2, 3]);
    s.settle([0]);
    s.giveBack([0]); // already back: ignored
    expect(s.done).toBe(1);
  });

  it('is finished at once when there is nothing to evaluate', () => {
    expect(new GenerationSchedule([]).finished).toBe(true);
  });

  it('refuses an index listed twice or not a whole number', () => {
    expect(() => new GenerationSchedule(items([1, 1]))).toThrow(/twice/);
    expect(() => new GenerationSchedule(items([-1]))).toThrow(/index/);
  });
});
