// "How it works": the explain panel. Students first: a short page of what you
// see, the two steps in plain words and what to try next, for a 15-year-old to
// read. Then, folded under "For teachers: the model", every equation of the
// paper with the page's symbols and where evoswim departs from it
// (explain-teachers.ts, one entry a section). A disclosure: the header button
// (`explain-toggle`, aria-expanded) opens and closes the panel over the scene;
// Escape or "Close" closes it and gives the focus back to the button.
import { TEACHER_SECTIONS } from './explain-teachers';

/** The students' page: short sentences, no equations. */
const STUDENT_HTML = `
<div class="explain-head">
  <h2 id="explain-title" tabindex="-1">How evoswim works</h2>
  <button type="button" class="explain-close" data-testid="explain-close">Close</button>
</div>
<p class="lead">
  The creatures in the water were not designed by anyone. A computer made them up at random and then kept the best
  swimmers, again and again, the way living things change over many generations. You can watch it happen.
</p>

<section id="explain-see" aria-labelledby="explain-see-h">
  <h3 id="explain-see-h">What you see</h3>
  <ul>
    <li>Each creature is a few <strong>body parts</strong> (rounded tubes) joined by <strong>joints</strong>. The bright part in the middle is its main body.</li>
    <li>Every joint swings back and forth in a rhythm. Pushing against the water with those swings is how it swims. There is no gravity and no floor to walk on.</li>
    <li>The numbers in the corner say how long it has swum, how far it got and its <strong>fitness</strong>: its score for swimming far and straight.</li>
  </ul>
</section>

<section id="explain-steps" aria-labelledby="explain-steps-h">
  <h3 id="explain-steps-h">The two steps</h3>
  <p>
    <strong>1. Evolve a swimmer.</strong> Press <em>Evolve</em>. The computer makes 100 random creatures and lets each one swim
    for a while. The ones that got furthest become the parents of the next <em>generation</em>: copies with small random
    changes, or mixes of two parents. After many generations the swimmers are much better than the first random ones.
    The chart shows the best and the average score of each generation, and the best creature so far swims in the scene.
    When it is done, move the slider to see the champion of any generation.
  </p>
  <p>
    <strong>2. Teach it to follow a path.</strong> Now the body and its rhythm stay the same, and the creature gets a
    small <em>brain</em>. The brain looks at where the path goes and makes each joint swing a bit stronger, weaker,
    earlier or later, so the creature turns. <em>Swim the path</em> shows it before training; <em>Train</em> evolves
    brains the same way as bodies, keeping the ones that stay closest to the path. The pink marker is the point it aims for.
  </p>
</section>

<section id="explain-try" aria-labelledby="explain-try-h">
  <h3 id="explain-try-h">What to try next</h3>
  <ul>
    <li><strong>Is it luck?</strong> Open <em>Advanced settings</em>, change the <em>seed</em> (the dice the computer rolls) and evolve again. Do you get the same kind of swimmer?</li>
    <li><strong>Faster or slower.</strong> Use <em>Faster</em> and <em>Slower</em> at the top to watch a swim in slow motion, or <em>Step</em> to go one moment at a time.</li>
    <li><strong>Which generation learnt it?</strong> After a run, move the slider back to generation 0, then forward. When did the big jump happen?</li>
    <li><strong>A path of your own.</strong> Drag the path's points in the scene, or raise and lower them, then press <em>Swim the path</em>. Can a trained creature follow a path it has never seen?</li>
    <li><strong>Look inside.</strong> Under <em>Look inside</em>, turn on the drag arrows: they show how the water pushes each part.</li>
    <li><strong>The computer's mistake.</strong> The computer moves the creature in small jumps of time. In <em>Advanced settings</em>, under <em>Physics</em>, choose <em>the paper's coarse step</em>: one jump every 0.05 s, as in the paper. The same creature now swims differently. Which one is the water's answer? (The fine steps: the teachers' part says why.)</li>
    <li><strong>Share it.</strong> <em>Share link</em> makes a link to the creature on screen, to send to a friend.</li>
  </ul>
</section>

<details class="teachers" id="explain-teachers" data-testid="explain-teachers">
  <summary>For teachers: the model (the equations, and where evoswim departs from the paper)</summary>
  <p>
    evoswim follows a two-step method for making swimming creatures (after Karl Sims, 1994).
    <strong>Stage 1</strong> evolves a body and the rhythm of its joints until it swims straight and fast.
    <strong>Stage 2</strong> keeps that body and rhythm and trains a small neural network, the <em>brain</em>,
    that speeds up, slows down and shifts each joint's rhythm so that the creature follows a path you draw.
    Both stages use a genetic algorithm: make many candidates, score each by simulating it, keep and breed the best.
  </p>
  <nav aria-label="Contents for teachers">
    <ol>
${TEACHER_SECTIONS.map((t) => `      <li><a href="#${t.id}">${t.title}</a></li>`).join('\n')}
    </ol>
  </nav>
${TEACHER_SECTIONS.map((t, i) => `  <section id="${t.id}" aria-labelledby="${t.id}-h">\n    <h3 id="${t.id}-h">${i + 1}. ${t.title}</h3>\n${t.html}\n  </section>`).join('\n')}
</details>
`;

/** The panel's text. Equation numbers are the paper's; "Table 1" is its table of values. */
export const EXPLAIN_HTML = STUDENT_HTML;

/** Wires the toggle and fills the panel; returns a function that tells whether it is open. */
export function initExplain(toggle: HTMLButtonElement, panel: HTMLElement): { open(): boolean; setOpen(open: boolean): void } {
  panel.innerHTML = EXPLAIN_HTML;
  const heading = panel.querySelector<HTMLElement>('#explain-title');
  const close = panel.querySelector<HTMLButtonElement>('.explain-close');
  const setOpen = (open: boolean) => {
    panel.hidden = !open;
    toggle.setAttribute('aria-expanded', String(open));
    toggle.textContent = open ? 'Hide how it works' : 'How it works';
    if (open) heading?.focus();
  };
  const isOpen = () => panel.hidden === false;
  toggle.addEventListener('click', () => setOpen(!isOpen()));
  close?.addEventListener('click', () => {
    setOpen(false);
    toggle.focus();
  });
  panel.addEventListener('keydown', (e) => {
    if (e.key === 'Escape') {
      e.stopPropagation();
      setOpen(false);
      toggle.focus();
    }
  });
  // In-panel links scroll within the panel and leave the page's URL alone.
  panel.addEventListener('click', (e) => {
    const a = (e.target as HTMLElement).closest('a[href^="#"]');
    if (!a) return;
    e.preventDefault();
    const target = panel.querySelector<HTMLElement>(a.getAttribute('href') ?? '');
    // A teachers' section opens their part first.
    const fold = target?.closest('details');
    if (fold) fold.open = true;
    target?.scrollIntoView({ block: 'start' });
    target?.querySelector<HTMLElement>('h3')?.setAttribute('tabindex', '-1');
    target?.querySelector<HTMLElement>('h3')?.focus();
  });
  setOpen(isOpen());
  return { open: isOpen, setOpen };
}
