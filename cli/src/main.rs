//! `evoswim`: the command line of the contract (`../shared/CONTRACT.md`).
//!
//! One JSON object on stdout; progress on stderr; exit 0 on success, 2 on bad input
//! with one `error:` line naming the file or flag and the field.
mod args;
mod files;
mod generations;
mod progress;

use args::{Args, Fail};
use files::read_text_file;
use sim_core::drag::{DragCoefficients, DragForm};
use sim_core::genotype::Genotype;
use sim_core::physics::integrator::Integrator;
use sim_core::random::random_genotype;
use sim_core::swim::{swim_with, SwimSettings, MAX_STEPS};
use sim_core::world::{PhysicsSettings, WorldSettings};
use std::io::Write;
use std::path::Path;
use std::process::ExitCode;

const USAGE: &str =
    "usage: evoswim <random|drag|swim|evolve|train|follow|mjcf|bench> [options]  (see README.md)";

enum Failure {
    /// Bad input: exit 2.
    Input(String),
    /// Our own failure (e.g. cannot write a file): exit 1.
    Internal(String),
}

impl From<Fail> for Failure {
    fn from(s: Fail) -> Self {
        Failure::Input(s)
    }
}

fn main() -> ExitCode {
    let raw: Vec<String> = std::env::args().skip(1).collect();
    match run(&raw) {
        Ok(json) => {
            let mut out = std::io::stdout().lock();
            let _ = writeln!(out, "{json}");
            ExitCode::SUCCESS
        }
        Err(Failure::Input(msg)) => {
            eprintln!("error: {msg}");
            ExitCode::from(2)
        }
        Err(Failure::Internal(msg)) => {
            eprintln!("error: {msg}");
            ExitCode::from(1)
        }
    }
}

fn run(raw: &[String]) -> Result<String, Failure> {
    let Some((cmd, rest)) = raw.split_first() else {
        return Err(Failure::Input(USAGE.into()));
    };
    match cmd.as_str() {
        "random" => cmd_random(rest),
        "drag" => cmd_drag(rest),
        "swim" => cmd_swim(rest),
        "bench" => cmd_bench(rest),
        "evolve" => cmd_evolve(rest),
        "train" => cmd_train(rest),
        "follow" => cmd_follow(rest),
        "mjcf" => cmd_mjcf(rest),
        "-h" | "--help" | "help" => {
            println!("{USAGE}");
            std::process::exit(0)
        }
        other => Err(Failure::Input(format!("{other}: unknown command; {USAGE}"))),
    }
}

/// Reads and validates a genome file; errors name the file, then the field.
fn load_genome(path: &str) -> Result<Genotype, Failure> {
    let text =
        read_text_file(Path::new(path)).map_err(|e| Failure::Input(format!("{path}: {e}")))?;
    Genotype::from_json(&text).map_err(|e| Failure::Input(format!("{path}: {e}")))
}

/// Reads and validates a path file.
fn load_path(path: &str) -> Result<sim_core::path::Path, Failure> {
    let text =
        read_text_file(Path::new(path)).map_err(|e| Failure::Input(format!("{path}: {e}")))?;
    sim_core::path::Path::from_json(&text).map_err(|e| Failure::Input(format!("{path}: {e}")))
}

fn write_file(path: &str, text: &str) -> Result<(), Failure> {
    std::fs::write(path, text).map_err(|e| Failure::Internal(format!("{path}: cannot write: {e}")))
}

fn to_json(v: serde_json::Value) -> String {
    serde_json::to_string_pretty(&v).expect("JSON values serialise")
}

