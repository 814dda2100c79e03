//! Thin wasm-bindgen bindings over `sim-core`, for the page's workers and for Node.
//!
//! Every function here converts arguments, calls one `sim-core` function and converts
//! the result back; no simulation logic lives in this crate. `web/src/wasm.ts` is the
//! only TypeScript module that imports the generated package.
use sim_core::creature::genotype::Genotype;
use sim_core::tasks::swim::{swim, SwimSettings};
use sim_core::physics::world::{PhysicsSettings, Swimmer as CoreSwimmer, WorldSettings};
use wasm_bindgen::prelude::*;

fn err(e: impl std::fmt::Display) -> JsError {
    JsError::new(&e.to_string())
}

/// The crate version, to check that page and package match.
#[wasm_bindgen]
pub fn version() -> String {
    env!("CARGO_PKG_VERSION").to_string()
}

/// `PhysicsSettings` JSON (missing fields take the defaults), or the defaults.
fn physics(physics_json: Option<String>) -> Result<PhysicsSettings, JsError> {
    let p: PhysicsSettings = match physics_json {
        Some(j) => sim_core::error::parse_json(&j).map_err(err)?,
        None => PhysicsSettings::default(),
    };
    p.validate().map_err(err)?;
    Ok(p)
}

/// Straight swimming with the brain off: the same JSON as `evoswim swim`, bit for
/// bit. `physics_json`: `PhysicsSettings` (undefined: the default, converged physics;
/// `{"integrator": "fixed", "substeps": 50}` is `--substeps 50`).
#[wasm_bindgen]
pub fn swim_json(
    genome_json: &str,
    steps: u32,
    dt: f32,
    physics_json: Option<String>,
) -> Result<String, JsError> {
    let genotype = Genotype::from_json(genome_json).map_err(err)?;
    let mut settings = SwimSettings::new(steps, dt).map_err(err)?;
    let heading = settings.world.heading;
    settings.world = WorldSettings {
        heading,
        ..physics(physics_json)?.world(dt, sim_core::physics::drag::DragForm::Consistent)
    };
    Ok(swim(&genotype, &settings).to_json())
}

/// The physics settings' defaults, every field.
#[wasm_bindgen]
pub fn default_physics_json() -> String {
    serde_json::to_string(&PhysicsSettings::default()).expect("serialises")
}

/// A random valid creature within Table 1, as genome JSON (the same as `evoswim random`).
#[wasm_bindgen]
pub fn random_genome_json(seed: u64) -> String {
    sim_core::creature::random::random_genotype(seed).to_json()
}

/// Validates genome JSON; returns the normalised JSON or throws a one-line error.
#[wasm_bindgen]
pub fn validate_genome_json(genome_json: &str) -> Result<String, JsError> {
    Genotype::from_json(genome_json)
        .map(|g| g.to_json())
        .map_err(err)
}

/// A creature stepping in its own world, for drawing. Call `free()` when done.
#[wasm_bindgen]
pub struct Swimmer(CoreSwimmer);

#[wasm_bindgen]
impl Swimmer {
    #[wasm_bindgen(constructor)]
    pub fn new(genome_json: &str, dt: f32) -> Result<Swimmer, JsError> {
        let genotype = Genotype::from_json(genome_json).map_err(err)?;
        let settings = WorldSettings::with_dt(dt).map_err(err)?;
        Ok(Swimmer(CoreSwimmer::new(&genotype, &settings)))
    }

    /// Number of body parts (capsules).
    pub fn body_parts(&self) -> u32 {
        self.0.body_parts() as u32
    }

    /// Index of the central body (the part nearest the initial centre of mass).
    pub fn central_body(&self) -> u32 {
        self.0.central_body() as u32
    }

    /// `[radius, length]` per body part; length is the cylinder without its caps.
    pub fn shapes(&self) -> Vec<f32> {
        self.0.shapes()
    }

    /// Advances `n` fixed steps; returns false once the run has blown up.
    pub fn step(&mut self, n: u32) -> bool {
        for _ in 0..n {
            if self.0.step().is_err() {
                return false;
            }
        }
        true
    }

    /// 7 floats per body part: centre x, y, z and rotation quaternion x, y, z, w
    /// (the capsule's axis is its local z).
    pub fn poses(&self) -> Vec<f32> {
        self.0.poses()
    }

