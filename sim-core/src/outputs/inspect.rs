//! Read-only introspection of a running world, for the page's classroom overlays
//! and figures: what the simulation applied in its last step, read from its own
//! state, never recomputed by the page.
//!
//! - Per body part ([`PartDrag`]): the drag force and torque of equations 2 to 9
//!   (as bounded by [`crate::physics::drag::limited_drag`]) that `Swimmer::step` applied in
//!   the last step, in world axes, as the world handed them to the engine.
//! - Per joint DOF ([`DofState`]): the joint's anchor and its hinge axis in world
//!   coordinates, the target angle the PD motor aimed for in the last step
//!   (equation 1, or the brain's modulated signal, mapped onto the DOF's limits)
//!   and the joint's actual angle after it (Figure 9's lower plot).
//! - With a brain ([`crate::tasks::follow::Follower`]): per DOF the network's scale and
//!   phase outputs (Figure 9's upper plot) and the values held for this cycle.
//!
//! [`Swimmer::overlay`] and [`Follower::overlay`] pack all of it into one flat
//! `f32` buffer (layout in [`OVERLAY_HEADER`], [`PART_FLOATS`], [`DOF_FLOATS`]),
//! so the page gets it in one call a frame.
use crate::tasks::follow::Follower;
use crate::physics::world::Swimmer;
use glam::Vec3;

/// The drag on one capsule as applied in the last step (world axes).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PartDrag {
    /// The capsule's centre (m), where the force acts.
    pub centre: Vec3,
    /// Equation 2's force (N).
    pub force: Vec3,
    /// Equation 9's torque (N m).
    pub torque: Vec3,
}

/// One motorised joint DOF, now.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DofState {
    /// The body part whose joint (to its parent) this DOF belongs to.
    pub part: usize,
    /// The hinge's axis in the child's frame: 0 x, 1 y, 2 z (the twist).
    pub axis_index: usize,
    /// The joint centre (m, world).
    pub anchor: Vec3,
    /// The hinge axis (unit, world).
    pub axis: Vec3,
    /// The angle (rad) the motor aimed for in the last step.
    pub target: f32,
    /// The joint's angle (rad) now.
    pub angle: f32,
    /// The brain's scale held for this cycle (`1 + o`; 1 without a brain).
    pub held_scale: f32,
    /// The brain's time warp held for this cycle (cycles; 0 without a brain).
    pub held_shift: f32,
}

/// Floats before the per-part block: body parts, DOFs, brain (1 or 0), time (s),
/// steps, the cycle duration in force (s), the brain's duration output (NaN
/// without a brain), the phase within the cycle (0 to 1).
pub const OVERLAY_HEADER: usize = 8;
/// Floats per body part: centre xyz, drag force xyz, drag torque xyz.
pub const PART_FLOATS: usize = 9;
/// Floats per DOF: anchor xyz, axis xyz, target angle, actual angle, part, axis
/// index, held scale, held shift, the network's scale output and phase output
/// (the last two NaN without a brain).
pub const DOF_FLOATS: usize = 14;

impl Swimmer {
    /// The drag applied to every body part in the last step (zero before the first).
    pub fn part_drags(&self) -> Vec<PartDrag> {
        self.drags
            .iter()
            .enumerate()
            .map(|(b, &(force, torque))| PartDrag {
                centre: self.engine.state(b).position,
                force,
                torque,
            })
            .collect()
    }

    /// Every motorised DOF in body-part order, then DOF order (the order of
    /// [`crate::physics::world::Modulation`]). Empty when the motors are off.
    pub fn dof_states(&self) -> Vec<DofState> {
        let modulation = self.modulation.as_ref();
        self.motors
            .iter()
            .enumerate()
            .map(|(k, m)| {
                let (anchor, axis) = self.engine.hinge_frame(k);
                DofState {
                    part: m.part,
                    axis_index: m.axis,
                    anchor,
                    axis,
                    target: self.targets[k],
                    angle: self.engine.hinge_angle(k),
                    held_scale: modulation.map_or(1.0, |b| b.scale[k]),
                    held_shift: modulation.map_or(0.0, |b| b.shift[k]),
                }
            })
            .collect()
    }

