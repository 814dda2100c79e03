//! The low-level controller: equation 1, a periodic piecewise-sinusoidal signal.
//!
//! With N control points p_0..p_{N-1}, p_N = p_0, cycle duration D and time taken
//! modulo D, in segment n = floor(N t / D):
//!
//!   U(t) = (p_n + p_{n+1}) / 2 + (p_n - p_{n+1}) / 2 * cos(pi * (N t / D - n))
//!
//! U passes through p_n at t = n D / N, is periodic with period D and has a
//! continuous first derivative (zero at every control point). Uses `libm` so that
//! native and wasm builds agree bit for bit.
use core::f32::consts::PI;

/// Equation 1 at time `t` (s). `phase` (a fraction of the cycle) shifts the signal
/// earlier by `phase * D`: the optional phase-shift gene.
pub fn control_signal(points: &[f32], duration: f32, phase: f32, t: f32) -> f32 {
    let shifted = t + phase * duration;
    control_signal_at(points, duration, shifted.rem_euclid(duration))
}

/// Equation 1 at the time `local` within the cycle, `(t + phase D) mod D`: what
/// `control_signal` computes after its one remainder, for callers that share the
/// remainder between DOFs of one phase.
pub fn control_signal_at(points: &[f32], duration: f32, local: f32) -> f32 {
    let n = points.len();
    debug_assert!(n >= 1 && duration > 0.0);
    let x = n as f32 * local / duration;
    let seg = (libm::floorf(x) as usize).min(n - 1);
    let frac = x - seg as f32;
    let p0 = points[seg];
    let p1 = points[(seg + 1) % n];
    (p0 + p1) * 0.5 + (p0 - p1) * 0.5 * libm::cosf(PI * frac)
}

/// The joint angle a DOF's PD motor aims for: U in [-1, 1] mapped onto [min, max].
pub fn target_angle(u: f32, min: f32, max: f32) -> f32 {
    let mid = 0.5 * (min + max);
    let half = 0.5 * (max - min);
    mid + half * u.clamp(-1.0, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    const PTS: [f32; 5] = [0.3, -0.8, 1.0, 0.0, -0.2];

    #[test]
    fn passes_through_every_control_point() {
        for n in 2..=6 {
            let pts = &PTS[..n.min(5)];
            let n = pts.len();
            let d = 0.9;
            for (i, p) in pts.iter().enumerate() {
                let t = i as f32 * d / n as f32;
                let u = control_signal(pts, d, 0.0, t);
                assert!((u - p).abs() < 1e-5, "n={n} i={i}: {u} vs {p}");
            }
        }
    }

    #[test]
    fn is_periodic() {
        let d = 0.7;
        for k in 0..50 {
            let t = k as f32 * 0.0371;
            let a = control_signal(&PTS, d, 0.0, t);
            for cycles in [1.0, 2.0, 5.0] {
                let b = control_signal(&PTS, d, 0.0, t + cycles * d);
                assert!((a - b).abs() < 1e-4, "t={t}: {a} vs {b}");
            }
        }
    }

    #[test]
    fn is_smooth() {
        // Continuous value and slope everywhere, including across segment joins and
        // the wrap from p_{N-1} back to p_0: compare one-sided finite differences.
        let d = 1.0;
        let h = 1e-3f32;
        let n = PTS.len();
        let mut max_jump = 0.0f32;
        for k in 0..=(4 * n) {
            let t = k as f32 * d / (4 * n) as f32 + 0.25 * h;
            let u = |t: f32| control_signal(&PTS, d, 0.0, t);
            let left = (u(t) - u(t - h)) / h;
            let right = (u(t + h) - u(t)) / h;
            max_jump = max_jump.max((left - right).abs());
            // value continuity
            assert!((u(t + 1e-4) - u(t)).abs() < 1e-2);
        }
        // The second derivative is bounded by pi^2 N^2 / D^2 * max|p|, so the slope
        // changes by at most that times h between the two one-sided estimates.
        let bound = PI * PI * (n * n) as f32 * 1.8 / 2.0 * h * 1.5;
        assert!(max_jump < bound, "slope jump {max_jump} >= {bound}");
        // At a control point the slope is zero (cos has zero slope at 0 and pi).
        let slope_at_p1 = (control_signal(&PTS, d, 0.0, 0.2 + h)
            - control_signal(&PTS, d, 0.0, 0.2 - h))
            / (2.0 * h);
        assert!(slope_at_p1.abs() < 0.05, "{slope_at_p1}");
    }

    #[test]
    fn stays_within_the_control_points_range() {
        for k in 0..1000 {
            let u = control_signal(&PTS, 0.5, 0.0, k as f32 * 0.00123);
            assert!((-0.8 - 1e-6..=1.0 + 1e-6).contains(&u));
        }
    }

    #[test]
    fn phase_shifts_the_signal() {
        let d = 0.8;
        let a = control_signal(&PTS, d, 0.25, 0.1);
        let b = control_signal(&PTS, d, 0.0, 0.1 + 0.25 * d);
        assert!((a - b).abs() < 1e-5);
    }

    #[test]
    fn target_maps_onto_limits() {
        assert_eq!(target_angle(-1.0, -0.5, 1.0), -0.5);
        assert_eq!(target_angle(1.0, -0.5, 1.0), 1.0);
        assert_eq!(target_angle(0.0, -0.5, 1.0), 0.25);
    }
}
