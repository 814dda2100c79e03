//! Stage 2's run: a creature with its brain swimming along a path (section 7),
//! scored by equation 11 and grouped by equation 12.
//!
//! Each step: the target point of Figure 7 from the centre of mass and its velocity;
//! the brain's inputs in the central body's frame; at the start of each controller
//! cycle the brain's outputs are sampled and held (`crate::creature::brain`); one physics step;
//! then equation 11's integrand `k1 d_min - k2 v_t - k3 a_T` (lower is better):
//! d_min the distance to the path, v_t the centre of mass velocity along the nearest
//! segment's direction, a_T its acceleration towards the target point. "The path"
//! and "nearest" are the branch the creature is on (`Follower::branch`): the stretch
//! from the reached arc to a body length beyond it, never a stretch of a path that
//! crosses or passes near itself that the creature has not swum to (docs/model.md,
//! "Stage 2").
//!
//! Before the run the creature is set on the path: turned about its centre of mass so
//! that the way it swims straight (measured over `ORIENT_STEPS` with the brain off)
//! points along the path's first segment, and put at the path's first point.
use crate::creature::brain::{BrainGene, Network};
use crate::creature::development::{develop, develop_with};
use crate::physics::drag::DragForm;
use crate::creature::genotype::Genotype;
use crate::tasks::path::Path;
use crate::physics::world::{Modulation, PhysicsSettings, Swimmer};
use glam::{Quat, Vec3};
use serde::{Deserialize, Serialize};

/// Table 1: k1, k2, k3 of equation 11.
pub const K1: f64 = 0.1;
pub const K2: f64 = 2.0;
pub const K3: f64 = 1.0;
/// Equation 11's weights `[k1, k2, k3]`, Table 1's values.
pub const K: [f64; 3] = [K1, K2, K3];

fn table1_k() -> [f64; 3] {
    K
}
/// Equation 12's penalties for a heading failure and a blow-up, far above any
/// integral of equation 11 a run can reach.
pub const P_HEADING: f64 = 1.0e6;
pub const Q_BLOW_UP: f64 = 2.0e6;
/// Steps of straight swimming used to find the creature's heading.
pub const ORIENT_STEPS: u32 = 200;

/// How a stage-2 run ended (equation 12's groups).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Group {
    Survivor,
    HeadingFailure,
    BlewUp,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FollowSettings {
    pub steps: u32,
    pub dt: f32,
    /// A centre of mass further than this from the path (m) is a heading failure.
    pub heading_limit: f32,
    /// Failures are checked only up to this step (equation 13's checktime); and a
    /// run is stopped at its first failure only when `abort` is set.
    pub check_until: u32,
    pub abort: bool,
    /// Stop once the far end of the path is reached.
    pub stop_at_end: bool,
    /// Equation 11's `[k1, k2, k3]`; missing in JSON: Table 1's `[0.1, 2.0, 1.0]`.
    #[serde(default = "table1_k")]
    pub k: [f64; 3],
    /// The hemisphere torque (equations 6 to 8); missing in JSON: the consistent form.
    #[serde(default)]
    pub drag_form: DragForm,
    /// The physics; missing in JSON: the converged default.
    #[serde(default)]
    pub physics: PhysicsSettings,
}

/// Where the creature starts: its rotation about its centre of mass and the
/// straight-swimming speed measured while finding it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Placement {
    pub rotation: [f32; 4],
    pub straight_speed: f32,
}

/// Measures the creature's straight-swimming heading and turns it onto the path.
pub fn placement(g: &Genotype, path: &Path, dt: f32) -> Placement {
    placement_in(
        g,
        path,
        dt,
        DragForm::Consistent,
        &PhysicsSettings::default(),
    )
}

/// `placement` in water of the given drag form, with the given physics.
pub fn placement_in(
    g: &Genotype,
    path: &Path,
    dt: f32,
    drag_form: DragForm,
    physics: &PhysicsSettings,
) -> Placement {
    let mut s = Swimmer::new(g, &physics.world(dt, drag_form));
    let start = s.com();
    for _ in 0..ORIENT_STEPS {
        if s.step().is_err() {
            break;
        }
    }
    let d = s.com() - start;
    let time = s.steps_done().max(1) as f32 * dt;
    let rotation = if d.length() > 1e-6 {
        Quat::from_rotation_arc(d.normalize(), path.direction(0))
    } else {
        Quat::IDENTITY
    };
    Placement {
        rotation: rotation.to_array(),
        straight_speed: d.length() / time,
    }
}

