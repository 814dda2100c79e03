// The page's wiring: makes each part once and connects them. What the scene
// shows is one state in show.ts; the simulation and its animation loop are
// sim-view.ts; each panel keeps its own state. Nothing here changes after
// start-up: there are no module-level flags.
import { errorText, type PosesMessage } from '../shared/protocol';
import { Classroom } from './classroom';
import { ErrorBar } from './error-bar';
import { EvolvePanel } from './evolve';
import { initExplain } from './explain';
import { FollowPanel } from './follow-panel';
import { fetchShipped } from './gallery';
import { GenomePanel } from './genome-panel';
import { SettingsPanel } from './gui';
import { Notices } from './notices';
import { initOffline } from './offline';
import { RunOwnership } from './ownership';
import { PathEditor } from './path-editor';
import { bindPlaybackControls } from './playback';
import { Roving } from './roving';
import { SwimScene } from './scene';
import { settingsFromQuery, workerCount } from './settings';
import { ShowController } from './show';
import { DT, SimView } from './sim-view';
import { installTestHooks } from './test-hooks';
import { TrainPanel } from './train';
import { element, fmt } from './dom';

const REFERENCE = 'creatures/reference.json';

const ui = {
  canvas: element<HTMLCanvasElement>('scene'),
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
};

const errors = new ErrorBar(element('error'));
const notices = new Notices(element('notices'));
const offline = initOffline(notices);
const ownership = new RunOwnership();
const scene = new SwimScene(ui.canvas);
// The classroom's refresh asks for a frame of no steps; it is only called on later clicks, once `sim` exists.
const classroom = new Classroom(element('classroom'), scene, () => sim.refresh());
const sim = new SimView(scene, () => classroom.wantsOverlay);
const playback = sim.playback;

const editor = new PathEditor(scene, {
  problem: (message) => (message ? errors.show('path', message) : errors.clear('path')),
  changed: (final) => show.pathChanged(final),
  replaced: () => show.pathReplaced(),
  editing: () => scene.setPathShown(true),
});

// The settings panel (lil-gui): its values go into every run, and its water (drag form, physics, heading window) into the creature shown.
const settingsPanel = new SettingsPanel(element('settings'), {
  errors,
  seedInput: element<HTMLInputElement>('evolve-seed'),
  dragChanged: () => show.waterChanged(),
});

const show = new ShowController(sim, scene, editor, {
  errors,
  note: (text) => {
    ui.note.textContent = text;
  },
  water: () => settingsPanel.water(),
});
initExplain(element<HTMLButtonElement>('explain-toggle'), element('explain'));
// The skip link moves the focus to step 1 (its next Tab stop is Evolve) without touching the URL's hash, where share links live.
element('skip').addEventListener('click', (event) => {
  event.preventDefault();
  const step = element('step-evolve');
  step.focus();
  step.scrollIntoView({ block: 'nearest' });
});

function updateHud(time: number, steps: number, distance: number, fitness: number): void {
  ui.time.textContent = fmt(time, 1);
  ui.steps.textContent = String(steps);
  ui.distance.textContent = fmt(distance, 2);
  ui.fitness.textContent = fmt(fitness, 2);
}

function posesStatus(msg: PosesMessage): void {
  if (msg.blewUp) ui.status.textContent = `The simulation blew up at t = ${fmt(msg.time, 2)} s (step ${msg.steps}); press Restart.`;
  else if (msg.follow) ui.status.textContent = `Following the path: ${fmt(100 * msg.follow.progress, 0)}% along, ${fmt(msg.follow.meanDmin, 2)} m from it on average.`;
}

sim.listen({
  loaded: (msg) => {
    classroom.loaded(msg, show.mode === 'follow' ? editor.model.points : null);
    ui.bodyParts.textContent = String(msg.bodyParts);
    ui.status.textContent = '';
    updateHud(0, 0, 0, 0);
    ui.pause.disabled = false;
    ui.restart.disabled = false;
  },
  poses: (msg) => {
    classroom.poses(msg);
    updateHud(msg.time, msg.steps, msg.distance, msg.fitness);
    posesStatus(msg);
  },
  failed: () => {},
});

// Playback: Pause / Play is playback's own state; the button shows it.
const renderPause = () => {
  const label = playback.paused ? 'Play' : 'Pause';
  if (ui.pause.textContent !== label) ui.pause.textContent = label;
  ui.pause.setAttribute('aria-pressed', String(playback.paused));
};
bindPlaybackControls(
  playback,
  { step: element('step'), slower: element('slower'), faster: element('faster'), speed: element('speed') },
  () => playback.setPaused(!playback.paused),
);
playback.onChange(renderPause);
ui.pause.addEventListener('click', () => playback.setPaused(!playback.paused));
ui.restart.addEventListener('click', () => show.restart());
// The playback buttons are one Tab stop; the arrow keys move between them.
new Roving(element('playback'), () => [...element('playback').querySelectorAll('button')], { orientation: 'horizontal' });