fn cmd_random(raw: &[String]) -> Result<String, Failure> {
    let a = Args::parse(raw, &["--seed", "--out"], &["--quiet"])?;
    let seed = a.u64_or("--seed", 0)?;
    if a.get("--seed").is_none() {
        return Err(Failure::Input("--seed: required".into()));
    }
    let out = a.required("--out")?;
    let mut g = random_genotype(seed);
    g.provenance = Some(serde_json::json!({
        "made_by": format!("evoswim random --seed {seed}"),
        "seed": seed,
    }));
    let ph = sim_core::development::develop(&g);
    write_file(out, &(g.to_json() + "\n"))?;
    Ok(to_json(serde_json::json!({
        "out": out,
        "seed": seed,
        "body_parts": ph.parts.len(),
        "dofs": ph.dofs(),
        "body_length": ph.body_length,
    })))
}

fn cmd_drag(raw: &[String]) -> Result<String, Failure> {
    let a = Args::parse(
        raw,
        &[
            "--radius",
            "--length",
            "--velocity",
            "--angular",
            "--density",
        ],
        &["--printed", "--quiet"],
    )?;
    let radius = args::parse_f32("--radius", a.required("--radius")?, 1e-6, 1e3)?;
    let length = args::parse_f32("--length", a.required("--length")?, 0.0, 1e3)?;
    let v = a.vec3("--velocity", [0.0; 3], -1e4, 1e4)?;
    let w = a.vec3("--angular", [0.0; 3], -1e4, 1e4)?;
    let density = a.f32_in("--density", sim_core::ranges::WATER_DENSITY, 1e-6, 1e5)?;
    let form = if a.has("--printed") {
        DragForm::Printed
    } else {
        DragForm::Consistent
    };
    let c = DragCoefficients::new(radius, length, density, form);
    let (f, t) = c.raw(glam::Vec3::from(v), glam::Vec3::from(w));
    Ok(to_json(serde_json::json!({
        "force": f.to_array(),
        "torque": t.to_array(),
        "form": form,
        "radius": radius,
        "length": length,
        "density": density,
        "frame": "capsule local axes, z along the capsule",
    })))
}

fn cmd_swim(raw: &[String]) -> Result<String, Failure> {
    let a = Args::parse(
        raw,
        &with_physics(&[
            "--creature",
            "--steps",
            "--dt",
            "--trace",
            "--poses",
            "--solver-iterations",
            "--engine",
            "--heading-window",
        ]),
        &["--printed", "--quiet"],
    )?;
    let path = a.required("--creature")?;
    let steps = a.u32_in("--steps", 500, 1, MAX_STEPS)?;
    let dt = a.f32_in("--dt", 0.05, 1e-4, 0.2)?;
    let genotype = load_genome(path)?;
    let mut settings = SwimSettings::new(steps, dt).map_err(|e| Failure::Input(e.to_string()))?;
    let form = if a.has("--printed") {
        DragForm::Printed
    } else {
        DragForm::Consistent
    };
    settings.world = WorldSettings {
        heading: settings.world.heading,
        ..physics(&a, PhysicsSettings::default())?.world(dt, form)
    };
    settings.world.heading.window = a.f32_in(
        "--heading-window",
        settings.world.heading.window,
        0.0,
        sim_core::fitness::MAX_HEADING_WINDOW,
    )?;
    settings.world.engine = engine(&a)?;
    if settings.world.engine != sim_core::physics::EngineKind::Featherstone
        && settings.world.integrator != Integrator::Paper
    {
        // rapier steps only as the paper's integrator does.
        settings.world.integrator = Integrator::Paper;
    }
    settings.world.solver_iterations = a.u32_in(
        "--solver-iterations",
        settings.world.solver_iterations as u32,
        1,
        64,
    )? as usize;

    let mut trace = a.get("--trace").map(|p| {
        (
            p.to_string(),
            String::from("step,time,com_x,com_y,com_z,vel_x,vel_y,vel_z,fitness\n"),
        )
    });
    let mut poses = a.get("--poses").map(|p| (p.to_string(), String::new()));
    let report = swim_with(&genotype, &settings, |s| {
        if let Some((_, buf)) = poses.as_mut() {
            if s.steps_done() == 1 {
                buf.push_str(&sim_core::swim::poses_header(s));
                buf.push('\n');
                buf.push_str(&sim_core::swim::poses_start_line(
                    &genotype,
                    &settings.world,
                ));
                buf.push('\n');
            }
            buf.push_str(&sim_core::swim::poses_line(s));
            buf.push('\n');
        }
        if let Some((_, buf)) = trace.as_mut() {
            let c = s.com();
            let v = s.com_velocity();
            buf.push_str(&format!(
                "{},{},{},{},{},{},{},{},{}\n",
                s.steps_done(),
                s.time(),
                c.x,
                c.y,
                c.z,
                v.x,
                v.y,
                v.z,
                s.fitness()
            ));
        }
    });
    if let Some((p, buf)) = trace {
        write_file(&p, &buf)?;
    }
    if let Some((p, mut buf)) = poses {
        if buf.is_empty() {
            // Not one good step: the header and the start.
            buf = sim_core::swim::poses_start(&genotype, &settings.world);
        }
        write_file(&p, &buf)?;
    }
    Ok(report.to_json())
}

