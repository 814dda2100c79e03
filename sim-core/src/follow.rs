//! Stage 2's run: a creature with its brain swimming along a path (section 7),
//! scored by equation 11 and grouped by equation 12.
//!
//! Each step: the target point of Figure 7 from the centre of mass and its velocity;
//! the brain's inputs in the central body's frame; at the start of each controller
//! cycle the brain's outputs are sampled and held (`crate::brain`); one physics step;
//! then equation 11's integrand `k1 d_min - k2 v_t - k3 a_T` (lower is better):
//! d_min the distance to the path, v_t the centre of mass velocity along the nearest
//! segment's direction, a_T its acceleration towards the target point.
//!
//! Before the run the creature is set on the path: turned about its centre of mass so
//! that the way it swims straight (measured over `ORIENT_STEPS` with the brain off)
//! points along the path's first segment, and put at the path's first point.
use crate::brain::{BrainGene, Network};
use crate::development::develop;
use crate::genotype::Genotype;
use crate::path::Path;
use crate::world::{Modulation, Swimmer, WorldSettings};
use glam::{Quat, Vec3};
use serde::{Deserialize, Serialize};

/// Table 1: k1, k2, k3 of equation 11.
pub const K1: f64 = 0.1;
pub const K2: f64 = 2.0;
pub const K3: f64 = 1.0;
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
    let mut s = Swimmer::new(
        g,
        &WorldSettings {
            dt,
            ..Default::default()
        },
    );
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
    /// Arc length of the furthest path point reached (come within one body length
    /// of, following the path: see `Path::advance`), over the path's length.
    pub progress: f64,
    pub mean_path_speed: f64,
    pub heading_failure: bool,
    pub blew_up: bool,
    pub body_length: f32,
}

/// Something that watches a run step by step (the page, a trace).
pub trait Observer {
    fn step(&mut self, _s: &Swimmer, _target: Vec3, _outputs: &[f32]) {}
}
impl Observer for () {}

/// Runs `g` with `brain` (none: the zero brain, the creature as evolved) along `path`.
pub fn follow(
    g: &Genotype,
    brain: Option<&BrainGene>,
    path: &Path,
    place: &Placement,
    settings: &FollowSettings,
    observer: &mut dyn Observer,
) -> FollowReport {
    let start = path.points[0];
    let ph = develop(g).placed(Quat::from_array(place.rotation).normalize(), start);
    let body_length = ph.body_length;
    let central = ph.central;
    let dofs = ph.dofs();
    let mut s = Swimmer::from_phenotype(
        ph,
        &WorldSettings {
            dt: settings.dt,
            ..Default::default()
        },
    );
    let zero;
    let gene = match brain {
        Some(b) => b,
        None => {
            let hidden = crate::brain::inputs(dofs);
            zero = BrainGene {
                hidden,
                weights: vec![0.0; crate::brain::chromosome_length(dofs, hidden)],
            };
            &zero
        }
    };
    let mut net = Network::new(dofs, gene).expect("a validated brain fits its body");
    let gene_duration = g.cycle_duration;
    let mut input = vec![0.0f32; net.n_in];
    let mut output = vec![0.0f32; net.n_out];
    let dt = settings.dt as f64;
    let (mut integral, mut sum_d, mut max_d, mut sum_vt, mut furthest) =
        (0.0f64, 0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let mut group = Group::Survivor;
    let mut reached = 0.0f32;
    let mut heading_failure = false;
    let mut steps = 0u32;
    for step in 0..settings.steps {
        let c = s.com();
        let v = s.com_velocity();
        let (target, _) = path.target(c, v);
        let frame = s.part_rotation(central).inverse();
        let to_target = frame * (target - c);
        let heading = frame * v;
        input[..3].copy_from_slice(&to_target.normalize_or_zero().to_array());
        input[3..6].copy_from_slice(&heading.normalize_or_zero().to_array());
        input[6..].copy_from_slice(&output);
        net.forward(&input, &mut output);
        if s.at_cycle_start() && s.motor_count() == dofs {
            let n = dofs;
            s.set_modulation(Modulation {
                scale: output[..n].iter().map(|o| 1.0 + o).collect(),
                shift: output[n..2 * n].iter().map(|o| 0.5 * o).collect(),
                duration: (gene_duration * (1.0 + 0.5 * output[2 * n])).clamp(0.3, 1.2),
            });
        }
        observer.step(&s, target, &output);
        if s.step().is_err() {
            group = Group::BlewUp;
            break;
        }
        steps = step + 1;
        let (c1, v1) = (s.com(), s.com_velocity());
        let near = path.nearest(c1);
        let d_min = near.distance as f64;
        let v_t = v1.dot(path.direction(near.segment)) as f64;
        let a_t = ((v1 - v) / settings.dt).dot((target - c).normalize_or_zero()) as f64;
        integral += (K1 * d_min - K2 * v_t - K3 * a_t) * dt;
        sum_d += d_min;
        max_d = max_d.max(d_min);
        sum_vt += v_t;
        reached = path.advance(reached, c1, body_length, 3.0 * body_length);
        furthest = reached as f64;
        if steps <= settings.check_until && near.distance > settings.heading_limit {
            heading_failure = true;
            if settings.abort {
                group = Group::HeadingFailure;
                break;
            }
        }
        if settings.stop_at_end && furthest >= path.length() as f64 - 1e-3 {
            break;
        }
    }
    let n = steps.max(1) as f64;
    let mean_rate = if steps > 0 {
        integral / (steps as f64 * dt)
    } else {
        0.0
    };
    let fitness = match group {
        Group::Survivor => integral,
        Group::HeadingFailure => P_HEADING + mean_rate,
        Group::BlewUp => Q_BLOW_UP + mean_rate,
    };
    let finite = |x: f64| if x.is_finite() { x } else { 0.0 };
    FollowReport {
        fitness: finite(fitness),
        group,
        integral: finite(integral),
        steps,
        mean_dmin: finite(sum_d / n),
        max_dmin: finite(max_d),
        progress: finite(furthest / path.length() as f64).clamp(0.0, 1.0),
        mean_path_speed: finite(sum_vt / n),
        heading_failure: heading_failure || group == Group::HeadingFailure,
        blew_up: group == Group::BlewUp,
        body_length,
    }
}