const follow = new FollowPanel(errors, show);
const setWorkers = (n: number) => {
  ui.workers.textContent = String(n);
};

const evolution = new EvolvePanel({
  errors,
  show,
  onStepped: (l) => sim.onStepped(l),
  ownership,
  setWorkers,
  extraSettings: () => settingsPanel.evolveExtras(),
  dt: DT,
});

const training = new TrainPanel(
  {
    errors,
    show,
    onStepped: (l) => sim.onStepped(l),
    ownership,
    extraSettings: () => settingsPanel.trainExtras(),
    subject: async () => {
      const path = editor.pathJson();
      if (path === null) throw new Error(editor.model.problem() ?? 'the path cannot be followed');
      const { genome, name } = await follow.chosen();
      return { genome, path, name };
    },
    trained: (genome) => follow.offerTrained(genome),
    showPath: (path) => {
      try {
        editor.loadJson(path);
      } catch (e) {
        errors.show('train', `The saved training's path: ${errorText(e)}`);
      }
    },
    setWorkers,
    dt: DT,
  },
  workerCount(settingsFromQuery(location.search).workers, navigator.hardwareConcurrency),
);

/** No gallery: the reference, else a random creature. */
async function showReference(): Promise<void> {
  let text: string;
  try {
    text = await fetchShipped(REFERENCE);
  } catch (e) {
    if (show.showing.kind === 'starting') show.random(`No ${REFERENCE} (${errorText(e)})`);
    return;
  }
  show.swimFirst(text, `Reference creature (${REFERENCE}).`, { kind: 'shipped', file: REFERENCE });
}

// The gallery, export, import, share links and the follow-camera toggle (genome-panel.ts).
const genomes = new GenomePanel(
  {
    showError: (message) => (message ? errors.show('creature', message) : errors.clear('creature')),
    showShipped: (genome, file, note, initial) => {
      // A creature chosen in the gallery is the one step 2 swims and trains.
      if (!initial) follow.matchShown(file);
      return initial ? show.swimFirst(genome, note, { kind: 'shipped', file }) : show.swim(genome, note, { kind: 'shipped', file });
    },
    showGenome: (genome, note) => {
      follow.matchShown(null);
      return show.swim(genome, note, { kind: 'checked' });
    },
    follow: (genome, note, file) => {
      follow.matchShown(file ?? null);
      void show.follow(genome, note);
    },
    fallback: () => void showReference(),
    mode: () => show.mode,
    pathJson: () => editor.pathJson(),
    pathName: () => editor.model.name,
    drag: () => settingsPanel.dragForm(),
    swimFlags: () => settingsPanel.swimFlags(),
  },
  sim.worker,
  editor,
  scene,
  DT,
);

if (import.meta.env.MODE === 'test') {
  installTestHooks({
    steps: () => sim.steps,
    frames: () => sim.frames,
    stepsShown: () => sim.stepsShown,
    shownFrames: () => scene.shownFrames,
    inFlight: () => sim.inFlight,
    com: () => sim.com,
    running: () => !playback.paused,
    genome: () => show.loaded,
    evolution: () => evolution.view(),
    mode: () => show.mode,
    showing: () => {
      const s = show.showing;
      return { kind: s.kind, ...('stage' in s ? { stage: s.stage } : {}), ...('note' in s ? { note: s.note } : {}), ...('generation' in s ? { generation: s.generation } : {}) };
    },
    target: () => sim.target,
    trail: () => scene.trailDots,
    path: () => editor.model.points,
    pathMarks: () => scene.pathMarks,
    selectedPoint: () => editor.model.selected,
    handle: (i) => {
      const p = editor.model.points[i];
      const at = p ? scene.screenPoint(p) : null;
      return at ? { ...at, radius: scene.handleRadiusPx(i) } : null;
    },
    training: () => training.view(),
    fault: (stage, worker, fault) => (stage === 'evolve' ? evolution.fault(worker, fault) : training.fault(worker, fault)),
    measured: () => genomes.measured(),
    gallery: () => genomes.gallery.current,
    camera: () => scene.camera.position.toArray(),
    cameraTarget: () => scene.controls.target.toArray(),
    framed: () => scene.framed,
    settings: () => settingsPanel.view(),
    playback: () => ({ speed: playback.speed, paused: playback.paused }),
    drive: (frames, seconds) => sim.drive(frames, seconds),
    classroom: () => classroom.view(),
    offline,
    owner: () => ownership.state,
    error: () => errors.text,
    software: () => scene.software,
  });
}

void editor.loadPreset('s-curve');
void genomes.start(); // a share link, else the gallery's creature (else the reference, else a random one)
void evolution.init();
void training.init();
