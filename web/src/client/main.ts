// The page: loads a creature, runs it in the simulation worker in real time and
// draws it. The page owns the clock: once per animation frame it asks the worker
// for the steps owed (one request in flight at a time) and draws the poses,
// interpolated between the last two states.
import { assertNever, errorText, type FromWorker, type PoolFault, type ToWorker, type Vec3 } from '../shared/protocol';
import { Classroom, type ClassroomView } from './classroom';
import { FixedStepClock } from './clock';
import { EvolvePanel, type EvolutionView } from './evolve';
import { initExplain } from './explain';
import { GenomePanel, type Shown } from './genome-panel';
import { SettingsPanel, type SettingsView } from './gui';
import { PathEditor } from './path-editor';
import { bindPlaybackControls, drive, Playback } from './playback';
import { SwimScene } from './scene';
import { settingsFromQuery, workerCount } from './settings';
import { TrainPanel, type TrainingView } from './train';
import { element, fmt } from './dom';

/** Simulated seconds per step, as in the paper and the CLI's default. */
const DT = 0.05;
/** At most this many steps per request: half a second of simulated time. */
const MAX_STEPS_PER_FRAME = 10;
const RANDOM_SEED = 1;
const REFERENCE = 'creatures/reference.json';
/** The trained follower that may ship (made by `evoswim train` on the s-curve); offered when present. */
const SHIPPED_FOLLOWER = 'creatures/s-curve-follower.json';
/** An edited path reloads the follower this long after the last change. */
const PATH_RELOAD_MS = 300;

declare global {
  interface Window {
    /** A hook for the browser tests. */
    __evoswim?: {
      steps(): number;
      com(): number[];
      running(): boolean;
      /** The genome JSON being shown. */
      genome(): string | null;
      /** Where stage-1 evolution stands. */
      evolution(): EvolutionView;
      /** 'swim' (straight) or 'follow' (a path). */
      mode(): 'swim' | 'follow';
      /** The latest target point while following a path, else null. */
      target(): number[] | null;
      /** Centre-of-mass dots drawn so far. */
      trail(): number;
      /** The editor's points. */
      path(): number[][];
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
      /** The camera's position, [x, y, z]. */
      camera(): number[];
      /** The settings panel (gui.ts): its values and the core's objection to them, if any. */
      settings(): SettingsView;
    };
  }
}

const ui = {
  canvas: element<HTMLCanvasElement>('scene'),
  error: element<HTMLParagraphElement>('error'),
  note: element<HTMLParagraphElement>('creature-note'),
  status: element<HTMLParagraphElement>('status'),
  pause: element<HTMLButtonElement>('pause'),
  restart: element<HTMLButtonElement>('restart'),
  time: element('time'),
  steps: element('steps'),
  distance: element('distance'),
  fitness: element('fitness'),
  bodyParts: element('body-parts'),
  workers: element('workers'),
  followCreature: element<HTMLSelectElement>('follow-creature'),
  followStart: element<HTMLButtonElement>('follow-start'),
};

function showError(message: string): void {
  ui.error.textContent = message;
  ui.error.hidden = message === '';
}

const scene = new SwimScene(ui.canvas);
const clock = new FixedStepClock(DT, MAX_STEPS_PER_FRAME);
/** Pause, single steps, slow motion and fast forward: how many fixed steps each frame asks for (playback.ts). */
const playback = new Playback(clock);
const worker = new Worker(new URL('../worker/sim.worker.ts', import.meta.url), { type: 'module', name: 'sim' });

