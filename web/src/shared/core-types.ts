// Generated: do not edit. The TypeScript of sim-core's settings types
// (EvolveSettings, TrainSettings, PhysicsSettings, Integrator, Muscle,
// MutationRates, GenerationRanges, DragForm), written by ts-rs from the Rust,
// and the core's defaults and caps, from sim-core/tests/ts_types.rs.
// Regenerate with `npm run types` (EVOSWIM_WRITE_TS=1 cargo test -p sim-core --test ts_types);
// `cargo test` fails while this file is not what the Rust gives.
// These are the core's full values (what it writes); what the page sends may
// leave out any field with a default (`shared/protocol.ts`).

/**
 * Everything that defines a run: the same settings give the same run. Fields
 * missing from JSON take the paper's values.
 */
export type EvolveSettings = { seed: number, population: number, generations: number, steps: number, dt: number, 
/**
 * Evolve a phase shift per controller (the paper's future work).
 */
phase_shift: boolean, 
/**
 * Stop hopeless runs at a quarter of the evaluation (section 6).
 */
interim_cull: boolean, elite_fraction: number, copy_rate: number, crossover_rate: number, graft_rate: number, random_rate: number, 
/**
 * Probability that a copy takes the fitter parent.
 */
fitter_probability: number, mutation: MutationRates, 
/**
 * The ranges new genes are drawn from (Table 1 by default).
 */
ranges: GenerationRanges, 
/**
 * The hemisphere torque of equations 6 to 8 the evaluations use.
 */
drag_form: DragForm, 
/**
 * The physics the evaluations use (`crate::physics::world::PhysicsSettings`).
 */
physics: PhysicsSettings, 
/**
 * Equation 10's heading window (s; `crate::tasks::fitness`; 0 as printed).
 */
heading_window: number, };

export type TrainSettings = { seed: number, population: number, generations: number, steps: number, dt: number, 
/**
 * Hidden nodes as a multiple of the inputs (1 to 2, section 7.2).
 */
hidden_factor: number, 
/**
 * Equation 13's starting fraction.
 */
alpha: number, 
/**
 * A heading failure: the centre of mass this many body lengths from the path.
 */
heading_limit_body_lengths: number, elite_fraction: number, copy_rate: number, crossover_rate: number, random_rate: number, fitter_probability: number, max_crossover_points: number, 
/**
 * Expected weights mutated per child, and the step.
 */
mutation_count: number, mutation_sigma: number, 
/**
 * Spread of random weights.
 */
init_sigma: number, 
/**
 * Equation 11's weights of the distance to the path, the speed along it and the
 * acceleration towards the target (Table 1: 0.1, 2.0, 1.0).
 */
k1: number, k2: number, k3: number, 
/**
 * The hemisphere torque of equations 6 to 8 the runs use.
 */
drag_form: DragForm, 
/**
 * The physics the runs use (`crate::physics::world::PhysicsSettings`).
 */
physics: PhysicsSettings, };

/**
 * The physics a run's settings file or flags choose (the part of
 * [`WorldSettings`] a person sets). Fields missing from JSON take the defaults.
 */
export type PhysicsSettings = { integrator: Integrator, 
/**
 * Physics steps a step, for the fixed and the paper's integrators.
 */
substeps: number, 
/**
 * The adaptive integrator's tolerance.
 */
tolerance: number, muscle: Muscle, };

/**
 * How a step of `dt` is integrated.
 */
export type Integrator = "adaptive" | "rosenbrock" | "fixed" | "paper";