/// Times whole 500-step evaluations of one creature (default: the reference
/// creature), each in a fresh world, after one warm-up evaluation.
fn cmd_bench(raw: &[String]) -> Result<String, Failure> {
    use rayon::prelude::*;
    use std::time::Instant;
    let a = Args::parse(
        raw,
        &with_physics(&["--creature", "--evals", "--threads", "--steps", "--engine"]),
        &["--quiet"],
    )?;
    let path = a
        .get("--creature")
        .unwrap_or("public/creatures/reference.json");
    let evals = a.u32_in("--evals", 20, 1, 100_000)?;
    let steps = a.u32_in("--steps", 500, 1, MAX_STEPS)?;
    let threads = a.u32_in("--threads", 1, 1, 256)? as usize;
    let genotype = load_genome(path)?;
    let mut settings = SwimSettings::new(steps, 0.05).map_err(|e| Failure::Input(e.to_string()))?;
    let physics = physics(&a, PhysicsSettings::default())?;
    settings.world = physics.world(0.05, DragForm::Consistent);
    settings.world.engine = engine(&a)?;
    if settings.world.engine != sim_core::physics::EngineKind::Featherstone {
        settings.world.integrator = Integrator::Paper;
    }
    let pool = thread_pool(threads)?;
    let one = |_: u32| {
        let t = Instant::now();
        let r = swim_with(&genotype, &settings, |_| {});
        (t.elapsed().as_secs_f64(), r.steps as u64, r.substeps)
    };
    let warm = one(0);
    let start = Instant::now();
    let results: Vec<(f64, u64, f64)> =
        pool.install(|| (0..evals).into_par_iter().map(one).collect());
    let wall = start.elapsed().as_secs_f64();
    let busy: f64 = results.iter().map(|r| r.0).sum();
    let total_steps: u64 = results.iter().map(|r| r.1).sum();
    let physics_steps: f64 = results.iter().map(|r| r.1 as f64 * r.2).sum();
    let ph = sim_core::development::develop(&genotype);
    Ok(to_json(serde_json::json!({
        "creature": path,
        "micros_per_step": busy * 1e6 / total_steps as f64,
        "micros_per_physics_step": busy * 1e6 / physics_steps,
        "substeps": physics_steps / total_steps as f64,
        "integrator": settings.world.integrator.name(),
        "steps_per_second": total_steps as f64 / wall,
        "evals_per_second": evals as f64 / wall,
        "evals": evals,
        "steps": steps,
        "warmup_seconds": warm.0,
        "seconds": wall,
        "body_parts": ph.parts.len(),
        "dofs": ph.dofs(),
        "threads": threads,
        "engine": settings.world.engine.name(),
    })))
}

/// The flags every simulating command takes for its physics, over `base` (the
/// settings file's, or the defaults): `--physics adaptive|fixed|paper` and
/// `--substeps K` (K equal physics steps a step; 50 is the reference).
const PHYSICS_FLAGS: [&str; 4] = [
    "--physics",
    "--substeps",
    "--muscle-stress",
    "--muscle-time",
];