/// The outcome of one run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FollowReport {
    /// Equation 11 for a survivor; P or Q plus the mean of the integrand up to the
    /// abort for a failure (equation 12). Lower is better.
    pub fitness: f64,
    pub group: Group,
    /// The integral of equation 11 over the steps run.
    pub integral: f64,
    pub steps: u32,
    pub mean_dmin: f64,
    pub max_dmin: f64,
    /// The reached arc over the path's length: how far along the path the creature
    /// has swum, moved only forward along the path, only to points the centre of
    /// mass came within a body length of, by at most what it swam in a step
    /// (`Path::advance`). 0 at the start.
    pub progress: f64,
    pub mean_path_speed: f64,
    pub heading_failure: bool,
    pub blew_up: bool,
    pub body_length: f32,
    /// Physics steps per step (their mean, where adaptive).
    #[serde(default)]
    pub substeps: f64,
    /// The deepest overlap of two parts that are not parent and child (m).
    #[serde(default)]
    pub max_penetration: f32,
}

/// Something that watches a run step by step (the page, a trace).
pub trait Observer {
    fn step(&mut self, _s: &Swimmer, _target: Vec3, _outputs: &[f32]) {}
}
impl Observer for () {}

/// A creature with its brain on a path, stepped one step at a time (the page draws
/// it; `follow` runs it to the end).
pub struct Follower {
    swimmer: Swimmer,
    net: Network,
    path: Path,
    central: usize,
    dofs: usize,
    gene_duration: f32,
    body_length: f32,
    input: Vec<f32>,
    output: Vec<f32>,
    target: Vec3,
    heading_limit: f32,
    check_until: u32,
    k: [f64; 3],
    integral: f64,
    sum_d: f64,
    max_d: f64,
    sum_vt: f64,
    /// Arc length of the furthest point of the path reached (see `Path::advance`).
    reached: f32,
    /// Arc length of the last target.
    target_arc: f32,
    /// The length of the centre of mass's track, step by step (m).
    swum: f32,
    heading_failure: bool,
    steps: u32,
}

impl Follower {
    /// Sets `g` on `path` by its own heading (`placement`), with its brain or none.
    pub fn new(g: &Genotype, path: Path) -> Follower {
        Follower::in_water(g, path, DragForm::Consistent)
    }

    /// `new` in water of the given drag form (equations 6 to 8).
    pub fn in_water(g: &Genotype, path: Path, drag_form: DragForm) -> Follower {
        Follower::in_world(g, path, drag_form, &PhysicsSettings::default())
    }

    /// `new` in water of the given drag form, with the given physics.
    pub fn in_world(
        g: &Genotype,
        path: Path,
        drag_form: DragForm,
        physics: &PhysicsSettings,
    ) -> Follower {
        let place = placement_in(g, &path, crate::physics::world::DT, drag_form, physics);
        let body_length = develop(g).body_length;
        let settings = FollowSettings {
            steps: u32::MAX,
            dt: crate::physics::world::DT,
            heading_limit: HEADING_LIMIT_BODY_LENGTHS * body_length,
            check_until: u32::MAX,
            abort: false,
            stop_at_end: false,
            k: K,
            drag_form,
            physics: *physics,
        };
        Follower::with(g, g.brain.as_ref(), path, &place, &settings)
    }

