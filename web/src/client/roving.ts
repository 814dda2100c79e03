// A roving tabindex: a group of controls (a toolbar, the gallery, the path's
// points) that is one stop of the Tab key. The arrow keys, Home and End move
// the focus inside it; the control last focused is the group's stop, and a
// disabled one never is. `nextIndex` is pure (tests/web/roving.test.ts).

/** Where a key moves the focus in a group of `count` items from `from`, or null for a key it does not handle. */
export function nextIndex(key: string, from: number, count: number, enabled: (i: number) => boolean, orientation: 'horizontal' | 'vertical' | 'both' = 'both'): number | null {
  if (count <= 0) return null;
  const forward = orientation !== 'vertical' ? ['ArrowRight'] : [];
  const back = orientation !== 'vertical' ? ['ArrowLeft'] : [];
  if (orientation !== 'horizontal') {
    forward.push('ArrowDown');
    back.push('ArrowUp');
  }
  let step: number;
  let start: number;
  if (forward.includes(key)) {
    step = 1;
    start = from + 1;
  } else if (back.includes(key)) {
    step = -1;
    start = from - 1;
  } else if (key === 'Home') {
    step = 1;
    start = 0;
  } else if (key === 'End') {
    step = -1;
    start = count - 1;
  } else {
    return null;
  }
  // Arrows stop at the ends (no wrap), skipping disabled items.
  for (let i = start; i >= 0 && i < count; i += step) if (enabled(i)) return i;
  return from;
}

export interface RovingOptions {
  orientation?: 'horizontal' | 'vertical' | 'both';
  /** Told when the arrow keys move the focus to item `i` (the path's points select it). */
  moved?(index: number, item: HTMLElement): void;
}

/**
 * Makes the items `items()` returns (in order) inside `root` one Tab stop.
 * Call `refresh()` after the items change; it keeps the stop on an enabled item.
 */
export class Roving {
  readonly #root: HTMLElement;
  readonly #items: () => HTMLElement[];
  readonly #options: RovingOptions;
  #current = 0;

  constructor(root: HTMLElement, items: () => HTMLElement[], options: RovingOptions = {}) {
    this.#root = root;
    this.#items = items;
    this.#options = options;
    root.addEventListener('keydown', (e) => this.#key(e));
    root.addEventListener('focusin', (e) => {
      const i = this.#items().indexOf(e.target as HTMLElement);
      if (i >= 0) this.#setStop(i);
    });
    // A control that becomes disabled must not keep the group's only stop.
    new MutationObserver(() => this.refresh()).observe(root, { subtree: true, attributes: true, attributeFilter: ['disabled'] });
    this.refresh();
  }

  /** The index of the group's Tab stop. */
  get current(): number {
    return this.#current;
  }

  /** Makes item `i` the stop (without focusing it). */
  setCurrent(i: number): void {
    this.#setStop(i);
  }

  /** Re-reads the items: exactly one enabled item is in the Tab order. */
  refresh(): void {
    const items = this.#items();
    if (items.length === 0) return;
    let i = Math.min(this.#current, items.length - 1);
    if (!usable(items[i])) {
      const j = items.findIndex(usable);
      if (j >= 0) i = j;
    }
    this.#setStop(i);
  }

  #setStop(i: number): void {
    const items = this.#items();
    this.#current = i;
    items.forEach((el, k) => {
      const t = k === i ? '0' : '-1';
      if (el.getAttribute('tabindex') !== t) el.setAttribute('tabindex', t);
    });
  }

  #key(e: KeyboardEvent): void {
    if (e.altKey || e.ctrlKey || e.metaKey) return;
    const items = this.#items();
    const from = items.indexOf(e.target as HTMLElement);
    if (from < 0) return; // a field inside the group (typing in it)
    const to = nextIndex(e.key, from, items.length, (k) => usable(items[k]), this.#options.orientation);
    if (to === null) return;
    e.preventDefault();
    const el = items[to];
    if (!el || to === from) return;
    this.#setStop(to);
    el.focus();
    this.#options.moved?.(to, el);
  }
}

function usable(el: HTMLElement | undefined): boolean {
  return el !== undefined && !(el as HTMLButtonElement).disabled;
}