    /// Centre of mass of the whole creature, `[x, y, z]`.
    pub fn com(&self) -> Vec<f32> {
        self.0.com().to_array().to_vec()
    }

    pub fn steps(&self) -> u32 {
        self.0.steps_done()
    }

    pub fn time(&self) -> f64 {
        self.0.time() as f64
    }

    pub fn blew_up(&self) -> bool {
        self.0.blew_up()
    }

    /// Equation 10 fitness so far.
    pub fn fitness(&self) -> f32 {
        self.0.fitness()
    }

    /// The run so far as `evoswim swim` reports it (distance and fitness in f64),
    /// the same JSON as the CLI after as many steps.
    pub fn report_json(&self) -> String {
        sim_core::tasks::swim::report(&self.0).to_json()
    }

    /// What the last step applied, in one buffer (`sim_core::outputs::inspect`): per part the
    /// drag force and torque (world axes), per DOF the joint's anchor and axis, the
    /// motor's target and actual angle. The layout is in `sim_core::outputs::inspect`'s doc.
    pub fn overlay(&self) -> Vec<f32> {
        self.0.overlay()
    }
}

use sim_core::ga::evaluation::{evaluate, EvalSettings};
use sim_core::ga::stage1::{EvolveSettings, Stage1};
use sim_core::ga::strategy::Strategy;

/// One stage-1 evaluation, for a pool worker: the genome JSON in, the evaluation
/// JSON (`{fitness, distance, steps, outcome}`) out. `cull` is the interim cull's
/// threshold from `Evolution.cull_threshold()`, or undefined; `drag_form` is
/// `"consistent"` (undefined: the same) or `"printed"`.
#[wasm_bindgen]
pub fn evaluate_json(
    genome_json: &str,
    steps: u32,
    dt: f32,
    cull: Option<f64>,
    drag_form: Option<String>,
    physics_json: Option<String>,
    heading_window: Option<f32>,
) -> Result<String, JsError> {
    let genotype = Genotype::from_json(genome_json).map_err(err)?;
    sim_core::tasks::swim::check_steps(steps).map_err(err)?;
    sim_core::physics::world::check_dt(dt).map_err(err)?;
    let drag_form = settings_ui::drag_form(drag_form.as_deref()).map_err(err)?;
    let heading_window = heading_window.unwrap_or(sim_core::tasks::fitness::HEADING_WINDOW);
    sim_core::tasks::fitness::Heading::check(heading_window).map_err(err)?;
    let e = evaluate(
        &genotype,
        &EvalSettings {
            steps,
            dt,
            drag_form,
            physics: physics(physics_json)?,
            heading_window,
        },
        cull,
    );
    Ok(serde_json::to_string(&e).expect("evaluation serialises"))
}

/// Stage 1's genetic algorithm, ask/tell, for the coordinator worker. Call `free()`.
#[wasm_bindgen]
pub struct Evolution(Stage1);

#[wasm_bindgen]
impl Evolution {
    /// `settings_json`: `EvolveSettings` as JSON; missing fields take the paper's values.
    #[wasm_bindgen(constructor)]
    pub fn new(settings_json: &str) -> Result<Evolution, JsError> {
        let settings: EvolveSettings = sim_core::error::parse_json(settings_json).map_err(err)?;
        Stage1::new(settings).map(Evolution).map_err(err)
    }

    /// Restores a state saved by `state_json`.
    pub fn from_state(state_json: &str) -> Result<Evolution, JsError> {
        Stage1::from_json(state_json).map(Evolution).map_err(err)
    }

    /// `[{"index": i, "genome": "<genome JSON>"}]`: what is left to evaluate in this generation.
    pub fn ask_json(&self) -> String {
        let asked: Vec<serde_json::Value> = self
            .0
            .ask()
            .into_iter()
            .map(|(i, g)| serde_json::json!({ "index": i, "genome": g.to_json() }))
            .collect();
        serde_json::to_string(&asked).expect("serialises")
    }

    /// The interim cull's threshold for this generation's evaluations.
    pub fn cull_threshold(&self) -> Option<f64> {
        self.0.cull_threshold()
    }

    pub fn population(&self) -> u32 {
        self.0.settings.population as u32
    }

    /// The settings in force, as JSON.
    pub fn settings_json(&self) -> String {
        serde_json::to_string(&self.0.settings).expect("serialises")
    }