fn physics(a: &Args, base: PhysicsSettings) -> Result<PhysicsSettings, Failure> {
    let mut p = base;
    if let Some(name) = a.get("--physics") {
        p.integrator = Integrator::from_name(name).ok_or_else(|| {
            Failure::Input(format!(
                "--physics must be adaptive, fixed or paper, not {name:?}"
            ))
        })?;
    }
    if a.get("--substeps").is_some() {
        p = p.with_substeps(a.u32_in("--substeps", 1, 1, 1000)?);
    }
    let (lo, hi) = sim_core::mass::MUSCLE_STRESS_RANGE;
    p.muscle.stress = a.f32_in("--muscle-stress", p.muscle.stress, lo, hi)?;
    let (lo, hi) = sim_core::mass::MUSCLE_TIME_RANGE;
    p.muscle.time_constant = a.f32_in("--muscle-time", p.muscle.time_constant, lo, hi)?;
    p.validate().map_err(|e| Failure::Input(e.to_string()))?;
    Ok(p)
}

/// The physics in a provenance's `made_by`: nothing for the default.
fn physics_flags(p: &PhysicsSettings) -> String {
    let mut f = match p.integrator {
        Integrator::Adaptive => String::new(),
        Integrator::Fixed => format!(" --substeps {}", p.substeps),
        Integrator::Paper if p.substeps > 1 => {
            format!(" --physics paper --substeps {}", p.substeps)
        }
        Integrator::Paper => " --physics paper".into(),
    };
    let d = sim_core::mass::Muscle::default();
    if p.muscle.stress != d.stress {
        f += &format!(" --muscle-stress {}", p.muscle.stress);
    }
    if p.muscle.time_constant != d.time_constant {
        f += &format!(" --muscle-time {}", p.muscle.time_constant);
    }
    f
}

/// Valued flags of a command plus the physics flags.
fn with_physics<'a>(flags: &[&'a str]) -> Vec<&'a str> {
    let mut v = flags.to_vec();
    v.extend(PHYSICS_FLAGS);
    v
}

/// `--engine featherstone|rapier` (default featherstone; see `sim_core::physics`).
fn engine(a: &Args) -> Result<sim_core::physics::EngineKind, Failure> {
    let name = a.get("--engine").unwrap_or("featherstone");
    sim_core::physics::EngineKind::from_name(name).ok_or_else(|| {
        Failure::Input(format!(
            "--engine must be featherstone or rapier, not {name:?}"
        ))
    })
}

