//! The settings a person can change (the page's settings panel, `evoswim evolve
//! --settings`): Table 1's ranges as `GenerationRanges`, the GA's rates, the drag
//! form and equation 11's k weights. Defaults are the paper's; bad values are
//! refused with one line naming the field; changed values change the runs.
use sim_core::creature::development::develop;
use sim_core::physics::drag::DragForm;
use sim_core::ga::evaluation::evaluate;
use sim_core::ga::stage1::{EvolveSettings, Stage1};
use sim_core::ga::stage2::{Stage2, TrainSettings};
use sim_core::ga::strategy::Strategy;
use sim_core::creature::gene_ranges::GenerationRanges;
use sim_core::creature::genotype::Genotype;
use sim_core::tasks::path::Path;
use sim_core::rng::Rng;
use std::f32::consts::PI;

#[test]
fn default_ranges_are_table_1() {
    let r = GenerationRanges::default();
    // Table 1 of the paper.
    assert_eq!(r.body_parts, (3, 10));
    assert_eq!(r.length, (0.2, 1.0));
    assert_eq!(r.radius, (0.1, 0.4));
    assert_eq!(r.theta, (0.0, PI));
    assert_eq!(r.phi, (0.0, PI));
    assert_eq!(r.delta, (0.0, PI));
    assert_eq!(r.cycle_duration, (0.3, 1.2));
    assert_eq!(r.control_points, (2, 6));
    // Section 3, and ours where the paper is silent.
    assert_eq!(r.dofs, (1, 3));
    assert_eq!(r.scale, (0.5, 2.0));
    assert_eq!(r.initial_scale(), (0.7, 1.3));
    assert!(r.validate().is_ok());
    // Missing from JSON: the same values; as JSON: [min, max] pairs.
    let empty: GenerationRanges = serde_json::from_str("{}").unwrap();
    assert_eq!(empty, r);
    let v = serde_json::to_value(&r).unwrap();
    assert_eq!(v["radius"], serde_json::json!([0.1f32, 0.4f32]));
    assert_eq!(v["body_parts"], serde_json::json!([3, 10]));
}

