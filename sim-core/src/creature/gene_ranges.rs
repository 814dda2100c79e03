//! The ranges new genes are drawn from: random creatures (the first generation of
//! stage 1, the GA's random newcomers, added nodes and edges) and mutation steps.
//!
//! The default is the paper's Table 1: 3 to 10 body parts, cylinder length 0.2 to
//! 1.0 m, radius 0.1 to 0.4 m, theta, phi and delta in [0, pi], controller duration
//! 0.3 to 1.2 s, 2 to 6 control points per controller; and, where Table 1 is silent,
//! the fixed values evoswim always used (1 to 3 DOF per joint, section 3; the
//! edges' child scale factors 0.5 to 2, random ones starting within 0.7 to 1.3).
//! With the default, every run draws exactly the numbers it drew before these
//! ranges were settings, so old runs and files give the same results.
//!
//! A person may narrow the ranges (a class comparing thin creatures with fat ones,
//! say), never widen them: each must lie within the hard caps of
//! `crate::creature::table1`, which every genome file is validated against. The ranges are
//! gene ranges: a part grown through an edge has its node's size times the edge's
//! scale factors (multiplied along the path from the root, then clamped to the hard
//! caps by development). Set `scale` to [1, 1] for every developed part to keep its
//! node's size, and so stay within `length` and `radius`.
use crate::error::InputError;
use crate::creature::table1;
use serde::{Deserialize, Serialize};

/// Gene ranges, each `[min, max]` inclusive. Missing fields take Table 1's values.
#[cfg_attr(feature = "ts", derive(ts_rs::TS))]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GenerationRanges {
    /// Body parts of the developed creature (Table 1: 3 to 10). Random creatures and
    /// bred children outside it are drawn or bred again.
    pub body_parts: (usize, usize),
    /// Cylinder length of a node, m (Table 1: 0.2 to 1.0).
    pub length: (f32, f32),
    /// Cylinder radius of a node, m (Table 1: 0.1 to 0.4).
    pub radius: (f32, f32),
    /// The joining angles of an edge, rad (Table 1: each 0 to pi; Figure 3).
    pub theta: (f32, f32),
    pub phi: (f32, f32),
    pub delta: (f32, f32),
    /// Controller cycle duration D, s (Table 1: 0.3 to 1.2; equation 1).
    pub cycle_duration: (f32, f32),
    /// Control points per controller (Table 1: 2 to 6; equation 1).
    pub control_points: (usize, usize),
    /// DOF per joint (section 3: 1 to 3).
    pub dofs: (usize, usize),
    /// An edge's child length and radius scale factors (ours: 0.5 to 2). Random edges
    /// start within 0.7 to 1.3 (narrowed to this range); mutation moves them within it.
    pub scale: (f32, f32),
}

/// Where random edges' scale factors start, before mutation spreads them.
pub const INITIAL_SCALE: (f32, f32) = (0.7, 1.3);

impl Default for GenerationRanges {
    fn default() -> Self {
        // Table 1's ranges are the caps, but for the body parts: Table 1's start
        // at MIN_PARTS, the cap's at 1 (BODY_PARTS_CAP).
        GenerationRanges {
            body_parts: (table1::MIN_PARTS, table1::MAX_PARTS),
            ..GenerationRanges::CAPS
        }
    }
}

/// The hard caps each range must lie within (what genome validation enforces;
/// body parts: at least 1, at most the development cap).
pub const BODY_PARTS_CAP: (usize, usize) = (1, table1::MAX_PARTS);

fn check_real(field: &str, (lo, hi): (f32, f32), cap: (f32, f32)) -> Result<(), InputError> {
    for x in [lo, hi] {
        if !x.is_finite() {
            return Err(InputError::new(
                format!("ranges.{field}"),
                format!("{x} is not a finite number"),
            ));
        }
    }
    check_ordered(field, (lo, hi), cap)
}

/// `min <= max`, and both within `cap`.
fn check_ordered<T: PartialOrd + std::fmt::Display>(
    field: &str,
    (lo, hi): (T, T),
    cap: (T, T),
) -> Result<(), InputError> {
    let field = format!("ranges.{field}");
    if lo > hi {
        return Err(InputError::new(
            field,
            format!("min {lo} is above max {hi}"),
        ));
    }
    if lo < cap.0 || hi > cap.1 {
        return Err(InputError::new(
            field,
            format!("[{lo}, {hi}] is outside the allowed [{}, {}]", cap.0, cap.1),
        ));
    }
    Ok(())
}

impl GenerationRanges {
    /// The hard cap of each range, as one value: `validate` holds every range
    /// within it, and the page's settings panel bounds its controls by it.
    pub const CAPS: GenerationRanges = GenerationRanges {
        body_parts: BODY_PARTS_CAP,
        length: table1::LENGTH,
        radius: table1::RADIUS,
        theta: table1::ANGLE,
        phi: table1::ANGLE,
        delta: table1::ANGLE,
        cycle_duration: table1::CYCLE_DURATION,
        control_points: table1::CONTROL_POINTS,
        dofs: table1::DOFS,
        scale: table1::SCALE,
    };

    /// Each range is `min <= max` and lies within its hard cap; the first problem
    /// is one line naming the field, e.g. `ranges.radius: [0.05, 0.2] is outside the
    /// allowed [0.1, 0.4]`.
    pub fn validate(&self) -> Result<(), InputError> {
        let cap = &Self::CAPS;
        check_ordered("body_parts", self.body_parts, cap.body_parts)?;
        check_real("length", self.length, cap.length)?;
        check_real("radius", self.radius, cap.radius)?;
        check_real("theta", self.theta, cap.theta)?;
        check_real("phi", self.phi, cap.phi)?;
        check_real("delta", self.delta, cap.delta)?;
        check_real("cycle_duration", self.cycle_duration, cap.cycle_duration)?;
        check_ordered("control_points", self.control_points, cap.control_points)?;
        check_ordered("dofs", self.dofs, cap.dofs)?;
        check_real("scale", self.scale, cap.scale)?;
        Ok(())
    }

    /// The range random edges' scale factors are drawn from: `INITIAL_SCALE`
    /// narrowed into `scale` (with the default, exactly `INITIAL_SCALE`).
    pub fn initial_scale(&self) -> (f32, f32) {
        let (lo, hi) = self.scale;
        (INITIAL_SCALE.0.clamp(lo, hi), INITIAL_SCALE.1.clamp(lo, hi))
    }

    /// True if a developed body of `parts` parts is within `body_parts`.
    pub fn parts_ok(&self, parts: usize) -> bool {
        (self.body_parts.0..=self.body_parts.1).contains(&parts)
    }
}
