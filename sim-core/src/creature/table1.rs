//! The paper's Table 1 and the bounds evoswim adds where the paper is silent.
//!
//! Values from Table 1 are marked so; the others are our choices, each with its reason.
use core::f32::consts::PI;

/// Table 1: number of body parts, 3 to 10. Development caps a body at `MAX_PARTS`;
/// the random generator and the GA keep at least `MIN_PARTS`.
pub const MIN_PARTS: usize = 3;
pub const MAX_PARTS: usize = 10;
/// Table 1: cylinder length (m), without the hemispherical ends.
pub const LENGTH: (f32, f32) = (0.2, 1.0);
/// Table 1: cylinder radius (m).
pub const RADIUS: (f32, f32) = (0.1, 0.4);
/// Table 1: theta, phi, delta in [0, pi].
pub const ANGLE: (f32, f32) = (0.0, PI);
/// Table 1: density of a body part and of water (kg/m^3).
pub const BODY_DENSITY: f32 = 1000.0;
pub const WATER_DENSITY: f32 = 1000.0;
/// Table 1: controller cycle duration (s).
pub const CYCLE_DURATION: (f32, f32) = (0.3, 1.2);
/// Table 1: control points per controller.
pub const CONTROL_POINTS: (usize, usize) = (2, 6);
/// Equation 1: each control point lies in [-1, 1].
pub const CONTROL_VALUE: (f32, f32) = (-1.0, 1.0);
/// Section 3: 1 to 3 DOF per joint.
pub const DOFS: (usize, usize) = (1, 3);
/// Ours: a DOF's limits lie within +-pi/2 (a child cannot fold through its parent's axis).
pub const DOF_LIMIT: (f32, f32) = (-PI / 2.0, PI / 2.0);
/// Ours: the child scale factors of an edge. The developed size is then clamped to
/// Table 1's ranges, so scales only matter within them.
pub const SCALE: (f32, f32) = (0.5, 2.0);
/// Ours: a recursion limit above the part cap can never matter, so it is refused.
pub const RECURSION_LIMIT: (u32, u32) = (1, MAX_PARTS as u32);
/// Ours: bounds on the graph itself, far above anything a 10-part body needs.
pub const MAX_NODES: usize = 32;
pub const MAX_EDGES: usize = 64;
/// Ours: the per-controller phase shift (the paper's future work), a fraction of a cycle.
pub const PHASE: (f32, f32) = (0.0, 1.0);
/// Section 6: a part faster than this (m/s) has blown up.
pub const BLOW_UP_SPEED: f32 = 1000.0;

/// True if `x` is finite and within `[lo, hi]`.
pub fn within(x: f32, (lo, hi): (f32, f32)) -> bool {
    x.is_finite() && x >= lo && x <= hi
}
