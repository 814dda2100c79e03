// The creature strip under the header: the gallery, and the genome in and out of
// the page: Export (the genome with what the page measured in its provenance),
// Import (a file, checked by the schema, then by the wasm core), Share link (the
// genome, and the path when following, in the URL's hash), and the follow-camera
// toggle. It also decides what the page shows first: a share link in the hash,
// else `?creature=<id>`, else the gallery's default.
import { errorText, type FromWorker } from '../shared/protocol';
import { GenomeChecker } from './checker';
import { GalleryPanel, clearShareHash, type ShowHost } from './gallery';
import { originOf, provenanceOf } from './gallery-model';
import { checkFileSize, checkGenomeText, checkPathText, exportGenome, fileSlug, finiteOrNull, type Measured } from './genome-file';
import type { PathEditor } from './path-editor';
import type { SwimScene } from './scene';
import { MAX_HASH_CHARS, decodeShare, encodeShare, isShareHash } from './share';
import { element } from './dom';

export interface PanelHost extends ShowHost {
  /** 'follow' while a creature swims a path. */
  mode(): 'swim' | 'follow';
  /** The editor's path JSON (null when it cannot be followed). */
  pathJson(): string | null;
  /** The editor's path name (a preset's), or null once edited. */
  pathName(): string | null;
  /** The water's hemisphere torque the creature shown swims in (the settings panel's). */
  drag(): 'consistent' | 'printed';
  /** `evoswim swim` flags for the water the creature swims in ('' for the defaults). */
  swimFlags(): string;
}

/** What the page shows and has measured: the numbers of the last `poses`, unrounded. */
export interface Shown extends Measured {
  genome: string | null;
  time: number;
}

/** A short description of where a genome came from, for notes. */
function describe(genome: string): string {
  const o = originOf(provenanceOf(genome), null);
  const seed = o.seed === null ? '' : `, seed ${o.seed}`;
  return o.madeBy ? `${o.how}${seed}` : 'no record of how it was made';
}

