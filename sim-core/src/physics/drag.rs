//! Water drag on one capsule: the paper's equations 2 to 9, in the capsule's local
//! frame (z along its axis).
//!
//! - Linear (2): `F = -rho A |v| v`, with `A = 2 R L sin(theta_v) + pi R^2` the
//!   capsule's projection on the plane normal to v.
//! - Cylinder torque (3-5): `Tc_x = -rho R L^4 |w_x| w_x / 16` (same for y),
//!   `Tc_z = -rho (L + 2R) R^4 |w_z| w_z / 2`.
//! - Hemisphere torque (6-8), lever arms `l_x = 4R/(3 pi) + L/2`, `l_z = 4R/(3 pi)`:
//!   printed `-rho pi R^2 |w| w l^2`; that has the units of a force, so the default
//!   is the consistent `-rho pi R^2 |w| w l^3` (the force on the hemispheres times
//!   its lever). [`DragForm`] selects.
//! - The paper writes w^2; we use |w| w so the torque always opposes the rotation.
//!
//! [`limited_drag`] applies this over a time step without ever reversing a velocity.
use crate::physics::exact::length;
use core::f32::consts::PI;
use glam::Vec3;

/// Which hemisphere torque to use (equations 6-8).
#[cfg_attr(feature = "ts", derive(ts_rs::TS))]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DragForm {
    /// `l^3`: dimensionally a torque. The default.
    #[default]
    Consistent,
    /// `l^2`, as printed in the paper.
    Printed,
}

/// Per-axis quadratic coefficients of one capsule: torque_a = -coef_a |w_a| w_a,
/// and the linear one, which depends on the direction of v.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DragCoefficients {
    pub radius: f32,
    pub length: f32,
    pub density: f32,
    /// Angular coefficients about local x, y, z (cylinder plus hemispheres).
    pub angular: Vec3,
}

impl DragCoefficients {
    pub fn new(radius: f32, length: f32, density: f32, form: DragForm) -> Self {
        let (r, l, rho) = (radius, length, density);
        // Powers as explicit products: `powi` leaves the order of its
        // multiplications to the compiler, and so to the target (determinism).
        let cyl_xy = rho * r * ((l * l) * (l * l)) / 16.0;
        let cyl_z = rho * (l + 2.0 * r) * ((r * r) * (r * r)) / 2.0;
        let lx = 4.0 * r / (3.0 * PI) + l / 2.0;
        let lz = 4.0 * r / (3.0 * PI);
        let (hx, hz) = match form {
            DragForm::Consistent => ((lx * lx) * lx, (lz * lz) * lz),
            DragForm::Printed => (lx * lx, lz * lz),
        };
        let hemi = rho * PI * r * r;
        DragCoefficients {
            radius,
            length,
            density,
            angular: Vec3::new(cyl_xy + hemi * hx, cyl_xy + hemi * hx, cyl_z + hemi * hz),
        }
    }

    /// Equation 2's coefficient rho A for a velocity `v` in local axes.
    pub fn linear_coefficient(&self, v: Vec3) -> f32 {
        let speed = length(v);
        let sin_theta = if speed > 0.0 {
            ((v.x * v.x + v.y * v.y).sqrt() / speed).min(1.0)
        } else {
            0.0
        };
        let area = 2.0 * self.radius * self.length * sin_theta + PI * self.radius * self.radius;
        self.density * area
    }

    /// Equations 2 and 9 as written: force and torque in local axes.
    pub fn raw(&self, v: Vec3, w: Vec3) -> (Vec3, Vec3) {
        self.raw_with(self.linear_coefficient(v), v, w)
    }

    /// As `raw`, given equation 2's coefficient for `v`.
    fn raw_with(&self, c: f32, v: Vec3, w: Vec3) -> (Vec3, Vec3) {
        let force = -c * length(v) * v;
        let torque = -self.angular * w.abs() * w;
        (force, torque)
    }
}

