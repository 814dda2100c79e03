// `window.__evoswim`: what the browser tests and the page benchmarks read and
// drive. Only the test build has it (`vite build --mode test`, written to
// dist-test/); main.ts installs it behind `import.meta.env.MODE === 'test'`, so
// the production bundle (`npm run build`, dist/) carries none of it.
import type { PoolFault } from '../shared/protocol';
import type { ClassroomView } from './classroom';
import type { EvolutionView } from './evolve';
import type { Shown } from './genome-panel';
import type { SettingsView } from './gui';
import type { OfflineView } from './offline';
import type { Showing } from './show';
import type { TrainingView } from './train';

export interface TestHooks {
  steps(): number;
  /** Animation frames drawn so far (what a test waits for to see that nothing moved meanwhile). */
  frames(): number;
  /** New pictures of the scene drawn on the canvas so far (an animation frame may skip one while the GPU is busy). */
  shownFrames(): number;
  /** Fixed steps the scene has shown since the page loaded, over every creature (watch mode's measure). */
  stepsShown(): number;
  /** A frame request to the simulation worker is on its way (steps may still land). */
  inFlight(): boolean;
  com(): number[];
  /** Playback plays (not paused). */
  running(): boolean;
  /** The genome JSON being shown. */
  genome(): string | null;
  /** Where stage-1 evolution stands. */
  evolution(): EvolutionView;
  /** 'swim' (straight) or 'follow' (a path). */
  mode(): 'swim' | 'follow';
  /** What the scene shows (show.ts), without the genome. */
  showing(): { kind: Showing['kind']; stage?: string; note?: string; generation?: number };
  /** The latest target point while following a path, else null. */
  target(): number[] | null;
  /** Centre-of-mass dots drawn so far. */
  trail(): number;
  /** The editor's points. */
  path(): number[][];
  /** The path's start arrow and direction arrows drawn in the scene. */
  pathMarks(): { start: number; direction: number };
  /** The editor's selected point, or -1. */
  selectedPoint(): number;
  /** Where point `i` of the path is drawn on the canvas (client px), with its handle's radius on screen, or null. */
  handle(i: number): { x: number; y: number; radius: number | null } | null;
  /** Where stage-2 training stands. */
  training(): TrainingView;
  /** Playback (playback.ts): the speed, a multiple of real time, and whether paused. */
  playback(): { speed: number; paused: boolean };
  /** Drives `frames` animation frames of `seconds` each through playback at its speed, as if playing; resolves to the steps the worker took. */
  drive(frames: number, seconds: number): Promise<number>;
  /** The classroom's overlays, signal plot and figures (classroom.ts). */
  classroom(): ClassroomView;
  /** Makes pool worker `worker` of a stage's run die or hang on its next batch (the recovery tests). */
  fault(stage: 'evolve' | 'train', worker: number, fault: PoolFault): void;
  /** The creature shown and the page's unrounded figures of it (steps, distance, fitness as `evoswim swim` computes them). */
  measured(): Shown;
  /** The id of the gallery item shown, or null. */
  gallery(): string | null;
  /** The camera's position, [x, y, z], and where it looks. */
  camera(): number[];
  cameraTarget(): number[];
  /** The view is fitted to the path. */
  framed(): boolean;
  /** The settings panel (gui.ts): its values and the core's objection to them, if any. */
  settings(): SettingsView;
  /** The service worker (offline.ts). */
  offline(): OfflineView;
  /** Whether this tab keeps the saved runs. */
  owner(): 'owner' | 'elsewhere' | null;
  /** The error line's text ('' when hidden). */
  error(): string;
  /** Scene drawn with software WebGL (lower resolution). */
  software(): boolean;
}

declare global {
  interface Window {
    /** The test build's hooks (test-hooks.ts); absent from the production page. */
    __evoswim?: TestHooks;
  }
}

export function installTestHooks(hooks: TestHooks): void {
  window.__evoswim = hooks;
}
