#![cfg(feature = "rapier")]
//! The two engines of `sim_core::physics` (our articulated-body algorithm and
//! rapier's multibody) step the same creature to nearly the same motion: each checks
//! the other's mechanics. They are not bit-identical (different arithmetic), so the
//! bounds below are measured differences with margin.
use glam::Vec3;
use sim_core::physics::EngineKind;
use sim_core::random::random_genotype;
use sim_core::world::{Swimmer, WorldSettings};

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
    // (2026-12-15): the centre of mass agrees to 1 to 25% of the distance moved and
    // the joint angles to 0.002 to 0.2 rad (median 0.015); the joint limits, solved
    // differently, are most of the difference.
    let mut angles = Vec::new();
    for seed in 0..12 {
        let (dx, dq, travel) = difference(seed, |e| world(e, 0.01), 200);
        eprintln!("seed {seed}: centre {dx} m of {travel} m, angle {dq} rad");
        assert!(
            dx < 0.4 * travel,
            "seed {seed}: centre {dx} m of {travel} m"
        );
        assert!(dq < 0.4, "seed {seed}: angle {dq} rad");
        angles.push(dq);
    }
    angles.sort_by(f32::total_cmp);
    assert!(angles[6] < 0.04, "median angle difference {}", angles[6]);
}

#[test]
fn without_water_both_engines_keep_the_centre_of_mass_still() {
    // In vacuum the centre of mass cannot move; both engines hold it (with the
    // world's momentum laws), and their joint motion agrees.
    for seed in 0..6 {
        let (dx, _, travel) = difference(
            seed,
            |e| WorldSettings {
                water: false,
                ..world(e, 0.01)
            },
            200,
        );
        assert!(travel < 1e-2, "seed {seed}: moved {travel} m");
        assert!(dx < 1e-3, "seed {seed}: {dx} m apart");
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
