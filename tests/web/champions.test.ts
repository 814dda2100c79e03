// The record of each generation's champion that the generation slider replays.
import { describe, expect, it } from 'vitest';
import { ChampionRecord } from '../../web/src/client/champions';

describe('the champion record', () => {
  it('keeps one entry per change and answers for every generation', () => {
    const r = new ChampionRecord();
    r.record(0, 'a');
    r.record(1, 'a');
    r.record(2, 'b');
    r.record(3, 'b');
    r.record(4, 'c');
    expect(r.generations).toBe(5);
    expect(r.changes).toBe(3);
    expect(r.toJSON()).toEqual([
      { from: 0, genome: 'a' },
      { from: 2, genome: 'b' },
      { from: 4, genome: 'c' },
    ]);
    expect([0, 1, 2, 3, 4].map((g) => r.at(g)?.genome)).toEqual(['a', 'a', 'b', 'b', 'c']);
    expect(r.at(3)).toEqual({ from: 2, genome: 'b' });
    expect(r.at(5)).toBeNull();
    expect(r.at(-1)).toBeNull();
  });

  it('ignores a generation without a champion, and forgets what came after a resumed earlier one', () => {
    const r = new ChampionRecord();
    r.record(0, null);
    expect(r.generations).toBe(0);
    r.record(0, 'a');
    r.record(1, 'b');
    r.record(2, 'c');
    r.record(1, 'b');
    expect(r.generations).toBe(2);
    expect(r.toJSON()).toEqual([
      { from: 0, genome: 'a' },
      { from: 1, genome: 'b' },
    ]);
  });

  it('reads back what it saved, and refuses a bad record naming the entry', () => {
    const r = new ChampionRecord();
    r.record(3, 'x');
    r.record(5, 'y');
    const back = ChampionRecord.from(r.toJSON(), 6);
    expect(back.first).toBe(3);
    expect(back.at(4)?.genome).toBe('x');
    expect(back.at(5)?.genome).toBe('y');
    expect(back.at(2)).toBeNull();
    expect(ChampionRecord.from(undefined, 6).generations).toBe(0);
    expect(() => ChampionRecord.from({}, 6)).toThrow(/^champions: is not an array$/);
    expect(() => ChampionRecord.from([{ from: 2, genome: 'a' }, { from: 2, genome: 'b' }], 6)).toThrow(/^champions\[1\]\.from/);
    expect(() => ChampionRecord.from([{ from: 6, genome: 'a' }], 6)).toThrow(/^champions\[0\]\.from/);
    expect(() => ChampionRecord.from([{ from: 0, genome: '' }], 6)).toThrow(/^champions\[0\]\.genome/);
  });
});