    /// The best creature so far as genome JSON with provenance, or undefined.
    pub fn champion_genome_json(&self) -> Option<String> {
        sim_core::ga::provenance::stage1_champion(&self.0, "evoswim page, stage 1").map(|g| g.to_json())
    }

    /// The best creature's evaluation, `{fitness, distance, steps, outcome}`, or undefined.
    pub fn champion_evaluation_json(&self) -> Option<String> {
        self.0
            .champion
            .as_ref()
            .map(|c| serde_json::to_string(&c.evaluation).expect("serialises"))
    }
}

use sim_core::tasks::follow::{follow, FollowReport};
use sim_core::ga::stage2::{Stage2, TrainSettings};
use sim_core::tasks::path::Path;

/// `evoswim follow` through the wasm build: the same JSON fields as the native
/// command's report (`FollowReport`), for `npm run follow:wasm`.
#[wasm_bindgen]
pub fn follow_json(
    genome_json: &str,
    path_json: &str,
    steps: Option<u32>,
    physics_json: Option<String>,
) -> Result<String, JsError> {
    let g = Genotype::from_json(genome_json).map_err(err)?;
    let path = Path::from_json(path_json).map_err(err)?;
    let physics = physics(physics_json)?;
    let (settings, place) =
        sim_core::tasks::follow::report_settings(&g, &path, steps, &physics).map_err(err)?;
    let r = follow(&g, g.brain.as_ref(), &path, &place, &settings, &mut ());
    Ok(sim_core::tasks::follow::report_json(
        &r, &g, &path, &place, &settings,
    ))
}

/// Stage 2's GA, ask/tell, for the coordinator worker. Call `free()`.
#[wasm_bindgen]
pub struct Training(Stage2);

#[wasm_bindgen]
impl Training {
    /// `settings_json`: `TrainSettings` (missing fields take the paper's values);
    /// the creature (its brain, if any, is ignored) and the path as JSON.
    #[wasm_bindgen(constructor)]
    pub fn new(
        settings_json: &str,
        genome_json: &str,
        path_json: &str,
    ) -> Result<Training, JsError> {
        let settings: TrainSettings = sim_core::error::parse_json(settings_json).map_err(err)?;
        let g = Genotype::from_json(genome_json).map_err(err)?;
        let path = Path::from_json(path_json).map_err(err)?;
        Stage2::new(settings, &g, &path).map(Training).map_err(err)
    }

    pub fn from_state(state_json: &str) -> Result<Training, JsError> {
        Stage2::from_json(state_json).map(Training).map_err(err)
    }

    /// The indices still to evaluate in this generation, as a JSON array.
    pub fn ask_json(&self) -> String {
        let idx: Vec<usize> = self.0.ask().into_iter().map(|(i, _)| i).collect();
        serde_json::to_string(&idx).expect("serialises")
    }

    /// The weight vector of individual `index`; throws a one-line error for an
    /// index outside the population (an empty vector would be a brain of no weights).
    pub fn weights(&self, index: usize) -> Result<Vec<f32>, JsError> {
        let population = &self.0.population;
        population.get(index).cloned().ok_or_else(|| {
            err(sim_core::error::InputError::new(
                "index",
                format!("{index} is not in the population of {}", population.len()),
            ))
        })
    }

    /// What a pool worker needs to evaluate this generation's brains:
    /// pass it to `evaluate_brain` with a weight vector.
    pub fn context_json(&self) -> String {
        serde_json::to_string(&self.0.context()).expect("serialises")
    }

    /// The creature with the best brain so far, as genome JSON, or undefined.
    pub fn champion_genome_json(&self) -> Option<String> {
        self.0.champion_genotype().map(|g| g.to_json())
    }
}

/// What both stages' runs give the coordinator worker, written once over
/// `sim_core::ga::strategy::Strategy`: a second `#[wasm_bindgen] impl` of each
/// run type, so that the two have the same JavaScript names.
macro_rules! run_methods {
    ($run:ident, $told:literal, $history:literal) => {
        #[wasm_bindgen]
        impl $run {
            /// The whole state, to save after every generation.
            pub fn state_json(&self) -> String {
                Strategy::state_json(&self.0)
            }

            #[doc = $told]
            /// Returns true when a generation ended.
            pub fn tell_json(&mut self, results_json: &str) -> Result<bool, JsError> {
                Strategy::tell_json(&mut self.0, results_json).map_err(err)
            }

            /// The generation being evaluated (0-based).
            pub fn generation(&self) -> u32 {
                Strategy::generation(&self.0)
            }

            pub fn generations(&self) -> u32 {
                Strategy::generations(&self.0)
            }

            pub fn is_done(&self) -> bool {
                Strategy::is_done(&self.0)
            }

            #[doc = $history]
            pub fn history_json(&self) -> String {
                Strategy::history_json(&self.0)
            }
        }
    };
}

