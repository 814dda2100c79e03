//! How the body's state is carried over one step of `dt` (the paper's 0.05 s):
//! explicit Runge-Kutta steps under it, of equal size or error-controlled.
//!
//! The paper's ODE takes one first-order semi-implicit step per 0.05 s. Measured on
//! evolved swimmers, that step is the swimming: refined 50-fold, they barely move
//! (docs/model.md, "The physics step"). So the default here is the
//! Bogacki-Shampine 3(2) pair (Bogacki and Shampine 1989; MATLAB's `ode23`): a
//! third-order step with an embedded second-order one whose difference estimates
//! the error, and a step size chosen from it, as Sims integrated with
//! Runge-Kutta-Fehlberg. Every force is explicit (motors, drag, joint limits,
//! contacts): each is bounded by the muscle time constant or by its own stiffness
//! (see `crate::physics::mass`), and the controller shrinks the step wherever the body
//! stiffens. The choices depend only on the state, in plain `f32` arithmetic, so
//! they are the same natively and in wasm.
//!
//! Measured (docs/model.md): with these settings the default run and the run with
//! 50 equal steps a step agree to well within 10% in distance and fitness for
//! random creatures, the shipped ones and fresh champions, at about 4 to 8 steps of
//! three to four force evaluations each per 0.05 s.
use super::featherstone::{BodyRate, BodyState};

/// An explicit Runge-Kutta method with an embedded lower-order solution.
pub struct Tableau {
    pub c: &'static [f32],
    pub a: &'static [&'static [f32]],
    /// The solution's weights.
    pub b: &'static [f32],
    /// The embedded solution's weights (its difference from `b` estimates the error).
    pub b_hat: &'static [f32],
    /// The order of the embedded solution plus one: the error shrinks as h^order.
    pub order: f32,
}

/// Bogacki-Shampine 3(2).
pub const BOGACKI_SHAMPINE: Tableau = Tableau {
    c: &[0.0, 0.5, 0.75, 1.0],
    a: &[
        &[],
        &[0.5],
        &[0.0, 0.75],
        &[2.0 / 9.0, 1.0 / 3.0, 4.0 / 9.0],
    ],
    b: &[2.0 / 9.0, 1.0 / 3.0, 4.0 / 9.0, 0.0],
    b_hat: &[7.0 / 24.0, 0.25, 1.0 / 3.0, 0.125],
    order: 3.0,
};

/// ROS34PW2 (J. Rang and L. Angermann, "New Rosenbrock W-methods of order 3 for
/// partial differential algebraic equations of index 1", BIT 45, 2005): a
/// linearly implicit Runge-Kutta method of four stages, third order whatever
/// matrix stands in for the Jacobian (a W-method), with an embedded second-order
/// solution, L-stable and stiffly accurate. In the k form,
/// `(I - h g J) k_i = h f(y0 + sum a_ij k_j) + h J sum gamma_ij k_j`,
/// `y1 = y0 + sum b_i k_i`.
pub struct Rosenbrock {
    pub gamma: f64,
    pub a: [[f64; 4]; 4],
    /// The strictly lower part of the stage table Gamma (its diagonal is `gamma`).
    pub g: [[f64; 4]; 4],
    pub b: [f64; 4],
    pub b_hat: [f64; 4],
    /// The order of the embedded solution plus one: the error shrinks as h^order.
    pub order: f32,
}

