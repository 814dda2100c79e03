// The error line's messages by source: a later success clears its own.
import { describe, expect, it } from 'vitest';
import { ErrorList } from '../../web/src/client/error-bar';

describe('the error line', () => {
  it('shows the newest message, and a source clears only its own', () => {
    const e = new ErrorList();
    expect(e.current).toBe('');
    e.show('path', 'paths/spiral.json: Failed to fetch');
    e.show('evolve', 'Evolution: a worker failed');
    expect(e.current).toBe('Evolution: a worker failed');
    e.clear('path'); // a preset loaded later
    expect(e.current).toBe('Evolution: a worker failed');
    e.show('path', 'paths/heart.json: Failed to fetch');
    expect(e.currentSource).toBe('path');
    e.clear('path');
    expect(e.current).toBe('Evolution: a worker failed');
    e.clear('evolve');
    expect(e.current).toBe('');
    expect(e.currentSource).toBeNull();
  });

  it('keeps one line, and an empty message withdraws the source’s', () => {
    const e = new ErrorList();
    e.show('creature', 'a.json:\n  bad\r\n field');
    expect(e.current).toBe('a.json: bad field');
    e.show('creature', '');
    expect(e.current).toBe('');
  });
});
