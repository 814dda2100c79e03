//! The developed body as a MuJoCo model (MJCF), so that the very same creature can
//! be stepped in MuJoCo for comparison (`evoswim mjcf`).
//!
//! Each body part is a MuJoCo body with one capsule geom along its local z and its
//! own mass and inertia; its joint to the parent is one hinge per DOF about the
//! child's x, y, z axes at the child's point 0, in that order, which is how our
//! world chains its hinges too (MuJoCo composes several joints of one body in
//! order). Each DOF gets a position actuator with our stiffness as `kp`, our
//! damping on the joint, and our torque bound as `forcerange`. Zero gravity,
//! water's density and the same time step. MuJoCo's own fluid model differs from
//! the paper's drag, so the comparison is of cost per step, not of trajectories.
use crate::creature::development::Phenotype;
use crate::creature::table1::WATER_DENSITY;
use glam::{Quat, Vec3};
use std::fmt::Write;

fn v(x: Vec3) -> String {
    format!("{} {} {}", x.x, x.y, x.z)
}

fn q(r: Quat) -> String {
    // MuJoCo quaternions are w x y z.
    format!("{} {} {} {}", r.w, r.x, r.y, r.z)
}

/// MJCF text for `ph` stepped at `dt`.
pub fn to_mjcf(ph: &Phenotype, dt: f32, name: &str) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "<mujoco model=\"{}\">",
        name.replace(['"', '<', '>', '&'], "_")
    );
    let _ = writeln!(
        out,
        "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>"
    );
    let _ = writeln!(
        out,
        "  <option timestep=\"{dt}\" gravity=\"0 0 0\" density=\"{WATER_DENSITY}\" viscosity=\"0\" integrator=\"implicitfast\"/>"
    );
    let _ = writeln!(out, "  <worldbody>");
    write_body(&mut out, ph, 0, 2);
    let _ = writeln!(out, "  </worldbody>");
    let _ = writeln!(out, "  <actuator>");
    for (i, p) in ph.parts.iter().enumerate() {
        if let Some(j) = &p.joint {
            for d in &j.dofs {
                let g = &d.gains;
                let _ = writeln!(
                    out,
                    "    <position name=\"a{i}_{}\" joint=\"j{i}_{}\" kp=\"{}\" forcelimited=\"true\" forcerange=\"{} {}\" ctrllimited=\"true\" ctrlrange=\"{} {}\"/>",
                    d.axis, d.axis, g.stiffness, -g.max_torque, g.max_torque, d.min, d.max
                );
            }
        }
    }
    let _ = writeln!(out, "  </actuator>");
    let _ = writeln!(out, "</mujoco>");
    out
}

fn write_body(out: &mut String, ph: &Phenotype, i: usize, indent: usize) {
    let p = &ph.parts[i];
    let pad = " ".repeat(indent);
    // Pose relative to the parent's frame (the world for the root).
    let (pos, rot) = match p.parent {
        None => (p.position, p.rotation),
        Some(k) => {
            let parent = &ph.parts[k];
            let inv = parent.rotation.inverse();
            (
                inv * (p.position - parent.position),
                (inv * p.rotation).normalize(),
            )
        }
    };
    let _ = writeln!(
        out,
        "{pad}<body name=\"part{i}\" pos=\"{}\" quat=\"{}\">",
        v(pos),
        q(rot)
    );
    if p.parent.is_none() {
        let _ = writeln!(out, "{pad}  <freejoint name=\"root\"/>");
    }
    let _ = writeln!(
        out,
        "{pad}  <inertial pos=\"0 0 0\" mass=\"{}\" diaginertia=\"{}\"/>",
        p.mass,
        v(p.inertia)
    );
    if let Some(j) = &p.joint {
        for d in &j.dofs {
            let axis = [Vec3::X, Vec3::Y, Vec3::Z][d.axis];
            let _ = writeln!(
                out,
                "{pad}  <joint name=\"j{i}_{}\" type=\"hinge\" pos=\"{}\" axis=\"{}\" limited=\"true\" range=\"{} {}\" damping=\"{}\"/>",
                d.axis,
                v(j.child_anchor),
                v(axis),
                d.min,
                d.max,
                d.gains.damping
            );
        }
    }
    let half = Vec3::new(0.0, 0.0, p.length / 2.0);
    let _ = writeln!(
        out,
        "{pad}  <geom type=\"capsule\" fromto=\"{} {}\" size=\"{}\" mass=\"0\" contype=\"0\" conaffinity=\"0\"/>",
        v(-half),
        v(half),
        p.radius
    );
    for (k, c) in ph.parts.iter().enumerate() {
        if c.parent == Some(i) {
            write_body(out, ph, k, indent + 2);
        }
    }
    let _ = writeln!(out, "{pad}</body>");
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::creature::development::develop;
    use crate::creature::random::random_genotype;

    #[test]
    fn every_part_joint_and_actuator_is_there() {
        for seed in [1u64, 2, 130] {
            let ph = develop(&random_genotype(seed));
            let x = to_mjcf(&ph, 0.05, "test");
            assert_eq!(x.matches("<body ").count(), ph.parts.len());
            assert_eq!(x.matches("</body>").count(), ph.parts.len());
            assert_eq!(x.matches("type=\"hinge\"").count(), ph.dofs());
            assert_eq!(x.matches("<position ").count(), ph.dofs());
            assert_eq!(x.matches("<freejoint").count(), 1);
            assert!(x.contains("timestep=\"0.05\"") && x.contains("gravity=\"0 0 0\""));
            assert!(!x.contains("NaN") && !x.contains("inf"));
        }
    }
}