export class GenomePanel {
  readonly gallery: GalleryPanel;
  readonly #host: PanelHost;
  readonly #editor: PathEditor;
  readonly #dt: number;
  readonly #checker = new GenomeChecker();
  readonly #ui = {
    exportButton: element<HTMLButtonElement>('export-genome'),
    importInput: element<HTMLInputElement>('import-genome'),
    shareButton: element<HTMLButtonElement>('share-link'),
    shareBox: element<HTMLDivElement>('share-box'),
    shareUrl: element<HTMLInputElement>('share-link-url'),
    status: element<HTMLParagraphElement>('genome-status'),
    followCamera: element<HTMLInputElement>('follow-camera'),
  };
  #shown: Shown;
  /** Where genomes shown came from ("file: x.json", "share link"), by their text. */
  readonly #sources = new Map<string, string>();

  constructor(host: PanelHost, worker: Worker, editor: PathEditor, scene: SwimScene, dt: number) {
    this.#host = host;
    this.#editor = editor;
    this.#dt = dt;
    this.#shown = this.#fresh(null, 'swim');
    this.gallery = new GalleryPanel(host, editor, element('gallery'));
    // Listens beside the page's own handler: what was loaded, and the numbers as they come.
    worker.addEventListener('message', (event: MessageEvent<FromWorker>) => this.#observe(event.data));
    const ui = this.#ui;
    ui.exportButton.addEventListener('click', () => this.#export());
    ui.importInput.addEventListener('change', () => void this.#import());
    ui.shareButton.addEventListener('click', () => void this.#share());
    ui.followCamera.addEventListener('change', () => {
      scene.followCamera = ui.followCamera.checked;
      // Ticked: follow the creature now, even when the view was fitted to the path.
      if (ui.followCamera.checked) scene.unframe();
    });
    scene.followCamera = ui.followCamera.checked;
    // A link pasted into the address bar of the open page changes only the hash.
    window.addEventListener('hashchange', () => {
      if (isShareHash(location.hash)) void this.#openShare(location.hash, false);
    });
  }

  /** The first creature: a share link in the hash, else the gallery's choice; and the gallery listed either way. */
  async start(): Promise<void> {
    const listed = this.gallery.init().then((ok) => {
      // A creature loaded before the list was read is marked now, if it is one of them.
      if (this.#shown.genome !== null) this.gallery.shown(this.#shown.genome);
      return ok;
    });
    if (isShareHash(location.hash)) {
      const ok = await this.#openShare(location.hash, true);
      const hasGallery = await listed;
      if (ok) return;
      await this.#showDefault(hasGallery);
      return;
    }
    await this.#showDefault(await listed);
  }

  /** The creature shown and what the page measured of it (unrounded; NaN never, null-free). */
  measured(): Shown {
    return { ...this.#shown };
  }

  async #showDefault(hasGallery: boolean): Promise<void> {
    const id = hasGallery ? this.gallery.defaultId(location.search) : null;
    if (id === null || !(await this.gallery.choose(id, true))) {
      if (id === null) this.#host.fallback('No gallery');
    }
  }

  #fresh(genome: string | null, mode: 'swim' | 'follow'): Shown {
    return { genome, mode, steps: 0, dt: this.#dt, time: 0, distance: 0, fitness: 0, blewUp: false, path: null, progress: 0, meanDmin: 0 };
  }

  #observe(m: FromWorker): void {
    if (m.type === 'loaded') {
      const mode = this.#host.mode();
      this.#shown = this.#fresh(m.genome, mode);
      this.#shown.drag = this.#host.drag();
      this.#shown.flags = this.#host.swimFlags();
      if (mode === 'follow') this.#shown.path = this.#host.pathName();
      this.gallery.shown(m.genome);
      this.#ui.exportButton.disabled = false;
      this.#ui.shareButton.disabled = false;
    } else if (m.type === 'poses') {
      const s = this.#shown;
      if (s.genome === null) return;
      // The worker sends only finite numbers; keep it so (a blown-up run holds its last ones).
      s.steps = m.steps;
      s.time = finiteOrNull(m.time) ?? s.time;
      s.distance = finiteOrNull(m.distance) ?? s.distance;
      s.fitness = finiteOrNull(m.fitness) ?? s.fitness;
      s.blewUp = s.blewUp || m.blewUp;
      if (m.follow) {
        s.progress = finiteOrNull(m.follow.progress) ?? s.progress ?? 0;
        s.meanDmin = finiteOrNull(m.follow.meanDmin) ?? s.meanDmin ?? 0;
      }
    }
  }

  #source(genome: string): string {
    const item = this.gallery.itemOf(genome);
    if (item) return `gallery: ${item.id}`;
    const known = this.#sources.get(genome);
    if (known) return known;
    const o = originOf(provenanceOf(genome), null);
    return o.madeBy ? o.madeBy : 'shown in the page';
  }

  #remember(genome: string, source: string): void {
    if (this.#sources.size > 50) this.#sources.clear();
    this.#sources.set(genome, source);
  }

  #say(text: string): void {
    this.#ui.status.textContent = text;
  }

  #export(): void {
    const s = this.#shown;
    if (s.genome === null) return;
    let text: string;
    try {
      text = exportGenome(s.genome, { source: this.#source(s.genome), measured: s, when: new Date().toISOString() });
    } catch (e) {
      this.#host.showError(`Export: ${errorText(e)}`);
      return;
    }
    const item = this.gallery.itemOf(s.genome);
    const name = `evoswim-${fileSlug(item?.id ?? 'creature')}-${s.steps}-steps.json`;
    const url = URL.createObjectURL(new Blob([text], { type: 'application/json' }));
    const a = document.createElement('a');
    a.href = url;
    a.download = name;
    a.hidden = true;
    document.body.append(a);
    a.click();
    a.remove();
    setTimeout(() => URL.revokeObjectURL(url), 60_000);
    const what = s.mode === 'swim' ? `${s.distance.toFixed(2)} m, fitness ${s.fitness.toFixed(2)}` : `${(100 * (s.progress ?? 0)).toFixed(0)}% along the path`;
    this.#say(`Saved ${name}: ${s.steps} steps, ${what}${s.blewUp ? ' (blew up)' : ''}.`);
  }

  async #import(): Promise<void> {
    const input = this.#ui.importInput;
    const file = input.files?.[0];
    if (!file) return;
    const name = file.name || 'genome.json';
    try {
      checkFileSize(name, file.size);
      const text = await file.text();
      checkGenomeText(text, name);
      await this.#checker.check({ type: 'load', genome: text, dt: this.#dt }).catch((e: unknown) => {
        throw new Error(`${name}: ${errorText(e)}`);
      });
      this.#remember(text, `file: ${name}`);
      this.#host.showError('');
      clearShareHash();
      this.#host.showGenome(text, `Imported ${name} (${describe(text)}).`);
      this.#say(`Imported ${name}.`);
    } catch (e) {
      this.#host.showError(errorText(e));
      this.#say(`${name} was not imported; the creature shown goes on.`);
    } finally {
      input.value = '';
    }
  }

  async #share(): Promise<void> {
    const s = this.#shown;
    if (s.genome === null) return;
    const path = s.mode === 'follow' ? this.#host.pathJson() : null;
    let hash: string;
    try {
      hash = encodeShare({ genome: s.genome, path });
    } catch (e) {
      this.#host.showError(`Share link: ${errorText(e)}`);
      return;
    }
    if (hash.length > MAX_HASH_CHARS) {
      this.#host.showError(`Share link: this creature needs ${hash.length} characters, more than a link may carry (${MAX_HASH_CHARS})`);
      return;
    }
    const link = `${location.href.split('#')[0] ?? ''}#${hash}`;
    const ui = this.#ui;
    ui.shareUrl.value = link;
    ui.shareBox.hidden = false;
    ui.shareUrl.focus();
    ui.shareUrl.select();
    const about = path === null ? 'this creature' : 'this creature and its path';
    try {
      if (!navigator.clipboard) throw new Error('no clipboard');
      await navigator.clipboard.writeText(link);
      this.#say(`A link to ${about} is copied to the clipboard (${link.length} characters).`);
    } catch {
      this.#say(`A link to ${about} is in the box above: copy it from there (${link.length} characters).`);
    }
  }

  /** Opens a share link's creature; false (with the reason in `error`) when it is refused. */
  async #openShare(hash: string, initial: boolean): Promise<boolean> {
    try {
      const { genome, path } = decodeShare(hash);
      checkGenomeText(genome, 'share link: the genome');
      if (path !== null) checkPathText(path, 'share link: the path');
      await this.#checker.check(path === null ? { type: 'load', genome, dt: this.#dt } : { type: 'follow', genome, path }).catch((e: unknown) => {
        throw new Error(`share link: ${errorText(e)}`);
      });
      this.#remember(genome, 'share link');
      if (!initial) this.#host.showError('');
      const note = `From a share link (${describe(genome)})`;
      if (path !== null) {
        try {
          this.#editor.loadText(path);
        } catch (e) {
          throw new Error(`share link: the path: ${errorText(e)}`);
        }
        this.#host.follow(genome, `${note}, following its path.`);
      } else {
        this.#host.showGenome(genome, `${note}.`);
      }
      return true;
    } catch (e) {
      this.#host.showError(errorText(e));
      return false;
    }
  }
}
