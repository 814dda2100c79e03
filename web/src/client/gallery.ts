// The gallery: the shipped creatures (public/gallery.json) as a list of buttons,
// each with its name, how it was made (its file's provenance: the command and
// the seed) and what it does. Choosing one shows it: a swimmer swims straight,
// a follower swims its shipped path. The item shown is marked (aria-pressed).
// The strip is a toolbar: one Tab stop, the arrow keys move between items.
// Each button is named by the creature's name alone; how it was made is its
// description (and shown in smaller text), so a voice command of the visible
// name finds it.
import { errorText } from '../shared/protocol';
import { originOf, parseGallery, provenanceOf, type Gallery, type GalleryItem, type Origin } from './gallery-model';
import type { PathEditor } from './path-editor';
import { Roving } from './roving';

/** What the gallery, imports and links need of the page (main.ts). */
export interface ShowHost {
  /** One line in the error element for a creature that could not be shown; '' withdraws it. */
  showError(message: string): void;
  /**
   * Shipped genome text, swimming straight; a failed load names `file` and swims a
   * random creature. `initial`: skipped when something was chosen meanwhile.
   */
  showShipped(genome: string, file: string, note: string, initial: boolean): void;
  /** A checked genome (from a file or a link), swimming straight. */
  showGenome(genome: string, note: string): void;
  /** `genome` following the editor's path (the caller puts the path there first). */
  /** `file`: the gallery item's file, when the gallery chose it. */
  follow(genome: string, note: string, file?: string): void;
  /** No shipped creature could be shown: the page's own fallback. */
  fallback(reason: string): void;
}

export function assetUrl(path: string): URL {
  return new URL(path, new URL(import.meta.env.BASE_URL, document.baseURI));
}

/** A shipped file's text; throws `<path>: <why>` (a missing file is served as the page by some servers). */
export async function fetchShipped(path: string): Promise<string> {
  let res: Response;
  try {
    res = await fetch(assetUrl(path));
  } catch (e) {
    throw new Error(`${path}: ${errorText(e)}`);
  }
  if (!res.ok) throw new Error(`${path}: HTTP ${res.status}`);
  if ((res.headers.get('content-type') ?? '').includes('text/html')) throw new Error(`${path}: not found`);
  return res.text();
}

interface Entry {
  item: GalleryItem;
  /** The genome text, or why it could not be read. */
  genome: string | null;
  problem: string | null;
  /** The genome as canonical JSON, to know it when shown (a link's copy is minified). */
  canonical: string | null;
  origin: Origin;
  button: HTMLButtonElement;
}

/** Genome text as canonical JSON (null when it is not JSON). */
function canonical(text: string): string | null {
  try {
    return JSON.stringify(JSON.parse(text));
  } catch {
    return null;
  }
}

/** Drops a share link's hash from the address bar once another creature is chosen. */
export function clearShareHash(): void {
  const h = location.hash.slice(1);
  if (h.split('&').some((kv) => kv.startsWith('g='))) history.replaceState(null, '', `${location.pathname}${location.search}`);
}

export class GalleryPanel {
  readonly #host: ShowHost;
  readonly #editor: PathEditor;
  readonly #list: HTMLElement;
  #gallery: Gallery | null = null;
  #entries: Entry[] = [];
  #current: string | null = null;
  /** Path files read so far. */
  readonly #paths = new Map<string, string>();

  constructor(host: ShowHost, editor: PathEditor, list: HTMLElement) {
    this.#host = host;
    this.#editor = editor;
    this.#list = list;
    new Roving(list, () => this.#entries.map((e) => e.button), { orientation: 'horizontal' });
  }

  /** Reads the manifest and every creature in it, and lists them; false when there is no gallery. */
  async init(): Promise<boolean> {
    let gallery: Gallery;
    try {
      gallery = parseGallery(await fetchShipped('gallery.json'));
    } catch (e) {
      this.#list.replaceChildren(note(`No gallery: ${errorText(e)}`));
      return false;
    }
    this.#gallery = gallery;
    const texts = await Promise.all(
      gallery.items.map((item) =>
        fetchShipped(item.file).then(
          (text) => ({ text, problem: null }),
          (e: unknown) => ({ text: null, problem: errorText(e) }),
        ),
      ),
    );
    this.#entries = gallery.items.map((item, i) => {
      const got = texts[i] ?? { text: null, problem: 'not read' };
      const origin = originOf(got.text === null ? null : provenanceOf(got.text), item.madeBy);
      const c = got.text === null ? null : canonical(got.text);
      return { item, genome: got.text, problem: got.problem, canonical: c, origin, button: this.#button(item, origin, got.problem) };
    });
    this.#list.replaceChildren(...this.#entries.map((e) => e.button));
    this.#mark();
    return true;
  }