const state = {
  /** The genome JSON being shown (what Restart reloads). */
  genome: null as string | null,
  /** Set while a load is on its way: `poses` of the previous creature are dropped. */
  loading: true,
  /** Whether the reference is being loaded (a failure then falls back to a random creature). */
  loadingReference: false,
  /** The shipped file being loaded (named when it fails). */
  shippedFile: REFERENCE as string,
  /** An evolved champion is shown: the reference, fetched late, does not replace it. */
  showingChampion: false,
  inFlight: false,
  running: true,
  blewUp: false,
  prev: new Float32Array(0) as Float32Array,
  curr: new Float32Array(0) as Float32Array,
  com: [0, 0, 0] as Vec3,
  steps: 0,
  mode: 'swim' as 'swim' | 'follow',
  /** While following: the genome on the path (what a path edit reloads). */
  followGenome: null as string | null,
  followNote: '',
  target: null as number[] | null,
  /** The champion of the last training in this page. */
  trained: null as string | null,
};

function send(msg: ToWorker): void {
  worker.postMessage(msg);
}

// The settings panel (lil-gui): its values go into every run, and its water (drag form, physics, heading window) into the creature shown.
const settingsPanel = new SettingsPanel(element('settings'), {
  showError,
  currentError: () => (ui.error.hidden ? '' : (ui.error.textContent ?? '')),
  seedInput: element<HTMLInputElement>('evolve-seed'),
  dragChanged: () => {
    if (state.genome === null || state.loading) return;
    if (state.mode === 'follow' && state.followGenome !== null) followPath(state.followGenome, state.followNote);
    else beginLoad({ type: 'load', genome: state.genome, dt: DT });
  },
});
initExplain(element<HTMLButtonElement>('explain-toggle'), element('explain'));

function beginLoad(msg: ToWorker & { type: 'load' | 'load-random' | 'follow' }): void {
  state.mode = msg.type === 'follow' ? 'follow' : 'swim';
  // The path is drawn while following it or editing it, not over a straight swimmer.
  scene.setPathShown(msg.type === 'follow');
  if (msg.type !== 'follow') state.followGenome = null;
  state.target = null;
  scene.setTarget(null);
  scene.clearTrail();
  state.loading = true;
  state.inFlight = false;
  state.blewUp = false;
  state.steps = 0;
  playback.reset();
  ui.status.textContent = '';
  const w = settingsPanel.water();
  send(msg.type === 'follow' ? { ...msg, drag: w.drag, physics: w.physics } : { ...msg, ...w });
}

function loadRandom(reason: string): void {
  ui.note.textContent = `${reason}: showing a random creature (seed ${RANDOM_SEED}).`;
  state.loadingReference = false;
  beginLoad({ type: 'load-random', seed: RANDOM_SEED, dt: DT });
}

async function loadReference(): Promise<void> {
  const url = new URL(REFERENCE, new URL(import.meta.env.BASE_URL, document.baseURI));
  let text: string;
  try {
    const res = await fetch(url);
    if (!res.ok) throw new Error(`HTTP ${res.status}`);
    if ((res.headers.get('content-type') ?? '').includes('text/html')) throw new Error('not found');
    text = await res.text();
  } catch (e) {
    if (!state.showingChampion) loadRandom(`No ${REFERENCE} (${errorText(e)})`);
    return;
  }
  if (state.showingChampion) return;
  ui.note.textContent = `Reference creature (${REFERENCE}).`;
  state.shippedFile = REFERENCE;
  state.loadingReference = true;
  beginLoad({ type: 'load', genome: text, dt: DT });
}

/** A shipped creature (the gallery's), swimming straight; `initial`: not over one chosen meanwhile. */
function showShipped(genome: string, file: string, note: string, initial: boolean): void {
  if (initial && state.showingChampion) return;
  if (!initial) state.showingChampion = true; // chosen: nothing fetched late replaces it
  ui.note.textContent = note;
  state.shippedFile = file;
  state.loadingReference = true; // a failed load names the file and swims a random creature
  beginLoad({ type: 'load', genome, dt: DT });
}

/** A genome from a file or a link, already checked by the schema and the wasm core, swimming straight. */
function showGenome(genome: string, note: string): void {
  state.showingChampion = true;
  state.loadingReference = false;
  ui.note.textContent = note;
  beginLoad({ type: 'load', genome, dt: DT });
}

