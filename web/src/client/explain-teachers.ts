// "How it works", for teachers: the model behind the page, equation by
// equation in plain words with the page's symbols, and where evoswim departs
// from the paper and why (docs/model.md has the measurements). Each section is
// one entry of TEACHER_SECTIONS, shown in order under "For teachers: the model"
// with a contents list made from the titles: to add a section, add an entry.

export interface TeacherSection {
  /** The section's id (links in other sections point at `#<id>`). */
  id: string;
  title: string;
  /** Its body: paragraphs, lists, `<p class="equation">` blocks. */
  html: string;
}

export const TEACHER_SECTIONS: readonly TeacherSection[] = [
  {
    id: 'explain-body',
    title: 'Genes to body (the genotype and Figure 3)',
    html: `  <p>
    A creature's genes are a small directed graph. Each <em>node</em> describes one kind of body part: a capsule
    (a cylinder of length <var>L</var> and radius <var>R</var> with a half-sphere on each end), the joint that holds it to
    its parent (1 to 3 degrees of freedom, DOF), and one controller per DOF. Each <em>edge</em> says where a child part
    grows on its parent and how it is turned. An edge may point back to its own node, so one gene can grow a chain of
    similar parts; each node has a recursion limit.
  </p>
  <p>Growing a child through an edge follows Figure 3's joining sequence:</p>
  <ol>
    <li>put the child's start point at <var>L</var><sub>percent</sub> of the way along the parent's axis (0 = its start, 1 = its end);</li>
    <li>turn the child about the parent's axis by <var>θ</var>;</li>
    <li>turn it about its own <var>y</var> axis by <var>φ</var> (<var>φ</var> = 0 carries straight on, <var>φ</var> = π/2 sticks out sideways);</li>
    <li>turn it about its own axis by <var>δ</var>.</li>
  </ol>
  <p>
    That pose is the joint's rest position. The child's size is its node's size times the edge's scale factors.
    Table 1 gives the ranges: 3 to 10 body parts, length 0.2 to 1.0 m, radius 0.1 to 0.4 m, <var>θ</var>, <var>φ</var>,
    <var>δ</var> from 0 to π, density 1000 kg/m³. The settings panel's <em>New creatures: Table 1 ranges</em> can narrow
    them for the creatures a run makes. The part nearest the body's centre of mass is the <em>central body</em> (drawn brighter);
    stage 2's brain looks at the world from it.
  </p>`,
  },
  {
    id: 'explain-controllers',
    title: 'Joints: controllers (equation 1) and motors',
    html: `  <p>
    Every DOF has a controller: <var>N</var> control points <var>p</var><sub>0</sub> … <var>p</var><sub><var>N</var>−1</sub>
    between −1 and 1 (Table 1: 2 to 6 points), spread evenly over a cycle of <var>D</var> seconds (0.3 to 1.2 s, the same
    <var>D</var> for every joint of a creature). Between two points the signal follows half a cosine wave, so it passes
    smoothly through every point and repeats every <var>D</var> seconds:
  </p>
  <p class="equation" role="math" aria-label="equation 1">
    <var>U</var>(<var>t</var>) = (<var>p</var><sub><var>n</var></sub> + <var>p</var><sub><var>n</var>+1</sub>) / 2
    + (<var>p</var><sub><var>n</var></sub> − <var>p</var><sub><var>n</var>+1</sub>) / 2 · cos(π (<var>N t</var> / <var>D</var> − <var>n</var>)),
    &nbsp; with <var>n</var> = ⌊<var>N t</var> / <var>D</var>⌋ and <var>p</var><sub><var>N</var></sub> = <var>p</var><sub>0</sub>
    <span class="eqno">(1)</span>
  </p>
  <p>
    In words: <var>U</var> is the position the joint is asked to be at, −1 meaning one end of its range and +1 the other.
    A <em>PD motor</em> (proportional–derivative, like a spring with a shock absorber) pulls the joint towards it.
    The paper gives no motor strength; evoswim gives each joint a <em>muscle</em> as strong as the thinner of its two parts
    allows (3·10⁵ N/m², the peak stress of vertebrate muscle, × π<var>r</var>³: its cross-section at the lever <var>r</var>, as
    Sims scaled strength with the parts' cross-section), reached 0.5 rad away from the target, no quicker than 0.04 s for the
    inertia it moves, and with just enough damping not to wobble (see <a href="#explain-physics">the physics step</a>). The <em>phase shift</em> box of stage 1 lets each controller start at its own
    point of the cycle (the paper's future work), so a wave can run down the body like an eel's.
  </p>`,
  },
  {
    id: 'explain-water',
    title: 'Water (equations 2 to 9)',
    html: `  <p>
    There is no gravity, only water of density <var>ρ</var> = 1000 kg/m³. Each capsule feels a drag that grows with the
    square of its speed and always opposes its motion; moving sideways costs more than moving along its axis.
    <var>v</var> is the capsule's velocity, <var>ω</var> its spin, both in the capsule's own axes (<var>z</var> along it), and
    <var>θ</var><sub><var>v</var></sub> the angle between <var>v</var> and the axis.
  </p>
  <p class="equation" role="math" aria-label="equation 2">
    <var>F</var> = −<var>ρ</var> <var>A</var> |<var>v</var>| <var>v</var>, &nbsp;
    <var>A</var> = 2 <var>R L</var> sin <var>θ</var><sub><var>v</var></sub> + π <var>R</var>²
    <span class="eqno">(2)</span>
  </p>
  <p>
    <var>A</var> is the shadow the capsule casts along its direction of motion. Turning is resisted too. For the
    cylinder, adding up thin slices:
  </p>
  <p class="equation" role="math" aria-label="equations 3 to 5">
    <var>T</var><sub>c,<var>x</var></sub> = −<var>ρ R L</var>⁴ |<var>ω</var><sub><var>x</var></sub>| <var>ω</var><sub><var>x</var></sub> / 16
    (and the same about <var>y</var>), &nbsp;
    <var>T</var><sub>c,<var>z</var></sub> = −<var>ρ</var> (<var>L</var> + 2<var>R</var>) <var>R</var>⁴ |<var>ω</var><sub><var>z</var></sub>| <var>ω</var><sub><var>z</var></sub> / 2
    <span class="eqno">(3–5)</span>
  </p>
  <p>and for the two half-spheres, pushed at a lever arm <var>l</var> from the centre:</p>
  <p class="equation" role="math" aria-label="equations 6 to 8">
    <var>T</var><sub>s,<var>x</var></sub> = −<var>ρ</var> π <var>R</var>² |<var>ω</var><sub><var>x</var></sub>| <var>ω</var><sub><var>x</var></sub> <var>l</var><sub><var>x</var></sub>³, &nbsp;
    <var>l</var><sub><var>x</var></sub> = 4<var>R</var>/(3π) + <var>L</var>/2; &nbsp;
    <var>T</var><sub>s,<var>z</var></sub> = −<var>ρ</var> π <var>R</var>² |<var>ω</var><sub><var>z</var></sub>| <var>ω</var><sub><var>z</var></sub> <var>l</var><sub><var>z</var></sub>³, &nbsp;
    <var>l</var><sub><var>z</var></sub> = 4<var>R</var>/(3π)
    <span class="eqno">(6–8)</span>
  </p>
  <p class="equation" role="math" aria-label="equation 9">
    <var>T</var> = (<var>T</var><sub>c,<var>x</var></sub> + <var>T</var><sub>s,<var>x</var></sub>) <var>x̂</var>
    + (<var>T</var><sub>c,<var>y</var></sub> + <var>T</var><sub>s,<var>y</var></sub>) <var>ŷ</var>
    + (<var>T</var><sub>c,<var>z</var></sub> + <var>T</var><sub>s,<var>z</var></sub>) <var>ẑ</var>
    <span class="eqno">(9)</span>
  </p>
  <p>
    4<var>R</var>/(3π) is how far a half disc's centre of area lies from its straight edge. The paper prints
    <var>l</var>² in (6–8): see <a href="#explain-departures">departures</a>; the settings panel's <em>Water</em> folder switches
    between the two (<em>hemisphere torque</em>), and the creature shown swims again in the water chosen.
  </p>`,
  },
  {
    id: 'explain-physics',
    title: 'Why the physics step matters',
    html: `  <p>
    The computer cannot move the water and the body continuously: it moves them in small jumps of time, the
    <em>physics step</em>, working out the forces at each jump. The paper took one jump every 0.05 s. That is too coarse
    for a muscle that acts in a few hundredths of a second: each jump lands a little wrong, and a genetic algorithm is
    very good at finding creatures that gain from the same small error again and again. Our first evolved swimmers did
    exactly that: with one step of 0.05 s they swam 17 m in 25 s; with the physics refined fifty-fold, less than a metre.
    Their swimming was the computer's mistake, not the water's.
  </p>
  <p>
    So evoswim keeps 0.05 s for everything you see and count (the controllers, the brain, the fitness, the files) and
    integrates the body under it in as many small steps as it needs: a third-order Runge-Kutta step (Bogacki and
    Shampine) with an error estimate that shrinks the step wherever the body moves fast or two parts touch. A run is
    then checked against the same run with fifty equal steps under each 0.05 s (<code>evoswim swim --substeps 50</code>):
    the creatures in the gallery, random ones and freshly evolved champions all give the same distance and fitness
    within a few per cent.
  </p>
  <p>
    Two more things make the body one that such steps can follow. Each joint's <em>muscle</em> is as strong as the
    thinner of its two parts allows (0.3 MPa, the peak stress of vertebrate muscle, over that part's cross-section) and
    no quicker than 0.04 s for the inertia it moves. And the parts are <em>solid</em>: parts that are not parent and
    child push each other apart instead of passing through, and no creature is born overlapping.
  </p>
  <p>
    To see the difference, choose <em>Settings → Physics → the paper's coarse step</em>: the creature shown swims
    again in one step of 0.05 s, as the paper's simulator took. Switch back to <em>converged</em> to see the water's answer.
  </p>`,
  },
  {
    id: 'explain-stage1',
    title: 'Stage 1: fitness (equation 10) and the genetic algorithm',
    html: `  <p>A creature swims for a fixed number of steps of 0.05 s (the page's <em>steps per evaluation</em>, 500 in the paper) and scores</p>
  <p class="equation" role="math" aria-label="equation 10">
    <var>f</var> = <var>k</var><sub>a</sub> <var>d</var><sub>tot</sub> + <var>k</var><sub>b</sub> ∫ <var>v</var>(<var>t</var>) · <var>u</var>(<var>t</var> − 1) d<var>t</var>,
    &nbsp; <var>k</var><sub>a</sub> = 0.5, <var>k</var><sub>b</sub> = 1.0 (Table 1)
    <span class="eqno">(10)</span>
  </p>
  <p>
    <var>d</var><sub>tot</sub> is how far the centre of mass ends up from where it started, in a straight line;
    the integral adds up, step by step, the speed in the direction the creature was already going. The paper takes that
    direction from the previous step's velocity; evoswim takes it from the way the centre of mass went over about the last
    five seconds of whole strokes (<em>eq. 10 heading window</em> in Settings; 0 is the paper's). With the paper's, a creature
    that only sloshes back and forth on the spot scores almost as if it swam, because a moment ago it was nearly always
    moving the way it moves now; over whole strokes a slosh goes nowhere and scores nothing. So going far <em>and</em>
    keeping a steady heading both pay; sloshing and circling do not. Higher is better: this is the page's <em>best fitness</em> in stage 1.
    A run whose parts pass 1000 m/s has <em>blown up</em> and ranks below every complete run. After a quarter of the run,
    a creature below a fifth of last generation's least fit one (scaled to a quarter run) is stopped early (the interim cull).
  </p>
  <p>
    Each generation (section 8), the best 20% (<em>elite fraction</em>) go on unchanged. Every other child has two parents
    picked by a roulette wheel (fitter creatures get bigger slices) and is made by one of four ways, in proportion to the
    four rates: a <em>copy</em> of one parent (the fitter one with probability <em>copy takes the fitter</em>, 0.9), a
    <em>crossover</em> (the first parent's nodes up to a random point, the second parent's after it), a <em>graft</em> (a branch of one parent joined
    onto the other), or a brand-new <em>random</em> creature; 30%, 30%, 30% and 10% in the paper. The rates are weights:
    evoswim divides each by their sum, so they need not add up to 1 (the panel shows the resulting shares).
    All but the random ones are then mutated: a few numbers nudged, and now and then a node, an edge, a DOF or a control
    point added or dropped (the <em>Mutation</em> folder). The same seed and settings give the same run, whatever the
    number of workers.
  </p>`,
  },
  {
    id: 'explain-stage2',
    title: 'Stage 2: the brain and the path (equations 11 to 13)',
    html: `  <p>
    The brain is a small network with one hidden layer whose nodes use the bipolar sigmoid
    <var>f</var>(<var>x</var>) = 2 / (1 + <var>e</var><sup>−<var>x</var></sup>) − 1 (outputs between −1 and 1).
    <strong>Inputs</strong>, seen from the central body: the direction to the <em>target point</em>, the direction the
    centre of mass is moving, and the brain's own previous outputs. <strong>Outputs</strong>, read at the start of each
    cycle and held for it: per joint a <em>scale</em> (the controller's swing times 1 + <var>o</var>, from 0 to 2) and a
    <em>phase</em> (the rhythm shifted by up to half a cycle), and one new cycle duration
    <var>D</var> (1 + 0.5 <var>o</var>), kept within 0.3 to 1.2 s. A brain of zero weights swims the creature exactly as
    stage 1 evolved it.
  </p>
  <p>
    <strong>How far along</strong>: the page keeps the furthest point of the path the creature has swum to, moving it only
    forward along the path, only to points the centre of mass came within a body length of, and never further in a step
    than the creature swam. So a figure eight's crossing, a loop's start or the next turn of a spiral is not counted as
    reached before the creature swam the path between. The paper measures from the nearest part of the path, which on such
    a path may be a part not yet swum; here "nearest" means nearest on the stretch just ahead of how far along it is.
  </p>
  <p>
    The <strong>target point</strong> (Figure 7): find the part of that stretch nearest the centre of mass; draw the velocity
    arrow (one second long) from the centre of mass; the target is where the path crosses the plane through the arrow's tip,
    square to that part of the path (round a sharp corner: as far along the path as the tip is ahead). A faster creature
    looks further ahead. It is the magenta marker in the scene.
  </p>
  <p class="equation" role="math" aria-label="equation 11">
    <var>f</var> = ∫ ( <var>k</var><sub>1</sub> <var>d</var><sub>min</sub>(<var>t</var>) − <var>k</var><sub>2</sub> <var>v</var><sub>t</sub>(<var>t</var>) − <var>k</var><sub>3</sub> <var>a</var><sub>T</sub>(<var>t</var>) ) d<var>t</var>,
    &nbsp; <var>k</var><sub>1</sub> = 0.1, <var>k</var><sub>2</sub> = 2.0, <var>k</var><sub>3</sub> = 1.0 (Table 1)
    <span class="eqno">(11)</span>
  </p>
  <p>
    Lower is better. <var>d</var><sub>min</sub> is the distance from the centre of mass to that stretch of the path (a penalty);
    <var>v</var><sub>t</sub> the speed along the path's direction there and <var>a</var><sub>T</sub> the acceleration
    towards the target point (both rewards). The settings panel's <em>Path following: equation 11</em> sets
    <var>k</var><sub>1</sub>, <var>k</var><sub>2</sub>, <var>k</var><sub>3</sub> for the next training.
  </p>
  <p>
    <strong>Groups (equation 12).</strong> Creatures are ranked in three groups: those that finished the run first, then
    <em>heading failures</em> (the centre of mass strayed more than 3 body lengths from the path), then blow-ups. A failed
    run scores a huge penalty, <var>P</var> = 10⁶ for a heading failure or <var>Q</var> = 2·10⁶ for a blow-up, plus its
    mean score up to the moment <var>t</var><sub>a</sub> it failed, so failures are still compared among themselves:
  </p>
  <p class="equation" role="math" aria-label="equation 12">
    <var>f</var> = <var>P</var> (or <var>Q</var>) + (1 / <var>t</var><sub>a</sub>) ∫<sub>0</sub><sup><var>t</var><sub>a</sub></sup>
    ( <var>k</var><sub>1</sub> <var>d</var><sub>min</sub> − <var>k</var><sub>2</sub> <var>v</var><sub>t</sub> − <var>k</var><sub>3</sub> <var>a</var><sub>T</sub> ) d<var>t</var>
    <span class="eqno">(12)</span>
  </p>
  <p>
    <strong>Checktime (equation 13).</strong> Failures are only checked up to the time <var>t</var><sub>c</sub>,
    which grows with the share of survivors:
  </p>
  <p class="equation" role="math" aria-label="equation 13">
    <var>t</var><sub>c</sub>(<var>g</var> + 1) = <var>ζ</var> ( (1 − <var>α</var>) <var>S</var><sub><var>g</var></sub> / <var>P</var> + <var>α</var> )
    <span class="eqno">(13)</span>
  </p>
  <p>
    <var>ζ</var> is the whole run, <var>S</var><sub><var>g</var></sub> how many survived generation <var>g</var>,
    <var>P</var> here the population and <var>α</var> the starting fraction (0.3; the paper does not give it). Early on, when
    few survive, brains are judged on a short stretch; as more survive, on more of the run. The training chart shows
    best fitness and survivors per generation.
  </p>`,
  },
  {
    id: 'explain-departures',
    title: 'Where evoswim departs from the paper, and why',
    html: `  <ul>
    <li>
      <strong>The physics engine is our own.</strong> The paper used ODE's articulated bodies. evoswim steps the same kind
      of body (joint angles, no gaps at the joints) with Featherstone's articulated-body algorithm, whose cost grows only
      in proportion to the number of joints, and integrates it in error-controlled steps under each 0.05 s (see
      <a href="#explain-physics">the physics step</a>).
    </li>
    <li>
      <strong>The hemisphere torque uses the dimensionally consistent <var>l</var>³, not the printed <var>l</var>².</strong> As printed, equations 6 to 8
      have the units of a force (newtons), not of a torque (newton metres): one factor of the lever arm is missing.
      The push on a half-sphere is <var>ρ</var> π <var>R</var>² (<var>ω l</var>)², and its torque is that push times
      <var>l</var>. The printed form stays selectable (settings panel, <em>Water</em>; <code>evoswim drag --printed</code>)
      to compare. For every part Table 1 allows, <var>l</var> is under 1 m, so <var>l</var>² is larger than
      <var>l</var>³: printed water resists turning more.
    </li>
    <li>
      <strong>Solid bodies.</strong> The paper's parts pass through each other. evoswim's parts that are not parent and
      child push each other apart, and no creature is born with parts overlapping (as Sims discarded such creatures).
    </li>
    <li>
      <strong>Momentum is conserved.</strong> A body stepped in joint angles (reduced coordinates, as the paper's ODE
      bodies and our own articulated-body engine are) does not conserve momentum on its own: with the first engine we
      used, a flapping chain in empty space drifted 10 m in 25 s. After each step evoswim corrects the
      body's overall motion so that only the water's push changes it (<var>M</var> Δ<var>v</var> = <var>F</var> Δ<var>t</var>,
      Δ<var>L</var> = <var>T</var> Δ<var>t</var>); the joints' own motion is untouched.
    </li>
    <li>
      <strong>Drag with |<var>ω</var>| <var>ω</var>.</strong> The paper writes <var>ω</var>², whose sign would push
      some rotations along instead of against.
    </li>
    <li>
      <strong>Choices where the paper is silent</strong>: the motor strength (above); the interim cull compares like with
      like (a quarter run against a quarter of last generation's least fitness); the brain's weights are laid out as the
      network has them (the paper's printed count of (<var>H</var> + 1)(4<var>N</var> + 9) has too many output biases);
      <var>α</var> = 0.3; a heading failure at 3 body lengths. Every choice, with its measurement, is in
      <code>docs/model.md</code>.
    </li>
    <li>
      <strong>Known limit</strong>: with muscles no stronger than real ones and water that only resists (no added mass,
      no lift), the evolved swimmers make 0.07 to 0.13 body lengths a second; real fish make 1 to 10. The numbers are the
      water's now, not the integrator's.
    </li>
  </ul>`,
  },
  {
    id: 'explain-more-try',
    title: 'More to try, with the settings',
    html: `  <ul>
    <li><strong>Luck or design?</strong> Evolve with a small run (population 20, 10 generations, 200 steps), then change only the <em>seed</em> and evolve again. Same rules, different luck: compare the best fitness and the bodies.</li>
    <li><strong>Eels against blobs.</strong> In <em>New creatures: Table 1 ranges</em>, set radius 0.10–0.15 and length 0.6–1.0 (thin, long parts), and <em>child scale</em> 1–1 so every part keeps its node's size; evolve; then try radius 0.3–0.4, length 0.2–0.3. Which swims further? Tick <em>phase shift</em> for the eel.</li>
    <li><strong>How many parts?</strong> Set <em>body parts</em> 3–3, then 8–10. Does a longer body help?</li>
    <li><strong>Printed water.</strong> Switch <em>hemisphere torque</em> to "as printed" and watch the same creature swim again: the distance in the corner changes. Evolve in printed water and compare.</li>
    <li><strong>Is selection doing the work?</strong> Set <em>random rate</em> to 1 and every other breeding rate to 0: the algorithm becomes a random search. Compare its chart with the paper's rates. Then try <em>elite fraction</em> 0: can the best fitness now fall from one generation to the next?</li>
    <li><strong>Mutation.</strong> Raise <em>numbers nudged per child</em> to 10 or the <em>nudge size</em> to 0.5: faster change, or chaos?</li>
    <li><strong>What the path score rewards.</strong> In <em>Path following</em>, set <var>k</var><sub>2</sub> to 0 and train: with no reward for speed, brains learn to hover near the path (the paper's "local optimum" of staying close at low speed). Then set <var>k</var><sub>1</sub> to 0 instead.</li>
    <li><strong>Does it generalise?</strong> Train on the s-curve, then pick the spiral or the heart preset: the trained creature swims paths it never saw (the paper's Figure 13). Drag a path point and watch it adapt.</li>
    <li><strong>Keep your settings.</strong> <em>Copy a link with these settings</em> for a class, or <em>Download settings</em> and run the same evolution on a computer: <code>evoswim evolve --settings evoswim-settings.json --out best.json</code>.</li>
  </ul>`,
  },
];
