//! Stage 2: equation 12's groups, equation 13's checktime, following a path (the
//! train and follow commands are tested with the command line, `cli/tests/train.rs`).
use sim_core::tasks::follow::{follow, placement, FollowReport, FollowSettings, Group};
use sim_core::ga::stage2::{checktime, Stage2, TrainSettings};
use sim_core::ga::strategy::Strategy;
use sim_core::creature::genotype::Genotype;
use sim_core::tasks::path::Path;

fn creature(name: &str) -> Genotype {
    let p = format!(
        "{}/../public/creatures/{name}.json",
        env!("CARGO_MANIFEST_DIR")
    );
    Genotype::from_json(&std::fs::read_to_string(p).unwrap()).unwrap()
}

/// A made-up report of a run of 100 steps: a survivor ran them all, a failure 10.
fn report(group: Group, fitness: f64) -> FollowReport {
    FollowReport {
        fitness,
        group,
        integral: fitness,
        steps: if group == Group::Survivor { 100 } else { 10 },
        mean_dmin: 0.0,
        max_dmin: 0.0,
        progress: 0.0,
        mean_path_speed: 0.0,
        heading_failure: group == Group::HeadingFailure,
        blew_up: group == Group::BlewUp,
        body_length: 1.0,
        substeps: 1.0,
        max_penetration: 0.0,
    }
}

#[test]
fn checktime_grows_with_the_survivors() {
    // zeta ((1 - alpha) S / P + alpha)
    assert_eq!(checktime(1000, 0.3, 0, 200), 300);
    assert_eq!(checktime(1000, 0.3, 50, 200), 475);
    assert_eq!(checktime(1000, 0.3, 200, 200), 1000);
    assert_eq!(checktime(1000, 0.0, 100, 200), 500);
}

#[test]
fn groups_rank_survivors_then_heading_failures_then_blow_ups() {
    let path = Path::new(vec![glam::Vec3::ZERO, glam::Vec3::new(30.0, 0.0, 0.0)]).unwrap();
    let settings = TrainSettings {
        population: 6,
        generations: 2,
        steps: 100,
        ..Default::default()
    };
    let mut run = Stage2::new(settings, &creature("swimmer-seed2"), &path).unwrap();
    assert_eq!(run.checktime, 30);
    // Made-up evaluations: a survivor with a poor number still ranks above a heading
    // failure with a good one (whose fitness carries P), and that above a blow-up.
    let made = vec![
        (0, report(Group::HeadingFailure, 1.0e6 - 50.0)),
        (1, report(Group::Survivor, 5.0)),
        (2, report(Group::BlewUp, 2.0e6 - 80.0)),
        (3, report(Group::Survivor, -3.0)),
        (4, report(Group::HeadingFailure, 1.0e6 + 2.0)),
        (5, report(Group::Survivor, 1.0)),
    ];
    assert!(run.tell(made).unwrap());
    let h = &run.history[0];
    assert_eq!((h.survivors, h.heading_failures, h.blew_up), (3, 2, 1));
    assert_eq!(h.best, -3.0);
    assert!(
        (h.mean - 1.0).abs() < 1e-12,
        "mean of the survivors: {}",
        h.mean
    );
    let champion = run.champion.as_ref().unwrap();
    assert_eq!(champion.report.fitness, -3.0);
    // Equation 13 for the next generation: 100 * (0.7 * 3/6 + 0.3) = 65.
    assert_eq!(run.checktime, 65);
    assert_eq!(run.generation, 1);
    // Elites (20% of 6 = 1): the best survivor's weights lead the new population.
    assert_eq!(run.population[0], champion.weights);
}

