import { describe, expect, it } from 'vitest';
import { parseHistory, parseSavedRun, type SavedRun } from '../../web/src/client/store';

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
