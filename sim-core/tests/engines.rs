#![cfg(feature = "rapier")]
//! The two engines of `sim_core::physics` (our articulated-body algorithm and
//! rapier's multibody) step the same creature to nearly the same motion: each checks
//! the other's mechanics. They are not bit-identical (different arithmetic), so the
//! bounds below are measured differences with margin.
use glam::Vec3;
use sim_core::physics::EngineKind;
use sim_core::creature::random::random_genotype;
use sim_core::physics::world::{Swimmer, WorldSettings};

/// Both engines with the paper's integrator (rapier steps only so).
fn world(engine: EngineKind, dt: f32) -> WorldSettings {
    WorldSettings {
        engine,
        dt,
        integrator: sim_core::physics::integrator::Integrator::Paper,
        ..Default::default()
    }
}

/// Largest difference of the centre of mass and of any joint angle over `steps`.
fn difference(
    seed: u64,
    settings: impl Fn(EngineKind) -> WorldSettings,
    steps: u32,
) -> (f32, f32, f32) {
    let g = random_genotype(seed);
    let mut a = Swimmer::new(&g, &settings(EngineKind::Featherstone));
    let mut b = Swimmer::new(&g, &settings(EngineKind::Rapier));
    let (mut dx, mut dq, mut travel) = (0.0f32, 0.0f32, 0.0f32);
    for _ in 0..steps {
        a.step().unwrap();
        b.step().unwrap();
        dx = dx.max(a.com().distance(b.com()));
        travel = travel.max(b.com().distance(Vec3::ZERO));
        for k in 0..a.motor_count() {
            dq = dq.max((a.hinge_angle(k) - b.hinge_angle(k)).abs());
        }
    }
    (dx, dq, travel)
}

#[test]
fn both_engines_swim_random_creatures_alike() {
    // 12 random creatures, 2 s at dt 0.01 with water, motors and limits. Measured
    // (2026-12-17): the centres of mass end at most 1.7 mm apart, 0.6 to 12.6% of
    // the distance moved; the joint angles agree to 0.0002 to 0.0094 rad (median
    // 0.0045). The bounds are those with a margin of about 1.5 to 2.
    let mut angles = Vec::new();
    for seed in 0..12 {
        let (dx, dq, travel) = difference(seed, |e| world(e, 0.01), 200);
        eprintln!("seed {seed}: centre {dx} m of {travel} m, angle {dq} rad");
        assert!(
            dx < 3e-3 && dx < 0.2 * travel,
            "seed {seed}: centre {dx} m of {travel} m"
        );
        assert!(dq < 0.015, "seed {seed}: angle {dq} rad");
        angles.push(dq);
    }
    angles.sort_by(f32::total_cmp);
    assert!(angles[6] < 0.007, "median angle difference {}", angles[6]);
}

#[test]
fn without_water_both_engines_move_the_joints_alike() {
    // In vacuum the world's momentum laws hold the centre of mass still in either
    // engine, so only the joints tell the engines apart: their motion is the
    // motors', the limits' and the body's inertia, which those laws leave alone.
    // Measured (2026-12-17), 6 random creatures, 2 s at dt 0.01: the joint angles
    // agree to 0.00004 to 0.0103 rad.
    for seed in 0..6 {
        let (_, dq, _) = difference(
            seed,
            |e| WorldSettings {
                water: false,
                ..world(e, 0.01)
            },
            200,
        );
        eprintln!("vacuum seed {seed}: angle {dq} rad");
        assert!(dq < 0.02, "seed {seed}: angle {dq} rad");
    }
}

#[test]
fn the_difference_shrinks_with_the_step() {
    // Same simulated time at dt 0.01 and 0.0025, limits off: two integrations of one
    // set of equations of motion converge to each other.
    for seed in [0u64, 3, 9] {
        let limp = |dt: f32| {
            move |e| WorldSettings {
                joint_limits: false,
                ..world(e, dt)
            }
        };
        let (_, coarse, _) = difference(seed, limp(0.01), 100);
        let (_, fine, _) = difference(seed, limp(0.0025), 400);
        eprintln!("seed {seed}: angle {coarse} -> {fine}");
        assert!(fine < coarse, "seed {seed}: {coarse} -> {fine}");
    }
}