    /// Everything above in one buffer (module doc), without brain outputs.
    pub fn overlay(&self) -> Vec<f32> {
        self.pack_overlay(None)
    }

    fn pack_overlay(&self, outputs: Option<&[f32]>) -> Vec<f32> {
        let drags = self.part_drags();
        let dofs = self.dof_states();
        let n = dofs.len();
        let (duration, phase) = match &self.modulation {
            Some(b) => (b.duration, self.cycle_phase()),
            None => {
                let d = self.phenotype().cycle_duration;
                (d, (self.time() / d).fract())
            }
        };
        // The duration output is the last of the network's 2N + 1 outputs.
        let out = |i: usize| {
            outputs
                .filter(|o| o.len() == 2 * n + 1)
                .map_or(f32::NAN, |o| o[i])
        };
        let mut v = Vec::with_capacity(OVERLAY_HEADER + PART_FLOATS * drags.len() + DOF_FLOATS * n);
        v.extend_from_slice(&[
            drags.len() as f32,
            n as f32,
            if outputs.is_some() { 1.0 } else { 0.0 },
            self.time(),
            self.steps_done() as f32,
            duration,
            out(2 * n),
            phase,
        ]);
        for d in &drags {
            v.extend_from_slice(&d.centre.to_array());
            v.extend_from_slice(&d.force.to_array());
            v.extend_from_slice(&d.torque.to_array());
        }
        for (k, d) in dofs.iter().enumerate() {
            v.extend_from_slice(&d.anchor.to_array());
            v.extend_from_slice(&d.axis.to_array());
            v.extend_from_slice(&[
                d.target,
                d.angle,
                d.part as f32,
                d.axis_index as f32,
                d.held_scale,
                d.held_shift,
                out(k),
                out(n + k),
            ]);
        }
        v
    }
}

