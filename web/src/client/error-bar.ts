// The page's one error line (`data-testid="error"`), shared by every panel.
// Each message is filed under the source that raised it (a creature load, a
// path, a run, the settings...), so a later success of that source clears its
// own message and nothing else: a preset that failed offline stops being
// reported once a preset loads, without wiping what a run said meanwhile. The
// line shows the newest message still standing.

/** Who raised a message: a later success of the same source clears it. */
export type ErrorSource = 'creature' | 'path' | 'follow' | 'evolve' | 'train' | 'settings' | 'settings-url' | 'url' | 'storage' | 'page';

/** What panels are given to report and withdraw their problems. */
export interface ErrorSink {
  /** Shows `message` (one line) for `source`, replacing that source's earlier one. */
  show(source: ErrorSource, message: string): void;
  /** Withdraws `source`'s message, if it has one standing. */
  clear(source: ErrorSource): void;
}

/** The messages standing, oldest first; pure (tests/web/error-bar.test.ts). */
export class ErrorList {
  readonly #messages = new Map<ErrorSource, string>();

  show(source: ErrorSource, message: string): void {
    const line = message.replace(/\s*[\r\n]+\s*/g, ' ').trim();
    this.#messages.delete(source); // re-inserted: it is the newest now
    if (line !== '') this.#messages.set(source, line);
  }

  clear(source: ErrorSource): void {
    this.#messages.delete(source);
  }

  /** The newest message still standing, or '' when none is. */
  get current(): string {
    let last = '';
    for (const m of this.#messages.values()) last = m;
    return last;
  }

  /** The source of the message shown, or null. */
  get currentSource(): ErrorSource | null {
    let last: ErrorSource | null = null;
    for (const s of this.#messages.keys()) last = s;
    return last;
  }
}

/** The error element, kept in step with an `ErrorList`. */
export class ErrorBar implements ErrorSink {
  readonly #el: HTMLElement;
  readonly #list = new ErrorList();

  constructor(el: HTMLElement) {
    this.#el = el;
    this.#render();
  }

  show(source: ErrorSource, message: string): void {
    this.#list.show(source, message);
    this.#render();
  }

  clear(source: ErrorSource): void {
    this.#list.clear(source);
    this.#render();
  }

  /** The line shown ('' when hidden). */
  get text(): string {
    return this.#list.current;
  }

  #render(): void {
    const text = this.#list.current;
    if (this.#el.textContent !== text) this.#el.textContent = text;
    this.#el.hidden = text === '';
  }
}
