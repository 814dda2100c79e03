//! Version 1 genome files keep loading after every change: each file under
//! `tests/fixtures/genomes/v1/` (the shipped creatures as first shipped, a
//! phase-shift genome, a random one, a one-capsule one without provenance)
//! parses, validates, develops into the body it always had, swims without
//! blowing up, and writes back as version 1. The files under `refused/` (a
//! future version, no version, another format) are refused with one line that
//! names the field. The page's checker reads the same files (tests/web/fixtures.test.ts).
use sim_core::creature::development::develop;
use sim_core::creature::genotype::Genotype;
use sim_core::tasks::swim::{swim, SwimSettings};
use std::path::PathBuf;

fn dir(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../tests/fixtures/genomes")
        .join(name)
}

fn files(name: &str) -> Vec<(String, String)> {
    let mut out: Vec<(String, String)> = std::fs::read_dir(dir(name))
        .expect("fixtures directory")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .map(|p| {
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            (name, std::fs::read_to_string(&p).expect("readable"))
        })
        .collect();
    out.sort();
    out
}

/// Body parts and DOFs of each fixture's developed body, as when it was added.
const BODIES: &[(&str, usize, usize)] = &[
    ("one-capsule.json", 1, 0),
    ("phase-shift.json", 4, 6),
    ("random-seed7.json", 6, 7),
    ("reference.json", 5, 10),
    ("s-curve-follower.json", 4, 6),
    ("swimmer-seed1.json", 5, 12),
    ("swimmer-seed2.json", 4, 6),
    ("swimmer-seed3.json", 5, 12),
];

#[test]
fn version_1_files_keep_loading() {
    let fixtures = files("v1");
    assert_eq!(
        fixtures.iter().map(|(n, _)| n.as_str()).collect::<Vec<_>>(),
        BODIES.iter().map(|b| b.0).collect::<Vec<_>>(),
        "every fixture has its expected body listed"
    );
    for ((name, text), &(_, parts, dofs)) in fixtures.iter().zip(BODIES) {
        let g = Genotype::from_json(text).unwrap_or_else(|e| panic!("{name}: {e}"));
        let body = develop(&g);
        assert_eq!(
            (body.parts.len(), body.dofs()),
            (parts, dofs),
            "{name}: developed body"
        );
        let report = swim(&g, &SwimSettings::new(100, 0.05).unwrap());
        assert!(!report.blew_up, "{name} blew up");
        assert!(
            report.distance.is_finite() && report.fitness.is_finite(),
            "{name}"
        );
        // Written back, it is still a version 1 file that reads as the same genotype.
        let again = g.to_json();
        assert!(
            again.contains("\"version\": 1") || again.contains("\"version\":1"),
            "{name}: {again}"
        );
        assert_eq!(
            Genotype::from_json(&again).unwrap_or_else(|e| panic!("{name} again: {e}")),
            g,
            "{name}"
        );
    }
}

#[test]
fn other_versions_and_formats_are_refused_in_one_line() {
    let expect = [
        ("no-version.json", "version"),
        ("version-2.json", "version"),
        ("wrong-format.json", "format"),
    ];
    let fixtures = files("refused");
    assert_eq!(fixtures.len(), expect.len());
    for ((name, text), (want_name, field)) in fixtures.iter().zip(expect) {
        assert_eq!(name, want_name);
        let e = Genotype::from_json(text).expect_err(name).to_string();
        assert!(e.starts_with(field), "{name}: {e}");
        assert!(!e.contains('\n'), "{name}: one line: {e}");
    }
    let e = Genotype::from_json(&files("refused")[1].1)
        .unwrap_err()
        .to_string();
    assert!(e.contains("version 1"), "says which version it reads: {e}");
}