/// Stage 1: evolves straight swimmers, evaluating each generation in parallel.
fn cmd_evolve(raw: &[String]) -> Result<String, Failure> {
    use sim_core::ga::stage1::{EvolveSettings, Stage1};
    let a = Args::parse(
        raw,
        &[
            "--seed",
            "--population",
            "--generations",
            "--steps",
            "--threads",
            "--out",
            "--dt",
            "--settings",
            "--physics",
            "--substeps",
            "--muscle-stress",
            "--muscle-time",
        ],
        &["--quiet", "--phase-shift", "--no-cull"],
    )?;
    // `--settings FILE`: EvolveSettings JSON (the page's settings panel can export
    // it); the flags given override it.
    let base: EvolveSettings = settings_with_seed(&a)?;
    let out = a.required("--out")?.to_string();
    let settings = EvolveSettings {
        seed: a.u64_or("--seed", base.seed)?,
        population: u32_given(&a, "--population", 2, 10_000)?
            .map_or(base.population, |n| n as usize),
        generations: u32_given(&a, "--generations", 1, 100_000)?.unwrap_or(base.generations),
        steps: u32_given(&a, "--steps", 1, MAX_STEPS)?.unwrap_or(base.steps),
        dt: a.f32_in("--dt", base.dt, 1e-4, 0.2)?,
        phase_shift: a.has("--phase-shift") || base.phase_shift,
        interim_cull: !a.has("--no-cull") && base.interim_cull,
        physics: physics(&a, base.physics)?,
        ..base
    };
    if let (Some(f), Err(e)) = (a.get("--settings"), settings.validate()) {
        return Err(Failure::Input(format!("{f}: {e}")));
    }
    let threads = a.u32_in("--threads", default_threads(), 1, 256)? as usize;
    let pool = thread_pool(threads)?;
    let mut evolving = generations::Evolving {
        run: Stage1::new(settings.clone()).map_err(|e| Failure::Input(e.to_string()))?,
        eval: settings.eval(),
    };
    let mut bar = progress::Progress::new(settings.generations, a.has("--quiet"));
    let start = std::time::Instant::now();
    generations::run_to_end(&mut evolving, &pool, &mut bar)?;
    let run = evolving.run;
    let seconds = start.elapsed().as_secs_f64();
    let champion = run.champion.clone().expect("a finished run has a champion");
    let ph = sim_core::development::develop(&champion.genotype);
    let mut best = champion.genotype.clone();
    let made_by = format!(
        "evoswim evolve{} --seed {} --population {} --generations {} --steps {}{}{}{}",
        a.get("--settings")
            .map(|f| format!(" --settings {f}"))
            .unwrap_or_default(),
        settings.seed,
        settings.population,
        settings.generations,
        settings.steps,
        physics_flags(&settings.physics),
        if settings.phase_shift {
            " --phase-shift"
        } else {
            ""
        },
        if settings.interim_cull {
            ""
        } else {
            " --no-cull"
        },
    );
    best.provenance = Some(serde_json::json!({
        "made_by": made_by,
        "engine": sim_core::physics::EngineKind::default().name(),
        "seed": settings.seed,
        "settings": settings,
        "fitness": champion.evaluation.fitness,
        "distance": champion.evaluation.distance,
        "generation": champion.generation,
    }));
    write_file(&out, &(best.to_json() + "\n"))?;
    let time = champion.evaluation.steps as f64 * settings.dt as f64;
    Ok(to_json(serde_json::json!({
        "out": out,
        "best_fitness": champion.evaluation.fitness,
        "distance": champion.evaluation.distance,
        "best_generation": champion.generation,
        "body_length": ph.body_length,
        "body_parts": ph.parts.len(),
        "dofs": ph.dofs(),
        "body_lengths_per_second": champion.evaluation.distance / time / ph.body_length as f64,
        "generations": settings.generations,
        "population": settings.population,
        "steps": settings.steps,
        "seed": settings.seed,
        "threads": threads,
        "evaluations": run.total_evaluations,
        "seconds": seconds,
        "evaluations_per_second": run.total_evaluations as f64 / seconds,
        "history": run.history,
    })))
}

/// `--settings FILE` (a stage's settings JSON) or the defaults; the seed must
/// come from `--seed` or from the file.
fn settings_with_seed<T: serde::de::DeserializeOwned + Default>(a: &Args) -> Result<T, Failure> {
    let (base, given) = match a.get("--settings") {
        Some(f) => args::settings_file::<T>(f)?,
        None => (T::default(), Vec::new()),
    };
    if a.get("--seed").is_none() && !given.iter().any(|k| k == "seed") {
        return Err(Failure::Input(
            "--seed: required (or a \"seed\" in the --settings file)".into(),
        ));
    }
    Ok(base)
}

/// Flag `name` as a whole number in [lo, hi], if it is given. Not given, the
/// settings file's value stands, which the settings' own `validate` checks.
fn u32_given(a: &Args, name: &str, lo: u32, hi: u32) -> Result<Option<u32>, Failure> {
    match a.get(name) {
        Some(_) => Ok(Some(a.u32_in(name, lo, lo, hi)?)),
        None => Ok(None),
    }
}

/// The rayon pool evaluations run in; `threads` never changes a result.
fn thread_pool(threads: usize) -> Result<rayon::ThreadPool, Failure> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| Failure::Internal(format!("thread pool: {e}")))
}

