// The notice strip under the header: short, polite messages that are not
// errors, each under a key so it can be replaced or withdrawn: "ready to work
// offline", "a new version is ready" (with its button), "another tab keeps the
// saved runs". One live region for all of them.

export interface NoticeAction {
  label: string;
  run(): void;
  testid?: string;
}

export class Notices {
  readonly #root: HTMLElement;
  readonly #items = new Map<string, HTMLElement>();

  constructor(root: HTMLElement) {
    this.#root = root;
    this.#render();
  }

  /** Shows `text` under `key` (replacing that key's notice), with a button when `action` is given. */
  set(key: string, text: string, action?: NoticeAction): void {
    let item = this.#items.get(key);
    if (!item) {
      item = document.createElement('p');
      item.className = 'notice';
      item.dataset['notice'] = key;
      this.#items.set(key, item);
      this.#root.append(item);
    }
    const span = document.createElement('span');
    span.textContent = text;
    const parts: Node[] = [span];
    if (action) {
      const b = document.createElement('button');
      b.type = 'button';
      b.textContent = action.label;
      if (action.testid) b.dataset['testid'] = action.testid;
      b.addEventListener('click', () => action.run());
      parts.push(b);
    }
    const dismiss = document.createElement('button');
    dismiss.type = 'button';
    dismiss.className = 'notice-dismiss';
    dismiss.textContent = 'Dismiss';
    dismiss.setAttribute('aria-label', `Dismiss: ${text}`);
    dismiss.addEventListener('click', () => this.clear(key));
    parts.push(dismiss);
    item.replaceChildren(...parts);
    this.#render();
  }

  clear(key: string): void {
    this.#items.get(key)?.remove();
    this.#items.delete(key);
    this.#render();
  }

  /** The text under `key`, or null. */
  text(key: string): string | null {
    return this.#items.get(key)?.querySelector('span')?.textContent ?? null;
  }

  #render(): void {
    this.#root.hidden = this.#items.size === 0;
  }
}
