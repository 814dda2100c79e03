//! The edges a new user hits: a settings file that is not an object, an `--out`
//! that cannot be written (found before any work), a body whose parts sit inside
//! each other, a body cut at ten parts, and the shapes people draw as paths.
mod common;
use common::*;

fn root(rel: &str) -> String {
    format!("{}/../{rel}", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn a_settings_file_must_be_a_json_object() {
    for (name, text, kind) in [
        ("arr.json", "[7, 3, 2, 200]", "an array"),
        ("empty-arr.json", "[]", "an array"),
        ("num.json", "3", "a number"),
        ("str.json", "\"population\"", "a string"),
        ("null.json", "null", "null"),
    ] {
        let f = write(name, text);
        for cmd in ["evolve", "train"] {
            let mut args = vec![cmd, "--settings", &f, "--seed", "1", "--out"];
            let out_file = tmp("never.json").to_string_lossy().into_owned();
            args.push(&out_file);
            let creature = root("public/creatures/reference.json");
            let path = root("public/paths/s-curve.json");
            if cmd == "train" {
                args.extend(["--creature", &creature, "--path", &path]);
            }
            let out = run(&args);
            assert_refused(&out, &format!("must be a JSON object of settings fields, not {kind}"));
            assert_refused(&out, name);
        }
    }
}

#[test]
fn an_out_that_cannot_be_written_is_refused_before_any_work() {
    let creature = root("public/creatures/reference.json");
    let path = root("public/paths/s-curve.json");
    let dir = tmp("").to_string_lossy().into_owned();
    for out_file in ["/nonexistent/dir/ev.json", dir.as_str()] {
        let cases: Vec<Vec<&str>> = vec![
            // A run long enough that only a check before it answers at once.
            vec!["evolve", "--seed", "1", "--population", "100", "--generations", "100", "--out", out_file],
            vec!["train", "--creature", &creature, "--path", &path, "--seed", "1", "--out", out_file],
            vec!["random", "--seed", "1", "--out", out_file],
            vec!["mjcf", "--creature", &creature, "--out", out_file],
        ];
        for args in cases {
            let out = run(&args);
            assert_refused(&out, &format!("--out {out_file}: cannot write there"));
        }
    }
    // A file that exists is left as it was by the check.
    let kept = write("kept.json", "keep me");
    let out = run(&["random", "--seed", "3", "--out", &kept]);
    assert_eq!(out.status.code(), Some(0));
    assert!(std::fs::read_to_string(&kept).unwrap().contains("evoswim-genome"));
    // A new file that the command would have written is not left behind when the
    // command is refused for another reason.
    let fresh = tmp("fresh.json");
    let out = run(&["mjcf", "--creature", "/nonexistent.json", "--out", fresh.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(!fresh.exists());
}

/// Ten parts in a chain, each folded back onto its parent: all in one place.
fn folded(length: f32, radius: f32) -> String {
    let pi = std::f32::consts::PI;
    serde_json::json!({
        "format": "evoswim-genome", "version": 1, "cycle_duration": 0.8, "root": 0,
        "nodes": [{"length": length, "radius": radius, "recursion_limit": 10,
                   "dofs": [{"min": -0.6, "max": 0.6, "controller": {"points": [0.5, -0.5], "phase": 0.0}}]}],
        "edges": [{"from": 0, "to": 0, "l_percent": 1.0, "theta": pi, "phi": pi, "delta": pi,
                   "length_scale": 1.0, "radius_scale": 1.0}]
    })
    .to_string()
}

#[test]
fn a_body_whose_parts_sit_inside_each_other_is_refused_naming_them() {
    let f = write("folded.json", &folded(1.0, 0.4));
    for args in [vec!["swim", "--creature", &f], vec!["mjcf", "--creature", &f]] {
        let out = run(&args);
        assert_refused(&out, "body parts 0 and 5 (nodes 0 and 0) overlap by 0.80 m at rest");
        assert_refused(&out, "folded.json");
    }
}

#[test]
fn a_body_cut_at_ten_parts_says_so() {
    let g = serde_json::json!({
        "format": "evoswim-genome", "version": 1, "cycle_duration": 0.8, "root": 0,
        "nodes": [{"length": 0.3, "radius": 0.1, "recursion_limit": 10,
                   "dofs": [{"min": -0.6, "max": 0.6, "controller": {"points": [0.5, -0.5], "phase": 0.0}}]}],
        "edges": (0..4).map(|k| serde_json::json!({"from": 0, "to": 0, "l_percent": 1.0, "theta": k as f32 * 0.9,
            "phi": 1.2, "delta": 0.0, "length_scale": 1.0, "radius_scale": 1.0})).collect::<Vec<_>>()
    });
    let f = write("bushy.json", &g.to_string());
    let out = run(&["swim", "--creature", &f, "--steps", "5"]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let err = String::from_utf8_lossy(&out.stderr);
    let warnings: Vec<&str> = err.lines().filter(|l| l.starts_with("warning: ")).collect();
    assert_eq!(warnings.len(), 1, "{err}");
    assert!(warnings[0].contains("bushy.json") && warnings[0].contains("cut at 10"), "{err}");
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["cut_at_parts"], 10);
    assert_eq!(v["body_parts"], 10);
    // A body that is not cut has neither.
    let out = run(&["swim", "--creature", &root("public/creatures/reference.json"), "--steps", "5"]);
    assert!(!String::from_utf8_lossy(&out.stderr).contains("warning"));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(v.get("cut_at_parts").is_none());
}

#[test]
fn follow_on_a_figure_eight_from_its_crossing_is_not_done_before_it_moved() {
    // Before: progress 1.0 after 5 steps, the end being at the start.
    let out = run(&[
        "follow",
        "--creature",
        &root("public/creatures/s-curve-follower.json"),
        "--path",
        &root("tests/fixtures/paths/eight-at-start.json"),
        "--steps",
        "20",
    ]);
    assert_eq!(out.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let progress = v["progress"].as_f64().unwrap();
    let length = v["path_length"].as_f64().unwrap();
    // 20 steps of 0.05 s at well under 1 m/s: under a metre of path.
    assert!(progress * length < 1.0, "{v}");
    assert_eq!(v["steps"], 20);
    // And progress starts at 0: one step is at most one step's swim.
    let out = run(&[
        "follow",
        "--creature",
        &root("public/creatures/s-curve-follower.json"),
        "--path",
        &root("public/paths/s-curve.json"),
        "--steps",
        "1",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(v["progress"].as_f64().unwrap() < 0.002, "{v}");
}
