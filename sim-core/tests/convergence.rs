//! Sims' law, guarded: a result that changes when the physics is refined is the
//! integrator's, and a GA finds every such leak. The default physics (adaptive
//! steps) must give the distance and fitness of the reference (50 equal physics
//! steps under each 0.05 s step) within 10% or a tenth of a body length, for every
//! shipped creature, random ones, and the champions of short fresh evolutions; those
//! champions must also swim somewhere; parts must stay solid.
use sim_core::ga::evaluation::{evaluate, EvalSettings};
use sim_core::ga::stage1::{EvolveSettings, Stage1};
use sim_core::creature::genotype::Genotype;
use sim_core::creature::random::random_genotype;
use sim_core::tasks::swim::{swim, SwimReport, SwimSettings};
use sim_core::physics::world::{PhysicsSettings, REFERENCE_SUBSTEPS};

fn run(g: &Genotype, steps: u32, physics: PhysicsSettings) -> SwimReport {
    let mut s = SwimSettings::new(steps, 0.05).unwrap();
    let heading = s.world.heading;
    s.world = physics.world(0.05, Default::default());
    s.world.heading = heading;
    swim(g, &s)
}

fn reference() -> PhysicsSettings {
    PhysicsSettings::default().with_substeps(REFERENCE_SUBSTEPS)
}

/// Within 10% of the reference, or within `slack` of it.
fn agrees(a: f64, b: f64, slack: f64) -> bool {
    (a - b).abs() <= (0.1 * b.abs()).max(slack)
}

/// The default and the reference agree on distance and fitness; both reports.
fn converges(name: &str, g: &Genotype, steps: u32) -> (SwimReport, SwimReport) {
    let d = run(g, steps, PhysicsSettings::default());
    let r = run(g, steps, reference());
    let slack = 0.1 * d.body_length as f64;
    assert!(!d.blew_up && !r.blew_up, "{name}: blew up");
    assert!(
        agrees(d.distance, r.distance, slack),
        "{name}: distance {} by default, {} refined (body length {})",
        d.distance,
        r.distance,
        d.body_length
    );
    // Equation 10 is about 1.5 times a distance: the same slack, scaled.
    assert!(
        agrees(d.fitness, r.fitness, 1.5 * slack),
        "{name}: fitness {} by default, {} refined",
        d.fitness,
        r.fitness
    );
    (d, r)
}

/// The file names of the shipped creatures, sorted.
fn shipped_names() -> Vec<String> {
    let dir = format!("{}/../public/creatures", env!("CARGO_MANIFEST_DIR"));
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| n.ends_with(".json"))
        .collect();
    names.sort();
    names
}

fn shipped(name: &str) -> Genotype {
    let p = format!("{}/../public/creatures/{name}", env!("CARGO_MANIFEST_DIR"));
    Genotype::from_json(&std::fs::read_to_string(&p).unwrap()).unwrap()
}

#[test]
fn every_shipped_creature_converges_and_stays_solid() {
    let names = shipped_names();
    assert!(names.len() >= 4, "{names:?}");
    for name in &names {
        let (d, r) = converges(name, &shipped(name), 500);
        assert!(
            d.max_penetration <= 0.01,
            "{name}: parts {} m into each other",
            d.max_penetration
        );
        assert!(
            r.max_penetration <= 0.01,
            "{name}: refined, parts {} m into each other",
            r.max_penetration
        );
    }
}

/// The reference is a reference: refined twice as far again (100 equal steps a
/// step) it moves every shipped creature within 1% of the same distance, so the
/// default is held to a converged figure, not to one more integrator's.
#[test]
fn the_reference_is_itself_converged() {
    let names = shipped_names();
    for name in &names {
        let g = shipped(name);
        let r50 = run(&g, 500, reference());
        let r100 = run(&g, 500, PhysicsSettings::default().with_substeps(100));
        assert!(
            (r50.distance - r100.distance).abs() <= 0.01 * r100.distance.abs(),
            "{name}: {} m at 50 substeps, {} m at 100",
            r50.distance,
            r100.distance
        );
    }
}

#[test]
fn random_creatures_converge_and_are_born_solid() {
    for seed in 0..12u64 {
        let g = random_genotype(seed);
        assert_eq!(
            sim_core::creature::development::develop(&g).overlap(),
            0.0,
            "random creature {seed} is born overlapping"
        );
        let (d, _) = converges(&format!("random {seed}"), &g, 500);
        assert!(
            d.max_penetration <= 0.01,
            "random {seed}: {}",
            d.max_penetration
        );
    }
}