fn default_threads() -> u32 {
    std::thread::available_parallelism().map_or(1, |n| n.get() as u32)
}

/// Stage 2: trains a brain for a creature on one path.
fn cmd_train(raw: &[String]) -> Result<String, Failure> {
    use sim_core::ga::stage2::{Stage2, TrainSettings};
    let a = Args::parse(
        raw,
        &[
            "--creature",
            "--path",
            "--also-paths",
            "--seed",
            "--population",
            "--generations",
            "--steps",
            "--threads",
            "--out",
            "--hidden-factor",
            "--settings",
            "--physics",
            "--substeps",
            "--muscle-stress",
            "--muscle-time",
        ],
        &["--quiet"],
    )?;
    let creature_file = a.required("--creature")?.to_string();
    let path_file = a.required("--path")?.to_string();
    // `--settings FILE`: TrainSettings JSON (k1, k2, k3, drag_form, the GA's
    // rates...); the flags given override it.
    let base: TrainSettings = settings_with_seed(&a)?;
    let out = a.required("--out")?.to_string();
    let creature = load_genome(&creature_file)?;
    let path = load_path(&path_file)?;
    let settings = TrainSettings {
        seed: a.u64_or("--seed", base.seed)?,
        population: u32_given(&a, "--population", 2, 10_000)?
            .map_or(base.population, |n| n as usize),
        generations: u32_given(&a, "--generations", 1, 100_000)?.unwrap_or(base.generations),
        steps: u32_given(&a, "--steps", 1, MAX_STEPS)?.unwrap_or(base.steps),
        hidden_factor: a.f32_in("--hidden-factor", base.hidden_factor, 1.0, 2.0)?,
        physics: physics(&a, base.physics)?,
        ..base
    };
    if let (Some(f), Err(e)) = (a.get("--settings"), settings.validate()) {
        return Err(Failure::Input(format!("{f}: {e}")));
    }
    let threads = a.u32_in("--threads", default_threads(), 1, 256)? as usize;
    let pool = thread_pool(threads)?;
    let start = std::time::Instant::now();
    // More training paths, comma-separated: each brain is scored on all of them.
    let extra: Vec<sim_core::path::Path> = match a.get("--also-paths") {
        Some(list) => list
            .split(',')
            .filter(|f| !f.is_empty())
            .map(load_path)
            .collect::<Result<_, _>>()?,
        None => Vec::new(),
    };
    let mut run = Stage2::new(settings.clone(), &creature, &path)
        .map_err(|e| Failure::Input(e.to_string()))?
        .with_extra_paths(&extra);
    let mut bar = progress::Progress::new(settings.generations, a.has("--quiet"));
    generations::run_to_end(&mut run, &pool, &mut bar)?;
    let seconds = start.elapsed().as_secs_f64();
    let champion = run.champion.clone().expect("a finished run has a champion");
    let mut best = run.champion_genotype().expect("champion");
    let mut provenance = creature
        .provenance
        .clone()
        .unwrap_or_else(|| serde_json::json!({}));
    provenance["stage2"] = serde_json::json!({
        "made_by": format!(
            "evoswim train --creature {creature_file} --path {path_file}{}{} --seed {} --population {} --generations {} --steps {}{}",
            a.get("--also-paths").map(|p| format!(" --also-paths {p}")).unwrap_or_default(),
            a.get("--settings").map(|f| format!(" --settings {f}")).unwrap_or_default(),
            settings.seed, settings.population, settings.generations, settings.steps,
            physics_flags(&settings.physics)
        ),
        "engine": sim_core::physics::EngineKind::default().name(),
        "path": path_file,
        "also_paths": a.get("--also-paths"),
        "settings": settings,
        "fitness": champion.report.fitness,
        "generation": champion.generation,
        "placement": run.placement,
    });
    best.provenance = Some(provenance);
    write_file(&out, &(best.to_json() + "\n"))?;
    let survivors = run.history.last().map_or(0, |h| h.survivors);
    Ok(to_json(serde_json::json!({
        "out": out,
        "best_fitness": champion.report.fitness,
        "best_generation": champion.generation,
        "best": champion.report,
        "survivors": survivors,
        "generations": settings.generations,
        "population": settings.population,
        "steps": settings.steps,
        "hidden": run.hidden,
        "weights": sim_core::brain::chromosome_length(run.dofs, run.hidden),
        "seed": settings.seed,
        "threads": threads,
        "evaluations": run.total_evaluations,
        "seconds": seconds,
        "history": run.history,
    })))
}