#[test]
fn default_settings_are_the_papers() {
    let s = EvolveSettings::default();
    assert_eq!((s.population, s.steps, s.dt), (100, 500, 0.05));
    assert_eq!(s.elite_fraction, 0.2);
    assert_eq!(
        (s.copy_rate, s.crossover_rate, s.graft_rate, s.random_rate),
        (0.3, 0.3, 0.3, 0.1)
    );
    assert_eq!(s.fitter_probability, 0.9);
    assert_eq!(s.drag_form, DragForm::Consistent);
    assert_eq!(s.ranges, GenerationRanges::default());
    let t = TrainSettings::default();
    assert_eq!((t.k1, t.k2, t.k3), (0.1, 2.0, 1.0));
    assert_eq!(t.drag_form, DragForm::Consistent);
    // Old settings JSON (before ranges, drag form and k weights were settings) loads
    // to the same settings.
    let old: EvolveSettings =
        serde_json::from_str(r#"{"seed": 0, "population": 100, "phase_shift": false}"#).unwrap();
    assert_eq!(old, s);
    let old: TrainSettings = serde_json::from_str(r#"{"population": 200}"#).unwrap();
    assert_eq!(old, t);
}

fn refused(json: &str) -> String {
    let s: EvolveSettings = sim_core::error::parse_json(json).expect("parses");
    let e = s.validate().expect_err(json).to_string();
    assert!(!e.contains('\n'), "one line: {e}");
    e
}

#[test]
fn ranges_outside_the_hard_caps_are_refused_in_one_line() {
    assert_eq!(
        refused(r#"{"ranges": {"radius": [0.05, 0.3]}}"#),
        "ranges.radius: [0.05, 0.3] is outside the allowed [0.1, 0.4]"
    );
    assert_eq!(
        refused(r#"{"ranges": {"length": [0.2, 1.5]}}"#),
        "ranges.length: [0.2, 1.5] is outside the allowed [0.2, 1]"
    );
    assert_eq!(
        refused(r#"{"ranges": {"radius": [0.3, 0.2]}}"#),
        "ranges.radius: min 0.3 is above max 0.2"
    );
    assert_eq!(
        refused(r#"{"ranges": {"body_parts": [3, 11]}}"#),
        "ranges.body_parts: [3, 11] is outside the allowed [1, 10]"
    );
    assert_eq!(
        refused(r#"{"ranges": {"control_points": [1, 6]}}"#),
        "ranges.control_points: [1, 6] is outside the allowed [2, 6]"
    );
    assert!(
        refused(r#"{"ranges": {"theta": [0, 4]}}"#).starts_with("ranges.theta: [0, 4] is outside")
    );
    assert!(refused(r#"{"ranges": {"cycle_duration": [0.1, 1.0]}}"#)
        .starts_with("ranges.cycle_duration:"));
    assert!(refused(r#"{"ranges": {"dofs": [0, 3]}}"#).starts_with("ranges.dofs:"));
    assert!(refused(r#"{"ranges": {"scale": [0.5, 3]}}"#).starts_with("ranges.scale:"));
    // An unknown range is a JSON error naming it.
    let e =
        sim_core::error::parse_json::<EvolveSettings>(r#"{"ranges": {"radiuses": [0.1, 0.2]}}"#)
            .unwrap_err()
            .to_string();
    assert!(
        e.starts_with("ranges.radiuses") || e.contains("radiuses"),
        "{e}"
    );
}

#[test]
fn bad_rates_are_refused_in_one_line() {
    assert_eq!(
        refused(r#"{"elite_fraction": 1.5}"#),
        "elite_fraction: 1.5 is out of range [0, 1]"
    );
    assert_eq!(
        refused(r#"{"graft_rate": -0.1}"#),
        "graft_rate: -0.1 is out of range [0, 1]"
    );
    assert!(
        refused(r#"{"copy_rate": 0, "crossover_rate": 0, "graft_rate": 0, "random_rate": 0}"#)
            .starts_with("copy_rate: the four breeding rates")
    );
    assert_eq!(
        refused(r#"{"mutation": {"add_node": 2}}"#),
        "mutation.add_node: 2 is out of range [0, 1]"
    );
    assert_eq!(
        refused(r#"{"mutation": {"step": -1}}"#),
        "mutation.step: -1 is out of range [0, 1]"
    );
    let bad_k = |json: &str| {
        let t: TrainSettings = sim_core::error::parse_json(json).unwrap();
        t.validate().unwrap_err().to_string()
    };
    assert_eq!(bad_k(r#"{"k2": -1}"#), "k2: -1 is out of range [0, 100]");
    assert!(bad_k(r#"{"k1": 0, "k2": 0, "k3": 0}"#).starts_with("k1: k1, k2 and k3 are all 0"));
}

#[test]
fn breeding_rates_are_weights_normalised_by_their_sum() {
    // Twice the paper's rates breed exactly the paper's run.
    let small = EvolveSettings {
        seed: 4,
        population: 10,
        generations: 3,
        steps: 40,
        ..Default::default()
    };
    let doubled = EvolveSettings {
        copy_rate: 0.6,
        crossover_rate: 0.6,
        graft_rate: 0.6,
        random_rate: 0.2,
        ..small.clone()
    };
    assert!(doubled.validate().is_ok());
    let a = run(small);
    let b = run(doubled);
    assert_eq!(a.population, b.population);
    assert_eq!(a.history, b.history);
}

fn run(settings: EvolveSettings) -> Stage1 {
    let mut s = Stage1::new(settings).unwrap();
    while !s.is_done() {
        let cull = s.cull_threshold();
        let eval = s.settings.eval();
        let results: Vec<_> = s
            .ask()
            .into_iter()
            .map(|(i, g)| (i, evaluate(g, &eval, cull)))
            .collect();
        s.tell(results).unwrap();
    }
    s
}

fn narrow() -> GenerationRanges {
    GenerationRanges {
        body_parts: (4, 6),
        length: (0.3, 0.5),
        radius: (0.15, 0.2),
        theta: (0.5, 1.0),
        phi: (0.2, 0.6),
        delta: (1.0, 2.0),
        cycle_duration: (0.5, 0.7),
        control_points: (3, 4),
        dofs: (1, 2),
        scale: (1.0, 1.0),
    }
}

fn within(x: f32, (lo, hi): (f32, f32)) -> bool {
    x >= lo && x <= hi
}

/// Every gene of `g` within `r`, and its developed body too.
fn check_inside(g: &Genotype, r: &GenerationRanges) {
    assert!(g.validate().is_ok());
    assert!(
        within(g.cycle_duration, r.cycle_duration),
        "{}",
        g.cycle_duration
    );
    for n in &g.nodes {
        assert!(within(n.length, r.length), "length {}", n.length);
        assert!(within(n.radius, r.radius), "radius {}", n.radius);
        assert!((r.dofs.0..=r.dofs.1).contains(&n.dofs.len()));
        for d in &n.dofs {
            let k = d.controller.points.len();
            assert!(
                (r.control_points.0..=r.control_points.1).contains(&k),
                "{k} points"
            );
        }
    }
    for e in &g.edges {
        assert!(within(e.theta, r.theta) && within(e.phi, r.phi) && within(e.delta, r.delta));
        assert!(within(e.length_scale, r.scale) && within(e.radius_scale, r.scale));
    }
    let ph = develop(g);
    assert!(r.parts_ok(ph.parts.len()), "{} parts", ph.parts.len());
    // With scale [1, 1] every developed part has its node's size.
    for p in &ph.parts {
        assert!(
            within(p.length, r.length) && within(p.radius, r.radius),
            "{p:?}"
        );
    }
}

#[test]
fn a_run_with_narrowed_ranges_only_makes_creatures_inside_them() {
    let r = narrow();
    assert!(r.validate().is_ok());
    let mut rng = Rng::new(3);
    for _ in 0..200 {
        check_inside(&sim_core::creature::random::random_genotype_within(&mut rng, &r), &r);
    }
    // A GA run: every individual of every generation, bred, mutated or random.
    let settings = EvolveSettings {
        seed: 9,
        population: 16,
        generations: 4,
        steps: 30,
        ranges: r.clone(),
        // Plenty of graph mutation, to exercise added nodes, edges, DOF and points.
        mutation: sim_core::ga::mutation::MutationRates {
            parameters_per_genotype: 6.0,
            add_node: 0.5,
            drop_node: 0.3,
            add_edge: 0.5,
            drop_edge: 0.3,
            dof_count: 0.5,
            point_count: 0.5,
            ..Default::default()
        },
        ..Default::default()
    };
    let mut s = Stage1::new(settings).unwrap();
    let mut seen = 0;
    while !s.is_done() {
        for g in &s.population {
            check_inside(g, &r);
            seen += 1;
        }
        let eval = s.settings.eval();
        let results: Vec<_> = s
            .ask()
            .into_iter()
            .map(|(i, g)| (i, evaluate(g, &eval, None)))
            .collect();
        s.tell(results).unwrap();
    }
    assert_eq!(seen, 16 * 4);
    check_inside(&s.champion.unwrap().genotype, &r);
}

#[test]
fn default_ranges_draw_the_same_creatures_as_before() {
    // `random_genotype` (Table 1) and `random_genotype_within` the defaults agree.
    for seed in 0..50 {
        let a = sim_core::creature::random::random_genotype(seed);
        let b = sim_core::creature::random::random_genotype_within(
            &mut Rng::new(seed),
            &GenerationRanges::default(),
        );
        assert_eq!(a, b);
    }
    // And the shipped reference creature is still `evoswim random --seed 130`.
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../public/creatures/reference.json"
    ))
    .unwrap();
    let shipped = Genotype::from_json(&text).unwrap();
    let again = sim_core::creature::random::random_genotype(130);
    assert_eq!(again.nodes, shipped.nodes);
    assert_eq!(again.edges, shipped.edges);
}

#[test]
fn the_printed_drag_form_swims_differently() {
    let g = sim_core::creature::random::random_genotype(130);
    let eval = |drag_form| {
        evaluate(
            &g,
            &sim_core::ga::evaluation::EvalSettings {
                steps: 200,
                dt: 0.05,
                drag_form,
                ..Default::default()
            },
            None,
        )
    };
    let (a, b) = (eval(DragForm::Consistent), eval(DragForm::Printed));
    assert_ne!(a.distance, b.distance);
    // The settings carry it to the evaluations of a run.
    let s = EvolveSettings {
        drag_form: DragForm::Printed,
        ..Default::default()
    };
    assert_eq!(s.eval().drag_form, DragForm::Printed);
    assert_eq!(s.eval().world().drag_form, DragForm::Printed);
}

#[test]
fn k_weights_reach_the_path_fitness() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../public/creatures/swimmer-seed2.json"
    ))
    .unwrap();
    let g = Genotype::from_json(&text).unwrap();
    let path = Path::new(vec![glam::Vec3::ZERO, glam::Vec3::new(0.0, 0.0, 20.0)]).unwrap();
    let fitness = |t: TrainSettings| {
        let s = Stage2::new(t, &g, &path).unwrap();
        let ctx = s.context();
        let w = s.population[0].clone();
        (ctx.settings.k, s.evaluate(&w))
    };
    let base = TrainSettings {
        population: 4,
        generations: 1,
        steps: 100,
        ..Default::default()
    };
    let (k, paper) = fitness(base.clone());
    assert_eq!(k, [0.1, 2.0, 1.0]);
    // Only the distance term: a different integral, the same run.
    let (k, only_distance) = fitness(TrainSettings {
        k1: 1.0,
        k2: 0.0,
        k3: 0.0,
        ..base.clone()
    });
    assert_eq!(k, [1.0, 0.0, 0.0]);
    assert_eq!(only_distance.mean_dmin, paper.mean_dmin);
    assert_ne!(only_distance.integral, paper.integral);
    // k1 d_min summed over the run: the mean distance times the run's length.
    let expected = only_distance.mean_dmin * only_distance.steps as f64 * 0.05;
    assert!((only_distance.integral - expected).abs() < 1e-6 * expected.max(1.0));
    // The drag form reaches the runs too.
    let (_, printed) = fitness(TrainSettings {
        drag_form: DragForm::Printed,
        ..base
    });
    assert_ne!(printed.integral, paper.integral);
}
