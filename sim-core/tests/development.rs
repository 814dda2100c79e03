//! Development: the joining sequence of Figure 3, recursion, the part cap, and
//! thousands of random genotypes developing into finite, valid bodies.
mod common;
use common::*;
use core::f32::consts::{FRAC_PI_2, PI};
use glam::{Quat, Vec3};
use proptest::prelude::*;
use sim_core::creature::development::develop;
use sim_core::creature::genotype::*;
use sim_core::creature::table1::*;

fn close(a: Vec3, b: Vec3) -> bool {
    a.distance(b) < 1e-5
}

#[test]
fn child_placed_by_the_joining_sequence() {
    // Parent 0.6 m along z; child 0.4 m attached at Lpercent 0.5, phi = pi/2: it
    // turns about its own y axis and sticks out along the parent's +x.
    let g = genotype(
        vec![
            node(0.6, 0.1, 1, 1, &[0.0, 0.0]),
            node(0.4, 0.1, 1, 1, &[0.0, 0.0]),
        ],
        vec![edge(0, 1, 0.5, 0.0, FRAC_PI_2, 0.0)],
    );
    let ph = develop(&g);
    assert_eq!(ph.parts.len(), 2);
    let (p, c) = (&ph.parts[0], &ph.parts[1]);
    // Relative to the parent's point 0 (its centre minus 0.3 along z).
    let parent_start = p.position - Vec3::new(0.0, 0.0, 0.3);
    assert!(
        close(c.position - parent_start, Vec3::new(0.2, 0.0, 0.3)),
        "{}",
        c.position - parent_start
    );
    assert!(close(c.rotation * Vec3::Z, Vec3::X));

    // theta turns the child about the parent's z axis: theta = pi/2 points it along +y.
    let g = genotype(
        vec![
            node(0.6, 0.1, 1, 1, &[0.0, 0.0]),
            node(0.4, 0.1, 1, 1, &[0.0, 0.0]),
        ],
        vec![edge(0, 1, 1.0, FRAC_PI_2, FRAC_PI_2, 0.0)],
    );
    let ph = develop(&g);
    let parent_start = ph.parts[0].position - Vec3::new(0.0, 0.0, 0.3);
    assert!(close(ph.parts[1].rotation * Vec3::Z, Vec3::Y));
    assert!(close(
        ph.parts[1].position - parent_start,
        Vec3::new(0.0, 0.2, 0.6)
    ));

    // delta spins the child about its own axis: the axis stays, its x axis turns.
    let g = genotype(
        vec![
            node(0.6, 0.1, 1, 1, &[0.0, 0.0]),
            node(0.4, 0.1, 1, 1, &[0.0, 0.0]),
        ],
        vec![edge(0, 1, 1.0, 0.0, 0.0, FRAC_PI_2)],
    );
    let ph = develop(&g);
    assert!(close(ph.parts[1].rotation * Vec3::Z, Vec3::Z));
    assert!(close(ph.parts[1].rotation * Vec3::X, Vec3::Y));
    let j = ph.parts[1].joint.as_ref().unwrap();
    assert!(j
        .neutral
        .abs_diff_eq(Quat::from_rotation_z(FRAC_PI_2), 1e-6));
}

#[test]
fn recursion_unrolls_up_to_the_limit() {
    for limit in 1..=6 {
        let g = chain(limit, 1, &[0.5, -0.5]);
        let ph = develop(&g);
        assert_eq!(ph.parts.len(), limit as usize, "limit {limit}");
        // A straight chain: parts end to end along z, each the child of the last.
        for (i, p) in ph.parts.iter().enumerate().skip(1) {
            assert_eq!(p.parent, Some(i - 1));
            assert!((p.position.z - ph.parts[i - 1].position.z - 0.5).abs() < 1e-5);
        }
        assert!((ph.body_length - (0.5 * limit as f32 + 0.24)).abs() < 1e-4);
    }
}

#[test]
fn body_is_capped_at_ten_parts() {
    // A node with two recursive edges would grow 2^10 parts without the cap.
    let mut g = chain(10, 1, &[0.5, -0.5]);
    g.edges.push(edge(0, 0, 0.5, 1.0, 1.2, 0.0));
    let ph = develop(&g);
    assert_eq!(ph.parts.len(), MAX_PARTS);
    // Breadth first: the cap cuts the deepest level, the first two levels are whole.
    assert_eq!(ph.parts.iter().filter(|p| p.parent == Some(0)).count(), 2);
}