/**
 * The muscles behind the PD motors. The paper gives no strength. As Sims scaled an
 * effector's strength with the cross-section of the parts it joins, a joint's
 * muscle has the cross-section of the thinner of its two parts, `pi r^2`, pulls with
 * the peak isometric stress `stress` of vertebrate skeletal muscle, about 0.3 MPa
 * (it varies little between vertebrates: see R. McN. Alexander, "Principles of
 * Animal Locomotion", 2003, and S. Medler, "Comparative trends in shortening
 * velocity and force production in skeletal muscles", Am. J. Physiol. 283, 2002),
 * and acts at the lever `r`: `max_torque = stress pi r^3`.
 *
 * A muscle also takes time to act: the PD servo is no quicker than the time
 * constant `time_constant` (T, fish fast muscle twitches in tens of
 * milliseconds). On a joint whose effective inertia is I (how the free-floating
 * body answers a torque on that joint alone, at rest in its first pose) the
 * stiffness is at most `I / T^2`, so no motor is a spring of more than `1 / T`
 * rad/s, whatever parts it joins. The damping is critical for that inertia. So
 * the physics resolves every motor: the error-controlled steps are a fraction of T.
 * (Before, strength scaled with the larger radius and stiffness with strength
 * alone: a thin limb on a thick body got a motor far quicker than the step, and
 * the evolved gaits were the coarse step's, not the water's; the figures are in
 * docs/model.md, "Motors and muscles".)
 */
export type Muscle = { 
/**
 * Peak stress (Pa).
 */
stress: number, 
/**
 * The servo's time constant (s).
 */
time_constant: number, };

/**
 * How often each kind of mutation happens.
 */
export type MutationRates = { 
/**
 * Expected number of numeric parameters changed per genotype.
 */
parameters_per_genotype: number, 
/**
 * Step size as a fraction of a parameter's range.
 */
step: number, 
/**
 * Probability per genotype of each graph change.
 */
add_node: number, drop_node: number, add_edge: number, drop_edge: number, recursion: number, dof_count: number, point_count: number, };

/**
 * Gene ranges, each `[min, max]` inclusive. Missing fields take Table 1's values.
 */
export type GenerationRanges = { 
/**
 * Body parts of the developed creature (Table 1: 3 to 10). Random creatures and
 * bred children outside it are drawn or bred again.
 */
body_parts: [number, number], 
/**
 * Cylinder length of a node, m (Table 1: 0.2 to 1.0).
 */
length: [number, number], 
/**
 * Cylinder radius of a node, m (Table 1: 0.1 to 0.4).
 */
radius: [number, number], 
/**
 * The joining angles of an edge, rad (Table 1: each 0 to pi; Figure 3).
 */
theta: [number, number], phi: [number, number], delta: [number, number], 
/**
 * Controller cycle duration D, s (Table 1: 0.3 to 1.2; equation 1).
 */
cycle_duration: [number, number], 
/**
 * Control points per controller (Table 1: 2 to 6; equation 1).
 */
control_points: [number, number], 
/**
 * DOF per joint (section 3: 1 to 3).
 */
dofs: [number, number], 
/**
 * An edge's child length and radius scale factors (ours: 0.5 to 2). Random edges
 * start within 0.7 to 1.3 (narrowed to this range); mutation moves them within it.
 */
scale: [number, number], };

/**
 * Which hemisphere torque to use (equations 6-8).
 */
export type DragForm = "consistent" | "printed";

/** `EvolveSettings::default()`: the paper's stage-1 values. */
export const EVOLVE_DEFAULTS: EvolveSettings = {
  "seed": 0,
  "population": 100,
  "generations": 100,
  "steps": 500,
  "dt": 0.05,
  "phase_shift": false,
  "interim_cull": true,
  "elite_fraction": 0.2,
  "copy_rate": 0.3,
  "crossover_rate": 0.3,
  "graft_rate": 0.3,
  "random_rate": 0.1,
  "fitter_probability": 0.9,
  "mutation": {
    "parameters_per_genotype": 2.0,
    "step": 0.1,
    "add_node": 0.05,
    "drop_node": 0.05,
    "add_edge": 0.05,
    "drop_edge": 0.05,
    "recursion": 0.05,
    "dof_count": 0.05,
    "point_count": 0.05
  },
  "ranges": {
    "body_parts": [3, 10],
    "length": [0.2, 1.0],
    "radius": [0.1, 0.4],
    "theta": [0.0, 3.1415927],
    "phi": [0.0, 3.1415927],
    "delta": [0.0, 3.1415927],
    "cycle_duration": [0.3, 1.2],
    "control_points": [2, 6],
    "dofs": [1, 3],
    "scale": [0.5, 2.0]
  },
  "drag_form": "consistent",
  "physics": {
    "integrator": "adaptive",
    "substeps": 1,
    "tolerance": 0.003,
    "muscle": {
      "stress": 300000.0,
      "time_constant": 0.04
    }
  },
  "heading_window": 5.0
};

