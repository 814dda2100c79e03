// Which tab keeps the saved runs (ownership.ts), over a fake Web Locks manager.
import { describe, expect, it } from 'vitest';
import { LOCK_NAME, RunOwnership, type LockManagerLike } from '../../web/src/client/ownership';

/** One exclusive lock per name, granted in request order; `release(holder)` ends a holder as a closed tab would. */
class FakeLocks implements LockManagerLike {
  held = new Map<string, number>();
  queue: { id: number; grant: () => void }[] = [];
  #next = 0;
  current = 0;
  request(name: string, options: { ifAvailable?: boolean }, callback: (lock: unknown) => unknown): Promise<unknown> {
    const id = this.current;
    if (!this.held.has(name)) {
      this.held.set(name, id);
      return Promise.resolve().then(() => callback({ name }));
    }
    if (options.ifAvailable) return Promise.resolve().then(() => callback(null));
    return new Promise((resolve) => {
      this.queue.push({
        id,
        grant: () => {
          this.held.set(name, id);
          resolve(callback({ name }));
        },
      });
    });
  }
  /** A tab (its id) closes: its lock passes to the first in the queue. */
  close(id: number, name: string): void {
    if (this.held.get(name) !== id) return;
    this.held.delete(name);
    this.queue = this.queue.filter((q) => q.id !== id);
    this.queue.shift()?.grant();
  }
  tab(): number {
    this.current = ++this.#next;
    return this.current;
  }
}

describe('the saved runs’ owner', () => {
  it('is the first tab; the second says elsewhere and takes over when the first closes', async () => {
    const locks = new FakeLocks();
    const first = locks.tab();
    const a = new RunOwnership(locks);
    expect(await a.ready()).toBe('owner');
    locks.tab();
    const b = new RunOwnership(locks);
    expect(await b.ready()).toBe('elsewhere');
    expect(b.owner).toBe(false);
    const heard: string[] = [];
    b.onChange((s) => heard.push(s));
    locks.close(first, LOCK_NAME);
    await Promise.resolve();
    expect(b.state).toBe('owner');
    expect(heard).toEqual(['owner']);
  });

  it('is every tab without Web Locks, and a tab whose locks are refused', async () => {
    expect(await new RunOwnership(undefined).ready()).toBe('owner');
    const refusing: LockManagerLike = { request: () => Promise.reject(new Error('SecurityError')) };
    expect(await new RunOwnership(refusing).ready()).toBe('owner');
  });
});