pub const ROS34PW2: Rosenbrock = Rosenbrock {
    gamma: 4.358_665_215_084_590e-1,
    a: [
        [0.0, 0.0, 0.0, 0.0],
        [8.717_330_430_169_180e-1, 0.0, 0.0, 0.0],
        [8.445_706_001_536_942e-1, -1.129_906_423_648_418e-1, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
    ],
    g: [
        [0.0, 0.0, 0.0, 0.0],
        [-8.717_330_430_169_180e-1, 0.0, 0.0, 0.0],
        [-9.033_805_701_304_408e-1, 5.418_067_238_809_533e-2, 0.0, 0.0],
        [2.421_238_070_609_535e-1, -1.223_250_583_904_515, 5.452_602_553_351_021e-1, 0.0],
    ],
    b: [
        2.421_238_070_609_535e-1,
        -1.223_250_583_904_515,
        1.545_260_255_335_102,
        4.358_665_215_084_590e-1,
    ],
    b_hat: [
        3.781_090_314_581_937e-1,
        -9.604_229_221_242_318e-2,
        0.5,
        2.179_332_607_542_295e-1,
    ],
    order: 3.0,
};

/// A Rosenbrock method in the variables `u_i = sum_j Gamma_ij k_j` (Hairer and
/// Wanner, "Solving ODEs II", IV.7), which need no product of J with a vector:
/// `(1/(h g) - J) u_i = f(y0 + sum a_ij u_j) + sum (c_ij / h) u_j`,
/// `y1 = y0 + sum m_i u_i`. All in `f32`, computed from the `f64` table by the
/// same arithmetic on every target.
pub struct RosenbrockU {
    pub gamma: f32,
    /// Each stage's time, as a fraction of the step.
    pub c: [f32; 4],
    pub a: [[f32; 4]; 4],
    pub cc: [[f32; 4]; 4],
    pub m: [f32; 4],
    pub m_hat: [f32; 4],
    /// The k form's `a` and `b`, for quantities the implicit part does not touch
    /// (the momentum laws' centre of mass: `crate::physics::world`).
    pub a_k: [[f32; 4]; 4],
    pub b_k: [f32; 4],
    pub order: f32,
}

impl Rosenbrock {
    /// The method in the `u` variables.
    pub fn transformed(&self) -> RosenbrockU {
        // Gamma^-1 by forward substitution (Gamma lower triangular, diagonal gamma).
        let mut gi = [[0.0f64; 4]; 4];
        for i in 0..4 {
            gi[i][i] = 1.0 / self.gamma;
            for j in 0..i {
                let mut s = 0.0;
                for k in j..i {
                    s += self.g[i][k] * gi[k][j];
                }
                gi[i][j] = -s / self.gamma;
            }
        }
        let mut out = RosenbrockU {
            gamma: self.gamma as f32,
            c: [0.0; 4],
            a: [[0.0; 4]; 4],
            cc: [[0.0; 4]; 4],
            m: [0.0; 4],
            m_hat: [0.0; 4],
            a_k: [[0.0; 4]; 4],
            b_k: [0.0; 4],
            order: self.order,
        };
        for i in 0..4 {
            out.c[i] = self.a[i].iter().sum::<f64>() as f32;
            for j in 0..i {
                out.a[i][j] = (j..i).map(|k| self.a[i][k] * gi[k][j]).sum::<f64>() as f32;
                out.cc[i][j] = -gi[i][j] as f32;
                out.a_k[i][j] = self.a[i][j] as f32;
            }
            out.m[i] = (i..4).map(|k| self.b[k] * gi[k][i]).sum::<f64>() as f32;
            out.m_hat[i] = (i..4).map(|k| self.b_hat[k] * gi[k][i]).sum::<f64>() as f32;
            out.b_k[i] = self.b[i] as f32;
        }
        out
    }
}

/// How a step of `dt` is integrated.
#[cfg_attr(feature = "ts", derive(ts_rs::TS))]
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Integrator {
    /// Bogacki-Shampine steps, their size chosen from the error estimate. The default.
    #[default]
    Adaptive,
    /// Linearly implicit ROS34PW2 steps, their size chosen from the error estimate,
    /// the motors' and joint stops' springs and dampers implicit. Measured against
    /// the default (docs/model.md, "The physics step"), kept for comparison.
    Rosenbrock,
    /// `substeps` equal Bogacki-Shampine steps (`--substeps K`; 50 is the reference).
    Fixed,
    /// The paper's: one semi-implicit Euler step per `substeps`-th of `dt`, the
    /// motors as implicit springs and the drag bounded so that it cannot overshoot
    /// (`physics::featherstone::Articulation::step`, `crate::physics::drag::limited_drag`).
    /// Kept for comparison: it does not converge (docs/model.md).
    Paper,
}

impl Integrator {
    pub fn name(self) -> &'static str {
        match self {
            Integrator::Adaptive => "adaptive",
            Integrator::Rosenbrock => "rosenbrock",
            Integrator::Fixed => "fixed",
            Integrator::Paper => "paper",
        }
    }

    pub fn from_name(name: &str) -> Option<Integrator> {
        match name {
            "adaptive" => Some(Integrator::Adaptive),
            "rosenbrock" => Some(Integrator::Rosenbrock),
            "fixed" => Some(Integrator::Fixed),
            "paper" => Some(Integrator::Paper),
            _ => None,
        }
    }
}

/// The relative tolerance of the adaptive steps (the default): a step is accepted
/// when every angle and position moves within `TOLERANCE * (1 + |value|)` (rad, m) of
/// the embedded solution, and every rate within ten times that (rad/s, m/s).
pub const TOLERANCE: f32 = 3e-3;
/// At most this many tries (accepted or not) per step of `dt`: past it the run is
/// reported as blown up rather than left to hang.
pub const MAX_TRIES: u32 = 2000;

