// Playback of the simulation for a classroom: pause, a single step, slow motion
// and fast forward, with keyboard shortcuts. The physics always takes fixed steps
// of dt (the paper's 0.05 s); the speed only scales the wall-clock time fed to the
// FixedStepClock, so it changes how many fixed steps are asked for per animation
// frame, never the size of a step. `Playback` and `shortcut` are pure (tested in
// tests/web/playback.test.ts); `bindPlaybackControls` wires them to the page.
import type { FixedStepClock } from './clock';

/** The speeds offered, slow motion to fast forward (multiples of real time). */
export const SPEEDS: readonly number[] = [0.25, 0.5, 1, 2, 4, 8];
const NORMAL = SPEEDS.indexOf(1);

/** What a key asks of playback. */
export type PlaybackAction = 'toggle' | 'step' | 'slower' | 'faster';

export class Playback {
  readonly clock: FixedStepClock;
  #index = NORMAL;
  #paused = false;
  /** Single steps asked for and not yet requested from the worker. */
  #pending = 0;
  readonly #listeners: (() => void)[] = [];

  constructor(clock: FixedStepClock) {
    this.clock = clock;
  }

  /** The current multiple of real time. */
  get speed(): number {
    return SPEEDS[this.#index] ?? 1;
  }

  get paused(): boolean {
    return this.#paused;
  }

  get canGoFaster(): boolean {
    return this.#index < SPEEDS.length - 1;
  }

  get canGoSlower(): boolean {
    return this.#index > 0;
  }

  /** Called after every change of speed, pause or a step asked for. */
  onChange(listener: () => void): void {
    this.#listeners.push(listener);
  }

  setPaused(paused: boolean): void {
    if (paused === this.#paused) return;
    this.#paused = paused;
    // Playing again starts from now: no backlog of wall time from before the pause.
    if (!paused) {
      this.clock.reset();
      this.#pending = 0;
    }
    this.#changed();
  }

  /** Pauses (if playing) and asks for exactly one more fixed step. */
  step(): void {
    if (!this.#paused) {
      this.#paused = true;
      this.clock.reset();
    }
    this.#pending++;
    this.#changed();
  }

  faster(): boolean {
    return this.#setIndex(this.#index + 1);
  }

  slower(): boolean {
    return this.#setIndex(this.#index - 1);
  }

  /** Sets one of SPEEDS; false (unchanged) for any other value. */
  setSpeed(speed: number): boolean {
    const i = SPEEDS.indexOf(speed);
    return i >= 0 && this.#setIndex(i);
  }

  /** Once per animation frame: `wallSeconds` since the last one, scaled by the speed; nothing while paused or not `live`. */
  tick(wallSeconds: number, live: boolean): void {
    if (live && !this.#paused) this.clock.tick(wallSeconds * this.speed);
  }

  /**
   * The steps to ask the worker for now (call only with no request in flight):
   * while paused, the single steps asked for; otherwise the whole steps the clock owes.
   */
  take(): number {
    if (this.#paused) {
      const n = this.#pending;
      this.#pending = 0;
      return n;
    }
    return this.clock.take();
  }

  /** How far to interpolate between the last two states: the clock's fraction, or the latest state while paused. */
  alpha(): number {
    return this.#paused ? 1 : this.clock.alpha();
  }

  /** A new creature: no backlog, no step pending. */
  reset(): void {
    this.clock.reset();
    this.#pending = 0;
  }

  /**
   * The steps one animation frame of `wallSeconds` owes at the current speed as
   * if playing, whatever the pause: what tests drive frame by frame (`drive`).
   */
  simulateFrame(wallSeconds: number): number {
    this.clock.tick(wallSeconds * this.speed);
    return this.clock.take();
  }

  #setIndex(i: number): boolean {
    if (i < 0 || i >= SPEEDS.length || i === this.#index) return false;
    this.#index = i;
    this.#changed();
    return true;
  }

  #changed(): void {
    for (const f of this.#listeners) f();
  }
}

/**
 * Drives `frames` animation frames of `wallSeconds` each through `playback`
 * (as if playing, from an empty clock), asking `request` for each frame's steps
 * and waiting for it; resolves to the steps asked for in all.
 */
export async function drive(playback: Playback, frames: number, wallSeconds: number, request: (steps: number) => Promise<void>): Promise<number> {
  playback.clock.reset();
  let total = 0;
  for (let i = 0; i < frames; i++) {
    const n = playback.simulateFrame(wallSeconds);
    if (n > 0) {
      total += n;
      await request(n);
    }
  }
  return total;
}

/** `1×`, `0.25×`: the speed as shown. */
export function speedLabel(speed: number): string {
  return `${speed}×`;
}

/** What `shortcut` needs of the element a key went to. */
export interface KeyTarget {
  tagName?: string;
  type?: string;
  isContentEditable?: boolean;
  getAttribute?(name: string): string | null;
}

/** Input types where typing goes into the field (`.` in a number, `[` in text). */
const NOT_TEXT = new Set(['checkbox', 'radio', 'button', 'submit', 'reset', 'range', 'color', 'file', 'image']);

/** True where a key types text: text-like inputs, text areas, selects, editable content. */
export function typesText(t: KeyTarget | null): boolean {
  if (!t) return false;
  if (t.isContentEditable) return true;
  const tag = (t.tagName ?? '').toUpperCase();
  if (tag === 'TEXTAREA' || tag === 'SELECT') return true;
  return tag === 'INPUT' && !NOT_TEXT.has((t.type ?? 'text').toLowerCase());
}

/** True where Space already does something: a control that Space presses or toggles, or a text field. */
function spaceIsTaken(t: KeyTarget | null): boolean {
  if (!t) return false;
  if (typesText(t)) return true;
  const tag = (t.tagName ?? '').toUpperCase();
  if (tag === 'BUTTON' || tag === 'INPUT' || tag === 'SUMMARY' || tag === 'A') return true;
  const role = t.getAttribute?.('role');
  return role === 'button' || role === 'checkbox' || role === 'switch' || role === 'menuitem' || role === 'tab' || role === 'option';
}

/**
 * The playback action of a key press, or null: Space pauses and plays, `.` steps,
 * `[` and `]` go slower and faster. None fires while typing in a field, with a
 * modifier held, or (Space) on a control Space already presses.
 */
export function shortcut(key: string, target: KeyTarget | null, modifiers = false): PlaybackAction | null {
  if (modifiers) return null;
  if (key === ' ' || key === 'Spacebar') return spaceIsTaken(target) ? null : 'toggle';
  if (typesText(target)) return null;
  if (key === '.') return 'step';
  if (key === '[') return 'slower';
  if (key === ']') return 'faster';
  return null;
}

/** The page's playback controls (web/index.html). */
export interface PlaybackElements {
  step: HTMLButtonElement;
  slower: HTMLButtonElement;
  faster: HTMLButtonElement;
  speed: HTMLOutputElement | HTMLElement;
}

/** Wires the buttons and the shortcuts; `toggle` pauses or plays (main.ts owns the Pause button). */
export function bindPlaybackControls(playback: Playback, el: PlaybackElements, toggle: () => void, doc: Document = document): void {
  const render = () => {
    el.speed.textContent = speedLabel(playback.speed);
    el.slower.disabled = !playback.canGoSlower;
    el.faster.disabled = !playback.canGoFaster;
  };
  playback.onChange(render);
  render();
  el.step.addEventListener('click', () => playback.step());
  el.slower.addEventListener('click', () => playback.slower());
  el.faster.addEventListener('click', () => playback.faster());
  doc.addEventListener('keydown', (event) => {
    if (event.defaultPrevented) return;
    const action = shortcut(event.key, event.target as KeyTarget | null, event.ctrlKey || event.metaKey || event.altKey);
    // Holding `.` steps on; holding Space must not flicker between pause and play.
    if (action === null || (event.repeat && action === 'toggle')) return;
    event.preventDefault();
    if (action === 'toggle') toggle();
    else if (action === 'step') playback.step();
    else if (action === 'slower') playback.slower();
    else playback.faster();
  });
}
