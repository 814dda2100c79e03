// The settings panel, drawn with lil-gui: Table 1's ranges for new creatures,
// the GA's rates (section 8) and mutation rates, the drag form (equations 6 to
// 8: consistent or as printed), equation 11's k1 k2 k3, and the run's seed
// (the stage-1 form's, kept in step both ways). "Reset to the paper's values"
// puts every value back.
//
// The values go into every run started after a change: stage 1's settings JSON
// (`evolveExtras`, the coordinator's `new Evolution`), stage 2's (`trainExtras`,
// `new Training`), and the water of the creature shown (`dragForm`). Every change
// is checked by sim-core itself (the wasm module, loaded on the first change),
// and a problem is shown in the page's error line, one line naming the field;
// runs then refuse to start with the same line. The values persist in
// localStorage and can be set in the URL (gui-model.ts names the parameters).
import GUI, { type Controller } from 'lil-gui';
import { errorText } from '../shared/protocol';
import type { ErrorSink } from './error-bar';
import {
  BREEDING_KEYS,
  copySettings,
  evolveExtras,
  isPaper,
  K_KEYS,
  K_PANEL_MAX,
  MUTATION_KEYS,
  PAPER,
  PHYSICS_CAPS,
  PHYSICS_KEYS,
  queryParams,
  RANGE_CAPS,
  RANGE_KEYS,
  settingsFromQuery,
  settingsFromStored,
  STORAGE_KEY,
  storedText,
  trainExtras,
  swimFlags,
  water,
  breedingShares,
  type DragForm,
  type GuiSettings,
  type Mutation,
  type Ranges,
} from './gui-model';

export interface SettingsHost {
  /** The page's error line: the panel's problems are filed under 'settings', the URL's under 'settings-url'. */
  errors: ErrorSink;
  /** The stage-1 form's seed input (the panel's seed is the same value). */
  seedInput: HTMLInputElement;
  /** The drag form changed: the creature shown swims again in the new water. */
  dragChanged(form: DragForm): void;
}

/** What the tests read (`window.__evoswim.settings()`). */
export interface SettingsView {
  settings: GuiSettings;
  seed: number;
  /** Every value is the paper's. */
  paper: boolean;
  /** The core's objection to the values, or null; `checked` false while a check is on its way. */
  problem: string | null;
  checked: boolean;
}

const NAMES: Record<keyof Mutation | keyof Ranges | 'elite_fraction' | 'copy_rate' | 'crossover_rate' | 'graft_rate' | 'random_rate' | 'fitter_probability', string> = {
  elite_fraction: 'elite fraction',
  copy_rate: 'copy rate',
  crossover_rate: 'crossover rate',
  graft_rate: 'graft rate',
  random_rate: 'random rate',
  fitter_probability: 'copy takes the fitter',
  parameters_per_genotype: 'numbers nudged per child',
  step: 'nudge size (of the range)',
  add_node: 'add a node',
  drop_node: 'drop a node',
  add_edge: 'add an edge',
  drop_edge: 'drop an edge',
  recursion: 'change a recursion limit',
  dof_count: 'add or drop a DOF',
  point_count: 'add or drop a control point',
  body_parts: 'body parts',
  length: 'length',
  radius: 'radius',
  theta: 'θ',
  phi: 'φ',
  delta: 'δ',
  cycle_duration: 'cycle duration D',
  control_points: 'control points',
  dofs: 'DOF per joint',
  scale: 'child scale',
};

const TITLE = "Settings (the paper's, unless changed)";

/** Waits this long after the last change before asking the core. */
const CHECK_DELAY_MS = 120;

type Checker = { evolve(json: string): string; train(json: string): string };

/** The wasm module in the page's own thread, loaded once, for the checks. */
let checker: Promise<Checker> | null = null;
function loadChecker(): Promise<Checker> {
  checker ??= import('../wasm').then(async (w) => {
    await w.initWeb();
    return { evolve: w.checkEvolveSettingsJson, train: w.checkTrainSettingsJson };
  });
  return checker;
}

function mark(c: Controller, testid: string): Controller {
  c.domElement.dataset.testid = testid;
  return c;
}

