//! Stage 1's genetic algorithm: each operator on its own, the schedule's rates,
//! elitism, determinism across threads and restarts, and that it improves.
use sim_core::creature::development::develop;
use sim_core::ga::crossover::crossover;
use sim_core::ga::evaluation::{cull_threshold, evaluate, EvalSettings, Evaluation, Outcome};
use sim_core::ga::grafting::graft;
use sim_core::ga::mutation::{mutate, MutationRates};
use sim_core::ga::stage1::{breed_child, EvolveSettings, Origin, Stage1};
use sim_core::creature::genotype::{Genotype, NodeGene};
use sim_core::creature::random::random_genotype;
use sim_core::rng::Rng;

fn from_parents(child: &Genotype, a: &Genotype, b: &Genotype) -> bool {
    let known = |n: &NodeGene| a.nodes.contains(n) || b.nodes.contains(n);
    child.nodes.iter().all(known)
}

#[test]
fn crossover_gives_valid_graphs_of_parental_parts() {
    let mut rng = Rng::new(1);
    let mut mixed = 0;
    for k in 0..500 {
        let (a, b) = (random_genotype(k), random_genotype(k + 1000));
        let c = crossover(&a, &b, &mut rng);
        c.validate().unwrap();
        assert!(from_parents(&c, &a, &b), "pair {k}");
        let ph = develop(&c);
        assert!(!ph.parts.is_empty());
        if c.nodes.iter().any(|n| a.nodes.contains(n))
            && c.nodes.iter().any(|n| b.nodes.contains(n))
        {
            mixed += 1;
        }
    }
    assert!(mixed > 50, "crossover rarely mixes both parents: {mixed}");
}

#[test]
fn grafting_gives_valid_graphs_of_parental_parts() {
    let mut rng = Rng::new(2);
    let mut grafted = 0;
    for k in 0..500 {
        let (a, b) = (random_genotype(k), random_genotype(k + 5000));
        let c = graft(&a, &b, &mut rng);
        c.validate().unwrap();
        assert!(from_parents(&c, &a, &b), "pair {k}");
        // The root stays the first parent's.
        assert_eq!(c.nodes[c.root], a.nodes[a.root]);
        if c.nodes
            .iter()
            .any(|n| b.nodes.contains(n) && !a.nodes.contains(n))
        {
            grafted += 1;
        }
    }
    assert!(
        grafted > 300,
        "grafting rarely brings in the second parent: {grafted}"
    );
}

#[test]
fn mutation_stays_within_the_ranges() {
    let rates = MutationRates {
        parameters_per_genotype: 20.0,
        add_node: 0.5,
        drop_node: 0.5,
        add_edge: 0.5,
        drop_edge: 0.5,
        recursion: 0.5,
        dof_count: 0.5,
        point_count: 0.5,
        step: 0.5,
    };
    let mut rng = Rng::new(3);
    let mut changed = 0;
    for k in 0..200 {
        let mut g = random_genotype(k);
        for _ in 0..50 {
            let before = g.clone();
            mutate(&mut g, &rates, k % 2 == 0, &mut rng);
            g.validate().unwrap_or_else(|e| panic!("genotype {k}: {e}"));
            let ph = develop(&g);
            assert!(ph.parts.iter().all(|p| p.position.is_finite()));
            if g != before {
                changed += 1;
            }
        }
    }
    assert!(changed > 9000, "mutation changed only {changed} of 10000");
}

#[test]
fn breeding_rates_match_the_schedule() {
    let population: Vec<Genotype> = (0..20).map(random_genotype).collect();
    let weights: Vec<f64> = (0..20).map(|i| 1.0 + i as f64).collect();
    let scores = weights.clone();
    let s = EvolveSettings::default();
    let mut counts = std::collections::HashMap::new();
    let n = 3000;
    for i in 0..n {
        let mut rng = Rng::new(i);
        let (child, origin) = breed_child(&population, &weights, &scores, &s, &mut rng);
        child.validate().unwrap();
        assert!(develop(&child).parts.len() >= 3);
        *counts.entry(origin).or_insert(0usize) += 1;
    }
    let rate = |o| *counts.get(&o).unwrap_or(&0) as f64 / n as f64;
    for (o, want) in [
        (Origin::Copy, 0.3),
        (Origin::Crossover, 0.3),
        (Origin::Graft, 0.3),
        (Origin::Random, 0.1),
    ] {
        assert!(
            (rate(o) - want).abs() < 0.04,
            "{o:?}: {} vs {want} ({counts:?})",
            rate(o)
        );
    }
}

