// Where the arrow keys move the focus in a one-Tab-stop group (roving.ts).
import { describe, expect, it } from 'vitest';
import { nextIndex } from '../../web/src/client/roving';

describe('a roving tabindex', () => {
  const all = () => true;
  it('moves with the arrows, stops at the ends, and jumps with Home and End', () => {
    expect(nextIndex('ArrowRight', 0, 4, all)).toBe(1);
    expect(nextIndex('ArrowDown', 2, 4, all)).toBe(3);
    expect(nextIndex('ArrowDown', 3, 4, all)).toBe(3);
    expect(nextIndex('ArrowLeft', 0, 4, all)).toBe(0);
    expect(nextIndex('Home', 2, 4, all)).toBe(0);
    expect(nextIndex('End', 0, 4, all)).toBe(3);
    expect(nextIndex('a', 0, 4, all)).toBeNull();
    expect(nextIndex('ArrowDown', 0, 0, all)).toBeNull();
  });

  it('skips disabled items and keeps to its orientation', () => {
    const enabled = (i: number) => i !== 1 && i !== 3;
    expect(nextIndex('ArrowRight', 0, 5, enabled)).toBe(2);
    expect(nextIndex('End', 0, 4, enabled)).toBe(2);
    expect(nextIndex('ArrowDown', 0, 3, all, 'horizontal')).toBeNull();
    expect(nextIndex('ArrowRight', 0, 3, all, 'vertical')).toBeNull();
    expect(nextIndex('ArrowUp', 2, 3, all, 'vertical')).toBe(1);
  });
});