function updateHud(time: number, steps: number, distance: number, fitness: number): void {
  ui.time.textContent = fmt(time, 1);
  ui.steps.textContent = String(steps);
  ui.distance.textContent = fmt(distance, 2);
  ui.fitness.textContent = fmt(fitness, 2);
}

function onMessage(msg: FromWorker): void {
  switch (msg.type) {
    case 'loaded':
      state.loading = false;
      state.loadingReference = false;
      state.genome = msg.genome;
      state.prev = msg.poses;
      state.curr = msg.poses;
      state.com = msg.com;
      scene.setCreature(msg.shapes, msg.centralBody, msg.poses, msg.com);
      state.target = msg.target ? [...msg.target] : null;
      scene.setTarget(msg.target);
      classroom.loaded(msg, state.mode === 'follow' ? editor.model.points : null);
      ui.bodyParts.textContent = String(msg.bodyParts);
      updateHud(0, 0, 0, 0);
      ui.pause.disabled = false;
      ui.restart.disabled = false;
      return;
    case 'poses':
      if (state.loading) return; // the previous creature's, answered before the load
      state.inFlight = false;
      state.prev = state.curr;
      state.curr = msg.poses;
      state.com = msg.com;
      state.steps = msg.steps;
      if (msg.target) {
        state.target = [...msg.target];
        scene.setTarget(msg.target);
      }
      if (msg.trail) scene.addTrail(msg.trail);
      classroom.poses(msg);
      posesArrived();
      updateHud(msg.time, msg.steps, msg.distance, msg.fitness);
      if (msg.follow && !msg.blewUp) ui.status.textContent = `Following the path: ${fmt(100 * msg.follow.progress, 0)}% along, ${fmt(msg.follow.meanDmin, 2)} m from it on average.`;
      if (msg.blewUp && !state.blewUp) {
        state.blewUp = true;
        state.prev = state.curr;
        ui.status.textContent = `The simulation blew up at t = ${fmt(msg.time, 2)} s (step ${msg.steps}); press Restart.`;
      }
      return;
    case 'error':
      state.inFlight = false;
      if (state.loadingReference) {
        showError(`${state.shippedFile}: ${msg.message}`);
        loadRandom(`Could not load ${state.shippedFile}`);
      } else {
        showError(msg.message);
        // A failed step: hold still rather than fail again every frame (Play retries).
        if (!state.loading) setRunning(false);
      }
      return;
    default:
      assertNever(msg);
  }
}

worker.onmessage = (event: MessageEvent<FromWorker>) => onMessage(event.data);
worker.onerror = (event) => {
  event.preventDefault();
  showError(`The simulation worker failed: ${event.message || 'could not start'}`);
};
worker.onmessageerror = () => showError('The simulation worker sent a message that could not be read');

function setRunning(running: boolean): void {
  state.running = running;
  playback.setPaused(!running);
  ui.pause.textContent = running ? 'Pause' : 'Play';
  ui.pause.setAttribute('aria-pressed', String(!running));
}

ui.pause.addEventListener('click', () => setRunning(!state.running));
ui.restart.addEventListener('click', () => {
  if (state.genome === null) return;
  showError('');
  if (state.mode === 'follow' && state.followGenome !== null) followPath(state.followGenome, state.followNote);
  else beginLoad({ type: 'load', genome: state.genome, dt: DT });
});

/** Sets `genome` on the editor's path in the scene; false (with the reason shown) when the path cannot be followed. */
function followPath(genome: string, note: string): boolean {
  const path = editor.pathJson();
  if (path === null) {
    showError(editor.model.problem() ?? 'The path cannot be followed');
    return false;
  }
  state.showingChampion = true; // the reference, fetched late, does not replace it
  state.loadingReference = false;
  ui.note.textContent = note;
  beginLoad({ type: 'follow', genome, path });
  state.followGenome = genome;
  state.followNote = note;
  return true;
}