run_methods!(
    Evolution,
    "`[{\"index\": i, \"evaluation\": {...}}]`.",
    "`[{generation, best, mean, complete, culled, blew_up, evaluated}]`."
);
run_methods!(
    Training,
    "`[{\"index\": i, \"report\": {...}}]`.",
    "`[{generation, best, mean, survivors, heading_failures, blew_up, checktime}]`."
);

/// One stage-2 evaluation for a pool worker: `context_json` from
/// `Training.context_json()`, and the weights. Returns the report JSON.
#[wasm_bindgen]
pub fn evaluate_brain(context_json: &str, weights: &[f32]) -> Result<String, JsError> {
    let ctx: sim_core::tasks::follow::EvalContext =
        sim_core::error::parse_json(context_json).map_err(err)?;
    let r: FollowReport = ctx.evaluate(weights).map_err(err)?;
    Ok(serde_json::to_string(&r).expect("serialises"))
}

/// Stage 2's evaluation of a generation's brains for a pool worker, built once
/// from `Training.context_json()` (the context parsed and its paths made once):
/// `evaluate` gives what `evaluate_brain` gives for the same context. Call `free()`.
#[wasm_bindgen]
pub struct BrainEvaluator(sim_core::tasks::follow::BrainEvaluator);

#[wasm_bindgen]
impl BrainEvaluator {
    #[wasm_bindgen(constructor)]
    pub fn new(context_json: &str) -> Result<BrainEvaluator, JsError> {
        let ctx: sim_core::tasks::follow::EvalContext =
            sim_core::error::parse_json(context_json).map_err(err)?;
        sim_core::tasks::follow::BrainEvaluator::new(&ctx)
            .map(BrainEvaluator)
            .map_err(err)
    }

    /// One brain's report JSON.
    pub fn evaluate(&self, weights: &[f32]) -> Result<String, JsError> {
        let r: FollowReport = self.0.evaluate(weights).map_err(err)?;
        Ok(serde_json::to_string(&r).expect("serialises"))
    }
}

/// A creature with its brain swimming a path, for drawing. Call `free()`.
#[wasm_bindgen]
pub struct Follower(sim_core::tasks::follow::Follower);

#[wasm_bindgen]
impl Follower {
    #[wasm_bindgen(constructor)]
    pub fn new(genome_json: &str, path_json: &str) -> Result<Follower, JsError> {
        let g = Genotype::from_json(genome_json).map_err(err)?;
        let path = Path::from_json(path_json).map_err(err)?;
        Ok(Follower(sim_core::tasks::follow::Follower::new(&g, path)))
    }

    /// Advances `n` steps; false once blown up.
    pub fn step(&mut self, n: u32) -> bool {
        (0..n).all(|_| self.0.step())
    }

    pub fn body_parts(&self) -> u32 {
        self.0.swimmer().body_parts() as u32
    }

    pub fn central_body(&self) -> u32 {
        self.0.swimmer().central_body() as u32
    }

    pub fn shapes(&self) -> Vec<f32> {
        self.0.swimmer().shapes()
    }

    /// 7 floats per part, as `Swimmer.poses()`.
    pub fn poses(&self) -> Vec<f32> {
        self.0.swimmer().poses()
    }

    pub fn com(&self) -> Vec<f32> {
        self.0.swimmer().com().to_array().to_vec()
    }

    /// The current target point (Figure 7).
    pub fn target(&self) -> Vec<f32> {
        self.0.target().to_array().to_vec()
    }

    /// The brain's latest outputs: per DOF the scale outputs, then the phase outputs,
    /// then the duration output, each in (-1, 1).
    pub fn outputs(&self) -> Vec<f32> {
        self.0.outputs().to_vec()
    }

    /// As `Swimmer.overlay()`, with the brain's scale and phase outputs per DOF.
    pub fn overlay(&self) -> Vec<f32> {
        self.0.overlay()
    }

