// Step 2's choice of creature and "Swim the path": which creature follows the
// path (a shipped swimmer, the creature shown now, or the one trained here)
// and setting it on the editor's path, brain on.
import { errorText } from '../shared/protocol';
import type { ErrorSink } from './error-bar';
import { fetchShipped } from './gallery';
import type { ShowController } from './show';
import { element } from './dom';

export class FollowPanel {
  readonly #errors: ErrorSink;
  readonly #show: ShowController;
  readonly #ui = {
    creature: element<HTMLSelectElement>('follow-creature'),
    start: element<HTMLButtonElement>('follow-start'),
  };
  /** The champion of the last training in this page. */
  #trained: string | null = null;

  constructor(errors: ErrorSink, show: ShowController) {
    this.#errors = errors;
    this.#show = show;
    this.#ui.start.addEventListener('click', () => void this.followChosen());
    this.#ui.creature.addEventListener('change', () => {
      if (this.#show.showing.kind === 'following') void this.followChosen();
    });
  }

  /** The creature chosen for following and training, as genome JSON and a name; throws one line. */
  async chosen(): Promise<{ genome: string; name: string }> {
    const select = this.#ui.creature;
    const v = select.value;
    const label = select.selectedOptions[0]?.textContent ?? v;
    if (v === 'shown') {
      const g = this.#show.loaded;
      if (g === null) throw new Error('no creature is shown yet');
      return { genome: g, name: 'the creature shown' };
    }
    if (v === 'trained') {
      if (this.#trained === null) throw new Error('nothing has been trained in this page yet');
      return { genome: this.#trained, name: 'the creature trained here' };
    }
    // A shipped file (the s-curve follower among them) that cannot be fetched says which and why.
    return { genome: await fetchShipped(v), name: label };
  }

  /** "Swim the path": the chosen creature on the editor's path. */
  async followChosen(): Promise<void> {
    try {
      const { genome, name } = await this.chosen();
      this.#errors.clear('follow');
      this.#show.follow(genome, `${name} following the path.`);
    } catch (e) {
      this.#errors.show('follow', `Follow: ${errorText(e)}`);
    }
  }

  /**
   * The scene shows a creature a person chose (a gallery item's `file`, or null
   * for an imported or linked one): step 2's select follows it, so "Swim the path"
   * and Train use the creature shown, not the select's own earlier choice.
   */
  matchShown(file: string | null): void {
    const select = this.#ui.creature;
    const option = file === null ? null : [...select.options].find((o) => o.value === file);
    select.value = option ? option.value : 'shown';
  }

  /** A training ended with `genome`: it is offered first, and chosen. */
  offerTrained(genome: string): void {
    this.#trained = genome;
    const select = this.#ui.creature;
    let option = select.querySelector<HTMLOptionElement>('option[value="trained"]');
    if (!option) {
      option = document.createElement('option');
      option.value = 'trained';
      option.textContent = 'trained here (best brain)';
      select.insertBefore(option, select.firstChild);
    }
    select.value = 'trained';
  }
}