    pub fn with(
        g: &Genotype,
        brain: Option<&BrainGene>,
        path: Path,
        place: &Placement,
        settings: &FollowSettings,
    ) -> Follower {
        let world = settings.physics.world(settings.dt, settings.drag_form);
        let ph = develop_with(g, &world.muscle)
            .placed(Quat::from_array(place.rotation).normalize(), path.points[0]);
        let body_length = ph.body_length;
        let central = ph.central;
        let dofs = ph.dofs();
        let swimmer = Swimmer::from_phenotype(ph, &world);
        let zero;
        let gene = match brain {
            Some(b) => b,
            None => {
                let hidden = crate::creature::brain::inputs(dofs);
                zero = BrainGene {
                    hidden,
                    weights: vec![0.0; crate::creature::brain::chromosome_length(dofs, hidden)],
                };
                &zero
            }
        };
        let net = Network::new(dofs, gene).expect("a validated brain fits its body");
        Follower {
            input: vec![0.0; net.n_in],
            output: vec![0.0; net.n_out],
            net,
            target: path.points[0],
            path,
            central,
            dofs,
            gene_duration: g.cycle_duration,
            body_length,
            swimmer,
            heading_limit: settings.heading_limit,
            check_until: settings.check_until,
            k: settings.k,
            integral: 0.0,
            sum_d: 0.0,
            max_d: 0.0,
            sum_vt: 0.0,
            reached: 0.0,
            target_arc: 0.0,
            swum: 0.0,
            heading_failure: false,
            steps: 0,
        }
    }

    pub fn swimmer(&self) -> &Swimmer {
        &self.swimmer
    }

    pub fn target(&self) -> Vec3 {
        self.target
    }

    pub fn outputs(&self) -> &[f32] {
        &self.output
    }

    /// The point of the path nearest `x` on the branch the creature is on: between
    /// the reached arc and one body length beyond it. The target, `d_min` and `v_t`
    /// are taken from it, never from the globally nearest point, which on a path
    /// that crosses or passes near itself may lie on a stretch not yet swum (or
    /// already swum).
    pub fn branch(&self, x: Vec3) -> crate::tasks::path::Nearest {
        self.path
            .nearest_between(x, self.reached, self.reached + self.body_length)
    }

    /// Arc length of the furthest point of the path reached so far (m).
    pub fn reached_arc(&self) -> f32 {
        self.reached
    }

    /// Arc length of the last target point (m).
    pub fn target_arc(&self) -> f32 {
        self.target_arc
    }

