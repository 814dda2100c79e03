//! The world's physics: drag never reverses motion, no energy or momentum from
//! nothing, bit-identical reruns.
mod common;
use common::*;
use glam::Vec3;
use sim_core::creature::random::random_genotype;
use sim_core::physics::world::{Swimmer, WorldSettings};

fn settings(dt: f32) -> WorldSettings {
    WorldSettings {
        dt,
        ..Default::default()
    }
}

#[test]
fn pushed_capsule_slows_monotonically_and_never_reverses() {
    for dt in [0.05f32, 0.01] {
        for (v0, w0) in [
            (Vec3::new(3.0, 0.0, 0.0), Vec3::ZERO),
            (Vec3::new(0.0, 0.0, -8.0), Vec3::ZERO),
            (Vec3::new(2.0, -1.0, 4.0), Vec3::ZERO),
            (Vec3::ZERO, Vec3::new(6.0, 0.0, 0.0)),
            (Vec3::ZERO, Vec3::new(0.0, 0.0, 20.0)),
        ] {
            // A light, thin part: the worst case for explicit drag (x = c|v|dt/m large).
            let mut s = Swimmer::new(&lone_capsule(0.2, 0.1), &settings(dt));
            s.push(v0, w0);
            let (mut v, mut w) = (v0, w0);
            for step in 0..400 {
                s.step().unwrap();
                let (nv, nw) = s.part_velocity(0);
                if v.length() > 0.0 {
                    assert!(
                        nv.dot(v) > 0.0,
                        "dt {dt} step {step}: velocity reversed {v} -> {nv}"
                    );
                    assert!(
                        nv.length() < v.length(),
                        "dt {dt} step {step}: sped up {v} -> {nv}"
                    );
                }
                if w.length() > 0.0 {
                    assert!(
                        nw.dot(w) > 0.0,
                        "dt {dt} step {step}: spin reversed {w} -> {nw}"
                    );
                    assert!(
                        nw.length() < w.length(),
                        "dt {dt} step {step}: spun up {w} -> {nw}"
                    );
                }
                v = nv;
                w = nw;
            }
            assert!(v.length() < 0.2 * v0.length().max(1e-9) + 1e-6);
        }
    }
}

#[test]
fn naive_explicit_drag_would_reverse_this_capsule() {
    // The case above needs the step limit: x = c|v|dt/m is well above 1 for it.
    use sim_core::physics::drag::{DragCoefficients, DragForm};
    use sim_core::physics::mass::capsule_mass;
    let (m, _) = capsule_mass(0.1, 0.2, 1000.0);
    let c = DragCoefficients::new(0.1, 0.2, 1000.0, DragForm::Consistent);
    let v = Vec3::new(3.0, 0.0, 0.0);
    let x = c.linear_coefficient(v) * v.length() * 0.05 / m;
    assert!(x > 1.0, "x = {x}");
}

#[test]
fn limp_body_in_water_only_loses_energy() {
    for dt in [0.05f32, 0.01] {
        for seed in 0..6 {
            let g = random_genotype(seed);
            let ws = WorldSettings {
                motors: false,
                ..settings(dt)
            };
            let mut s = Swimmer::new(&g, &ws);
            s.push(Vec3::new(1.5, -0.5, 0.8), Vec3::new(0.3, 0.6, -0.4));
            let mut e = s.kinetic_energy();
            let e0 = e;
            // Semi-implicit Euler lets a limp body's energy wobble by O(dt) from one
            // step to the next (measured: at most 4.5e-4 of the push's energy); the
            // water takes it out overall.
            for step in 0..300 {
                s.step().unwrap();
                let ne = s.kinetic_energy();
                assert!(
                    ne <= e + 2e-3 * e0,
                    "seed {seed} dt {dt} step {step}: {e} -> {ne}"
                );
                e = ne;
            }
            assert!(e < 0.05 * e0, "seed {seed}: {e} of {e0} left");
        }
    }
}

