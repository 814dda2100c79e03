//! The `evoswim` command line as the contract fixes it: JSON on stdout, and for bad
//! input exit code 2 with one `error:` line, never a panic or a hang.
mod common;
use common::{assert_refused, bin, run, tmp, write};
use std::process::{Command, Output};

fn valid_genome() -> serde_json::Value {
    // A file of its own per call: tests run in parallel.
    static N: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let k = N.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
    let p = tmp(&format!("valid-{k}.json"));
    let out = run(&["random", "--seed", "5", "--out", p.to_str().unwrap()]);
    assert!(out.status.success());
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

fn swim_genome(name: &str, g: &serde_json::Value) -> Output {
    let p = write(name, &g.to_string());
    run(&["swim", "--creature", &p, "--steps", "20"])
}

#[test]
fn random_then_swim_prints_the_contract_fields() {
    let p = tmp("r.json");
    let out = run(&["random", "--seed", "42", "--out", p.to_str().unwrap()]);
    assert!(out.status.success());
    let r: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for k in ["out", "body_parts", "dofs"] {
        assert!(r.get(k).is_some(), "random lacks {k}");
    }
    let out = run(&["swim", "--creature", p.to_str().unwrap(), "--steps", "100"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let s: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for k in [
        "distance",
        "fitness",
        "mean_speed",
        "body_length",
        "body_parts",
        "dofs",
        "blew_up",
        "steps",
    ] {
        assert!(s.get(k).is_some(), "swim lacks {k}");
    }
    assert_eq!(s["steps"], 100);
    assert_eq!(s["body_parts"], r["body_parts"]);
    assert!(s["distance"].as_f64().unwrap().is_finite());
    // Same seed, same creature.
    let q = tmp("r2.json");
    run(&["random", "--seed", "42", "--out", q.to_str().unwrap()]);
    assert_eq!(std::fs::read(&p).unwrap(), std::fs::read(&q).unwrap());
}

#[test]
fn swim_writes_a_trace() {
    let g = write("t.json", &valid_genome().to_string());
    let trace = tmp("trace.csv");
    let out = run(&[
        "swim",
        "--creature",
        &g,
        "--steps",
        "30",
        "--trace",
        trace.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let csv = std::fs::read_to_string(trace).unwrap();
    assert_eq!(csv.lines().count(), 31);
    assert!(csv.starts_with("step,time,com_x"));
}

#[test]
fn drag_matches_equation_two() {
    let out = run(&[
        "drag",
        "--radius",
        "0.1",
        "--length",
        "0.5",
        "--velocity",
        "2,0,0",
        "--angular",
        "0,0,0",
    ]);
    assert!(out.status.success());
    let d: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let fx = d["force"][0].as_f64().unwrap();
    // rho (2 R L + pi R^2) v^2 = 1000 * 0.131416 * 4
    assert!((fx + 525.66).abs() < 0.05, "{fx}");
    let printed = run(&[
        "drag",
        "--radius",
        "0.2",
        "--length",
        "0.6",
        "--angular",
        "1,0,0",
        "--printed",
    ]);
    let consistent = run(&[
        "drag",
        "--radius",
        "0.2",
        "--length",
        "0.6",
        "--angular",
        "1,0,0",
    ]);
    let tp: serde_json::Value = serde_json::from_slice(&printed.stdout).unwrap();
    let tc: serde_json::Value = serde_json::from_slice(&consistent.stdout).unwrap();
    assert!((tp["torque"][0].as_f64().unwrap() + 20.235).abs() < 0.01);
    assert!((tc["torque"][0].as_f64().unwrap() + 8.785).abs() < 0.01);
}

#[test]
fn bad_genome_files_are_refused() {
    let g = valid_genome();
    let mut cases: Vec<(&str, serde_json::Value, &str)> = Vec::new();
    let mut set = |name: &'static str, f: &dyn Fn(&mut serde_json::Value), needle: &'static str| {
        let mut v = g.clone();
        f(&mut v);
        cases.push((name, v, needle));
    };
    set("format", &|v| v["format"] = "evoswim-path".into(), "format");
    set("version", &|v| v["version"] = 2.into(), "version");
    set(
        "negative",
        &|v| v["nodes"][0]["radius"] = (-0.2).into(),
        "nodes[0].radius",
    );
    set(
        "zero",
        &|v| v["nodes"][0]["length"] = 0.into(),
        "nodes[0].length",
    );
    set(
        "absurd",
        &|v| v["nodes"][0]["length"] = 1e30.into(),
        "nodes[0].length",
    );
    set(
        "missing node",
        &|v| v["edges"][0]["to"] = 99.into(),
        "edges[0].to",
    );
    set("root", &|v| v["root"] = 50.into(), "root");
    set(
        "recursion",
        &|v| v["nodes"][0]["recursion_limit"] = 1_000_000.into(),
        "nodes[0].recursion_limit",
    );
    set(
        "dofs",
        &|v| v["nodes"][0]["dofs"] = serde_json::json!([]),
        "nodes[0].dofs",
    );
    set(
        "points",
        &|v| v["nodes"][0]["dofs"][0]["controller"]["points"] = serde_json::json!([0.5]),
        "points",
    );
    set(
        "point value",
        &|v| v["nodes"][0]["dofs"][0]["controller"]["points"][0] = 3.into(),
        "points[0]",
    );
    set(
        "type",
        &|v| v["cycle_duration"] = "fast".into(),
        "cycle_duration",
    );
    set(
        "unknown",
        &|v| v["nodes"][0]["lenght"] = 0.5.into(),
        "lenght",
    );
    set(
        "duration",
        &|v| v["cycle_duration"] = 0.into(),
        "cycle_duration",
    );
    for (name, v, needle) in cases {
        let out = swim_genome(&format!("bad-{}.json", name.replace(' ', "-")), &v);
        assert_refused(&out, needle);
    }
}

#[test]
fn broken_files_are_refused() {
    let huge_exponent = valid_genome().to_string().replacen(
        "\"cycle_duration\":",
        "\"cycle_duration\":1e999,\"x\":",
        1,
    );
    for (name, text, needle) in [
        (
            "invalid.json",
            "{\"format\": \"evoswim-genome\", ",
            "invalid JSON",
        ),
        ("array.json", "[1, 2, 3]", "object"),
        ("empty.json", "", "invalid JSON"),
        ("inf.json", huge_exponent.as_str(), "invalid JSON"),
        ("deep.json", &"[".repeat(100_000), "invalid JSON"),
    ] {
        let p = write(name, text);
        assert_refused(&run(&["swim", "--creature", &p]), name);
        assert_refused(&run(&["swim", "--creature", &p]), needle);
    }
    // Not UTF-8.
    let p = tmp("binary.json");
    std::fs::write(&p, [0xff, 0xfe, 0x00, 0x01]).unwrap();
    assert_refused(&run(&["swim", "--creature", p.to_str().unwrap()]), "UTF-8");
    // 100 MB (sparse): refused by its size, without reading it.
    let p = tmp("huge.json");
    let f = std::fs::File::create(&p).unwrap();
    f.set_len(100 * 1024 * 1024).unwrap();
    assert_refused(&run(&["swim", "--creature", p.to_str().unwrap()]), "limit");
    let _ = std::fs::remove_file(&p);
    // A device that never ends.
    assert_refused(&run(&["swim", "--creature", "/dev/zero"]), "limit");
    assert_refused(
        &run(&["swim", "--creature", "/no/such/file.json"]),
        "cannot open",
    );
    assert_refused(&run(&["swim", "--creature", "/tmp"]), "directory");
}

#[test]
fn bad_arguments_are_refused() {
    let g = write("args.json", &valid_genome().to_string());
    for (args, needle) in [
        (vec!["swim"], "--creature"),
        (vec!["swim", "--creature", &g, "--steps", "0"], "--steps"),
        (vec!["swim", "--creature", &g, "--steps", "-5"], "--steps"),
        (
            vec!["swim", "--creature", &g, "--steps", "99999999999"],
            "--steps",
        ),
        (vec!["swim", "--creature", &g, "--dt", "0"], "--dt"),
        (vec!["swim", "--creature", &g, "--dt", "inf"], "--dt"),
        (vec!["swim", "--creature", &g, "--dt", "NaN"], "--dt"),
        (vec!["swim", "--creature", &g, "--dt", "1e400"], "--dt"),
        (vec!["swim", "--creature", &g, "--wat"], "--wat"),
        (vec!["swim", "--creature"], "--creature"),
        (vec!["fly"], "fly"),
        (vec![], "usage"),
        (vec!["random", "--out", "/tmp/x.json"], "--seed"),
        (
            vec!["random", "--seed", "-1", "--out", "/tmp/x.json"],
            "--seed",
        ),
        (vec!["drag", "--radius", "-1", "--length", "1"], "--radius"),
        (vec!["drag", "--radius", "0", "--length", "1"], "--radius"),
        (
            vec!["drag", "--radius", "1e38", "--length", "1"],
            "--radius",
        ),
        (
            vec![
                "drag",
                "--radius",
                "0.1",
                "--length",
                "1",
                "--velocity",
                "1,2",
            ],
            "--velocity",
        ),
        (
            vec![
                "drag",
                "--radius",
                "0.1",
                "--length",
                "1",
                "--angular",
                "a,b,c",
            ],
            "--angular",
        ),
        (vec!["drag", "--radius", "0.1"], "--length"),
        (
            vec!["swim", "--creature", &g, "--steps", "5", "--steps", "6"],
            "--steps: given twice",
        ),
        (vec!["swim", "--creature", &g, "extra"], "extra"),
        (
            vec!["random", "--seed", "1", "--out", "/tmp/x.json", "--quiet=1"],
            "--quiet",
        ),
        (
            vec![
                "evolve",
                "--seed",
                "1",
                "--out",
                "/tmp/x.json",
                "--threads",
                "257",
            ],
            "--threads: 257 is out of range [1, 256]",
        ),
    ] {
        assert_refused(&run(&args), needle);
    }
    // An argument that is not UTF-8: refused in one line, not a panic.
    use std::os::unix::ffi::OsStrExt;
    let o = Command::new(bin())
        .args(["swim", "--creature"])
        .arg(std::ffi::OsStr::from_bytes(&[0xff]))
        .output()
        .unwrap();
    assert_refused(&o, "UTF-8");
}

#[test]
fn help_lists_the_commands_and_each_commands_flags() {
    let top = run(&["--help"]);
    assert_eq!(top.status.code(), Some(0));
    assert!(top.stderr.is_empty());
    let text = String::from_utf8(top.stdout).unwrap();
    for c in [
        "random", "drag", "swim", "evolve", "train", "follow", "mjcf", "bench",
    ] {
        assert!(
            text.contains(&format!("\n  {c} ")),
            "{c} missing from {text}"
        );
    }
    let swim = run(&["swim", "--help"]);
    assert_eq!(swim.status.code(), Some(0));
    let text = String::from_utf8(swim.stdout).unwrap();
    for flag in [
        "--creature <FILE>",
        "--steps <N>",
        "[default: 500]",
        "--substeps <K>",
        "--poses <FILE.jsonl>",
        "[possible values: adaptive, rosenbrock, fixed, paper]",
    ] {
        assert!(text.contains(flag), "{flag} missing from {text}");
    }
    assert_eq!(run(&["help", "evolve"]).status.code(), Some(0));
    // The two stages share their run's flags, each worded with its own defaults.
    for (stage, lines) in [
        (
            "evolve",
            [
                "Creatures a generation [default: 100]",
                "Steps of each evaluation [default: 500]",
                "Where to write the champion's genome",
            ],
        ),
        (
            "train",
            [
                "Brains a generation [default: 200]",
                "Steps of each evaluation [default: 1000]",
                "Where to write the trained creature",
            ],
        ),
    ] {
        let text = String::from_utf8(run(&[stage, "--help"]).stdout).unwrap();
        for line in lines {
            assert!(
                text.contains(line),
                "{line} missing from {stage} --help: {text}"
            );
        }
    }
}

#[test]
fn evolve_gives_the_same_best_genome_with_one_and_two_threads() {
    let mut outs = Vec::new();
    for threads in ["1", "2"] {
        let out = tmp(&format!("evolved-{threads}.json"));
        let o = run(&[
            "evolve",
            "--seed",
            "9",
            "--population",
            "12",
            "--generations",
            "4",
            "--steps",
            "100",
            "--threads",
            threads,
            "--quiet",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        assert!(o.stderr.is_empty(), "--quiet prints nothing");
        let r: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        for k in [
            "best_fitness",
            "distance",
            "generations",
            "evaluations",
            "seconds",
            "history",
        ] {
            assert!(r.get(k).is_some(), "evolve lacks {k}");
        }
        assert_eq!(r["history"].as_array().unwrap().len(), 4);
        for h in r["history"].as_array().unwrap() {
            for k in ["generation", "best", "mean"] {
                assert!(h.get(k).is_some());
            }
        }
        let genome = std::fs::read_to_string(&out).unwrap();
        let g = sim_core::creature::genotype::Genotype::from_json(&genome).unwrap();
        assert_eq!(g.provenance.as_ref().unwrap()["seed"], 9);
        outs.push((
            r["history"].clone(),
            r["best_fitness"].clone(),
            g.nodes,
            g.edges,
        ));
    }
    assert_eq!(outs[0], outs[1]);
}

#[test]
fn progress_is_a_plain_line_a_generation_when_stderr_is_not_a_terminal() {
    let out = tmp("progress.json");
    let o = run(&[
        "evolve",
        "--seed",
        "2",
        "--population",
        "4",
        "--generations",
        "3",
        "--steps",
        "20",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let err = String::from_utf8(o.stderr).unwrap();
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 3, "{err}");
    for (k, line) in lines.iter().enumerate() {
        let start = format!("generation {}/3 best ", k + 1);
        assert!(line.starts_with(&start) && line.ends_with(" s"), "{line}");
        assert!(!line.contains('\r'), "no bar drawn: {line:?}");
    }
    // The result is still the one JSON object on stdout.
    let r: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(r["history"].as_array().unwrap().len(), 3);
}

#[test]
fn evolve_refuses_bad_settings() {
    assert_refused(&run(&["evolve", "--out", "/tmp/x.json"]), "--seed");
    assert_refused(&run(&["evolve", "--seed", "1"]), "--out");
    assert_refused(
        &run(&[
            "evolve",
            "--seed",
            "1",
            "--out",
            "/tmp/x.json",
            "--population",
            "1",
        ]),
        "--population",
    );
    assert_refused(
        &run(&[
            "evolve",
            "--seed",
            "1",
            "--out",
            "/tmp/x.json",
            "--threads",
            "0",
        ]),
        "--threads",
    );
}

#[test]
fn mjcf_exports_the_developed_body() {
    let g = write("mjcf.json", &valid_genome().to_string());
    let out = tmp("body.xml");
    let o = run(&["mjcf", "--creature", &g, "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let r: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let xml = std::fs::read_to_string(out).unwrap();
    assert!(xml.starts_with("<mujoco") && xml.trim_end().ends_with("</mujoco>"));
    assert_eq!(
        xml.matches("<body ").count() as u64,
        r["body_parts"].as_u64().unwrap()
    );
    assert_eq!(
        xml.matches("<position ").count() as u64,
        r["dofs"].as_u64().unwrap()
    );
    assert_refused(&run(&["mjcf"]), "--creature");
}

fn evolve_json(args: &[&str]) -> (serde_json::Value, sim_core::creature::genotype::Genotype) {
    static N: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let k = N.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
    let out = tmp(&format!("settings-evolved-{k}.json"));
    let mut all = vec!["evolve", "--quiet", "--out", out.to_str().unwrap()];
    all.extend_from_slice(args);
    let o = run(&all);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let r: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let g =
        sim_core::creature::genotype::Genotype::from_json(&std::fs::read_to_string(&out).unwrap()).unwrap();
    (r, g)
}

#[test]
fn evolve_takes_a_settings_file() {
    // The same run from flags and from a file of EvolveSettings JSON.
    let file = write(
        "evolve-settings.json",
        r#"{"seed": 9, "population": 12, "generations": 3, "steps": 80}"#,
    );
    let (flags, g1) = evolve_json(&[
        "--seed",
        "9",
        "--population",
        "12",
        "--generations",
        "3",
        "--steps",
        "80",
    ]);
    let (from_file, g2) = evolve_json(&["--settings", &file]);
    assert_eq!(flags["history"], from_file["history"]);
    assert_eq!((g1.nodes, g1.edges), (g2.nodes.clone(), g2.edges.clone()));
    let made_by = g2.provenance.as_ref().unwrap()["made_by"]
        .as_str()
        .unwrap()
        .to_string();
    assert!(made_by.contains("--settings"), "{made_by}");
    // A flag overrides the file.
    let (seed10, _) = evolve_json(&["--settings", &file, "--seed", "10"]);
    assert_eq!(seed10["seed"], 10);
    assert_ne!(seed10["history"], flags["history"]);
    // Narrowed ranges reach the run: the champion's genes lie inside them.
    let narrow = write(
        "evolve-narrow.json",
        r#"{"seed": 9, "population": 12, "generations": 3, "steps": 80,
            "ranges": {"radius": [0.3, 0.35], "length": [0.5, 0.6], "body_parts": [4, 5], "scale": [1, 1]},
            "drag_form": "printed"}"#,
    );
    let (r, g) = evolve_json(&["--settings", &narrow]);
    assert_ne!(r["history"], flags["history"]);
    for n in &g.nodes {
        assert!(
            (0.3..=0.35).contains(&n.radius) && (0.5..=0.6).contains(&n.length),
            "{n:?}"
        );
    }
    let parts = r["body_parts"].as_u64().unwrap();
    assert!((4..=5).contains(&parts), "{parts}");
    let settings = &g.provenance.as_ref().unwrap()["settings"];
    assert_eq!(settings["drag_form"], "printed");
    assert_eq!(settings["ranges"]["body_parts"], serde_json::json!([4, 5]));
}

#[test]
fn evolve_refuses_a_bad_settings_file_in_one_line() {
    let out = tmp("never.json");
    let out = out.to_str().unwrap();
    for (text, needle) in [
        (
            r#"{"seed": 1, "ranges": {"radius": [0.05, 0.3]}}"#,
            "ranges.radius: [0.05, 0.3] is outside the allowed [0.1, 0.4]",
        ),
        (
            r#"{"seed": 1, "ranges": {"radius": [0.3, 0.2]}}"#,
            "ranges.radius: min 0.3 is above max 0.2",
        ),
        (
            r#"{"seed": 1, "elite_fraction": 1.5}"#,
            "elite_fraction: 1.5 is out of range [0, 1]",
        ),
        (
            r#"{"seed": 1, "mutation": {"drop_edge": 7}}"#,
            "mutation.drop_edge",
        ),
        (r#"{"seed": 1, "drag_form": "wet"}"#, "drag_form"),
        (r#"{"seed": 1, "colour": "red"}"#, "colour"),
        (
            r#"{"seed": 1, "population": 1}"#,
            "population: 1 is out of range",
        ),
        ("{not json", "invalid JSON"),
    ] {
        let f = write("bad-settings.json", text);
        let o = run(&["evolve", "--settings", &f, "--out", out]);
        assert_refused(&o, needle);
        assert_refused(&o, "bad-settings.json");
    }
    // Without a seed in the file or on the command line.
    let f = write("no-seed.json", r#"{"population": 4}"#);
    assert_refused(&run(&["evolve", "--settings", &f, "--out", out]), "--seed");
}

#[test]
fn train_takes_k_weights_from_a_settings_file() {
    let creature = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../public/creatures/swimmer-seed2.json"
    );
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../public/paths/s-curve.json");
    let train = |settings: &str| {
        static N: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
        let k = N.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
        let file = write(&format!("train-settings-{k}.json"), settings);
        let out = tmp(&format!("trained-{k}.json"));
        let o = run(&[
            "train",
            "--creature",
            creature,
            "--path",
            path,
            "--settings",
            &file,
            "--quiet",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        serde_json::from_slice::<serde_json::Value>(&o.stdout).unwrap()
    };
    let paper = train(r#"{"seed": 1, "population": 6, "generations": 2, "steps": 100}"#);
    let same = train(
        r#"{"seed": 1, "population": 6, "generations": 2, "steps": 100, "k1": 0.1, "k2": 2.0, "k3": 1.0}"#,
    );
    assert_eq!(paper["history"], same["history"]);
    let other = train(
        r#"{"seed": 1, "population": 6, "generations": 2, "steps": 100, "k1": 1.0, "k2": 0.0, "k3": 0.0}"#,
    );
    assert_ne!(paper["best_fitness"], other["best_fitness"]);
    let f = write("bad-train.json", r#"{"seed": 1, "k3": -2}"#);
    assert_refused(
        &run(&[
            "train",
            "--creature",
            creature,
            "--path",
            path,
            "--settings",
            &f,
            "--out",
            "/tmp/x.json",
        ]),
        "k3: -2 is out of range [0, 100]",
    );
}

fn json_of(out: &Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn substeps_and_physics_reach_every_simulating_command() {
    let creature = "../public/creatures/reference.json";
    let path = "../public/paths/s-curve.json";
    // swim: the default is adaptive (a mean of physics steps), --substeps K exactly K.
    let d = json_of(&run(&["swim", "--creature", creature, "--steps", "40"]));
    assert_eq!(d["integrator"], "adaptive");
    assert!(d["substeps"].as_f64().unwrap() >= 1.0);
    assert!(d["max_penetration"].as_f64().unwrap() >= 0.0);
    let k = json_of(&run(&[
        "swim",
        "--creature",
        creature,
        "--steps",
        "40",
        "--substeps",
        "7",
    ]));
    assert_eq!(
        (k["integrator"].as_str(), k["substeps"].as_f64()),
        (Some("fixed"), Some(7.0))
    );
    let p = json_of(&run(&[
        "swim",
        "--creature",
        creature,
        "--steps",
        "40",
        "--physics",
        "paper",
    ]));
    assert_eq!(
        (p["integrator"].as_str(), p["substeps"].as_f64()),
        (Some("paper"), Some(1.0))
    );
    assert_ne!(p["distance"], d["distance"]);
    // follow and bench report it too.
    let f = json_of(&run(&[
        "follow",
        "--creature",
        creature,
        "--path",
        path,
        "--steps",
        "30",
        "--substeps",
        "3",
    ]));
    assert_eq!(f["substeps"].as_f64(), Some(3.0));
    let b = json_of(&run(&[
        "bench",
        "--creature",
        creature,
        "--evals",
        "1",
        "--steps",
        "20",
        "--substeps",
        "2",
    ]));
    assert_eq!(b["substeps"].as_f64(), Some(2.0));
    assert!(b["micros_per_physics_step"].as_f64().unwrap() > 0.0);
    // evolve and train record the physics in what they make.
    let out = tmp("sub-evolve.json");
    let e = json_of(&run(&[
        "evolve",
        "--seed",
        "3",
        "--population",
        "4",
        "--generations",
        "1",
        "--steps",
        "20",
        "--substeps",
        "2",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]));
    assert!(e["best_fitness"].is_number());
    let g: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(
        g["provenance"]["settings"]["physics"]["integrator"],
        "fixed"
    );
    assert!(g["provenance"]["made_by"]
        .as_str()
        .unwrap()
        .ends_with("--steps 20 --substeps 2"));
    let tout = tmp("sub-train.json");
    json_of(&run(&[
        "train",
        "--creature",
        creature,
        "--path",
        path,
        "--seed",
        "1",
        "--population",
        "4",
        "--generations",
        "1",
        "--steps",
        "20",
        "--physics",
        "paper",
        "--quiet",
        "--out",
        tout.to_str().unwrap(),
    ]));
    let t: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&tout).unwrap()).unwrap();
    assert_eq!(
        t["provenance"]["stage2"]["settings"]["physics"]["integrator"],
        "paper"
    );
    // Out of range or unknown: one line naming the flag.
    assert_refused(
        &run(&["swim", "--creature", creature, "--substeps", "0"]),
        "--substeps",
    );
    assert_refused(
        &run(&["swim", "--creature", creature, "--physics", "exact"]),
        "--physics",
    );
    assert_refused(
        &run(&[
            "follow",
            "--creature",
            creature,
            "--path",
            path,
            "--substeps",
            "1001",
        ]),
        "--substeps",
    );
    assert_refused(
        &run(&["swim", "--creature", creature, "--muscle-time", "2"]),
        "--muscle-time",
    );
}

#[test]
fn swim_writes_the_poses_the_contract_describes() {
    let creature = "../public/creatures/reference.json";
    let poses = tmp("poses.jsonl");
    let r = json_of(&run(&[
        "swim",
        "--creature",
        creature,
        "--steps",
        "6",
        "--poses",
        poses.to_str().unwrap(),
    ]));
    let text = std::fs::read_to_string(&poses).unwrap();
    let lines: Vec<serde_json::Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    // The header, the start, then one line a step.
    assert_eq!(lines.len(), 2 + 6);
    let parts = r["body_parts"].as_u64().unwrap() as usize;
    let parents = lines[0]["parents"].as_array().unwrap();
    assert_eq!(parents.len(), parts);
    assert_eq!(parents[0], -1);
    assert_eq!(lines[0]["radii"].as_array().unwrap().len(), parts);
    for (n, line) in lines[1..].iter().enumerate() {
        assert_eq!(line["step"].as_u64(), Some(n as u64));
        let ends = line["ends"].as_array().unwrap();
        assert_eq!(ends.len(), parts);
        assert!(ends.iter().all(|e| e.as_array().unwrap().len() == 6));
    }
    assert!(text
        .lines()
        .nth(1)
        .unwrap()
        .starts_with("{\"step\":0,\"ends\":"));
    // The body moves.
    assert_ne!(lines[1]["ends"], lines[7]["ends"]);
}

#[test]
fn mjcf_writes_the_physics_step_as_its_timestep() {
    let creature = "../public/creatures/reference.json";
    let out = tmp("model.xml");
    let j = json_of(&run(&[
        "mjcf",
        "--creature",
        creature,
        "--out",
        out.to_str().unwrap(),
    ]));
    assert!(
        (j["timestep"].as_f64().unwrap() - 0.001).abs() < 1e-9,
        "{j}"
    );
    let xml = std::fs::read_to_string(&out).unwrap();
    assert!(
        xml.contains("timestep=\"0.001"),
        "{}",
        &xml[..300.min(xml.len())]
    );
    let j = json_of(&run(&[
        "mjcf",
        "--creature",
        creature,
        "--out",
        out.to_str().unwrap(),
        "--substeps",
        "5",
    ]));
    assert!((j["timestep"].as_f64().unwrap() - 0.01).abs() < 1e-9, "{j}");
}