    /// The length of the centre of mass's track so far, step by step (m): the
    /// reached arc never exceeds it.
    pub fn swum(&self) -> f32 {
        self.swum
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    /// True once the far end of the path has been reached.
    pub fn at_end(&self) -> bool {
        self.reached as f64 >= self.path.length() as f64 - 1e-3
    }

    /// One step: target, brain, physics, equation 11. False if it blew up.
    pub fn step(&mut self) -> bool {
        let c = self.swimmer.com();
        let v = self.swimmer.com_velocity();
        let near = self.branch(c);
        let (target, target_arc) = self.path.target_from(c, v, near);
        self.target = target;
        self.target_arc = target_arc;
        let s = &mut self.swimmer;
        let frame = s.part_rotation(self.central).inverse();
        self.input[..3].copy_from_slice(&(frame * (target - c)).normalize_or_zero().to_array());
        self.input[3..6].copy_from_slice(&(frame * v).normalize_or_zero().to_array());
        self.input[6..].copy_from_slice(&self.output);
        self.net.forward(&self.input, &mut self.output);
        if s.at_cycle_start() && s.motor_count() == self.dofs {
            let (n, o) = (self.dofs, &self.output);
            s.set_modulation(Modulation {
                scale: o[..n].iter().map(|o| 1.0 + o).collect(),
                shift: o[n..2 * n].iter().map(|o| 0.5 * o).collect(),
                duration: (self.gene_duration * (1.0 + 0.5 * o[2 * n])).clamp(0.3, 1.2),
            });
        }
        if s.step().is_err() {
            return false;
        }
        self.steps += 1;
        let dt = s.settings().dt;
        let (c1, v1) = (s.com(), s.com_velocity());
        self.swum += c1.distance(c);
        self.reached = self
            .path
            .advance(self.reached, c1, self.body_length, c1.distance(c));
        let near = self.branch(c1);
        let d_min = near.distance as f64;
        let v_t = v1.dot(self.path.direction(near.segment)) as f64;
        let a_t = ((v1 - v) / dt).dot((target - c).normalize_or_zero()) as f64;
        let [k1, k2, k3] = self.k;
        self.integral += (k1 * d_min - k2 * v_t - k3 * a_t) * dt as f64;
        self.sum_d += d_min;
        self.max_d = self.max_d.max(d_min);
        self.sum_vt += v_t;
        if self.steps <= self.check_until && near.distance > self.heading_limit {
            self.heading_failure = true;
        }
        true
    }

    /// The report so far; `group` from how the run ended.
    ///
    /// Every figure is finite by construction: the world ends a run at its first
    /// non-finite or runaway state (`Swimmer::step`), and the figures are those of
    /// its last good step. A figure that is not finite is therefore a fault, not a
    /// result, and is not passed off as a plausible number such as 0: the run is
    /// reported as blown up with the worst fitness there is, `f64::MAX` (JSON has no
    /// infinity), so it ranks after every real run; each non-finite figure takes its
    /// worst value too (see [`or_worst`]).
    pub fn report_as(&self, group: Group) -> FollowReport {
        let dt = self.swimmer.settings().dt as f64;
        let n = self.steps.max(1) as f64;
        let mean_rate = if self.steps > 0 {
            self.integral / (self.steps as f64 * dt)
        } else {
            0.0
        };
        let fitness = match group {
            Group::Survivor => self.integral,
            Group::HeadingFailure => P_HEADING + mean_rate,
            Group::BlewUp => Q_BLOW_UP + mean_rate,
        };
        let (mean_dmin, mean_path_speed) = (self.sum_d / n, self.sum_vt / n);
        let progress = self.reached as f64 / self.path.length() as f64;
        let figures = [
            fitness,
            self.integral,
            mean_dmin,
            self.max_d,
            progress,
            mean_path_speed,
        ];
        let (group, fitness) = if figures.iter().all(|x| x.is_finite()) {
            (group, fitness)
        } else {
            (Group::BlewUp, f64::MAX)
        };
        FollowReport {
            fitness,
            group,
            integral: or_worst(self.integral, f64::MAX),
            steps: self.steps,
            mean_dmin: or_worst(mean_dmin, f64::MAX),
            max_dmin: or_worst(self.max_d, f64::MAX),
            progress: or_worst(progress, 0.0).clamp(0.0, 1.0),
            mean_path_speed: or_worst(mean_path_speed, f64::MIN),
            heading_failure: self.heading_failure || group == Group::HeadingFailure,
            blew_up: group == Group::BlewUp,
            body_length: self.body_length,
            substeps: crate::tasks::swim::mean_substeps(&self.swimmer),
            max_penetration: self.swimmer.max_penetration(),
        }
    }

    pub fn report(&self) -> FollowReport {
        self.report_as(if self.swimmer.blew_up() {
            Group::BlewUp
        } else {
            Group::Survivor
        })
    }
}

/// `x`, or `worst` where `x` is not finite (see `Follower::report_as`): the worst a
/// figure can be in its own sense, the largest distance or fitness (lower is
/// better), the least progress or speed.
fn or_worst(x: f64, worst: f64) -> f64 {
    if x.is_finite() {
        x
    } else {
        worst
    }
}

/// Runs `g` with `brain` (none: the zero brain, the creature as evolved) along `path`.
pub fn follow(
    g: &Genotype,
    brain: Option<&BrainGene>,
    path: &Path,
    place: &Placement,
    settings: &FollowSettings,
    observer: &mut dyn Observer,
) -> FollowReport {
    let mut f = Follower::with(g, brain, path.clone(), place, settings);
    for _ in 0..settings.steps {
        if !f.step() {
            return f.report_as(Group::BlewUp);
        }
        observer.step(&f.swimmer, f.target, &f.output);
        if settings.abort && f.heading_failure {
            return f.report_as(Group::HeadingFailure);
        }
        if settings.stop_at_end && f.at_end() {
            break;
        }
    }
    f.report_as(Group::Survivor)
}

/// A heading failure: the centre of mass this many body lengths from the path.
pub const HEADING_LIMIT_BODY_LENGTHS: f32 = 3.0;

/// The settings of `evoswim follow`: without `steps`, long enough to swim the whole
/// path at the creature's straight speed twice over (200 to 50,000 steps).
pub fn report_settings(
    g: &Genotype,
    path: &Path,
    steps: Option<u32>,
    physics: &PhysicsSettings,
) -> Result<(FollowSettings, Placement), crate::error::InputError> {
    let dt = crate::physics::world::DT;
    if let Some(n) = steps {
        crate::tasks::swim::check_steps(n)?;
    }
    physics.validate()?;
    let place = placement_in(g, path, dt, DragForm::Consistent, physics);
    let body_length = develop(g).body_length;
    let auto = if place.straight_speed > 1e-3 {
        (2.0 * path.length() as f64 / place.straight_speed as f64 / dt as f64).ceil() as u64
    } else {
        20_000
    };
    let steps = steps.unwrap_or(auto.clamp(200, 50_000) as u32);
    Ok((
        FollowSettings {
            steps,
            dt,
            heading_limit: HEADING_LIMIT_BODY_LENGTHS * body_length,
            check_until: steps,
            abort: false,
            stop_at_end: true,
            k: K,
            drag_form: DragForm::Consistent,
            physics: *physics,
        },
        place,
    ))
}

/// The JSON `evoswim follow` prints (and `follow:wasm`), the same bytes from both.
pub fn report_json(
    r: &FollowReport,
    g: &Genotype,
    path: &Path,
    place: &Placement,
    settings: &FollowSettings,
) -> String {
    let mut v = serde_json::to_value(r).expect("serialises");
    v["brain"] = serde_json::json!(g.brain.is_some());
    v["path_length"] = serde_json::json!(path.length());
    v["straight_speed"] = serde_json::json!(place.straight_speed);
    v["steps_asked"] = serde_json::json!(settings.steps);
    v["heading_limit"] = serde_json::json!(settings.heading_limit);
    let ph = develop(g);
    if ph.cut_at_cap {
        v["cut_at_parts"] = serde_json::json!(ph.parts.len());
    }
    serde_json::to_string_pretty(&v).expect("serialises")
}

/// Everything a pool worker needs to evaluate brains of one stage-2 generation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EvalContext {
    pub creature: Genotype,
    pub path_points: Vec<[f32; 3]>,
    pub placement: Placement,
    pub settings: FollowSettings,
    pub hidden: usize,
    /// More training paths (a remedy for the local optima of section 8): a brain
    /// is then scored on every path, see [`combine`].
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub extra_paths: Vec<Vec<[f32; 3]>>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub extra_placements: Vec<Placement>,
}

