//! One evaluation of stage 1: equation 10 over a fixed number of steps, cut short by
//! a blow-up or by the interim cull.
//!
//! The interim cull (section 6): "after a quarter of the total evaluation period ...
//! removing individuals whose fitness is less than one fifth of that of the least fit
//! creature of the previous generation". Read like with like: equation 10 grows about
//! linearly with time, so the least fit complete run of the previous generation is
//! scaled to a quarter run, and a creature below a fifth of that at the quarter mark
//! is stopped: threshold = 0.25 * 0.2 * f_least. Only when f_least > 0: a fifth of a
//! negative fitness lies above it, which would cull better creatures than the least.
use crate::physics::drag::DragForm;
use crate::creature::genotype::Genotype;
use crate::physics::world::{PhysicsSettings, Swimmer, WorldSettings};
use serde::{Deserialize, Serialize};

/// How an evaluation ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    Complete,
    /// Stopped at the quarter mark by the interim cull.
    Culled,
    /// A part passed 1000 m/s or a value turned non-finite.
    BlewUp,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Evaluation {
    /// Equation 10 at the end of the run (or when it was cut short). Always finite
    /// (see [`finished`]).
    pub fitness: f64,
    pub distance: f64,
    pub steps: u32,
    pub outcome: Outcome,
}

impl Evaluation {
    pub fn complete(&self) -> bool {
        self.outcome == Outcome::Complete
    }

    /// Fitness of a complete run, `None` for one cut short.
    pub fn complete_fitness(&self) -> Option<f64> {
        self.complete().then_some(self.fitness)
    }

    /// Orders evaluations best first: every complete run above every cut-short one,
    /// then by fitness.
    pub fn better_than(&self, other: &Evaluation) -> bool {
        (self.complete(), self.fitness) > (other.complete(), other.fitness)
    }
}

/// An evaluation of individual `index` of the current generation, as it crosses a
/// worker boundary.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Scored {
    pub index: usize,
    pub evaluation: Evaluation,
}

/// What every evaluation of a run shares.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EvalSettings {
    pub steps: u32,
    pub dt: f32,
    /// The hemisphere torque (equations 6 to 8); missing in JSON: the consistent form.
    #[serde(default)]
    pub drag_form: DragForm,
    /// The physics (missing in JSON: the converged default).
    #[serde(default)]
    pub physics: PhysicsSettings,
    /// Equation 10's heading window (s; `crate::tasks::fitness`; 0 as printed).
    #[serde(default = "default_heading_window")]
    pub heading_window: f32,
}

impl Default for EvalSettings {
    fn default() -> Self {
        EvalSettings {
            steps: 500,
            dt: crate::physics::world::DT,
            drag_form: DragForm::default(),
            physics: PhysicsSettings::default(),
            heading_window: crate::tasks::fitness::HEADING_WINDOW,
        }
    }
}

fn default_heading_window() -> f32 {
    crate::tasks::fitness::HEADING_WINDOW
}

impl EvalSettings {
    pub fn world(&self) -> WorldSettings {
        WorldSettings {
            heading: crate::tasks::fitness::Heading {
                window: self.heading_window,
            },
            ..self.physics.world(self.dt, self.drag_form)
        }
    }
}

/// The interim cull's threshold for a generation, from the previous one's least fit
/// complete run (see the module doc).
pub fn cull_threshold(previous_least: Option<f64>) -> Option<f64> {
    previous_least.filter(|f| *f > 0.0).map(|f| 0.25 * 0.2 * f)
}

/// Evaluates one genotype. Pure: the same inputs give the same result on any thread.
pub fn evaluate(g: &Genotype, settings: &EvalSettings, cull: Option<f64>) -> Evaluation {
    let mut s = Swimmer::new(g, &settings.world());
    let quarter = settings.steps / 4;
    let mut outcome = Outcome::Complete;
    for step in 1..=settings.steps {
        if s.step().is_err() {
            outcome = Outcome::BlewUp;
            break;
        }
        if step == quarter {
            if let Some(t) = cull {
                if (s.fitness() as f64) < t {
                    outcome = Outcome::Culled;
                    break;
                }
            }
        }
    }
    let f = s.straight_fitness();
    finished(
        f.value(s.com()),
        f.distance(s.com()),
        s.steps_done(),
        outcome,
    )
}

/// The evaluation of a run that ended as `outcome`.
///
/// Its figures are finite by construction: the world ends a run at its first
/// non-finite or runaway state (`Swimmer::step`), and the figures are those of its
/// last good step. A figure that is not finite is therefore a fault, not a result,
/// and is not passed off as a plausible number such as 0: the run is reported as
/// blown up with the worst fitness there is, `f64::MIN` (JSON has no infinity), and
/// no distance.
pub fn finished(fitness: f64, distance: f64, steps: u32, outcome: Outcome) -> Evaluation {
    if fitness.is_finite() && distance.is_finite() {
        Evaluation {
            fitness,
            distance,
            steps,
            outcome,
        }
    } else {
        Evaluation {
            fitness: f64::MIN,
            distance: 0.0,
            steps,
            outcome: Outcome::BlewUp,
        }
    }
}