/// Work space of the Runge-Kutta stages (no allocation per step).
pub struct Stages {
    pub k: Vec<BodyRate>,
    pub stage: BodyState,
    pub next: BodyState,
    pub embedded: BodyState,
}

impl Stages {
    pub fn new(like: &BodyState, stages: usize) -> Stages {
        let n = like.q.len();
        Stages {
            k: (0..stages).map(|_| BodyRate::zero(n)).collect(),
            stage: like.clone(),
            next: like.clone(),
            embedded: like.clone(),
        }
    }
}

/// The error norm of a step: the largest component of `(next - embedded) / scale`.
/// Below 1 the step is accepted.
pub fn error_norm(next: &BodyState, embedded: &BodyState, tol: f32) -> f32 {
    let scaled = |a: f32, b: f32, atol: f32| (a - b).abs() / (atol + tol * a.abs());
    let mut err = 0.0f32;
    for i in 1..next.q.len() {
        err = err.max(scaled(next.q[i], embedded.q[i], tol));
        err = err.max(scaled(next.qd[i], embedded.qd[i], 10.0 * tol));
    }
    let (r, e) = (&next.root, &embedded.root);
    for k in 0..3 {
        err = err.max((r.position[k] - e.position[k]).abs() / tol);
        err = err.max(scaled(r.linvel[k], e.linvel[k], 10.0 * tol));
        err = err.max(scaled(r.angvel[k], e.angvel[k], 10.0 * tol));
    }
    let (qr, qe) = (glam::Vec4::from(r.rotation), glam::Vec4::from(e.rotation));
    err = err.max((qr - qe).abs().max_element() / tol);
    if err.is_finite() {
        err
    } else {
        f32::INFINITY
    }
}

/// The next step size after a step of `h` with error norm `err` (accepted or not):
/// the usual `0.9 err^(-1/order)`, within a fifth and five times `h`.
pub fn next_size(h: f32, err: f32, order: f32) -> f32 {
    let factor = if err > 0.0 {
        0.9 * libm::powf(err, -1.0 / order)
    } else {
        5.0
    };
    h * factor.clamp(0.2, 5.0)
}

/// The size of the next step within a step of `dt` of which `remaining` is left,
/// given the controller's wish `want`: the rest when it fits, half the rest when
/// the last piece would be a sliver (under a tenth of `want`).
pub fn clip_to(remaining: f32, want: f32) -> f32 {
    if want >= remaining {
        remaining
    } else if remaining - want < 0.1 * want {
        0.5 * remaining
    } else {
        want
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_tableau_is_consistent() {
        let t = &BOGACKI_SHAMPINE;
        for (i, row) in t.a.iter().enumerate() {
            let sum: f32 = row.iter().sum();
            assert!((sum - t.c[i]).abs() < 1e-6, "row {i}");
        }
        assert!((t.b.iter().sum::<f32>() - 1.0).abs() < 1e-6);
        assert!((t.b_hat.iter().sum::<f32>() - 1.0).abs() < 1e-6);
        // Third order: sum b c = 1/2, sum b c^2 = 1/3, sum b a c = 1/6.
        let bc: f32 = t.b.iter().zip(t.c).map(|(b, c)| b * c).sum();
        let bc2: f32 = t.b.iter().zip(t.c).map(|(b, c)| b * c * c).sum();
        let bac: f32 = (0..4)
            .map(|i| {
                t.b[i]
                    * t.a[i]
                        .iter()
                        .enumerate()
                        .map(|(j, a)| a * t.c[j])
                        .sum::<f32>()
            })
            .sum();
        assert!(
            (bc - 0.5).abs() < 1e-6
                && (bc2 - 1.0 / 3.0).abs() < 1e-6
                && (bac - 1.0 / 6.0).abs() < 1e-6
        );
    }

    #[test]
    fn steps_land_on_the_end_without_slivers() {
        assert_eq!(clip_to(0.05, 0.1), 0.05);
        assert_eq!(clip_to(0.05, 0.02), 0.02);
        // 0.0205 would leave 0.0005: take half of what is left instead.
        assert_eq!(clip_to(0.021, 0.0205), 0.0105);
        assert!(next_size(0.01, 1e-9, 3.0) <= 0.05 + 1e-9);
        assert!(next_size(0.01, 1e9, 3.0) >= 0.002 - 1e-9);
    }
}