function assetUrl(path: string): URL {
  return new URL(path, new URL(import.meta.env.BASE_URL, document.baseURI));
}

/** A shipped file's text; throws one line (a missing file is served as the page by some servers). */
async function fetchText(path: string): Promise<string> {
  const res = await fetch(assetUrl(path));
  if (!res.ok) throw new Error(`${path}: HTTP ${res.status}`);
  if ((res.headers.get('content-type') ?? '').includes('text/html')) throw new Error(`${path}: not found`);
  return res.text();
}

/** The creature chosen for following and training, as genome JSON and a name. */
async function chosenCreature(): Promise<{ genome: string; name: string }> {
  const v = ui.followCreature.value;
  const label = ui.followCreature.selectedOptions[0]?.textContent ?? v;
  if (v === 'shown') {
    if (state.genome === null) throw new Error('no creature is shown yet');
    return { genome: state.genome, name: 'the creature shown' };
  }
  if (v === 'trained') {
    if (state.trained === null) throw new Error('nothing has been trained in this page yet');
    return { genome: state.trained, name: 'the creature trained here' };
  }
  try {
    return { genome: await fetchText(v), name: label };
  } catch (e) {
    // Offered before it ships: say so rather than fail obscurely.
    if (v === SHIPPED_FOLLOWER) throw new Error(`${SHIPPED_FOLLOWER} is not shipped with this build yet; train one here instead`);
    throw e;
  }
}

async function followChosen(): Promise<void> {
  try {
    const { genome, name } = await chosenCreature();
    showError('');
    followPath(genome, `${name} following the path.`);
  } catch (e) {
    showError(`Follow: ${errorText(e)}`);
  }
}

let pathTimer: ReturnType<typeof setTimeout> | null = null;
const editor = new PathEditor(scene, {
  showError,
  changed: (final) => {
    if (!final || state.mode !== 'follow' || state.followGenome === null) return;
    if (pathTimer !== null) clearTimeout(pathTimer);
    pathTimer = setTimeout(() => {
      pathTimer = null;
      if (state.mode === 'follow' && state.followGenome !== null && editor.model.problem() === null) followPath(state.followGenome, state.followNote);
    }, PATH_RELOAD_MS);
  },
});

// Working in the path editor shows the path being edited.
for (const type of ['focusin', 'pointerdown', 'input', 'change']) document.getElementById('path-editor')?.addEventListener(type, () => scene.setPathShown(true));
ui.followStart.addEventListener('click', () => void followChosen());
ui.followCreature.addEventListener('change', () => {
  if (state.mode === 'follow') void followChosen();
});

function offerTrained(genome: string): void {
  state.trained = genome;
  let option = ui.followCreature.querySelector<HTMLOptionElement>('option[value="trained"]');
  if (!option) {
    option = document.createElement('option');
    option.value = 'trained';
    option.textContent = 'trained here (best brain)';
    ui.followCreature.insertBefore(option, ui.followCreature.firstChild);
  }
  ui.followCreature.value = 'trained';
  if (state.mode === 'follow') state.followGenome = genome;
}

/** Asks the worker for `steps` fixed steps (with the overlay buffer while the classroom panel shows something that needs it). */
function requestSteps(steps: number): void {
  state.inFlight = true;
  send({ type: 'frame', steps, ...(classroom.wantsOverlay ? { overlay: true } : {}) });
}

/** Set while a test drives frames (`__evoswim.drive`): the animation loop asks for no steps of its own. */
let driving = false;
let posesWaiter: (() => void) | null = null;
function posesArrived(): void {
  const w = posesWaiter;
  posesWaiter = null;
  w?.();
}

let last = performance.now();
function animate(now: number): void {
  const seconds = (now - last) / 1000;
  last = now;
  const live = !state.loading && !state.blewUp;
  playback.tick(seconds, live && !driving);
  if (live && !driving && !state.inFlight) {
    const steps = playback.take();
    if (steps > 0) requestSteps(steps);
  }
  scene.showPoses(state.prev, state.curr, state.blewUp ? 1 : playback.alpha());
  scene.follow(state.com, seconds);
  scene.render();
  requestAnimationFrame(animate);
}
requestAnimationFrame(animate);

