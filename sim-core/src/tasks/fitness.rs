//! Stage 1 fitness, equation 10: f = k_a d_tot + k_b * integral of v(t) . u(t - 1) dt.
//!
//! v is the centre of mass velocity, sampled once a step of `dt` (the paper's 0.05 s,
//! however many physics steps the world takes under it), d_tot the straight-line
//! distance of the centre of mass from its start at the end. Higher is better.
//! Accumulated in f64 so long runs lose nothing to rounding.
//!
//! u(t - 1), the heading the integral rewards, is the unit vector of the centre of
//! mass's displacement over the last `window` seconds ([`Heading`]):
//! - `window` 0 is the equation as printed: the previous step's velocity, a fixed
//!   lag of one step of 0.05 s (never one physics step: that would make the
//!   integral the length of the path, whatever its direction). In converged physics
//!   a body that sloshes back and forth in place scores nearly its whole path
//!   length, since the velocity a step ago points almost the way it does now except
//!   near each reversal; the GA breeds sloshers (docs/model.md).
//! - the default, about 5 s, rounded to a whole number of controller cycles D:
//!   `integral v . u dt` over a while is the displacement along the heading of the
//!   strokes before, so sloshing in place scores about nothing (over whole cycles a
//!   periodic slosh goes nowhere; over a window that is not a whole number of
//!   cycles its displacement would swing with the stroke and score it again) and a
//!   swimmer about the distance it swam. Several strokes (a cycle is 0.3 to 1.2 s)
//!   so a wobble within a stroke costs nothing, while a body that swims in circles
//!   of less than about ten seconds gains little: stage 1 is for swimming
//!   straight. Before the window has passed, the displacement since the start
//!   stands in for it.
use glam::Vec3;

/// Table 1: k_a, k_b.
pub const K_A: f64 = 0.5;
pub const K_B: f64 = 1.0;

/// The default heading window (s).
pub const HEADING_WINDOW: f32 = 5.0;
/// The longest heading window we accept (s).
pub const MAX_HEADING_WINDOW: f32 = 60.0;

/// Which heading u(t - 1) equation 10's integral rewards (see the module doc).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Heading {
    /// Seconds: 0 the previous step's velocity (as printed), else the displacement
    /// over that long.
    pub window: f32,
}

impl Default for Heading {
    fn default() -> Self {
        Heading {
            window: HEADING_WINDOW,
        }
    }
}

impl Heading {
    /// As printed: the previous step's velocity.
    pub const PRINTED: Heading = Heading { window: 0.0 };

    pub fn check(window: f32) -> Result<(), crate::error::InputError> {
        crate::error::check_range("heading_window", window, (0.0, MAX_HEADING_WINDOW))
    }
}

#[derive(Clone, Debug)]
pub struct StraightFitness {
    start: Vec3,
    prev_velocity: Vec3,
    /// The centre of mass at the last `window + 1` samples, oldest first (a window
    /// heading only).
    trail: std::collections::VecDeque<Vec3>,
    /// The window in samples; 0 for the previous step's velocity.
    window: usize,
    integral: f64,
    speed_sum: f64,
    samples: u64,
}

impl StraightFitness {
    /// Equation 10 as printed (`Heading::PRINTED`).
    pub fn new(start_com: Vec3) -> Self {
        StraightFitness::with_heading(start_com, Heading::PRINTED, 1.0, 1.0)
    }

    /// Equation 10 with `heading`, sampled every `dt` seconds, for a body whose
    /// controllers' cycle is `cycle` seconds (the window is that many whole cycles).
    pub fn with_heading(start_com: Vec3, heading: Heading, dt: f32, cycle: f32) -> Self {
        let window = if heading.window > 0.0 {
            let cycles = libm::roundf(heading.window / cycle).max(1.0);
            (libm::roundf(cycles * cycle / dt) as usize).max(1)
        } else {
            0
        };
        let mut trail = std::collections::VecDeque::with_capacity(window + 1);
        trail.push_back(start_com);
        StraightFitness {
            start: start_com,
            prev_velocity: Vec3::ZERO,
            trail,
            window,
            integral: 0.0,
            speed_sum: 0.0,
            samples: 0,
        }
    }