#[test]
fn tell_refuses_what_no_run_of_its_own_reports() {
    // Before, a NaN fitness was taken and the generation's sort panicked, and a
    // report of a run of another length was taken as this run's.
    let path = Path::new(vec![glam::Vec3::ZERO, glam::Vec3::new(30.0, 0.0, 0.0)]).unwrap();
    let settings = TrainSettings {
        population: 3,
        generations: 2,
        steps: 100,
        ..Default::default()
    };
    let mut run = Stage2::new(settings, &creature("swimmer-seed2"), &path).unwrap();
    let cases = [
        (1, report(Group::Survivor, f64::NAN), "individual 1 fitness: NaN is not a finite number"),
        (2, report(Group::HeadingFailure, f64::INFINITY), "individual 2 fitness: inf is not a finite number"),
        (
            0,
            FollowReport { steps: 99, ..report(Group::Survivor, 1.0) },
            "individual 0 steps: 99 steps for a run to the end, but this run's evaluations are 100 steps long",
        ),
        (
            0,
            FollowReport { steps: 101, ..report(Group::BlewUp, 2.0e6) },
            "individual 0 steps: 101 steps for a run cut short, but this run's evaluations are 100 steps long",
        ),
        (3, report(Group::Survivor, 1.0), "index: 3 is not in the population"),
    ];
    for (index, r, message) in cases {
        // Alone, and after a good report in the same batch, which is refused with it.
        let e = run.tell(vec![(index, r.clone())]).unwrap_err();
        assert_eq!(e.to_string(), message);
        let batch = vec![
            (if index == 0 { 1 } else { 0 }, report(Group::Survivor, 1.0)),
            (index, r),
        ];
        assert_eq!(run.tell(batch).unwrap_err().to_string(), message);
    }
    // Nothing refused was kept: the generation still waits for all three.
    assert_eq!(run.ask().len(), 3);
    assert_eq!(run.total_evaluations, 0);
    let good = vec![
        (0, report(Group::Survivor, 2.0)),
        (1, report(Group::BlewUp, 2.0e6)),
        (2, report(Group::Survivor, -1.0)),
    ];
    assert!(run.tell(good).unwrap());
    assert_eq!(run.history[0].best, -1.0);
}

#[test]
fn failure_scores_are_p_or_q_plus_the_mean() {
    // A path far off to the side: the creature is a heading failure at once.
    let g = creature("swimmer-seed2");
    let path = Path::new(vec![
        glam::Vec3::new(0.0, 0.0, 0.0),
        glam::Vec3::new(0.0, 100.0, 0.0),
    ])
    .unwrap();
    let place = placement(&g, &path, 0.05);
    let settings = FollowSettings {
        steps: 400,
        dt: 0.05,
        heading_limit: 0.01,
        check_until: 400,
        abort: true,
        stop_at_end: false,
        k: sim_core::tasks::follow::K,
        drag_form: Default::default(),
        physics: Default::default(),
    };
    let r = follow(&g, None, &path, &place, &settings, &mut ());
    assert_eq!(r.group, Group::HeadingFailure);
    assert!(r.steps < 400);
    let mean = r.integral / (r.steps as f64 * 0.05);
    assert!((r.fitness - (1.0e6 + mean)).abs() < 1e-6);
    // Past the checktime a failure is no longer checked.
    let late = FollowSettings {
        check_until: 0,
        ..settings
    };
    assert_eq!(
        follow(&g, None, &path, &place, &late, &mut ()).group,
        Group::Survivor
    );
}