#[test]
fn scale_factors_multiply_and_clamp() {
    let mut g = chain(4, 1, &[0.0, 0.0]);
    g.edges[0].length_scale = 0.5;
    g.edges[0].radius_scale = 2.0;
    let ph = develop(&g);
    let lengths: Vec<f32> = ph.parts.iter().map(|p| p.length).collect();
    let radii: Vec<f32> = ph.parts.iter().map(|p| p.radius).collect();
    assert_eq!(lengths, vec![0.5, 0.25, 0.2, 0.2]);
    assert_eq!(radii, vec![0.12, 0.24, 0.4, 0.4]);
}

#[test]
fn central_body_is_nearest_the_centre_of_mass() {
    let ph = develop(&chain(5, 1, &[0.0, 0.0]));
    assert_eq!(ph.central, 2);
    let ph = develop(&chain(2, 1, &[0.0, 0.0]));
    assert!(ph.central < 2);
}

fn genotype_strategy() -> impl Strategy<Value = Genotype> {
    // Mostly in range, sometimes out: validation must refuse, development must hold.
    let f =
        |lo: f32, hi: f32| prop_oneof![400 => lo..=hi, 1 => -10.0f32..10.0, 1 => Just(f32::NAN)];
    let controller = (proptest::collection::vec(f(-1.0, 1.0), 2..=6), f(0.0, 1.0))
        .prop_map(|(points, phase)| ControllerGene { points, phase });
    let dof = (f(-1.5, 0.0), f(0.0, 1.5), controller).prop_map(|(min, max, controller)| DofGene {
        min,
        max,
        controller,
    });
    let node = (
        f(0.2, 1.0),
        f(0.1, 0.4),
        prop_oneof![50 => 1u32..=10, 1 => 0u32..2_000_000],
        proptest::collection::vec(dof, 1..=3),
    )
        .prop_map(|(length, radius, recursion_limit, dofs)| NodeGene {
            length,
            radius,
            recursion_limit,
            dofs,
        });
    let edge = (
        0usize..7,
        0usize..7,
        f(0.0, 1.0),
        f(0.0, PI),
        f(0.0, PI),
        f(0.0, PI),
        f(0.5, 2.0),
        f(0.5, 2.0),
    )
        .prop_map(
            |(from, to, l_percent, theta, phi, delta, length_scale, radius_scale)| EdgeGene {
                from,
                to,
                l_percent,
                theta,
                phi,
                delta,
                length_scale,
                radius_scale,
            },
        );
    (
        proptest::collection::vec(node, 1..6),
        proptest::collection::vec(edge, 0..10),
        0usize..6,
        f(0.3, 1.2),
        proptest::bool::weighted(0.02),
    )
        .prop_map(|(nodes, mut edges, root, cycle_duration, corrupt)| {
            let n = nodes.len();
            if !corrupt {
                for e in edges.iter_mut() {
                    e.from %= n;
                    e.to %= n;
                }
            }
            let root = if corrupt { root } else { root % n };
            Genotype {
                format: GENOME_FORMAT.into(),
                version: GENOME_VERSION,
                cycle_duration,
                root,
                nodes,
                edges,
                brain: None,
                provenance: None,
            }
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 4000, ..ProptestConfig::default() })]

    #[test]
    fn every_valid_genotype_develops_into_a_valid_body(g in genotype_strategy()) {
        // Development must survive the JSON boundary too.
        if let Ok(text) = serde_json::to_string(&g) {
            // A file is read when its graph is valid and its body is solid at rest.
            let parsed = Genotype::from_json(&text);
            let solid = g.validate().is_ok() && develop(&g).check_solid().is_ok();
            prop_assert_eq!(parsed.is_ok(), solid);
        }
        if g.validate().is_err() {
            // Refused cleanly; the JSON path of the refusal is reported.
            let e = g.validate().unwrap_err();
            prop_assert!(!e.to_string().is_empty());
            return Ok(());
        }
        let ph = develop(&g);
        prop_assert!(!ph.parts.is_empty() && ph.parts.len() <= MAX_PARTS);
        prop_assert!(ph.central < ph.parts.len());
        prop_assert!(ph.body_length.is_finite() && ph.body_length > 0.0);
        let com: Vec3 = ph.parts.iter().map(|p| p.position * p.mass).sum::<Vec3>() / ph.total_mass();
        prop_assert!(com.length() < 1e-3);
        for (i, p) in ph.parts.iter().enumerate() {
            prop_assert!(within(p.length, LENGTH) && within(p.radius, RADIUS));
            prop_assert!(p.position.is_finite() && p.rotation.is_finite() && p.rotation.is_normalized());
            prop_assert!(p.mass > 0.0 && p.inertia.min_element() > 0.0);
            if let (Some(parent), Some(j)) = (p.parent, p.joint.as_ref()) {
                prop_assert!(parent < i);
                // The joint's two anchors meet in the developed pose.
                let q = &ph.parts[parent];
                let a = q.position + q.rotation * j.parent_anchor;
                let b = p.position + p.rotation * j.child_anchor;
                prop_assert!(a.distance(b) < 1e-4, "anchors {} apart", a.distance(b));
                prop_assert!((1..=3).contains(&j.dofs.len()));
                for d in &j.dofs {
                    prop_assert!(d.gains.max_torque.is_finite() && d.gains.stiffness > 0.0 && d.gains.damping > 0.0);
                }
            } else {
                prop_assert_eq!(i, 0);
            }
        }
    }

    #[test]
    fn genome_json_round_trips(seed in 0u64..1_000_000) {
        let g = sim_core::creature::random::random_genotype(seed);
        let back = Genotype::from_json(&g.to_json()).unwrap();
        prop_assert_eq!(back, g);
    }
}