fn small(seed: u64) -> EvolveSettings {
    EvolveSettings {
        seed,
        population: 16,
        generations: 6,
        steps: 120,
        ..Default::default()
    }
}

fn run_to_end(mut run: Stage1) -> Stage1 {
    while !run.is_done() {
        let eval = run.settings.eval();
        let cull = run.cull_threshold();
        let results = run
            .ask()
            .into_iter()
            .map(|(i, g)| (i, evaluate(g, &eval, cull)))
            .collect();
        run.tell(results).unwrap();
    }
    run
}

#[test]
fn elitism_keeps_the_best_fitness_from_falling() {
    let run = run_to_end(Stage1::new(small(4)).unwrap());
    assert_eq!(run.history.len(), 6);
    for w in run.history.windows(2) {
        assert!(w[1].best >= w[0].best, "{:?}", run.history);
    }
    // Elites are not evaluated again.
    assert!(run.history[1..].iter().all(|h| h.evaluated == 16 - 3));
    assert_eq!(run.total_evaluations, 16 + 5 * 13);
}

#[test]
fn results_in_any_order_and_batches_give_the_same_run() {
    let straight = run_to_end(Stage1::new(small(5)).unwrap());
    let mut run = Stage1::new(small(5)).unwrap();
    while !run.is_done() {
        let eval = run.settings.eval();
        let cull = run.cull_threshold();
        let mut results: Vec<(usize, Evaluation)> = run
            .ask()
            .into_iter()
            .map(|(i, g)| (i, evaluate(g, &eval, cull)))
            .collect();
        results.reverse();
        let rest = results.split_off(results.len() / 2);
        assert!(!run.tell(results).unwrap());
        assert!(run.tell(rest).unwrap());
    }
    assert!(run == straight, "batched run differs");
}

#[test]
fn a_saved_run_resumes_where_it_was() {
    let straight = run_to_end(Stage1::new(small(6)).unwrap());
    let mut run = Stage1::new(small(6)).unwrap();
    for _ in 0..3 {
        let eval = run.settings.eval();
        let cull = run.cull_threshold();
        let results = run
            .ask()
            .into_iter()
            .map(|(i, g)| (i, evaluate(g, &eval, cull)))
            .collect();
        run.tell(results).unwrap();
    }
    let restored = Stage1::from_json(&run.to_json()).unwrap();
    assert!(restored == run, "state changed through JSON");
    assert!(run_to_end(restored) == straight, "resumed run differs");
}

#[test]
fn tell_refuses_what_no_evaluation_of_its_own_reports() {
    // A run of 120 steps (`small`) takes a complete evaluation of 120 steps, a cut
    // one of at most 120, and a finite fitness only; a refused batch is refused whole.
    let mut run = Stage1::new(small(7)).unwrap();
    let made = |fitness: f64, steps: u32, outcome: Outcome| Evaluation {
        fitness,
        distance: 1.0,
        steps,
        outcome,
    };
    let cases = [
        (2, made(f64::NAN, 120, Outcome::Complete), "individual 2 fitness: NaN is not a finite number"),
        (3, made(f64::NEG_INFINITY, 30, Outcome::Culled), "individual 3 fitness: -inf is not a finite number"),
        (
            4,
            made(1.0, 500, Outcome::Complete),
            "individual 4 steps: 500 steps for a run to the end, but this run's evaluations are 120 steps long",
        ),
        (
            5,
            made(1.0, 121, Outcome::BlewUp),
            "individual 5 steps: 121 steps for a run cut short, but this run's evaluations are 120 steps long",
        ),
        (16, made(1.0, 120, Outcome::Complete), "index: 16 is not in the population"),
    ];
    for (index, e, message) in cases {
        let batch = vec![(0, made(1.0, 120, Outcome::Complete)), (index, e)];
        assert_eq!(run.tell(batch).unwrap_err().to_string(), message);
    }
    assert_eq!(run.ask().len(), 16, "a refused batch left a result behind");
    assert_eq!(run.total_evaluations, 0);
    let good = (0..16)
        .map(|i| {
            let (steps, outcome) = if i % 2 == 0 {
                (120, Outcome::Complete)
            } else {
                (30, Outcome::Culled)
            };
            (i, made(i as f64, steps, outcome))
        })
        .collect();
    assert!(run.tell(good).unwrap());
    assert_eq!(run.history[0].best, 14.0);
}