/// Drag force and torque (local axes) to apply as constant values over a step of
/// `dt`, for a part of mass `mass` and principal inertia `inertia` (local axes)
/// in a body of `parts` parts.
///
/// Naive explicit quadratic drag overshoots: with `x = c |v| dt / m > 1` the velocity
/// reverses in one step, and it diverges at dt 0.05 for light parts. Each quadratic
/// term is therefore divided by `1 + parts * x`:
/// - for a lone part (`parts` = 1) that is the exact step of `dv/dt = -(c/m)|v| v`
///   along a fixed direction, `v(dt) = v / (1 + x)`: the speed falls, the velocity
///   never reverses;
/// - in an articulated body the parts' drags act together on the body's modes. The
///   explicit update `v+ = v - dt M^-1 D v` (D the drag's damping in the body's
///   coordinates) cannot overshoot in any mode if `dt lambda_max(M^-1 D) <= 1`, and
///   `lambda_max <= sum of c_i / m_i` (joined to others a part's effective inverse
///   mass only shrinks). Dividing by `1 + parts * x_i` makes each term below
///   `1 / (parts dt)`, so the sum stays below `1 / dt`. With the lone-part factor
///   the GA bred a swimmer for the overshoot, one that swam several times as far at
///   dt 0.05 as at dt 0.01; with this one it swims about as far at both (the
///   figures: BENCHMARKS.md, "Stage 1, the paper's budget").
///
/// As dt goes to 0 the factor goes to 1: the drag is equations 2 to 9 unchanged.
pub fn limited_drag(
    coef: &DragCoefficients,
    v: Vec3,
    w: Vec3,
    mass: f32,
    inertia: Vec3,
    dt: f32,
    parts: usize,
) -> (Vec3, Vec3) {
    let share = parts.max(1) as f32;
    let c = coef.linear_coefficient(v);
    let (force, torque) = coef.raw_with(c, v, w);
    let x = c * length(v) * dt / mass;
    let force = force / (1.0 + share * x);
    let xa = coef.angular * w.abs() * dt / inertia;
    let torque = torque / (Vec3::ONE + share * xa);
    (force, torque)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f32, b: f32) -> bool {
        (a - b).abs() <= 1e-4 * b.abs().max(1.0)
    }

    #[test]
    fn linear_drag_by_hand() {
        // R 0.1, L 0.5, v along x (theta_v = 90 deg): A = 2*0.1*0.5 + pi 0.01 = 0.131416
        let c = DragCoefficients::new(0.1, 0.5, 1000.0, DragForm::Consistent);
        let (f, _) = c.raw(Vec3::new(2.0, 0.0, 0.0), Vec3::ZERO);
        assert!(close(f.x, -1000.0 * 0.131_415_93 * 2.0 * 2.0), "{f}");
        assert_eq!(f.y, 0.0);
        // Along the axis (theta_v = 0): only the end disc pi R^2.
        let (f, _) = c.raw(Vec3::new(0.0, 0.0, -3.0), Vec3::ZERO);
        assert!(close(f.z, 1000.0 * PI * 0.01 * 9.0), "{f}");
        // 45 degrees in x-z, R 0.3, L 1.0, |v| = 1: A = 2*0.3*1*sin45 + pi 0.09
        let c = DragCoefficients::new(0.3, 1.0, 1000.0, DragForm::Consistent);
        let s = core::f32::consts::FRAC_1_SQRT_2;
        let (f, _) = c.raw(Vec3::new(s, 0.0, s), Vec3::ZERO);
        let a = 0.6 * s + PI * 0.09;
        assert!(close(f.x, -1000.0 * a * s), "{f} vs {}", -1000.0 * a * s);
        assert!(close(f.z, -1000.0 * a * s));
    }

    #[test]
    fn torque_by_hand_both_forms() {
        // R 0.2, L 0.6, w = (1, -2, 3)
        let (r, l, rho) = (0.2f32, 0.6f32, 1000.0f32);
        let w = Vec3::new(1.0, -2.0, 3.0);
        let lx = 4.0 * r / (3.0 * PI) + l / 2.0; // 0.384883
        let lz = 4.0 * r / (3.0 * PI); // 0.084883
        let cyl_xy = rho * r * l.powi(4) / 16.0; // 1.62
        let cyl_z = rho * (l + 2.0 * r) * r.powi(4) / 2.0; // 0.8
        assert!(close(cyl_xy, 1.62));
        assert!(close(cyl_z, 0.8));
        let hemi = rho * PI * r * r; // 125.66
        for (form, px, pz) in [
            (DragForm::Consistent, lx.powi(3), lz.powi(3)),
            (DragForm::Printed, lx * lx, lz * lz),
        ] {
            let c = DragCoefficients::new(r, l, rho, form);
            let (_, t) = c.raw(Vec3::ZERO, w);
            assert!(close(t.x, -(cyl_xy + hemi * px) * 1.0), "{form:?} {t}");
            assert!(close(t.y, (cyl_xy + hemi * px) * 4.0), "{form:?} {t}");
            assert!(close(t.z, -(cyl_z + hemi * pz) * 9.0), "{form:?} {t}");
        }
        // Numbers written out for the consistent form, x: 1.62 + 125.664 * 0.057015 = 8.785
        let c = DragCoefficients::new(r, l, rho, DragForm::Consistent);
        let (_, t) = c.raw(Vec3::ZERO, Vec3::X);
        assert!((t.x + 8.7847).abs() < 1e-2, "{t}");
        // printed, x: 1.62 + 125.664 * 0.148135 = 20.235
        let c = DragCoefficients::new(r, l, rho, DragForm::Printed);
        let (_, t) = c.raw(Vec3::ZERO, Vec3::X);
        assert!((t.x + 20.235).abs() < 1e-2, "{t}");
    }

    #[test]
    fn drag_opposes_motion_in_every_direction() {
        let c = DragCoefficients::new(0.15, 0.4, 1000.0, DragForm::Consistent);
        for (v, w) in [
            (Vec3::new(1.0, -2.0, 0.5), Vec3::new(-3.0, 0.1, 2.0)),
            (Vec3::new(-0.3, 0.0, -9.0), Vec3::new(0.0, -5.0, 0.0)),
        ] {
            let (f, t) = c.raw(v, w);
            assert!(f.dot(v) < 0.0);
            for a in 0..3 {
                if w[a] != 0.0 {
                    assert!(t[a] * w[a] < 0.0);
                }
            }
        }
    }

    #[test]
    fn limited_drag_never_reverses_even_with_huge_steps() {
        let c = DragCoefficients::new(0.1, 0.2, 1000.0, DragForm::Consistent);
        let (m, inertia) = (5.0, Vec3::new(0.05, 0.05, 0.02));
        for dt in [0.01, 0.05, 1.0, 100.0] {
            let mut v = Vec3::new(30.0, -10.0, 5.0);
            let mut w = Vec3::new(50.0, -20.0, 80.0);
            for _ in 0..50 {
                let (f, t) = limited_drag(&c, v, w, m, inertia, dt, 1);
                let nv = v + f / m * dt;
                let nw = w + t / inertia * dt;
                assert!(nv.dot(v) > 0.0 && nv.length() < v.length(), "dt {dt}");
                for a in 0..3 {
                    assert!(nw[a] * w[a] > 0.0 && nw[a].abs() < w[a].abs());
                }
                v = nv;
                w = nw;
            }
        }
    }
}
