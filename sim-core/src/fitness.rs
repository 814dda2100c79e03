//! Stage 1 fitness, equation 10: f = k_a d_tot + k_b * integral of v(t) . u(t - 1) dt.
//!
//! v is the centre of mass velocity, u(t - 1) the unit vector of the previous step's
//! centre of mass velocity (there is none at the first step, which adds nothing),
//! d_tot the straight-line distance of the centre of mass from its start at the end.
//! Higher is better. Accumulated in f64 so long runs lose nothing to rounding.
use glam::Vec3;

/// Table 1: k_a, k_b.
pub const K_A: f64 = 0.5;
pub const K_B: f64 = 1.0;

#[derive(Clone, Debug)]
pub struct StraightFitness {
    start: Vec3,
    prev_velocity: Vec3,
    integral: f64,
    speed_sum: f64,
    samples: u64,
}

impl StraightFitness {
    pub fn new(start_com: Vec3) -> Self {
        StraightFitness {
            start: start_com,
            prev_velocity: Vec3::ZERO,
            integral: 0.0,
            speed_sum: 0.0,
            samples: 0,
        }
    }

    /// Records one step's centre of mass velocity.
    pub fn record(&mut self, velocity: Vec3, dt: f32) {
        let prev = self.prev_velocity;
        let len = prev.length();
        if len > 0.0 {
            self.integral += (velocity.dot(prev / len) as f64) * dt as f64;
        }
        self.speed_sum += velocity.length() as f64;
        self.samples += 1;
        self.prev_velocity = velocity;
    }

    /// d_tot for the current centre of mass.
    pub fn distance(&self, com: Vec3) -> f64 {
        com.distance(self.start) as f64
    }

    /// The integral term of equation 10 so far.
    pub fn straightness_integral(&self) -> f64 {
        self.integral
    }

    /// Equation 10 with the current centre of mass.
    pub fn value(&self, com: Vec3) -> f64 {
        K_A * self.distance(com) + K_B * self.integral
    }

    /// Mean centre of mass speed over the recorded steps.
    pub fn mean_speed(&self) -> f64 {
        if self.samples == 0 {
            0.0
        } else {
            self.speed_sum / self.samples as f64
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn straight_constant_speed() {
        // 1 m/s along x for 10 steps of 0.1 s: distance 1, integral 0.9 (no first term).
        let mut f = StraightFitness::new(Vec3::ZERO);
        for _ in 0..10 {
            f.record(Vec3::X, 0.1);
        }
        let end = Vec3::new(1.0, 0.0, 0.0);
        assert!((f.straightness_integral() - 0.9).abs() < 1e-6);
        assert!((f.value(end) - (0.5 * 1.0 + 0.9)).abs() < 1e-6);
        assert!((f.mean_speed() - 1.0).abs() < 1e-9);
    }

    #[test]
    fn turning_back_is_penalised() {
        let mut f = StraightFitness::new(Vec3::ZERO);
        f.record(Vec3::X, 0.1);
        f.record(-Vec3::X, 0.1);
        assert!(f.straightness_integral() < 0.0);
        // A sideways step adds nothing.
        let mut g = StraightFitness::new(Vec3::ZERO);
        g.record(Vec3::X, 0.1);
        g.record(Vec3::Y, 0.1);
        assert_eq!(g.straightness_integral(), 0.0);
    }
}