fn to_path(points: &[[f32; 3]]) -> Result<Path, crate::error::InputError> {
    Path::new(points.iter().map(|p| Vec3::from(*p)).collect())
}

impl EvalContext {
    /// One brain's report; builds a [`BrainEvaluator`] for it alone (to evaluate
    /// many brains of a generation, build that once).
    pub fn evaluate(&self, weights: &[f32]) -> Result<FollowReport, crate::error::InputError> {
        BrainEvaluator::new(self)?.evaluate(weights)
    }
}

/// Stage 2's evaluation of a generation's brains, built once from its
/// [`EvalContext`]: the paths made and the context checked once, not for every
/// brain. Evaluating is pure, so any thread or worker may share one.
#[derive(Clone, Debug)]
pub struct BrainEvaluator {
    creature: Genotype,
    /// The brain's length for this creature (`crate::creature::brain::chromosome_length`).
    weights: usize,
    hidden: usize,
    /// The training path first, then any more, each with its placement.
    runs: Vec<(Path, Placement)>,
    settings: FollowSettings,
}

impl BrainEvaluator {
    /// Refuses, in one line, a context whose extra paths and placements do not
    /// pair up, or whose paths are not valid.
    pub fn new(ctx: &EvalContext) -> Result<BrainEvaluator, crate::error::InputError> {
        if ctx.extra_paths.len() != ctx.extra_placements.len() {
            return Err(crate::error::InputError::new(
                "extra_placements",
                "one placement per extra path",
            ));
        }
        let mut runs = vec![(to_path(&ctx.path_points)?, ctx.placement)];
        for (points, place) in ctx.extra_paths.iter().zip(&ctx.extra_placements) {
            runs.push((to_path(points)?, *place));
        }
        Ok(BrainEvaluator {
            weights: crate::creature::brain::chromosome_length(develop(&ctx.creature).dofs(), ctx.hidden),
            creature: ctx.creature.clone(),
            hidden: ctx.hidden,
            runs,
            settings: ctx.settings.clone(),
        })
    }

