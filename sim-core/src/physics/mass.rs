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

/// Error (rad) at which a PD motor reaches its maximum torque, if its muscle is
/// strong enough to be that stiff.
pub const SATURATION_ANGLE: f32 = 0.5;

/// The muscles behind the PD motors. The paper gives no strength. As Sims scaled an
/// effector's strength with the cross-section of the parts it joins, a joint's
/// muscle has the cross-section of the thinner of its two parts, `pi r^2`, pulls with
/// the peak isometric stress `stress` of vertebrate skeletal muscle, about 0.3 MPa
/// (it varies little between vertebrates: see R. McN. Alexander, "Principles of
/// Animal Locomotion", 2003, and S. Medler, "Comparative trends in shortening
/// velocity and force production in skeletal muscles", Am. J. Physiol. 283, 2002),
/// and acts at the lever `r`: `max_torque = stress pi r^3`.
///
/// A muscle also takes time to act: the PD servo is no quicker than the time
/// constant `time_constant` (T, fish fast muscle twitches in tens of
/// milliseconds). On a joint whose effective inertia is I (how the free-floating
/// body answers a torque on that joint alone, at rest in its first pose) the
/// stiffness is at most `I / T^2`, so no motor is a spring of more than `1 / T`
/// rad/s, whatever parts it joins. The damping is critical for that inertia. So
/// the physics resolves every motor: the error-controlled steps are a fraction of T.
/// (Before, strength scaled with the larger radius and stiffness with strength
/// alone: a thin limb on a thick body got a motor far quicker than the step, and
/// the evolved gaits were the coarse step's, not the water's; the figures are in
/// docs/model.md, "Motors and muscles".)
#[cfg_attr(feature = "ts", derive(ts_rs::TS))]
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Muscle {
    /// Peak stress (Pa).
    pub stress: f32,
    /// The servo's time constant (s).
    pub time_constant: f32,
}

/// Peak isometric stress of vertebrate skeletal muscle (Pa).
pub const MUSCLE_STRESS: f32 = 3.0e5;
/// The muscle's time constant (s).
pub const MUSCLE_TIME: f32 = 0.04;
/// The ranges a setting may take (Pa; s).
pub const MUSCLE_STRESS_RANGE: (f32, f32) = (1.0e4, 1.0e7);
pub const MUSCLE_TIME_RANGE: (f32, f32) = (0.005, 0.5);

impl Default for Muscle {
    fn default() -> Self {
        Muscle {
            stress: MUSCLE_STRESS,
            time_constant: MUSCLE_TIME,
        }
    }
}

impl Muscle {
    pub fn validate(&self) -> Result<(), crate::error::InputError> {
        crate::error::check_range("muscle.stress", self.stress, MUSCLE_STRESS_RANGE)?;
        crate::error::check_range(
            "muscle.time_constant",
            self.time_constant,
            MUSCLE_TIME_RANGE,
        )
    }

    /// A joint limit's spring and damper: twice as quick as the muscle, critically
    /// damped, for a joint of effective inertia `inertia`.
    pub fn limit_gains(&self, inertia: f32) -> (f32, f32) {
        let t = 0.5 * self.time_constant;
        (inertia / (t * t), 2.0 * inertia / t)
    }
}

/// The PD motor of one DOF (see [`Muscle`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MotorGains {
    pub max_torque: f32,
    pub stiffness: f32,
    pub damping: f32,
    /// The joint's effective inertia the gains were made for (kg m^2).
    pub inertia: f32,
}

impl MotorGains {
    /// `inertia`: the joint's effective inertia about this DOF's axis.
    pub fn for_joint(muscle: &Muscle, parent_radius: f32, child_radius: f32, inertia: f32) -> Self {
        let r = parent_radius.min(child_radius);
        let max_torque = muscle.stress * PI * r * r * r;
        let t = muscle.time_constant;
        let stiffness = (max_torque / SATURATION_ANGLE).min(inertia / (t * t));
        let damping = 2.0 * (stiffness * inertia).sqrt();
        MotorGains {
            max_torque,
            stiffness,
            damping,
            inertia,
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
    fn strength_is_the_thinner_parts_cross_section_and_speed_the_muscles() {
        let m = Muscle::default();
        let thin = MotorGains::for_joint(&m, 0.4, 0.1, 50.0);
        let thick = MotorGains::for_joint(&m, 0.2, 0.2, 50.0);
        // The thinner part decides: 0.1 against 0.2, a cross-section times a lever.
        assert!((thick.max_torque / thin.max_torque - 8.0).abs() < 1e-3);
        assert!((thin.max_torque - 3.0e5 * PI * 1e-3).abs() < 1e-2);
        // A light joint: the time constant bounds the stiffness, to 1 / T rad/s.
        let light = MotorGains::for_joint(&m, 0.4, 0.4, 0.5);
        let omega = (light.stiffness / light.inertia).sqrt();
        assert!((omega - 1.0 / MUSCLE_TIME).abs() < 1e-2, "{omega}");
        // Critically damped for its inertia.
        assert!((light.damping - 2.0 * (light.stiffness * 0.5f32).sqrt()).abs() < 1e-3);
        // A heavy one: the strength does (its torque saturates at 0.5 rad).
        let heavy = MotorGains::for_joint(&m, 0.1, 0.1, 500.0);
        assert!((heavy.stiffness * SATURATION_ANGLE - heavy.max_torque).abs() < 1e-2);
        assert!((heavy.stiffness / heavy.inertia).sqrt() < 1.0 / MUSCLE_TIME);
    }
}