#[test]
fn a_creature_makes_progress_along_a_path_straight_ahead() {
    // Set on the path along its own heading, the creature as evolved (zero brain)
    // swims along a straight path.
    let g = creature("swimmer-seed2");
    let path = Path::new(vec![glam::Vec3::ZERO, glam::Vec3::new(0.0, 0.0, 20.0)]).unwrap();
    let place = placement(&g, &path, 0.05);
    assert!(place.straight_speed > 0.1);
    let settings = FollowSettings {
        steps: 600,
        dt: 0.05,
        heading_limit: 10.0,
        check_until: 600,
        abort: false,
        stop_at_end: true,
        k: sim_core::tasks::follow::K,
        drag_form: Default::default(),
        physics: Default::default(),
    };
    let r = follow(&g, None, &path, &place, &settings, &mut ());
    assert!(r.progress > 0.3, "{r:?}");
    assert!(r.mean_path_speed > 0.1, "{r:?}");
    assert!(r.mean_dmin < 3.0, "{r:?}");
    // Turned the other way it would not: the placement matters.
    let back = sim_core::tasks::follow::Placement {
        rotation: (glam::Quat::from_rotation_y(std::f32::consts::PI)
            * glam::Quat::from_array(place.rotation))
        .to_array(),
        ..place
    };
    let r2 = follow(&g, None, &path, &back, &settings, &mut ());
    assert!(r2.progress < r.progress / 2.0, "{r2:?}");
}

#[test]
fn a_brain_changes_the_swimming() {
    let g = creature("swimmer-seed2");
    let path = Path::new(vec![glam::Vec3::ZERO, glam::Vec3::new(20.0, 5.0, 0.0)]).unwrap();
    let run = Stage2::new(
        TrainSettings {
            population: 3,
            generations: 1,
            steps: 200,
            ..Default::default()
        },
        &g,
        &path,
    )
    .unwrap();
    let zero = run.evaluate(&run.population[0]);
    let random = run.evaluate(&run.population[1]);
    assert!(run.population[0].iter().all(|w| *w == 0.0));
    assert_ne!(zero.integral, random.integral);
}

#[test]
fn the_shipped_follower_follows_a_path_straight_ahead() {
    let g = creature("s-curve-follower");
    assert!(g.brain.is_some());
    let path = Path::new(vec![glam::Vec3::ZERO, glam::Vec3::new(0.0, -15.0, 0.0)]).unwrap();
    let (settings, place) =
        sim_core::tasks::follow::report_settings(&g, &path, None, &Default::default()).unwrap();
    let r = follow(&g, g.brain.as_ref(), &path, &place, &settings, &mut ());
    assert!(r.progress > 0.9, "{r:?}");
    assert!(r.mean_dmin < r.body_length as f64, "{r:?}");
    assert!(!r.blew_up);
}

#[test]
fn several_training_paths_combine_into_one_score() {
    use sim_core::tasks::follow::combine;
    let a = FollowReport {
        progress: 0.8,
        ..report(Group::Survivor, -10.0)
    };
    let b = FollowReport {
        progress: 0.5,
        mean_dmin: 2.0,
        ..report(Group::HeadingFailure, 1.0e6 + 1.0)
    };
    let c = combine(&[a.clone(), b.clone()]);
    assert_eq!(c.group, Group::HeadingFailure);
    assert_eq!(c.fitness, 1.0e6 - 9.0);
    assert_eq!(c.progress, 0.5, "the least progress");
    assert_eq!(c.mean_dmin, 1.0, "the mean distance");
    assert_eq!(combine(std::slice::from_ref(&a)), a);
    // A run with an extra path scores each brain on both.
    let g = creature("swimmer-seed2");
    let s = Path::new(vec![glam::Vec3::ZERO, glam::Vec3::new(10.0, 0.0, 0.0)]).unwrap();
    let t = Path::new(vec![glam::Vec3::ZERO, glam::Vec3::new(0.0, 10.0, 0.0)]).unwrap();
    let settings = TrainSettings {
        population: 3,
        generations: 1,
        steps: 60,
        ..Default::default()
    };
    let one = Stage2::new(settings.clone(), &g, &s).unwrap();
    let both = Stage2::new(settings, &g, &s)
        .unwrap()
        .with_extra_paths(&[t]);
    let w = &one.population[1];
    let r1 = one.evaluate(w);
    let r2 = both.evaluate(w);
    assert_eq!(r2.steps, 2 * r1.steps);
    assert_ne!(r1.fitness, r2.fitness);
    let restored = Stage2::from_json(&both.to_json()).unwrap();
    assert_eq!(restored.evaluate(w), r2);
}
