// The page's number text (web/src/client/dom.ts): every panel shows numbers
// through `fmt`, so none shows NaN, Infinity or "null".
import { describe, expect, it } from 'vitest';
import { fmt } from '../../web/src/client/dom';

describe('fmt', () => {
  it('shows a finite number with the decimals asked for, 3 by default', () => {
    expect(fmt(17.03456)).toBe('17.035');
    expect(fmt(17.03456, 1)).toBe('17.0');
    expect(fmt(0, 2)).toBe('0.00');
  });

  it('shows a dash where there is no finite number', () => {
    for (const x of [null, undefined, Number.NaN, Number.POSITIVE_INFINITY, Number.NEGATIVE_INFINITY]) expect(fmt(x, 2)).toBe('–');
  });
});
