//! The `train` and `follow` commands: deterministic whatever `--threads`, the
//! contract's fields, and bad paths and brains refused in one line.
mod common;
use common::{assert_refused, run, tmp};
use sim_core::creature::genotype::Genotype;

#[test]
fn train_is_deterministic_across_threads_and_follow_reports_the_contract_fields() {
    let creature = format!(
        "{}/../public/creatures/swimmer-seed2.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let path = format!(
        "{}/../public/paths/s-curve.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let mut outs = Vec::new();
    for t in ["1", "2"] {
        let out = tmp(&format!("f{t}.json"));
        let o = run(&[
                "train",
                "--creature",
                &creature,
                "--path",
                &path,
                "--seed",
                "4",
                "--population",
                "8",
                "--generations",
                "2",
                "--steps",
                "150",
                "--threads",
                t,
                "--quiet",
                "--out",
                out.to_str().unwrap(),
            ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let r: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        for k in [
            "best_fitness",
            "survivors",
            "generations",
            "seconds",
            "history",
        ] {
            assert!(r.get(k).is_some(), "train lacks {k}");
        }
        assert!(r["history"][0].get("survivors").is_some());
        let g = Genotype::from_json(&std::fs::read_to_string(&out).unwrap()).unwrap();
        assert!(g.brain.is_some());
        outs.push((r["history"].clone(), g.brain));
    }
    assert_eq!(outs[0], outs[1]);
    let trained = tmp("f1.json");
    let o = run(&["follow", "--creature", trained.to_str().unwrap(), "--path", &path, "--steps", "100"]);
    assert!(o.status.success());
    let r: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for k in [
        "mean_dmin",
        "max_dmin",
        "progress",
        "mean_path_speed",
        "heading_failure",
        "blew_up",
        "steps",
        "body_length",
    ] {
        assert!(r.get(k).is_some(), "follow lacks {k}");
    }
    assert_eq!(r["brain"], true);
}

#[test]
fn bad_paths_and_brains_are_refused() {
    let creature = format!(
        "{}/../public/creatures/swimmer-seed2.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let bad_path = tmp("bad-path.json");
    std::fs::write(
        &bad_path,
        r#"{"format":"evoswim-path","version":1,"points":[[0,0,0]]}"#,
    )
    .unwrap();
    let mut g: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&creature).unwrap()).unwrap();
    g["brain"] = serde_json::json!({"hidden": 3, "weights": [0.0, 1.0]});
    let bad_brain = tmp("bad-brain.json");
    std::fs::write(&bad_brain, g.to_string()).unwrap();
    let path = format!("{}/../public/paths/spiral.json", env!("CARGO_MANIFEST_DIR"));
    for (args, needle) in [
        (
            vec![
                "follow",
                "--creature",
                &creature,
                "--path",
                bad_path.to_str().unwrap(),
            ],
            "points",
        ),
        (
            vec![
                "follow",
                "--creature",
                bad_brain.to_str().unwrap(),
                "--path",
                &path,
            ],
            "brain.weights",
        ),
        (vec!["follow", "--creature", &creature], "--path"),
        (
            vec![
                "train",
                "--creature",
                &creature,
                "--path",
                &path,
                "--out",
                "/tmp/x.json",
            ],
            "--seed",
        ),
    ] {
        assert_refused(&run(&args), needle);
    }
}