    /// Records one step's centre of mass velocity, and where the step ended.
    pub fn record(&mut self, velocity: Vec3, com: Vec3, dt: f32) {
        let u = if self.window == 0 {
            self.prev_velocity
        } else {
            let newest = *self.trail.back().expect("the trail holds the start");
            let oldest = *self.trail.front().expect("the trail holds the start");
            newest - oldest
        };
        let len = u.length();
        if len > 0.0 {
            self.integral += (velocity.dot(u / len) as f64) * dt as f64;
        }
        self.speed_sum += velocity.length() as f64;
        self.samples += 1;
        self.prev_velocity = velocity;
        if self.window > 0 {
            if self.trail.len() > self.window {
                self.trail.pop_front();
            }
            self.trail.push_back(com);
        }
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
            f.record(Vec3::X, Vec3::ZERO, 0.1);
        }
        let end = Vec3::new(1.0, 0.0, 0.0);
        assert!((f.straightness_integral() - 0.9).abs() < 1e-6);
        assert!((f.value(end) - (0.5 * 1.0 + 0.9)).abs() < 1e-6);
        assert!((f.mean_speed() - 1.0).abs() < 1e-9);
    }

    #[test]
    fn turning_back_is_penalised() {
        let mut f = StraightFitness::new(Vec3::ZERO);
        f.record(Vec3::X, Vec3::ZERO, 0.1);
        f.record(-Vec3::X, Vec3::ZERO, 0.1);
        assert!(f.straightness_integral() < 0.0);
        // A sideways step adds nothing.
        let mut g = StraightFitness::new(Vec3::ZERO);
        g.record(Vec3::X, Vec3::ZERO, 0.1);
        g.record(Vec3::Y, Vec3::ZERO, 0.1);
        assert_eq!(g.straightness_integral(), 0.0);
    }

    /// A centre of mass that follows `x(t)`, sampled every `dt` for `t_end`: its
    /// equation 10 with `heading`, and its mean speed.
    fn score(x: impl Fn(f32) -> Vec3, heading: Heading, dt: f32, t_end: f32) -> (f64, f64) {
        let mut f = StraightFitness::with_heading(x(0.0), heading, dt, 0.6);
        let steps = (t_end / dt).round() as usize;
        for k in 1..=steps {
            let t = k as f32 * dt;
            let v = (x(t) - x(t - dt)) / dt;
            f.record(v, x(t), dt);
        }
        (f.value(x(t_end)), f.mean_speed())
    }

    #[test]
    fn sloshing_in_place_scores_below_swimming_five_body_lengths_slower() {
        // Body length 2 m. The slosher goes 0.6 m back and forth along x every 0.6 s
        // (mean speed 2 m/s) and gets nowhere; the swimmer goes 10 m (five body
        // lengths) in 25 s at 0.4 m/s, with a wobble of its own cycle.
        let (dt, t_end, cycle) = (0.05f32, 25.0f32, 0.6f32);
        let w = 2.0 * core::f32::consts::PI / cycle;
        let slosh = |t: f32| Vec3::new(0.3 * (w * t).sin(), 0.0, 0.0);
        let swim = |t: f32| Vec3::new(0.4 * t, 0.05 * (w * t).sin(), 0.0);
        let (f_slosh, v_slosh) = score(slosh, Heading::default(), dt, t_end);
        let (f_swim, v_swim) = score(swim, Heading::default(), dt, t_end);
        assert!(v_slosh > v_swim, "{v_slosh} {v_swim}");
        assert!(f_slosh < f_swim, "slosh {f_slosh} swim {f_swim}");
        // In place it scores about nothing; swimming about 1.5 times the distance.
        assert!(f_slosh.abs() < 1.0, "{f_slosh}");
        assert!((f_swim - 15.0).abs() < 1.0, "{f_swim}");
        // As printed, the slosher wins: the reason the default is a window.
        let (p_slosh, _) = score(slosh, Heading::PRINTED, dt, t_end);
        let (p_swim, _) = score(swim, Heading::PRINTED, dt, t_end);
        assert!(p_slosh > p_swim, "printed: slosh {p_slosh} swim {p_swim}");
    }

    #[test]
    fn a_steady_swimmer_scores_its_distance_and_the_integral_whatever_the_window() {
        let x = |t: f32| Vec3::new(0.5 * t, 0.0, 0.0);
        let (a, _) = score(x, Heading { window: 0.3 }, 0.05, 10.0);
        let (b, _) = score(x, Heading { window: 5.0 }, 0.05, 10.0);
        assert!((a - b).abs() < 1e-4, "{a} {b}");
        // The first step has no heading yet: it adds nothing.
        assert!((a - (0.5 * 5.0 + 5.0 - 0.05 * 0.5)).abs() < 1e-3, "{a}");
    }

    #[test]
    fn circling_scores_less_than_swimming_straight_at_the_same_speed() {
        // 0.5 m/s for 25 s, in a circle of 8 s or straight on.
        let w = 2.0 * core::f32::consts::PI / 8.0;
        let r = 0.5 / w;
        let circle = |t: f32| Vec3::new(r * (w * t).sin(), r * (1.0 - (w * t).cos()), 0.0);
        let line = |t: f32| Vec3::new(0.5 * t, 0.0, 0.0);
        let (fc, _) = score(circle, Heading::default(), 0.05, 25.0);
        let (fl, _) = score(line, Heading::default(), 0.05, 25.0);
        assert!(fc < 0.25 * fl, "circle {fc} line {fl}");
    }
}