#[test]
fn a_run_that_went_non_finite_is_a_blow_up_with_the_worst_fitness() {
    // Before, a non-finite fitness was reported as 0: a plausible, complete run.
    use sim_core::ga::evaluation::finished;
    let e = finished(f64::NAN, 3.0, 120, Outcome::Complete);
    assert_eq!(
        (e.fitness, e.distance, e.outcome),
        (f64::MIN, 0.0, Outcome::BlewUp)
    );
    let e = finished(2.0, f64::INFINITY, 120, Outcome::Complete);
    assert_eq!((e.fitness, e.outcome), (f64::MIN, Outcome::BlewUp));
    let real = finished(-5.0, 1.0, 40, Outcome::BlewUp);
    assert_eq!(real.fitness, -5.0);
    assert!(real.better_than(&e) && !e.better_than(&real));
    assert_eq!(
        finished(2.0, 1.0, 120, Outcome::Complete).outcome,
        Outcome::Complete
    );
}

#[test]
fn the_ga_improves() {
    let run = run_to_end(
        Stage1::new(EvolveSettings {
            seed: 11,
            population: 30,
            generations: 12,
            steps: 200,
            ..Default::default()
        })
        .unwrap(),
    );
    let first = run.history[0].best;
    let last = run.history.last().unwrap().best;
    assert!(last > 1.5 * first, "{first} -> {last}");
    assert!(run.history.last().unwrap().mean > 1.5 * run.history[0].mean);
}

#[test]
fn interim_cull_reads_like_with_like() {
    assert_eq!(cull_threshold(None), None);
    assert_eq!(cull_threshold(Some(-1.0)), None);
    assert_eq!(cull_threshold(Some(4.0)), Some(0.2));
    let g = random_genotype(7);
    let eval = EvalSettings {
        steps: 200,
        dt: 0.05,
        drag_form: Default::default(),
        ..Default::default()
    };
    let full = evaluate(&g, &eval, None);
    assert_eq!(full.outcome, Outcome::Complete);
    assert_eq!(full.steps, 200);
    let cut = evaluate(&g, &eval, Some(1e9));
    assert_eq!(cut.outcome, Outcome::Culled);
    assert_eq!(cut.steps, 50);
    assert!(full.better_than(&cut) && !cut.better_than(&full));
    // Even a cut run with a higher number ranks below a complete one.
    let high_cut = Evaluation {
        fitness: 1e6,
        ..cut.clone()
    };
    assert!(full.better_than(&high_cut));
}

#[test]
fn bad_settings_are_refused() {
    for s in [
        EvolveSettings {
            population: 1,
            ..Default::default()
        },
        EvolveSettings {
            generations: 0,
            ..Default::default()
        },
        EvolveSettings {
            steps: 0,
            ..Default::default()
        },
        EvolveSettings {
            dt: f32::NAN,
            ..Default::default()
        },
        EvolveSettings {
            copy_rate: 2.0,
            ..Default::default()
        },
    ] {
        assert!(Stage1::new(s).is_err());
    }
    assert!(Stage1::from_json("{}").is_err());
    assert!(Stage1::from_json("not json").is_err());
}