impl Follower {
    /// The swimmer's overlay with the brain's outputs of the last step: per DOF
    /// its scale and phase outputs, and the duration output in the header.
    pub fn overlay(&self) -> Vec<f32> {
        self.swimmer().pack_overlay(Some(self.outputs()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::creature::controller::{control_signal, target_angle};
    use crate::creature::development::develop;
    use crate::physics::drag::{limited_drag, DragCoefficients};
    use crate::tasks::path::Path;
    use crate::creature::random::random_genotype;
    use crate::creature::table1::WATER_DENSITY;
    use crate::physics::world::WorldSettings;

    fn swimmer(seed: u64) -> Swimmer {
        Swimmer::new(&random_genotype(seed), &WorldSettings::default())
    }

    /// Part `i`'s drag shown is `f`, `t` (world axes), to f32 rounding.
    fn assert_drag(i: usize, d: &PartDrag, f: Vec3, t: Vec3) {
        let close = |a: Vec3, b: Vec3| (a - b).length() <= 1e-4 * b.length().max(1.0);
        assert!(close(d.force, f), "part {i}: {} vs {f}", d.force);
        assert!(close(d.torque, t), "part {i}: {} vs {t}", d.torque);
    }

    fn paper() -> WorldSettings {
        WorldSettings {
            integrator: crate::physics::integrator::Integrator::Paper,
            ..Default::default()
        }
    }

    #[test]
    fn no_drag_is_reported_before_the_first_step() {
        let s = swimmer(3);
        for d in s.part_drags() {
            assert_eq!(d.force, Vec3::ZERO);
            assert_eq!(d.torque, Vec3::ZERO);
        }
    }

    #[test]
    fn drag_shown_is_equations_2_to_9_at_the_pose_shown() {
        // The converged physics: the drag changes within a step; what is shown is
        // equations 2 to 9 at the state the step ended in.
        let mut s = swimmer(5);
        s.push(Vec3::new(0.8, -0.3, 0.5), Vec3::new(0.2, -0.4, 0.1));
        s.step().unwrap();
        let ph = s.phenotype().clone();
        for (i, d) in s.part_drags().iter().enumerate() {
            let (v, w) = s.part_velocity(i);
            let q = s.part_rotation(i);
            let p = &ph.parts[i];
            let c =
                DragCoefficients::new(p.radius, p.length, WATER_DENSITY, s.settings().drag_form);
            let (f, t) = c.raw(q.inverse() * v, q.inverse() * w);
            assert_drag(i, d, q * f, q * t);
            assert!(d.force.dot(v) < 0.0, "part {i}");
        }
    }

    #[test]
    fn drag_on_a_pushed_body_is_equations_2_to_9_and_opposes_each_parts_velocity() {
        // The paper's step: the drag it applied, bounded, from the velocities it began with.
        let mut s = Swimmer::new(&random_genotype(5), &paper());
        s.push(Vec3::new(0.8, -0.3, 0.5), Vec3::new(0.2, -0.4, 0.1));
        let ph = s.phenotype().clone();
        let before: Vec<_> = (0..s.body_parts())
            .map(|i| (s.part_velocity(i), s.part_rotation(i)))
            .collect();
        s.step().unwrap();
        let drags = s.part_drags();
        assert_eq!(drags.len(), ph.parts.len());
        for (i, d) in drags.iter().enumerate() {
            let ((v, w), q) = before[i];
            let p = &ph.parts[i];
            let c =
                DragCoefficients::new(p.radius, p.length, WATER_DENSITY, s.settings().drag_form);
            let inv = q.inverse();
            let (f, t) = limited_drag(
                &c,
                inv * v,
                inv * w,
                p.mass,
                p.inertia,
                s.settings().dt,
                ph.parts.len(),
            );
            assert_drag(i, d, q * f, q * t);
            // Equation 2: the force points straight against the part's velocity.
            assert!(d.force.dot(v) < 0.0, "part {i}");
            assert!(d.force.normalize().dot(v.normalize()) < -0.9999, "part {i}");
        }
    }

    #[test]
    fn a_lone_capsule_pushed_sideways_feels_equation_2() {
        let g: crate::creature::genotype::Genotype = serde_json::from_value(serde_json::json!({
            "format": "evoswim-genome", "version": 1, "cycle_duration": 0.8, "root": 0,
            "nodes": [{"length": 0.6, "radius": 0.2, "recursion_limit": 1,
                       "dofs": [{"min": -0.5, "max": 0.5, "controller": {"points": [0.0, 0.0]}}]}],
            "edges": []
        }))
        .unwrap();
        let mut s = Swimmer::new(&g, &paper());
        let q = s.part_rotation(0);
        // Across the capsule's axis: the whole side area 2 R L + pi R^2.
        let v = q * Vec3::X;
        s.push(v, Vec3::ZERO);
        s.step().unwrap();
        let d = s.part_drags()[0];
        let p = &s.phenotype().parts[0];
        let c = 1000.0 * (2.0 * 0.2 * 0.6 + core::f32::consts::PI * 0.04);
        let x = c * s.settings().dt / p.mass;
        let want = -c / (1.0 + x) * v;
        assert!(
            (d.force - want).length() < 1e-3 * want.length(),
            "{} vs {want}",
            d.force
        );
        assert!(d.torque.length() < 1e-6);
    }

    #[test]
    fn joint_axes_are_unit_and_anchored_at_the_joint_centre() {
        for seed in [1, 2, 7, 130] {
            let mut s = swimmer(seed);
            for _ in 0..20 {
                s.step().unwrap();
            }
            let ph = s.phenotype().clone();
            let dofs = s.dof_states();
            assert_eq!(dofs.len(), ph.dofs());
            for d in &dofs {
                assert!((d.axis.length() - 1.0).abs() < 1e-5);
                let p = &ph.parts[d.part];
                let j = p.joint.as_ref().unwrap();
                let centre =
                    s.part_rotation(d.part) * j.child_anchor + s.part_drags()[d.part].centre;
                assert!(
                    d.anchor.distance(centre) < 1e-4,
                    "seed {seed}: {} vs {centre}",
                    d.anchor
                );
                assert!(d.angle.is_finite());
            }
            // The last hinge of each joint turns the part itself: its axis is the
            // part's own x, y or z.
            for (k, d) in dofs.iter().enumerate() {
                let last = dofs.get(k + 1).is_none_or(|n| n.part != d.part);
                if last {
                    let own = s.part_rotation(d.part) * Vec3::AXES[d.axis_index];
                    assert!(d.axis.dot(own) > 0.9999, "seed {seed} dof {k}");
                }
            }
        }
    }

    #[test]
    fn the_target_angle_is_equation_1_now() {
        // The converged physics follows equation 1 under the step: the target shown
        // is equation 1 at the time the step ended.
        let mut s = swimmer(11);
        let ph = s.phenotype().clone();
        let dofs: Vec<_> = ph
            .parts
            .iter()
            .filter_map(|p| p.joint.as_ref())
            .flat_map(|j| j.dofs.clone())
            .collect();
        for n in 1..=37u32 {
            s.step().unwrap();
            let t = s.time();
            for (k, d) in s.dof_states().iter().enumerate() {
                let dof = &dofs[k];
                let u = control_signal(&dof.points, ph.cycle_duration, dof.phase, t);
                assert_eq!(
                    d.target,
                    target_angle(u, dof.min, dof.max),
                    "step {n} dof {k}"
                );
            }
        }
    }

    #[test]
    fn the_target_angle_is_equation_1_at_the_time_of_the_last_step() {
        // The paper's step holds the target over the step.
        let mut s = Swimmer::new(&random_genotype(11), &paper());
        let ph = s.phenotype().clone();
        let dt = s.settings().dt;
        let dofs: Vec<_> = ph
            .parts
            .iter()
            .filter_map(|p| p.joint.as_ref())
            .flat_map(|j| j.dofs.clone())
            .collect();
        for n in 1..=37u32 {
            s.step().unwrap();
            let t = (n - 1) as f32 * dt;
            for (k, d) in s.dof_states().iter().enumerate() {
                let dof = &dofs[k];
                let u = control_signal(&dof.points, ph.cycle_duration, dof.phase, t);
                assert_eq!(
                    d.target,
                    target_angle(u, dof.min, dof.max),
                    "step {n} dof {k}"
                );
                assert_eq!((d.held_scale, d.held_shift), (1.0, 0.0));
            }
        }
    }

    #[test]
    fn the_overlay_packs_parts_and_dofs_as_documented() {
        let mut s = swimmer(130);
        for _ in 0..5 {
            s.step().unwrap();
        }
        let o = s.overlay();
        let (p, n) = (s.body_parts(), s.dof_states().len());
        assert_eq!(o.len(), OVERLAY_HEADER + PART_FLOATS * p + DOF_FLOATS * n);
        assert_eq!((o[0], o[1], o[2], o[4]), (p as f32, n as f32, 0.0, 5.0));
        let drag = s.part_drags()[1];
        let at = OVERLAY_HEADER + PART_FLOATS;
        assert_eq!(
            &o[at..at + 9],
            [
                drag.centre.to_array(),
                drag.force.to_array(),
                drag.torque.to_array()
            ]
            .concat()
            .as_slice()
        );
        let d = s.dof_states()[0];
        let at = OVERLAY_HEADER + PART_FLOATS * p;
        assert_eq!(&o[at + 6..at + 8], &[d.target, d.angle]);
        assert!(o[at + 12].is_nan() && o[at + 13].is_nan());
    }

    #[test]
    fn a_followers_overlay_carries_its_brains_outputs() {
        let g = random_genotype(2);
        let path = Path::new(vec![
            Vec3::ZERO,
            Vec3::new(10.0, 0.0, 0.0),
            Vec3::new(10.0, 0.0, 10.0),
        ])
        .unwrap();
        let mut f = Follower::new(&g, path);
        for _ in 0..30 {
            assert!(f.step());
        }
        let o = f.overlay();
        let n = develop(&g).dofs();
        let p = f.swimmer().body_parts();
        assert_eq!((o[1], o[2]), (n as f32, 1.0));
        let out = f.outputs();
        assert_eq!(o[6], out[2 * n]);
        for k in 0..n {
            let at = OVERLAY_HEADER + PART_FLOATS * p + DOF_FLOATS * k;
            assert_eq!((o[at + 12], o[at + 13]), (out[k], out[n + k]));
            // The zero brain holds the creature as evolved: scale 1, no warp.
            assert_eq!((o[at + 10], o[at + 11]), (1.0, 0.0));
        }
    }
}