export class SettingsPanel {
  readonly #host: SettingsHost;
  readonly #gui: GUI;
  #s: GuiSettings;
  /** lil-gui edits flat numbers: ranges as `<name>_min` / `<name>_max`. */
  readonly #flat: Record<string, number> = {};
  readonly #seed: { seed: number };
  readonly #shares = { shares: '' };
  #sharesControl: Controller | null = null;
  #problem: string | null = null;
  #checked = true;
  #timer: ReturnType<typeof setTimeout> | null = null;
  #checks = 0;
  readonly #controllers: Controller[] = [];

  constructor(container: HTMLElement, host: SettingsHost, search: string = location.search) {
    this.#host = host;
    let stored: string | null = null;
    try {
      stored = localStorage.getItem(STORAGE_KEY);
    } catch {
      // no storage (a private window): the values last as long as the page
    }
    const query = settingsFromQuery(search, settingsFromStored(stored));
    this.#s = query.settings;
    const input = host.seedInput;
    this.#seed = {
      get seed(): number {
        const n = Number(input.value);
        return Number.isFinite(n) ? n : 0;
      },
      set seed(v: number) {
        input.value = String(v);
        input.dispatchEvent(new Event('input', { bubbles: true }));
      },
    };
    this.#gui = new GUI({ container, title: TITLE });
    this.#build();
    this.#sync();
    // Not the panel's own message: a later check does not clear it.
    if (query.errors.length) host.errors.show('settings-url', query.errors.join('; '));
    // A value from the URL or storage is checked at once; the paper's need no check.
    if (!isPaper(this.#s)) this.#schedule();
  }

  /** A copy of the panel's values. */
  settings(): GuiSettings {
    return copySettings(this.#s);
  }

  /** sim-core `EvolveSettings` fields for the next stage-1 run. */
  evolveExtras(): ReturnType<typeof evolveExtras> {
    return evolveExtras(this.#s);
  }

  /** sim-core `TrainSettings` fields for the next stage-2 run. */
  trainExtras(): ReturnType<typeof trainExtras> {
    return trainExtras(this.#s);
  }

  dragForm(): DragForm {
    return this.#s.drag_form;
  }

  /** `evoswim swim` flags for the creature shown in this water. */
  swimFlags(): string {
    return swimFlags(this.#s);
  }

  /** The water of the creature shown: drag form, physics and heading window (gui-model `water`). */
  water(): ReturnType<typeof water> {
    return water(this.#s);
  }

  view(): SettingsView {
    return { settings: this.settings(), seed: this.#seed.seed, paper: isPaper(this.#s), problem: this.#problem, checked: this.#checked };
  }

  /** Every value back to the paper's (the seed, population, generations and steps stay). */
  reset(): void {
    this.#assign(PAPER);
  }

  /** Sets values as the panel's controls would. */
  set(patch: Partial<GuiSettings>): void {
    this.#assign({ ...this.#s, ...patch });
  }

  /** Takes `next`'s values into the panel's own object (the controls stay bound to it). */
  #assign(next: Readonly<GuiSettings>): void {
    const waterWas = JSON.stringify(water(this.#s));
    const n = copySettings(next);
    const { mutation, ranges, ...flat } = n;
    Object.assign(this.#s, flat);
    Object.assign(this.#s.mutation, mutation);
    Object.assign(this.#s.ranges, ranges);
    this.#changed(waterWas !== JSON.stringify(water(this.#s)));
  }

  #build(): void {
    const gui = this.#gui;
    const s = this.#s;
    gui.domElement.dataset.testid = 'settings-gui';

    mark(gui.add(this.#seed, 'seed', 0, undefined, 1).name('seed (stage 1)'), 'settings-seed').listen();

    const ga = gui.addFolder('Genetic algorithm (section 8)');
    for (const k of ['elite_fraction', ...BREEDING_KEYS, 'fitter_probability'] as const) {
      this.#keep(mark(ga.add(s, k, 0, 1, 0.01).name(NAMES[k]), `settings-${k}`)).onChange(() => this.#changed(false));
    }
    this.#sharesControl = mark(ga.add(this.#shares, 'shares').name('children are'), 'settings-shares').disable();

    const mutation = gui.addFolder('Mutation (Sims 1994)');
    for (const k of MUTATION_KEYS) {
      const max = k === 'parameters_per_genotype' ? 20 : 1;
      const step = k === 'parameters_per_genotype' ? 0.1 : 0.01;
      this.#keep(mark(mutation.add(s.mutation, k, 0, max, step).name(NAMES[k]), `settings-mutation-${k}`)).onChange(() => this.#changed(false));
    }
    mutation.close();

    const ranges = gui.addFolder('New creatures: Table 1 ranges');
    for (const k of RANGE_KEYS) {
      const { cap, step, unit } = RANGE_CAPS[k];
      const label = `${NAMES[k]}${unit ? ` (${unit})` : ''}`;
      for (const end of ['min', 'max'] as const) {
        const key = `${k}_${end}`;
        this.#flat[key] = s.ranges[k][end === 'min' ? 0 : 1];
        this.#keep(mark(ranges.add(this.#flat, key, cap[0], cap[1], step).name(`${label} ${end}`), `settings-ranges-${k}-${end}`)).onChange(() => {
          const v = this.#flat[key] ?? 0;
          this.#s.ranges[k][end === 'min' ? 0 : 1] = v;
          this.#changed(false);
        });
      }
    }
    ranges.close();

    const water = gui.addFolder('Water (equations 2 to 9)');
    this.#keep(
      mark(water.add(s, 'drag_form', { 'consistent (l³, ours)': 'consistent', 'as printed (l²)': 'printed' }).name('hemisphere torque'), 'settings-drag_form'),
    ).onChange(() => this.#changed(true));

    // The physics step: why it matters is in "How it works"; the paper's coarse
    // step is here so a class can see the same creature both ways.
    const physics = gui.addFolder('Physics: the step under each 0.05 s');
    this.#keep(
      mark(
        physics.add(s, 'physics', { 'converged (error-controlled steps)': 'adaptive', "the paper's coarse step (one per 0.05 s)": 'paper' }).name('physics'),
        'settings-physics',
      ),
    ).onChange(() => this.#changed(true));
    const physicsNames = { muscle_stress: 'muscle peak stress (Pa)', muscle_time: 'muscle time constant (s)', heading_window: 'eq. 10 heading window (s)' };
    for (const k of PHYSICS_KEYS) {
      const { cap, step } = PHYSICS_CAPS[k];
      this.#keep(mark(physics.add(s, k, cap[0], cap[1], step).name(physicsNames[k]), `settings-${k}`)).onChange(() => this.#changed(true));
    }

    const follow = gui.addFolder('Path following: equation 11');
    const kNames = { k1: 'k1 × distance to path', k2: 'k2 × speed along it', k3: 'k3 × acceleration to target' };
    for (const k of K_KEYS) {
      this.#keep(mark(follow.add(s, k, 0, K_PANEL_MAX, 0.01).name(kNames[k]), `settings-${k}`)).onChange(() => this.#changed(false));
    }

    const actions = { reset: () => this.reset(), download: () => this.#download(), link: () => void this.#copyLink() };
    mark(gui.add(actions, 'reset').name("Reset to the paper's values"), 'settings-reset');
    mark(gui.add(actions, 'download').name('Download settings (for evoswim evolve --settings)'), 'settings-download');
    mark(gui.add(actions, 'link').name('Copy a link with these settings'), 'settings-link');
  }

  #keep(c: Controller): Controller {
    this.#controllers.push(c);
    return c;
  }

  /** Points every control at the current values and redraws them. */
  #sync(): void {
    const s = this.#s;
    for (const k of RANGE_KEYS) {
      this.#flat[`${k}_min`] = s.ranges[k][0];
      this.#flat[`${k}_max`] = s.ranges[k][1];
    }
    for (const c of this.#controllers) c.updateDisplay();
    const shares = breedingShares(s);
    this.#shares.shares = shares
      ? `${pct(shares.copy_rate)} copies, ${pct(shares.crossover_rate)} crossovers, ${pct(shares.graft_rate)} grafts, ${pct(shares.random_rate)} random`
      : 'no breeding: every rate is 0';
    this.#sharesControl?.updateDisplay();
  }

  #changed(drag: boolean): void {
    this.#sync();
    try {
      localStorage.setItem(STORAGE_KEY, storedText(this.#s));
    } catch {
      // not stored: the values last as long as the page
    }
    if (drag) this.#host.dragChanged(this.#s.drag_form);
    this.#schedule();
  }

  #schedule(): void {
    this.#checked = false;
    if (this.#timer !== null) clearTimeout(this.#timer);
    this.#timer = setTimeout(() => {
      this.#timer = null;
      void this.#check();
    }, CHECK_DELAY_MS);
  }

  /** Asks the core whether the values make a run; shows its objection, or clears the last one. */
  async #check(): Promise<void> {
    const id = ++this.#checks;
    const evolveJson = JSON.stringify({ seed: this.#seed.seed, ...this.evolveExtras() });
    const trainJson = JSON.stringify(this.trainExtras());
    let problem: string | null = null;
    try {
      const c = await loadChecker();
      try {
        c.evolve(evolveJson);
        c.train(trainJson);
      } catch (e) {
        problem = errorText(e);
      }
    } catch (e) {
      problem = null; // cannot check here: the run's own check still refuses bad values
      this.#show(`Settings cannot be checked in this page (${errorText(e)}); runs still check them`);
    }
    if (id !== this.#checks) return; // a newer check is on its way
    this.#problem = problem;
    this.#checked = true;
    if (problem !== null) this.#show(`Settings: ${problem}`);
    else this.#clear();
  }

  #show(message: string): void {
    this.#host.errors.show('settings', message);
  }

  /** Withdraws the panel's message, if it has one standing. */
  #clear(): void {
    this.#host.errors.clear('settings');
  }

  /** The stage-1 form's other whole numbers and its phase shift box, as far as they read well. */
  #form(): Record<string, number | boolean> {
    const out: Record<string, number | boolean> = {};
    for (const k of ['population', 'generations', 'steps'] as const) {
      const el = document.getElementById(`evolve-${k}`) as HTMLInputElement | null;
      const n = el ? Number(el.value) : NaN;
      if (Number.isSafeInteger(n) && n > 0) out[k] = n;
    }
    const phase = document.getElementById('evolve-phase-shift') as HTMLInputElement | null;
    if (phase) out.phase_shift = phase.checked;
    return out;
  }

  /** A file of sim-core `EvolveSettings` for `evoswim evolve --settings FILE`: the same run as Evolve here. */
  #download(): void {
    const json = JSON.stringify({ seed: this.#seed.seed, ...this.#form(), ...this.evolveExtras() }, null, 2) + '\n';
    const a = document.createElement('a');
    a.href = URL.createObjectURL(new Blob([json], { type: 'application/json' }));
    a.download = 'evoswim-settings.json';
    a.click();
    setTimeout(() => URL.revokeObjectURL(a.href), 10_000);
  }

  /** A link to this page with these settings in its query (the form's other settings kept). */
  linkUrl(): string {
    const url = new URL(location.href);
    for (const k of [...url.searchParams.keys()]) {
      if (k.startsWith('ranges.') || k.startsWith('mutation.') || k === 'drag_form' || (K_KEYS as readonly string[]).includes(k) || k in PAPER) url.searchParams.delete(k);
    }
    for (const [k, v] of Object.entries(queryParams(this.#s))) url.searchParams.set(k, v);
    url.searchParams.set('seed', String(this.#seed.seed));
    return url.toString();
  }

  async #copyLink(): Promise<void> {
    const link = this.linkUrl();
    try {
      await navigator.clipboard.writeText(link);
      this.#gui.title('Settings: link copied');
    } catch {
      // No clipboard (an insecure page): show it to copy by hand.
      window.prompt('A link with these settings:', link);
    }
    setTimeout(() => this.#gui.title(TITLE), 2500);
  }
}

function pct(x: number): string {
  return `${Math.round(100 * x)}%`;
}