const setWorkers = (n: number) => {
  ui.workers.textContent = String(n);
};

const panel = new EvolvePanel({
  showError,
  showChampion: (genome, note) => {
    if (state.mode === 'follow' && training.view().phase === 'running') return; // training owns the scene
    state.showingChampion = true;
    state.loadingReference = false;
    ui.note.textContent = note;
    beginLoad({ type: 'load', genome, dt: DT });
  },
  setWorkers,
  extraSettings: () => settingsPanel.evolveExtras(),
});

const training = new TrainPanel(
  {
    showError,
    extraSettings: () => settingsPanel.trainExtras(),
    subject: async () => {
      const path = editor.pathJson();
      if (path === null) throw new Error(editor.model.problem() ?? 'the path cannot be followed');
      const { genome, name } = await chosenCreature();
      return { genome, path, name };
    },
    follow: (genome, note) => {
      followPath(genome, note);
    },
    trained: offerTrained,
    showPath: (path) => {
      try {
        editor.loadJson(path);
      } catch (e) {
        showError(`The saved training's path: ${errorText(e)}`);
      }
    },
    setWorkers,
  },
  workerCount(settingsFromQuery(location.search).workers, navigator.hardwareConcurrency),
);

// The gallery, export, import, share links and the follow-camera toggle (genome-panel.ts).
const genomes = new GenomePanel(
  {
    showError,
    showShipped,
    showGenome,
    follow: (genome, note) => void followPath(genome, note),
    fallback: () => void loadReference(),
    mode: () => state.mode,
    pathJson: () => editor.pathJson(),
    pathName: () => editor.model.name,
    drag: () => settingsPanel.dragForm(),
    swimFlags: () => settingsPanel.swimFlags(),
  },
  worker,
  editor,
  scene,
  DT,
);

// The classroom: playback controls and shortcuts, and the "Look inside" panel.
bindPlaybackControls(
  playback,
  { step: element('step'), slower: element('slower'), faster: element('faster'), speed: element('speed') },
  () => setRunning(!state.running),
);
playback.onChange(() => {
  if (state.running === playback.paused) setRunning(!playback.paused);
});
const classroom = new Classroom(element('classroom'), scene, () => {
  if (!state.inFlight && !state.loading && !driving) requestSteps(0);
});

window.__evoswim = {
  steps: () => state.steps,
  com: () => [...state.com],
  running: () => state.running,
  genome: () => state.genome,
  evolution: () => panel.view(),
  mode: () => state.mode,
  target: () => (state.target ? [...state.target] : null),
  trail: () => scene.trailDots,
  path: () => editor.model.points,
  training: () => training.view(),
  fault: (stage, worker, fault) => (stage === 'evolve' ? panel.fault(worker, fault) : training.fault(worker, fault)),
  measured: () => genomes.measured(),
  gallery: () => genomes.gallery.current,
  camera: () => scene.camera.position.toArray(),
  settings: () => settingsPanel.view(),
  playback: () => ({ speed: playback.speed, paused: playback.paused }),
  drive: async (frames, seconds) => {
    if (driving) throw new Error('already driving');
    driving = true;
    try {
      // Let a request of the animation loop land first.
      while (state.inFlight) await new Promise<void>((done) => (posesWaiter = done));
      const start = state.steps;
      await drive(playback, frames, seconds, (n) => {
        const landed = new Promise<void>((done) => (posesWaiter = done));
        requestSteps(n);
        return landed;
      });
      return state.steps - start;
    } finally {
      driving = false;
    }
  },
  classroom: () => classroom.view(),
};

void editor.loadPreset('s-curve');

void genomes.start(); // a share link, else the gallery's creature (else the reference, else a random one)
void panel.init();
void training.init();