#[test]
fn random_genotypes_have_three_to_ten_parts() {
    for seed in 0..300 {
        let g = sim_core::creature::random::random_genotype(seed);
        g.validate().unwrap();
        let n = develop(&g).parts.len();
        assert!(
            (MIN_PARTS..=MAX_PARTS).contains(&n),
            "seed {seed}: {n} parts"
        );
    }
}

#[test]
fn the_property_strategy_mostly_makes_valid_genotypes() {
    // Guards the test above: it must exercise development, not only refusals.
    use proptest::strategy::ValueTree;
    use proptest::test_runner::TestRunner;
    let mut runner = TestRunner::deterministic();
    let strategy = genotype_strategy();
    let valid = (0..1000)
        .filter(|_| {
            strategy
                .new_tree(&mut runner)
                .unwrap()
                .current()
                .validate()
                .is_ok()
        })
        .count();
    assert!(valid > 300 && valid < 1000, "{valid} of 1000 valid");
}

/// Ten parts in a chain, each folded back onto its parent (theta = phi = delta =
/// pi): every part develops in one place.
fn folded_chain(length: f32, radius: f32) -> Genotype {
    let pi = std::f32::consts::PI;
    let mut g = common::genotype(
        vec![common::node(length, radius, 10, 1, &[0.5, -0.5])],
        vec![common::edge(0, 0, 1.0, pi, pi, pi)],
    );
    g.cycle_duration = 0.8;
    g
}

#[test]
fn a_body_whose_parts_sit_inside_each_other_is_refused_in_one_line() {
    for (length, radius) in [(1.0, 0.4), (0.2, 0.1)] {
        let g = folded_chain(length, radius);
        assert!(g.validate().is_ok(), "the genes are within Table 1");
        let e = develop(&g).check_solid().unwrap_err().to_string();
        let text = serde_json::to_string(&g).unwrap();
        assert_eq!(Genotype::from_json(&text).unwrap_err().to_string(), e);
        assert!(!e.contains('\n'), "{e}");
        assert!(e.contains("body parts 0 and 5") && e.contains("overlap by"), "{e}");
        eprintln!("{e}");
    }
    // Every shipped creature and every version 1 fixture is solid.
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    for dir in ["public/creatures", "tests/fixtures/genomes/v1"] {
        for f in std::fs::read_dir(root.join(dir)).unwrap() {
            let p = f.unwrap().path();
            if p.extension().is_some_and(|e| e == "json") {
                let g = Genotype::from_json(&std::fs::read_to_string(&p).unwrap());
                assert!(g.is_ok(), "{}: {:?}", p.display(), g.err());
            }
        }
    }
}

#[test]
fn a_body_cut_at_ten_parts_says_so() {
    // A root with four self-edges, recursion limit 10: far more than ten parts asked.
    let mut g = common::genotype(
        vec![common::node(0.3, 0.1, 10, 1, &[0.5, -0.5])],
        (0..4)
            .map(|k| common::edge(0, 0, 1.0, k as f32 * 0.9, 1.2, 0.0))
            .collect(),
    );
    g.cycle_duration = 0.8;
    assert!(g.validate().is_ok());
    let ph = develop(&g);
    assert_eq!(ph.parts.len(), MAX_PARTS);
    assert!(ph.cut_at_cap);
    let r = sim_core::tasks::swim::swim(&g, &sim_core::tasks::swim::SwimSettings::new(5, 0.05).unwrap());
    assert_eq!(r.cut_at_parts, Some(MAX_PARTS));
    assert!(r.to_json().contains("\"cut_at_parts\": 10"));
    // A body that grows all it asks for says nothing.
    let small = common::chain(4, 1, &[0.5, -0.5]);
    assert!(!develop(&small).cut_at_cap);
    let r = sim_core::tasks::swim::swim(&small, &sim_core::tasks::swim::SwimSettings::new(5, 0.05).unwrap());
    assert!(!r.to_json().contains("cut_at_parts"));
}
