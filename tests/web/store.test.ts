import { describe, expect, it } from 'vitest';
import { LatestWriter, parseHistory, parseSavedRun, type RunStore, type SavedRun } from '../../web/src/client/store';

const HISTORY = '[{"generation":0,"best":0.5,"mean":0.25,"complete":10,"culled":0,"blew_up":0,"evaluated":10},{"generation":1,"best":0.6,"mean":0.3,"complete":10,"culled":0,"blew_up":0,"evaluated":8}]';

function good(): SavedRun {
  return {
    format: 'evoswim-run',
    version: 1,
    settings: { seed: 1, population: 10, generations: 50, steps: 60, phase_shift: false },
    state: '{"settings":{}}',
    generation: 2,
    generations: 50,
    done: false,
    history: HISTORY,
    champion: '{"format":"evoswim-genome"}',
    best: 0.6,
    savedAt: '2026-12-14T19:00:00.000Z',
  };
}

describe('a saved run', () => {
  it('is read back as saved', () => {
    expect(parseSavedRun(good())).toEqual(good());
    expect(parseSavedRun({ ...good(), generation: 0, history: '[]', champion: null, best: null })).toMatchObject({ champion: null });
  });

  it('is refused, naming the field, when it is not what the page wrote', () => {
    const cases: [unknown, RegExp][] = [
      [42, /^saved run: record: is not an object$/],
      [null, /record/],
      [[], /record/],
      [{ ...good(), format: 'other' }, /^saved run: format: "other" is not "evoswim-run"$/],
      [{ ...good(), version: 2 }, /version/],
      [{ ...good(), settings: null }, /settings/],
      [{ ...good(), settings: { ...good().settings, population: 1 } }, /settings\.population/],
      [{ ...good(), settings: { ...good().settings, phase_shift: 'no' } }, /settings\.phase_shift/],
      [{ ...good(), state: '' }, /state/],
      [{ ...good(), state: 3 }, /state/],
      [{ ...good(), generation: 1.5 }, /generation/],
      [{ ...good(), generation: 60 }, /generation: 60 is past generations/],
      [{ ...good(), done: 'yes' }, /done/],
      [{ ...good(), history: '{' }, /history: is not JSON/],
      [{ ...good(), history: '{}' }, /history: is not an array/],
      [{ ...good(), history: '[{"generation":0,"best":null,"mean":0,"evaluated":1}]' }, /history\[0\]\.best/],
      [{ ...good(), history: '[]' }, /history: has 0 generations, not 2/],
      [{ ...good(), champion: 5 }, /champion/],
      [{ ...good(), best: 'high' }, /best/],
      [{ ...good(), savedAt: undefined }, /savedAt/],
    ];
    for (const [value, message] of cases) expect(() => parseSavedRun(value), JSON.stringify(value)).toThrow(message);
  });

  it('keeps of the history what the chart draws', () => {
    expect(parseHistory(HISTORY)).toEqual([
      { generation: 0, best: 0.5, mean: 0.25, evaluated: 10 },
      { generation: 1, best: 0.6, mean: 0.3, evaluated: 8 },
    ]);
  });
});

/** A store whose writes finish when the test says, recording what was saved. */
function slowStore() {
  const saved: number[] = [];
  const pending: { n: number; finish: (ok: boolean) => void }[] = [];
  const store: RunStore<number> = {
    load: async () => undefined,
    clear: async () => {},
    save: (n) =>
      new Promise<void>((resolve, reject) => {
        pending.push({
          n,
          finish: (ok) => {
            if (!ok) return reject(new Error(`disk full at ${n}`));
            saved.push(n);
            resolve();
          },
        });
      }),
  };
  /** Ends the write under way. */
  const finish = async (ok = true) => {
    pending.shift()?.finish(ok);
    await new Promise((r) => setTimeout(r, 0));
  };
  return { store, saved, pending, finish };
}

describe('the latest-record writer', () => {
  it('writes one record at a time, and of those that came meanwhile only the newest', async () => {
    const { store, saved, pending, finish } = slowStore();
    const written: number[] = [];
    const thens: number[] = [];
    const w = new LatestWriter(store, (e) => expect.unreachable(String(e)), (n) => written.push(n));
    for (const n of [1, 2, 3, 4]) w.write(n, () => thens.push(n));
    expect(pending.map((p) => p.n)).toEqual([1]);
    await finish();
    expect(pending.map((p) => p.n)).toEqual([4]);
    await finish();
    await w.settled();
    expect(saved).toEqual([1, 4]);
    expect(written).toEqual([1, 4]);
    expect(thens).toEqual([1, 4]);
    // Idle again: the next record is written at once.
    w.write(5);
    expect(pending.map((p) => p.n)).toEqual([5]);
    await finish();
    expect(saved).toEqual([1, 4, 5]);
  });

  it('on clear, forgets the waiting record and empties the store after the write under way', async () => {
    const { store, saved, finish } = slowStore();
    let cleared = 0;
    store.clear = async () => {
      cleared = saved.length;
    };
    const w = new LatestWriter(store, (e) => expect.unreachable(String(e)));
    w.write(1);
    w.write(2);
    let done = false;
    void w.clear().then(() => (done = true));
    await new Promise((r) => setTimeout(r, 0));
    expect(done).toBe(false);
    await finish();
    expect(done).toBe(true);
    expect(saved).toEqual([1]);
    expect(cleared).toBe(1); // after record 1 was stored, not before
  });

  it('reports a failed write and goes on with the next record', async () => {
    const { store, saved, finish } = slowStore();
    const failures: string[] = [];
    const thens: number[] = [];
    const w = new LatestWriter(store, (e) => failures.push((e as Error).message));
    w.write(1, () => thens.push(1));
    w.write(2, () => thens.push(2));
    await finish(false);
    await finish();
    await w.settled();
    expect(failures).toEqual(['disk full at 1']);
    expect(saved).toEqual([2]);
    expect(thens).toEqual([2]);
  });
});

describe('a saved run’s champions and a full storage', () => {
  it('reads back each generation’s champions, and refuses bad ones naming the field', async () => {
    const { parseSavedRun: parse, isQuotaError } = await import('../../web/src/client/store');
    const run = {
      format: 'evoswim-run',
      version: 1,
      settings: { seed: 1, population: 10, generations: 50, steps: 60, phase_shift: false },
      state: '{}',
      generation: 2,
      generations: 50,
      done: false,
      history: '[{"generation":0,"best":0.5,"mean":0.25,"evaluated":10},{"generation":1,"best":0.6,"mean":0.3,"evaluated":8}]',
      champion: 'b',
      best: 0.6,
      savedAt: '2026-12-14T19:00:00.000Z',
    };
    expect(parse({ ...run, champions: [{ from: 0, genome: 'a' }, { from: 1, genome: 'b' }] }).champions).toEqual([
      { from: 0, genome: 'a' },
      { from: 1, genome: 'b' },
    ]);
    expect(parse(run).champions).toBeUndefined();
    expect(() => parse({ ...run, champions: [{ from: 2, genome: 'a' }] })).toThrow(/^saved run: champions: \[0\]\.from/);
    const quota = Object.assign(new Error('The quota has been exceeded.'), { name: 'QuotaExceededError' });
    expect(isQuotaError(quota)).toBe(true);
    expect(isQuotaError(new Error('Transaction aborted'))).toBe(false);
  });
});