  /** The id asked for by `?creature=<id>`, else the manifest's default; reports an unknown id. */
  defaultId(search: string): string | null {
    const g = this.#gallery;
    if (!g) return null;
    const asked = new URLSearchParams(search).get('creature');
    if (asked !== null) {
      if (this.#entries.some((e) => e.item.id === asked)) return asked;
      this.#host.showError(`?creature=${asked}: no such creature in the gallery (${this.#entries.map((e) => e.item.id).join(', ')})`);
    }
    return g.defaultId;
  }

  /** Shows the item `id`. `initial`: the first creature of the page, skipped if something was chosen meanwhile. */
  async choose(id: string, initial = false): Promise<boolean> {
    const e = this.#entries.find((x) => x.item.id === id);
    if (!e) return false;
    if (e.genome === null) {
      this.#host.showError(`${e.item.file}: ${e.problem ?? 'not available'}`);
      if (initial) this.#host.fallback(`Could not read ${e.item.file}`);
      return false;
    }
    const { item, origin } = e;
    if (item.kind === 'follower' && item.path !== null) {
      let path = this.#paths.get(item.path);
      try {
        if (path === undefined) {
          path = await fetchShipped(item.path);
          this.#paths.set(item.path, path);
        }
        this.#editor.loadText(path);
      } catch (err) {
        this.#host.showError(`${item.path}: ${errorText(err)}`);
        return false;
      }
      if (!initial) {
        this.#host.showError('');
        clearShareHash();
      }
      this.#host.follow(e.genome, `${item.name}, following ${item.path}: ${item.about} Made by: ${origin.madeBy}`, initial ? undefined : item.file);
    } else {
      if (!initial) {
        this.#host.showError('');
        clearShareHash();
      }
      this.#host.showShipped(e.genome, item.file, `${item.name}: ${item.about} Made by: ${origin.madeBy}`, initial);
    }
    return true;
  }

  /** Called with every creature the scene shows: marks the gallery item it is, if any. */
  shown(genome: string): void {
    this.#current = this.itemOf(genome)?.id ?? null;
    this.#mark();
  }

  /** The id of the gallery item shown, or null. */
  get current(): string | null {
    return this.#current;
  }

  /** The gallery item whose genome this is, or null. */
  itemOf(genome: string): GalleryItem | null {
    const exact = this.#entries.find((e) => e.genome === genome);
    if (exact) return exact.item;
    const c = canonical(genome);
    return c === null ? null : (this.#entries.find((e) => e.canonical === c)?.item ?? null);
  }

  #mark(): void {
    for (const e of this.#entries) {
      const on = e.item.id === this.#current;
      e.button.setAttribute('aria-pressed', String(on));
      if (on) e.button.setAttribute('aria-current', 'true');
      else e.button.removeAttribute('aria-current');
    }
  }

  #button(item: GalleryItem, origin: Origin, problem: string | null): HTMLButtonElement {
    const b = document.createElement('button');
    b.type = 'button';
    b.className = 'gallery-item';
    b.setAttribute('data-testid', 'gallery-item');
    b.dataset['id'] = item.id;
    b.setAttribute('aria-pressed', 'false');
    const name = document.createElement('span');
    name.className = 'gallery-name';
    name.id = `gallery-name-${item.id}`;
    name.textContent = item.name;
    const meta = document.createElement('span');
    meta.className = 'gallery-meta';
    meta.id = `gallery-meta-${item.id}`;
    const seed = origin.seed === null ? '' : ` · seed ${origin.seed}`;
    meta.textContent = problem === null ? `${origin.how}${seed}` : `not available: ${problem}`;
    const cmd = document.createElement('code');
    cmd.className = 'gallery-cmd';
    cmd.id = `gallery-cmd-${item.id}`;
    cmd.textContent = origin.madeBy;
    const about = document.createElement('span');
    about.className = 'sr-only';
    about.id = `gallery-about-${item.id}`;
    about.textContent = item.about;
    // The name names the button; the rest describes it (read after the name, not as part of it).
    for (const el of [meta, cmd, about]) el.setAttribute('aria-hidden', 'true');
    b.append(name, meta, cmd, about);
    b.setAttribute('aria-describedby', `${about.id} ${meta.id} ${cmd.id}`);
    b.title = `${item.about}${origin.madeBy ? `\nMade by: ${origin.madeBy}` : ''}`;
    if (problem !== null) b.disabled = true;
    b.addEventListener('click', () => void this.choose(item.id));
    return b;
  }
}

function note(text: string): HTMLElement {
  const p = document.createElement('p');
  p.className = 'hint';
  p.textContent = text;
  return p;
}