/// How well a creature (with its brain, if it has one) follows a path.
fn cmd_follow(raw: &[String]) -> Result<String, Failure> {
    use sim_core::follow::{follow, report_json, report_settings};
    let a = Args::parse(
        raw,
        &with_physics(&["--creature", "--path", "--steps", "--trace"]),
        &["--quiet"],
    )?;
    let creature_file = a.required("--creature")?;
    let path_file = a.required("--path")?;
    let physics = physics(&a, PhysicsSettings::default())?;
    let creature = load_genome(creature_file)?;
    let path = load_path(path_file)?;
    let steps = match a.get("--steps") {
        Some(_) => Some(a.u32_in("--steps", 1000, 1, MAX_STEPS)?),
        None => None,
    };
    let (settings, place) = report_settings(&creature, &path, steps, &physics)
        .map_err(|e| Failure::Input(e.to_string()))?;
    struct Trace(Option<String>);
    impl sim_core::follow::Observer for Trace {
        fn step(&mut self, s: &sim_core::world::Swimmer, target: glam::Vec3, _o: &[f32]) {
            if let Some(buf) = self.0.as_mut() {
                let c = s.com();
                buf.push_str(&format!(
                    "{},{},{},{},{},{},{},{}\n",
                    s.steps_done(),
                    s.time(),
                    c.x,
                    c.y,
                    c.z,
                    target.x,
                    target.y,
                    target.z
                ));
            }
        }
    }
    let mut trace = Trace(
        a.get("--trace")
            .map(|_| String::from("step,time,com_x,com_y,com_z,target_x,target_y,target_z\n")),
    );
    let report = follow(
        &creature,
        creature.brain.as_ref(),
        &path,
        &place,
        &settings,
        &mut trace,
    );
    if let (Some(p), Some(buf)) = (a.get("--trace"), trace.0) {
        write_file(p, &buf)?;
    }
    Ok(report_json(&report, &creature, &path, &place, &settings))
}

/// The developed body as a MuJoCo model: to FILE with `--out` (then a JSON summary
/// on stdout), or the XML itself on stdout.
fn cmd_mjcf(raw: &[String]) -> Result<String, Failure> {
    let a = Args::parse(
        raw,
        &with_physics(&["--creature", "--out", "--dt"]),
        &["--quiet"],
    )?;
    let path = a.required("--creature")?;
    let dt = a.f32_in("--dt", 0.05, 1e-4, 0.2)?;
    let genotype = load_genome(path)?;
    let ph = sim_core::development::develop(&genotype);
    // MuJoCo's timestep: the physics step. Adaptive steps vary; their typical size
    // is the reference's (`--substeps 50`) unless a count is given.
    let physics = physics(&a, PhysicsSettings::default())?;
    let substeps = match physics.integrator {
        Integrator::Adaptive => sim_core::world::REFERENCE_SUBSTEPS,
        _ => physics.substeps,
    };
    let timestep = dt / substeps as f32;
    let xml = sim_core::mjcf::to_mjcf(&ph, timestep, path);
    match a.get("--out") {
        Some(out) => {
            write_file(out, &xml)?;
            Ok(to_json(serde_json::json!({
                "out": out,
                "body_parts": ph.parts.len(),
                "dofs": ph.dofs(),
                "dt": dt,
                "timestep": timestep,
                "substeps": substeps,
            })))
        }
        None => Ok(xml.trim_end().to_string()),
    }
}