    pub fn steps(&self) -> u32 {
        self.0.swimmer().steps_done()
    }

    pub fn blew_up(&self) -> bool {
        self.0.swimmer().blew_up()
    }

    /// The follow report so far, as JSON.
    pub fn report_json(&self) -> String {
        serde_json::to_string(&self.0.report()).expect("serialises")
    }
}

/// The settings panel's needs: the paper's settings, their validation, and a
/// creature swimming (or following a path) in water of either drag form.
mod settings_ui {
    use sim_core::physics::drag::DragForm;
    use sim_core::error::InputError;

    /// `"consistent"` (or none) or `"printed"`.
    pub fn drag_form(name: Option<&str>) -> Result<DragForm, InputError> {
        match name {
            None | Some("consistent") => Ok(DragForm::Consistent),
            Some("printed") => Ok(DragForm::Printed),
            Some(other) => Err(InputError::new(
                "drag_form",
                format!("{other:?} is neither \"consistent\" nor \"printed\""),
            )),
        }
    }
}

/// Stage 1's settings, every field: the paper's values (Table 1, section 8).
#[wasm_bindgen]
pub fn default_evolve_settings_json() -> String {
    serde_json::to_string(&EvolveSettings::default()).expect("serialises")
}

/// Stage 2's settings, every field: the paper's values (Table 1, sections 7 and 8).
#[wasm_bindgen]
pub fn default_train_settings_json() -> String {
    serde_json::to_string(&TrainSettings::default()).expect("serialises")
}

/// Checks `EvolveSettings` JSON as `new Evolution` would; returns it with every
/// field, or throws the one-line error naming the field.
#[wasm_bindgen]
pub fn check_evolve_settings_json(settings_json: &str) -> Result<String, JsError> {
    let s: EvolveSettings = sim_core::error::parse_json(settings_json).map_err(err)?;
    s.validate().map_err(err)?;
    Ok(serde_json::to_string(&s).expect("serialises"))
}

/// Checks `TrainSettings` JSON as `new Training` would; returns it with every
/// field, or throws the one-line error naming the field.
#[wasm_bindgen]
pub fn check_train_settings_json(settings_json: &str) -> Result<String, JsError> {
    let s: TrainSettings = sim_core::error::parse_json(settings_json).map_err(err)?;
    s.validate().map_err(err)?;
    Ok(serde_json::to_string(&s).expect("serialises"))
}

#[wasm_bindgen]
impl Swimmer {
    /// As the constructor, in water of drag form `drag_form` (`"consistent"` or
    /// `"printed"`), with the physics `physics_json` (`PhysicsSettings`; undefined:
    /// the default) and equation 10's heading window (s; undefined: the default).
    pub fn in_water(
        genome_json: &str,
        dt: f32,
        drag_form: &str,
        physics_json: Option<String>,
        heading_window: Option<f32>,
    ) -> Result<Swimmer, JsError> {
        let genotype = Genotype::from_json(genome_json).map_err(err)?;
        sim_core::physics::world::check_dt(dt).map_err(err)?;
        let form = settings_ui::drag_form(Some(drag_form)).map_err(err)?;
        let mut settings = physics(physics_json)?.world(dt, form);
        if let Some(w) = heading_window {
            sim_core::tasks::fitness::Heading::check(w).map_err(err)?;
            settings.heading.window = w;
        }
        Ok(Swimmer(CoreSwimmer::new(&genotype, &settings)))
    }

    /// Physics steps per step so far (their mean, where adaptive).
    pub fn substeps(&self) -> f64 {
        sim_core::tasks::swim::mean_substeps(&self.0)
    }
}

#[wasm_bindgen]
impl Follower {
    /// As the constructor, in water of drag form `drag_form` (`"consistent"` or `"printed"`).
    pub fn in_water(
        genome_json: &str,
        path_json: &str,
        drag_form: &str,
        physics_json: Option<String>,
    ) -> Result<Follower, JsError> {
        let g = Genotype::from_json(genome_json).map_err(err)?;
        let path = Path::from_json(path_json).map_err(err)?;
        let form = settings_ui::drag_form(Some(drag_form)).map_err(err)?;
        let physics = physics(physics_json)?;
        Ok(Follower(sim_core::tasks::follow::Follower::in_world(
            &g, path, form, &physics,
        )))
    }
}