    /// One brain's report on every path (one path: its `follow`; more:
    /// [`combine`]d). Refuses weights that do not fit the creature.
    pub fn evaluate(&self, weights: &[f32]) -> Result<FollowReport, crate::error::InputError> {
        if weights.len() != self.weights {
            return Err(crate::error::InputError::new(
                "weights",
                "do not fit the creature",
            ));
        }
        let brain = BrainGene {
            hidden: self.hidden,
            weights: weights.to_vec(),
        };
        let reports: Vec<FollowReport> = self
            .runs
            .iter()
            .map(|(path, place)| {
                follow(
                    &self.creature,
                    Some(&brain),
                    path,
                    place,
                    &self.settings,
                    &mut (),
                )
            })
            .collect();
        Ok(combine(&reports))
    }
}

/// One score for a brain run on several paths: the worst group, the sum of the
/// fitnesses (so each failure adds its P or Q), the mean distances and speeds, the
/// least progress.
pub fn combine(reports: &[FollowReport]) -> FollowReport {
    if reports.len() == 1 {
        return reports[0].clone();
    }
    let n = reports.len() as f64;
    let group = reports
        .iter()
        .map(|r| r.group)
        .max()
        .unwrap_or(Group::Survivor);
    FollowReport {
        fitness: reports.iter().map(|r| r.fitness).sum(),
        group,
        integral: reports.iter().map(|r| r.integral).sum(),
        steps: reports.iter().map(|r| r.steps).sum(),
        mean_dmin: reports.iter().map(|r| r.mean_dmin).sum::<f64>() / n,
        max_dmin: reports.iter().map(|r| r.max_dmin).fold(0.0, f64::max),
        progress: reports.iter().map(|r| r.progress).fold(1.0, f64::min),
        mean_path_speed: reports.iter().map(|r| r.mean_path_speed).sum::<f64>() / n,
        heading_failure: reports.iter().any(|r| r.heading_failure),
        blew_up: reports.iter().any(|r| r.blew_up),
        body_length: reports[0].body_length,
        substeps: reports.iter().map(|r| r.substeps).sum::<f64>() / n,
        max_penetration: reports
            .iter()
            .map(|r| r.max_penetration)
            .fold(0.0, f32::max),
    }
}

/// A report of individual `index`, as it crosses a worker boundary.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ScoredReport {
    pub index: usize,
    pub report: FollowReport,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_run_that_went_non_finite_is_a_blow_up_with_the_worst_fitness() {
        // Before, a non-finite figure was reported as 0: a plausible survivor's score.
        let path = Path::new(vec![Vec3::ZERO, Vec3::new(30.0, 0.0, 0.0)]).unwrap();
        let mut f = Follower::new(&crate::creature::random::random_genotype(3), path);
        for _ in 0..20 {
            assert!(f.step());
        }
        let honest = f.report_as(Group::Survivor);
        assert_eq!(honest.group, Group::Survivor);
        assert!(honest.fitness.is_finite() && honest.fitness < Q_BLOW_UP);
        let real_blow_up = f.report_as(Group::BlewUp);
        f.integral = f64::NAN;
        let r = f.report_as(Group::Survivor);
        assert_eq!((r.group, r.blew_up), (Group::BlewUp, true));
        assert_eq!((r.fitness, r.integral), (f64::MAX, f64::MAX));
        assert!((r.group, r.fitness) > (real_blow_up.group, real_blow_up.fitness));
        // The report still crosses JSON (a worker boundary) as it is.
        let back: FollowReport = serde_json::from_str(&serde_json::to_string(&r).unwrap()).unwrap();
        assert_eq!(back, r);
        // A non-finite distance alone does it too, and takes its own worst value.
        f.integral = honest.integral;
        f.sum_d = f64::INFINITY;
        let r = f.report_as(Group::Survivor);
        assert_eq!(
            (r.group, r.fitness, r.mean_dmin),
            (Group::BlewUp, f64::MAX, f64::MAX)
        );
    }
}