#[test]
fn motors_holding_still_cannot_make_energy() {
    // All control points 0 and symmetric limits: every target is the neutral pose, so
    // the motors can only take energy out of a push.
    for dt in [0.05f32, 0.01] {
        let g = chain(5, 2, &[0.0, 0.0, 0.0]);
        let mut s = Swimmer::new(&g, &settings(dt));
        s.push(Vec3::new(0.5, 1.0, 0.0), Vec3::new(2.0, -1.0, 1.0));
        let e0 = s.kinetic_energy();
        let mut max_e: f32 = 0.0;
        for _ in 0..400 {
            s.step().unwrap();
            max_e = max_e.max(s.kinetic_energy());
        }
        assert!(
            max_e <= e0 * 1.0001,
            "dt {dt}: energy rose to {max_e} from {e0}"
        );
        assert!(s.kinetic_energy() < 0.01 * e0);
    }
}

#[test]
fn no_water_no_swimming() {
    // In vacuum the motors are internal forces: the centre of mass cannot move,
    // however hard the body flaps.
    for seed in 0..5 {
        let g = random_genotype(seed);
        let ws = WorldSettings {
            water: false,
            ..Default::default()
        };
        let mut s = Swimmer::new(&g, &ws);
        let start = s.com();
        let p0 = s.poses();
        for _ in 0..500 {
            if s.step().is_err() {
                break;
            }
        }
        assert!(!s.blew_up(), "seed {seed} blew up in vacuum");
        let moved: f32 = s.poses().iter().zip(&p0).map(|(a, b)| (a - b).abs()).sum();
        assert!(moved > 0.1, "seed {seed}: the body did not flap");
        let drift = s.com().distance(start);
        assert!(
            drift < 1e-3,
            "seed {seed}: centre of mass drifted {drift} m in vacuum"
        );
        let mut w = Swimmer::new(&g, &WorldSettings::default());
        for _ in 0..500 {
            if w.step().is_err() {
                break;
            }
        }
        assert!(
            w.com().distance(start) > 10.0 * drift.max(1e-4) || w.com().distance(start) > 0.05,
            "seed {seed}: in water it should move more than in vacuum"
        );
    }
}

#[test]
fn same_genome_gives_bit_identical_trajectories() {
    for seed in [3u64, 11, 27] {
        let g = random_genotype(seed);
        let run = || {
            let mut s = Swimmer::new(&g, &WorldSettings::default());
            let mut trace = Vec::new();
            for _ in 0..300 {
                if s.step().is_err() {
                    break;
                }
                trace.extend(s.poses().iter().map(|x| x.to_bits()));
            }
            (trace, s.fitness().to_bits())
        };
        assert_eq!(run(), run(), "seed {seed}");
    }
}

#[test]
fn joints_hold_together() {
    for seed in 0..10 {
        let mut s = Swimmer::new(&random_genotype(seed), &WorldSettings::default());
        let mut worst = 0.0f32;
        for _ in 0..500 {
            if s.step().is_err() {
                break;
            }
            worst = worst.max(s.max_joint_gap());
        }
        assert!(worst < 1e-3, "seed {seed}: joint gap {worst} m");
    }
}

#[test]
fn motors_follow_their_controllers() {
    // A two-part body whose one hinge swings between -0.6 and 0.6 rad: the child
    // really swings, by most of that range.
    let g = chain(2, 1, &[1.0, -1.0]);
    let mut s = Swimmer::new(&g, &WorldSettings::default());
    let mut min_dot: f32 = 1.0;
    for _ in 0..200 {
        s.step().unwrap();
        let p = s.poses();
        let q0 = glam::Quat::from_xyzw(p[3], p[4], p[5], p[6]);
        let q1 = glam::Quat::from_xyzw(p[10], p[11], p[12], p[13]);
        let a0 = q0 * Vec3::Z;
        let a1 = q1 * Vec3::Z;
        min_dot = min_dot.min(a0.dot(a1));
    }
    // The relative angle reaches at least 0.4 rad (cos 0.4 = 0.92).
    assert!(min_dot < 0.92, "the joint barely moved: min cos {min_dot}");
}

#[test]
fn blow_up_is_detected_and_reported() {
    // No water to slow it: a part faster than 1000 m/s ends the run.
    let ws = WorldSettings {
        water: false,
        ..Default::default()
    };
    let mut s = Swimmer::new(&chain(3, 1, &[0.5, -0.5]), &ws);
    s.push(Vec3::new(1500.0, 0.0, 0.0), Vec3::ZERO);
    let err = s.step().unwrap_err();
    assert!(err.reason.contains("m/s"), "{}", err.reason);
    assert!(s.blew_up());
    assert!(s.fitness().is_finite());
    assert!(s.step().is_err());
}

// The shipped creatures against the refined physics: `tests/convergence.rs`.
