//! A straight-swimming run with the brain off, and its report: `evoswim swim`.
//!
//! The report is serialised here, once, so that the native CLI and the wasm build
//! print the same JSON, bit for bit.
use crate::physics::drag::DragForm;
use crate::error::InputError;
use crate::creature::genotype::Genotype;
use crate::physics::world::{check_dt, Swimmer, WorldSettings};
use serde::Serialize;

/// The longest run we accept, in steps.
pub const MAX_STEPS: u32 = 1_000_000;

#[derive(Clone, Debug, PartialEq)]
pub struct SwimSettings {
    pub steps: u32,
    pub world: WorldSettings,
}

/// Physics steps per step so far: their mean where the integrator chose them.
pub fn mean_substeps(s: &Swimmer) -> f64 {
    match s.steps_done() {
        0 => 0.0,
        n => s.physics_steps() as f64 / n as f64,
    }
}

impl SwimSettings {
    pub fn new(steps: u32, dt: f32) -> Result<Self, InputError> {
        check_steps(steps)?;
        check_dt(dt)?;
        Ok(SwimSettings {
            steps,
            world: WorldSettings {
                dt,
                ..Default::default()
            },
        })
    }
}

pub fn check_steps(steps: u32) -> Result<(), InputError> {
    if steps == 0 || steps > MAX_STEPS {
        return Err(InputError::new(
            "steps",
            format!("{steps} is out of range [1, {MAX_STEPS}]"),
        ));
    }
    Ok(())
}

/// The contract's `swim` fields, plus a few more.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SwimReport {
    /// Straight-line distance of the centre of mass, start to end (m).
    pub distance: f64,
    /// Equation 10.
    pub fitness: f64,
    /// Mean centre of mass speed (m/s).
    pub mean_speed: f64,
    /// Distance over simulated time (m/s).
    pub net_speed: f64,
    /// The developed body's longest extent (m).
    pub body_length: f32,
    /// Net speed in body lengths per second.
    pub body_lengths_per_second: f64,
    pub body_parts: usize,
    pub dofs: usize,
    pub blew_up: bool,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub blow_up_reason: Option<String>,
    /// Steps simulated (fewer than asked if it blew up).
    pub steps: u32,
    /// Physics steps per step (their mean, where adaptive).
    pub substeps: f64,
    /// How the body was integrated: "adaptive", "fixed", or "paper".
    pub integrator: &'static str,
    /// The deepest overlap over the run of two parts that are not parent and child (m).
    pub max_penetration: f32,
    pub dt: f32,
    pub time: f64,
    pub drag: DragForm,
    /// Equation 10's heading window (s; 0 as printed).
    pub heading_window: f32,
    pub solver_iterations: usize,
    pub central_body: usize,
    pub final_com: [f32; 3],
    /// Present (10) when the genome grows more parts than the body may have and the
    /// body was cut at that many (`crate::creature::development`); absent otherwise.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cut_at_parts: Option<usize>,
}

impl SwimReport {
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a report always serialises")
    }
}

/// Runs `settings.steps` steps, calling `each` after every good step.
pub fn swim_with(
    genotype: &Genotype,
    settings: &SwimSettings,
    mut each: impl FnMut(&Swimmer),
) -> SwimReport {
    let mut s = Swimmer::new(genotype, &settings.world);
    for _ in 0..settings.steps {
        if s.step().is_err() {
            break;
        }
        each(&s);
    }
    report(&s)
}

pub fn swim(genotype: &Genotype, settings: &SwimSettings) -> SwimReport {
    swim_with(genotype, settings, |_| {})
}

/// The report of a swimmer's run so far.
pub fn report(s: &Swimmer) -> SwimReport {
    let f = s.straight_fitness();
    let com = s.com();
    let ph = s.phenotype();
    let time = s.steps_done() as f64 * s.settings().dt as f64;
    let distance = f.distance(com);
    let net_speed = if time > 0.0 { distance / time } else { 0.0 };
    SwimReport {
        distance,
        fitness: f.value(com),
        mean_speed: f.mean_speed(),
        net_speed,
        body_length: ph.body_length,
        body_lengths_per_second: net_speed / ph.body_length as f64,
        body_parts: ph.parts.len(),
        dofs: ph.dofs(),
        blew_up: s.blew_up(),
        blow_up_reason: s.blow_up().map(|b| b.reason.clone()),
        steps: s.steps_done(),
        substeps: mean_substeps(s),
        integrator: s.settings().integrator.name(),
        max_penetration: s.max_penetration(),
        dt: s.settings().dt,
        time,
        drag: s.settings().drag_form,
        heading_window: s.settings().heading.window,
        solver_iterations: s.settings().solver_iterations,
        central_body: ph.central,
        final_com: com.to_array(),
        cut_at_parts: ph.cut_at_cap.then_some(ph.parts.len()),
    }
}

/// The first line of `swim --poses` (the contract's JSONL): each part's parent
/// index (-1 for the root) and radius, in part order.
pub fn poses_header(s: &Swimmer) -> String {
    let ph = s.phenotype();
    let parents: Vec<i64> = ph
        .parts
        .iter()
        .map(|p| p.parent.map_or(-1, |i| i as i64))
        .collect();
    let radii: Vec<f32> = ph.parts.iter().map(|p| p.radius).collect();
    format!(
        "{{\"parents\":{},\"radii\":{}}}",
        serde_json::to_string(&parents).expect("serialises"),
        serde_json::to_string(&radii).expect("serialises")
    )
}

/// One line of `swim --poses`: after step `n`, each part's two hemisphere centres.
pub fn poses_line(s: &Swimmer) -> String {
    let ends: Vec<[f32; 6]> = s
        .capsules()
        .iter()
        .map(|c| [c.p.x, c.p.y, c.p.z, c.q.x, c.q.y, c.q.z])
        .collect();
    format!(
        "{{\"step\":{},\"ends\":{}}}",
        s.steps_done(),
        serde_json::to_string(&ends).expect("floats serialise")
    )
}

/// The line of step 0 (the start), from a fresh world of the same creature.
pub fn poses_start_line(g: &Genotype, world: &WorldSettings) -> String {
    poses_line(&Swimmer::new(g, world))
}

/// The header and the start line, for a run without one good step.
pub fn poses_start(g: &Genotype, world: &WorldSettings) -> String {
    let s = Swimmer::new(g, world);
    format!("{}\n{}\n", poses_header(&s), poses_line(&s))
}