/// Runs a short stage 1 to its end and returns the champion.
fn champion(seed: u64) -> Genotype {
    let settings = EvolveSettings {
        seed,
        population: 30,
        generations: 12,
        steps: 400,
        ..Default::default()
    };
    let eval: EvalSettings = settings.eval();
    let mut run = Stage1::new(settings).unwrap();
    while !run.is_done() {
        let cull = run.cull_threshold();
        let results: Vec<_> = run
            .ask()
            .into_iter()
            .map(|(index, g)| (index, evaluate(g, &eval, cull)))
            .collect();
        run.tell(results).unwrap();
    }
    run.champion.unwrap().genotype
}

#[test]
fn fresh_champions_converge_and_swim_somewhere() {
    for seed in [11u64, 12, 13] {
        let g = champion(seed);
        let (d, r) = converges(&format!("champion of seed {seed}"), &g, 500);
        // Somewhere: most of its motion is net displacement, not sloshing.
        let ratio = d.net_speed / d.mean_speed.max(1e-9);
        assert!(
            ratio >= 0.5,
            "seed {seed}: net {} over mean {} m/s",
            d.net_speed,
            d.mean_speed
        );
        assert!(
            d.distance > 0.5 * d.body_length as f64,
            "seed {seed}: {} m",
            d.distance
        );
        assert!(
            d.max_penetration <= 0.01 && r.max_penetration <= 0.01,
            "seed {seed}: {}",
            d.max_penetration
        );
    }
}

#[test]
fn the_papers_step_differs_from_the_reference() {
    // The guard's other side: the earlier default, one semi-implicit step of
    // 0.05 s, still differs from the reference for the creature it evolved.
    // (docs/model.md, "The physics step".)
    let g = shipped("reference.json");
    let paper = PhysicsSettings {
        integrator: sim_core::physics::integrator::Integrator::Paper,
        ..Default::default()
    };
    let p = run(&g, 500, paper);
    let r = run(&g, 500, reference());
    assert!(p.substeps == 1.0 && r.substeps == REFERENCE_SUBSTEPS as f64);
    assert!(
        !agrees(p.distance, r.distance, 0.0),
        "the paper's step gave {} m, the reference {} m",
        p.distance,
        r.distance
    );
}

/// The shipped follower at the default physics and at the reference, on its
/// training path and on two it never saw (issue 7's target: progress >= 0.9 and a
/// mean distance within a body length). Returns (default, reference).
fn follows(path_name: &str) -> (sim_core::tasks::follow::FollowReport, sim_core::tasks::follow::FollowReport) {
    use sim_core::tasks::follow::{follow, report_settings};
    let g = shipped("s-curve-follower.json");
    let p = format!("{}/../public/paths/{path_name}.json", env!("CARGO_MANIFEST_DIR"));
    let path =
        sim_core::tasks::path::Path::from_json(&std::fs::read_to_string(&p).unwrap()).unwrap();
    let mut out = Vec::new();
    for physics in [PhysicsSettings::default(), reference()] {
        let (settings, place) = report_settings(&g, &path, None, &physics).unwrap();
        out.push(follow(&g, g.brain.as_ref(), &path, &place, &settings, &mut ()));
    }
    let r = out.pop().unwrap();
    let d = out.pop().unwrap();
    assert!(!d.blew_up && !r.blew_up, "{path_name}: blew up");
    assert!(
        (d.progress - r.progress).abs() <= 0.05,
        "{path_name}: progress {} by default, {} refined",
        d.progress,
        r.progress
    );
    assert!(
        agrees(d.mean_dmin, r.mean_dmin, 0.1 * d.body_length as f64),
        "{path_name}: mean distance {} m by default, {} m refined",
        d.mean_dmin,
        r.mean_dmin
    );
    assert!(r.max_penetration <= 0.01, "{path_name}: {} m", r.max_penetration);
    (d, r)
}

#[test]
fn the_shipped_follower_converges_and_follows_paths_it_never_saw() {
    // Issue 7's target on its training paths and on those it never saw, the
    // heart's near reversal (169 degrees at its lower tip) among them.
    for name in ["s-curve", "spiral", "heart"] {
        let (_, r) = follows(name);
        assert!(r.progress >= 0.9, "{name}: progress {}", r.progress);
        assert!(
            r.mean_dmin <= r.body_length as f64,
            "{name}: {} m from the path, body length {}",
            r.mean_dmin,
            r.body_length
        );
    }
}
