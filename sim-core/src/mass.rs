//! Mass and inertia of a capsule (a cylinder with two hemispherical caps), and the
//! motor strength the paper leaves open.
use core::f32::consts::PI;
use glam::Vec3;

/// Mass (kg) and principal moments of inertia about the centre (local x, y, z;
/// z along the axis) of a solid capsule of cylinder length `l`, radius `r`.
///
/// Cylinder: m_c = rho pi r^2 l; each hemisphere m_h = rho 2/3 pi r^3, its centroid
/// 3r/8 from its flat face. I_z = m_c r^2 / 2 + 2 m_h 2r^2/5;
/// I_x = I_y = m_c (l^2/12 + r^2/4) + 2 m_h (2r^2/5 + l^2/4 + 3 l r / 8).
pub fn capsule_mass(r: f32, l: f32, density: f32) -> (f32, Vec3) {
    let mc = density * PI * r * r * l;
    let mh = density * 2.0 / 3.0 * PI * r * r * r;
    let iz = mc * r * r / 2.0 + 2.0 * mh * 0.4 * r * r;
    let ix = mc * (l * l / 12.0 + r * r / 4.0)
        + 2.0 * mh * (0.4 * r * r + l * l / 4.0 + 3.0 * l * r / 8.0);
    (mc + 2.0 * mh, Vec3::new(ix, ix, iz))
}

/// Muscle stress (N/m^2) behind the motor strength: about that of vertebrate muscle.
pub const MUSCLE_STRESS: f32 = 2.0e5;
/// Error (rad) at which a PD motor reaches its maximum torque.
pub const SATURATION_ANGLE: f32 = 0.5;

/// The PD motor of one DOF. The paper gives no strength; as Sims scaled strength
/// with the cross-section of the parts joined, the maximum torque here is
/// `MUSCLE_STRESS * pi r^2 * r`, r the larger radius of parent and child (a muscle
/// of that cross-section pulling at that lever). The stiffness reaches it at an error
/// of `SATURATION_ANGLE`; the damping is critical for the child part alone turning
/// about the joint. The motor is solved implicitly by rapier (a velocity constraint
/// with a force bound), so with a fixed target it can only remove energy.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MotorGains {
    pub max_torque: f32,
    pub stiffness: f32,
    pub damping: f32,
}

impl MotorGains {
    /// `child_inertia_about_joint`: the child's moment of inertia about this DOF's
    /// axis through the joint.
    pub fn for_joint(
        parent_radius: f32,
        child_radius: f32,
        child_inertia_about_joint: f32,
    ) -> Self {
        let r = parent_radius.max(child_radius);
        let max_torque = MUSCLE_STRESS * PI * r * r * r;
        let stiffness = max_torque / SATURATION_ANGLE;
        let damping = 2.0 * (stiffness * child_inertia_about_joint).sqrt();
        MotorGains {
            max_torque,
            stiffness,
            damping,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(feature = "rapier")]
    #[test]
    fn capsule_matches_parry() {
        for (r, l) in [(0.1f32, 0.2f32), (0.25, 0.7), (0.4, 1.0)] {
            let (m, i) = capsule_mass(r, l, 1000.0);
            let mp = rapier3d::geometry::Capsule::new_z(l / 2.0, r);
            let props = rapier3d::parry::shape::Shape::mass_properties(&mp, 1000.0);
            assert!(
                (props.mass() - m).abs() / m < 1e-4,
                "mass {m} vs {}",
                props.mass()
            );
            let pi = props.principal_inertia();
            let mut got = [pi.x, pi.y, pi.z];
            let mut want = [i.x, i.y, i.z];
            got.sort_by(f32::total_cmp);
            want.sort_by(f32::total_cmp);
            for k in 0..3 {
                assert!(
                    (got[k] - want[k]).abs() / want[k] < 1e-3,
                    "{got:?} vs {want:?}"
                );
            }
        }
    }

    #[test]
    fn strength_grows_with_the_cross_section() {
        let small = MotorGains::for_joint(0.1, 0.1, 1.0);
        let big = MotorGains::for_joint(0.1, 0.2, 1.0);
        assert!((big.max_torque / small.max_torque - 8.0).abs() < 1e-3);
        assert!(big.damping > small.damping);
    }
}