/** `TrainSettings::default()`: the paper's stage-2 values. */
export const TRAIN_DEFAULTS: TrainSettings = {
  "seed": 0,
  "population": 200,
  "generations": 100,
  "steps": 1000,
  "dt": 0.05,
  "hidden_factor": 1.0,
  "alpha": 0.3,
  "heading_limit_body_lengths": 3.0,
  "elite_fraction": 0.2,
  "copy_rate": 0.3,
  "crossover_rate": 0.6,
  "random_rate": 0.1,
  "fitter_probability": 0.9,
  "max_crossover_points": 4,
  "mutation_count": 3.0,
  "mutation_sigma": 0.3,
  "init_sigma": 0.3,
  "k1": 0.1,
  "k2": 2.0,
  "k3": 1.0,
  "drag_form": "consistent",
  "physics": {
    "integrator": "adaptive",
    "substeps": 1,
    "tolerance": 0.003,
    "muscle": {
      "stress": 300000.0,
      "time_constant": 0.04
    }
  }
};

/** `GenerationRanges::CAPS`: the hard cap of each range (what `ranges` must lie within). */
export const RANGE_CAPS: GenerationRanges = {
  "body_parts": [1, 10],
  "length": [0.2, 1.0],
  "radius": [0.1, 0.4],
  "theta": [0.0, 3.1415927],
  "phi": [0.0, 3.1415927],
  "delta": [0.0, 3.1415927],
  "cycle_duration": [0.3, 1.2],
  "control_points": [2, 6],
  "dofs": [1, 3],
  "scale": [0.5, 2.0]
};

/** `mass::MUSCLE_STRESS_RANGE`: the muscle's peak stress the core accepts (Pa). */
export const MUSCLE_STRESS_RANGE: [number, number] = [10000.0, 10000000.0];

/** `mass::MUSCLE_TIME_RANGE`: the muscle's time constant the core accepts (s). */
export const MUSCLE_TIME_RANGE: [number, number] = [0.005, 0.5];

/** `fitness::MAX_HEADING_WINDOW`: the longest heading window of equation 10 (s). */
export const MAX_HEADING_WINDOW: number = 60.0;

/** `stage2::K_MAX`: the largest of equation 11's weights k1, k2, k3. */
export const K_MAX: number = 100.0;

/** `ga::POPULATION_RANGE`: the population a run may have. */
export const POPULATION_RANGE: [number, number] = [2, 10000];

/** `ga::GENERATIONS_RANGE`: the generations a run may have. */
export const GENERATIONS_RANGE: [number, number] = [1, 100000];

/** `swim::MAX_STEPS`: the most steps of one run. */
export const MAX_STEPS: number = 1000000;

/** `world::DT`: the paper's step (s), of the controllers, the brain, the fitness and the files. */
export const DT: number = 0.05;

/** `inspect::OVERLAY_HEADER`: floats before the parts in an overlay buffer (web/src/shared/overlay.ts reads it). */
export const OVERLAY_HEADER: number = 8;

/** `inspect::PART_FLOATS`: floats per body part in an overlay buffer. */
export const PART_FLOATS: number = 9;

/** `inspect::DOF_FLOATS`: floats per DOF in an overlay buffer. */
export const DOF_FLOATS: number = 14;
