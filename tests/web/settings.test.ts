import { describe, expect, it } from 'vitest';
import { DEFAULT_SETTINGS, MAX_PAGE_WORKERS, parseWhole, settingsFromFields, settingsFromQuery, workerCount } from '../../web/src/client/settings';

describe('the page’s stage-1 settings', () => {
  it('default to the paper’s run', () => {
    expect(DEFAULT_SETTINGS).toEqual({ seed: 1, population: 30, generations: 30, steps: 500, phase_shift: false });
  });

  it('read whole numbers in range, and name the field of a bad one', () => {
    expect(parseWhole(' 12 ', 'population', [2, 100])).toBe(12);
    expect(parseWhole('+3', 'seed', [0, 9])).toBe(3);
    expect(() => parseWhole('1.5', 'steps', [1, 10])).toThrow(/^steps: "1.5" is not a whole number$/);
    expect(() => parseWhole('', 'steps', [1, 10])).toThrow(/^steps: /);
    expect(() => parseWhole('1e3', 'steps', [1, 10])).toThrow(/not a whole number/);
    expect(() => parseWhole('1', 'population', [2, 100])).toThrow(/^population: 1 is out of range \[2, 100\]$/);
    expect(() => parseWhole('99999999999999999999', 'seed', [0, Number.MAX_SAFE_INTEGER])).toThrow(/out of range/);
  });

  it('come from the form', () => {
    const s = settingsFromFields({ seed: '7', population: '10', generations: '50', steps: '60', phase_shift: true });
    expect(s).toEqual({ seed: 7, population: 10, generations: 50, steps: 60, phase_shift: true });
    expect(() => settingsFromFields({ seed: '7', population: '10', generations: '0', steps: '60', phase_shift: false })).toThrow(/^generations:/);
  });

  it('come from the URL, bad parameters reported and left out', () => {
    const q = settingsFromQuery('?seed=4&population=20&generations=5&steps=200&workers=2&phase_shift=1');
    expect(q).toEqual({ settings: { seed: 4, population: 20, generations: 5, steps: 200, phase_shift: true }, workers: 2, errors: [] });
    expect(settingsFromQuery('?phase-shift').settings.phase_shift).toBe(true);
    expect(settingsFromQuery('?phase_shift=0').settings.phase_shift).toBe(false);
    const bad = settingsFromQuery('?population=1&steps=x&workers=0&phase_shift=maybe&seed=3');
    expect(bad.settings).toEqual({ ...DEFAULT_SETTINGS, seed: 3 });
    expect(bad.workers).toBeNull();
    expect(bad.errors).toEqual([
      'URL population: 1 is out of range [2, 10000]',
      'URL steps: "x" is not a whole number',
      'URL phase_shift: "maybe" is not 1 or 0',
      `URL workers: 0 is out of range [1, ${MAX_PAGE_WORKERS}]`,
    ]);
    expect(settingsFromQuery('').settings).toEqual(DEFAULT_SETTINGS);
  });

  it('start one worker per core less one (the page keeps a core), at least one, unless told otherwise', () => {
    // One core is left for the page.
    expect(workerCount(null, 2)).toBe(1);
    expect(workerCount(null, 4)).toBe(3);
    expect(workerCount(null, 1)).toBe(1);
    expect(workerCount(null, 0)).toBe(1);
    expect(workerCount(null, undefined)).toBe(1);
    expect(workerCount(null, 128)).toBe(MAX_PAGE_WORKERS);
    expect(workerCount(1, 8)).toBe(1);
    expect(workerCount(3, 2)).toBe(3);
  });
});
