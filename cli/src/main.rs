//! `evoswim`: the command line that README.md's "The command line" describes.
//!
//! One JSON object on stdout; progress on stderr; exit 0 on success, 2 on bad input
//! with one `error:` line naming the file or flag and the field.
mod args;
mod files;
mod generations;
mod progress;

use args::{Command, Fail, PhysicsArgs};
use files::read_text_file;
use sim_core::physics::drag::{DragCoefficients, DragForm};
use sim_core::creature::genotype::Genotype;
use sim_core::physics::integrator::Integrator;
use sim_core::creature::random::random_genotype;
use sim_core::tasks::swim::{swim_with, SwimSettings};
use sim_core::physics::world::{PhysicsSettings, WorldSettings};
use std::io::Write;
use std::path::Path;
use std::process::ExitCode;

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
    let cli = match args::parse(std::env::args_os()) {
        Ok(cli) => cli,
        Err(e) if e.exit_code() == 0 => {
            // --help, help COMMAND, --version: on stdout.
            let _ = e.print();
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            eprintln!("error: {}", args::one_line(&e));
            return ExitCode::from(2);
        }
    };
    match run(cli.command, cli.quiet) {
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

fn run(command: Command, quiet: bool) -> Result<String, Failure> {
    match command {
        Command::Random(a) => cmd_random(a),
        Command::Drag(a) => cmd_drag(a),
        Command::Swim(a) => cmd_swim(a),
        Command::Bench(a) => cmd_bench(a),
        Command::Evolve(a) => cmd_evolve(a, quiet),
        Command::Train(a) => cmd_train(a, quiet),
        Command::Follow(a) => cmd_follow(a),
        Command::Mjcf(a) => cmd_mjcf(a),
    }
}

/// Reads and validates a genome file; errors name the file, then the field.
fn load_genome(path: &str) -> Result<Genotype, Failure> {
    let text =
        read_text_file(Path::new(path)).map_err(|e| Failure::Input(format!("{path}: {e}")))?;
    let g = Genotype::from_json(&text).map_err(|e| Failure::Input(format!("{path}: {e}")))?;
    let ph = sim_core::creature::development::develop(&g);
    if ph.cut_at_cap {
        eprintln!(
            "warning: {path}: the genome grows more than {} body parts; the body is cut at {} (\"cut_at_parts\" in the output)",
            sim_core::creature::table1::MAX_PARTS,
            ph.parts.len()
        );
    }
    Ok(g)
}

/// Reads and validates a path file.
fn load_path(path: &str) -> Result<sim_core::tasks::path::Path, Failure> {
    let text =
        read_text_file(Path::new(path)).map_err(|e| Failure::Input(format!("{path}: {e}")))?;
    sim_core::tasks::path::Path::from_json(&text).map_err(|e| Failure::Input(format!("{path}: {e}")))
}

/// `--out FILE` checked before any work (contract: bad input exits 2): a file that
/// exists must open for writing (it is not changed), and a new one must be
/// creatable where it is named (it is made and removed again).
fn check_out(path: &str) -> Result<(), Failure> {
    let p = Path::new(path);
    let refuse = |why: String| Failure::Input(format!("--out {path}: cannot write there: {why}"));
    if p.is_dir() {
        return Err(refuse("it is a directory".into()));
    }
    if p.exists() {
        return std::fs::OpenOptions::new()
            .append(true)
            .open(p)
            .map(drop)
            .map_err(|e| refuse(e.to_string()));
    }
    std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(p)
        .map_err(|e| refuse(e.to_string()))?;
    let _ = std::fs::remove_file(p);
    Ok(())
}

fn write_file(path: &str, text: &str) -> Result<(), Failure> {
    std::fs::write(path, text).map_err(|e| Failure::Internal(format!("{path}: cannot write: {e}")))
}

fn to_json(v: serde_json::Value) -> String {
    serde_json::to_string_pretty(&v).expect("JSON values serialise")
}

fn cmd_random(a: args::RandomArgs) -> Result<String, Failure> {
    let (seed, out) = (a.seed, a.out.as_str());
    check_out(out)?;
    let mut g = random_genotype(seed);
    g.provenance = Some(serde_json::json!({
        "made_by": format!("evoswim random --seed {seed}"),
        "seed": seed,
    }));
    let ph = sim_core::creature::development::develop(&g);
    write_file(out, &(g.to_json() + "\n"))?;
    Ok(to_json(serde_json::json!({
        "out": out,
        "seed": seed,
        "body_parts": ph.parts.len(),
        "dofs": ph.dofs(),
        "body_length": ph.body_length,
    })))
}

fn cmd_drag(a: args::DragArgs) -> Result<String, Failure> {
    let (radius, length, density) = (a.radius, a.length, a.density);
    let (v, w) = (a.velocity, a.angular);
    let form = if a.printed {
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

fn cmd_swim(a: args::SwimArgs) -> Result<String, Failure> {
    let (steps, dt) = (a.steps, a.dt);
    let genotype = load_genome(&a.creature)?;
    let mut settings = SwimSettings::new(steps, dt).map_err(|e| Failure::Input(e.to_string()))?;
    let form = if a.printed {
        DragForm::Printed
    } else {
        DragForm::Consistent
    };
    settings.world = WorldSettings {
        heading: settings.world.heading,
        ..physics(&a.physics, PhysicsSettings::default())?.world(dt, form)
    };
    if let Some(window) = a.heading_window {
        settings.world.heading.window = window;
    }
    settings.world.engine = a.engine;
    if settings.world.engine != sim_core::physics::EngineKind::Featherstone
        && settings.world.integrator != Integrator::Paper
    {
        // rapier steps only as the paper's integrator does.
        settings.world.integrator = Integrator::Paper;
    }
    if let Some(n) = a.solver_iterations {
        settings.world.solver_iterations = n as usize;
    }

    let mut trace = a.trace.map(|p| {
        (
            p,
            String::from("step,time,com_x,com_y,com_z,vel_x,vel_y,vel_z,fitness\n"),
        )
    });
    let mut poses = a.poses.map(|p| (p, String::new()));
    let report = swim_with(&genotype, &settings, |s| {
        if let Some((_, buf)) = poses.as_mut() {
            if s.steps_done() == 1 {
                buf.push_str(&sim_core::tasks::swim::poses_header(s));
                buf.push('\n');
                buf.push_str(&sim_core::tasks::swim::poses_start_line(
                    &genotype,
                    &settings.world,
                ));
                buf.push('\n');
            }
            buf.push_str(&sim_core::tasks::swim::poses_line(s));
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
            buf = sim_core::tasks::swim::poses_start(&genotype, &settings.world);
        }
        write_file(&p, &buf)?;
    }
    Ok(report.to_json())
}

/// Times whole 500-step evaluations of one creature (default: the reference
/// creature), each in a fresh world, after one warm-up evaluation.
fn cmd_bench(a: args::BenchArgs) -> Result<String, Failure> {
    use rayon::prelude::*;
    use std::time::Instant;
    let path = a.creature.as_str();
    let (evals, steps, threads) = (a.evals, a.steps, a.threads as usize);
    let genotype = load_genome(path)?;
    let mut settings = SwimSettings::new(steps, 0.05).map_err(|e| Failure::Input(e.to_string()))?;
    let physics = physics(&a.physics, PhysicsSettings::default())?;
    settings.world = physics.world(0.05, DragForm::Consistent);
    settings.world.engine = a.engine;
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
    let ph = sim_core::creature::development::develop(&genotype);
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

/// The physics flags every simulating command takes, over `base` (the settings
/// file's, or the defaults): `--physics adaptive|rosenbrock|fixed|paper`, `--substeps K` (K
/// equal physics steps a step; 50 is the reference) and the muscles'.
fn physics(a: &PhysicsArgs, base: PhysicsSettings) -> Result<PhysicsSettings, Failure> {
    let mut p = base;
    if let Some(integrator) = a.physics {
        p.integrator = integrator;
    }
    if let Some(k) = a.substeps {
        p = p.with_substeps(k);
    }
    p.muscle.stress = a.muscle_stress.unwrap_or(p.muscle.stress);
    p.muscle.time_constant = a.muscle_time.unwrap_or(p.muscle.time_constant);
    p.validate().map_err(|e| Failure::Input(e.to_string()))?;
    Ok(p)
}

/// The physics in a provenance's `made_by`: nothing for the default.
fn physics_flags(p: &PhysicsSettings) -> String {
    let mut f = match p.integrator {
        Integrator::Adaptive => String::new(),
        Integrator::Rosenbrock => " --physics rosenbrock".into(),
        Integrator::Fixed => format!(" --substeps {}", p.substeps),
        Integrator::Paper if p.substeps > 1 => {
            format!(" --physics paper --substeps {}", p.substeps)
        }
        Integrator::Paper => " --physics paper".into(),
    };
    let d = sim_core::physics::mass::Muscle::default();
    if p.muscle.stress != d.stress {
        f += &format!(" --muscle-stress {}", p.muscle.stress);
    }
    if p.muscle.time_constant != d.time_constant {
        f += &format!(" --muscle-time {}", p.muscle.time_constant);
    }
    f
}

/// Stage 1: evolves straight swimmers, evaluating each generation in parallel.
fn cmd_evolve(a: args::EvolveArgs, quiet: bool) -> Result<String, Failure> {
    use sim_core::ga::stage1::{EvolveSettings, Stage1};
    let r = &a.run;
    let (settings, threads, pool) = stage_settings(r, &a.physics, |s: &mut EvolveSettings| {
        s.dt = a.dt.unwrap_or(s.dt);
        s.phase_shift |= a.phase_shift;
        s.interim_cull &= !a.no_cull;
    })?;
    let out = r.out.as_str();
    check_out(out)?;
    let mut run = Stage1::new(settings.clone()).map_err(|e| Failure::Input(e.to_string()))?;
    let mut bar = progress::Progress::new(settings.generations, quiet);
    let start = std::time::Instant::now();
    generations::run_to_end(&mut run, &pool, &mut bar)?;
    let seconds = start.elapsed().as_secs_f64();
    let champion = run.champion.clone().expect("a finished run has a champion");
    let ph = sim_core::creature::development::develop(&champion.genotype);
    let made_by = format!(
        "evoswim evolve{} --seed {} --population {} --generations {} --steps {}{}{}{}",
        r.settings
            .as_ref()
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
    let best = sim_core::ga::provenance::stage1_champion(&run, &made_by).expect("a finished run has a champion");
    write_file(out, &(best.to_json() + "\n"))?;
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
fn settings_with_seed<T: serde::de::DeserializeOwned + Default>(
    file: Option<&str>,
    seed: Option<u64>,
) -> Result<T, Failure> {
    let (base, given) = match file {
        Some(f) => args::settings_file::<T>(f)?,
        None => (T::default(), Vec::new()),
    };
    if seed.is_none() && !given.iter().any(|k| k == "seed") {
        return Err(Failure::Input(
            "--seed: required (or a \"seed\" in the --settings file)".into(),
        ));
    }
    Ok(base)
}

/// The fields of a stage's settings that the flags both stages take set.
trait StageSettings: serde::de::DeserializeOwned + Default {
    /// (seed, population, generations, steps, physics).
    fn shared(
        &mut self,
    ) -> (
        &mut u64,
        &mut usize,
        &mut u32,
        &mut u32,
        &mut PhysicsSettings,
    );
    fn validate(&self) -> Result<(), sim_core::error::InputError>;
}

/// Both stages' settings name the shared fields alike.
macro_rules! stage_settings_of {
    ($($settings:ty),*) => {$(
        impl StageSettings for $settings {
            fn shared(&mut self) -> (&mut u64, &mut usize, &mut u32, &mut u32, &mut PhysicsSettings) {
                let s = self;
                (&mut s.seed, &mut s.population, &mut s.generations, &mut s.steps, &mut s.physics)
            }
            fn validate(&self) -> Result<(), sim_core::error::InputError> {
                <$settings>::validate(self)
            }
        }
    )*};
}
stage_settings_of!(
    sim_core::ga::stage1::EvolveSettings,
    sim_core::ga::stage2::TrainSettings
);

/// A stage's settings: the `--settings` file (or the defaults) with the flags
/// given over it (`more` sets the stage's own), checked against the file; and
/// the threads and the pool to run in.
fn stage_settings<T: StageSettings>(
    r: &args::RunArgs,
    physics_args: &args::PhysicsArgs,
    more: impl FnOnce(&mut T),
) -> Result<(T, usize, rayon::ThreadPool), Failure> {
    let mut s: T = settings_with_seed(r.settings.as_deref(), r.seed)?;
    {
        let (seed, population, generations, steps, p) = s.shared();
        *seed = r.seed.unwrap_or(*seed);
        *population = r.population.map_or(*population, |n| n as usize);
        *generations = r.generations.unwrap_or(*generations);
        *steps = r.steps.unwrap_or(*steps);
        *p = physics(physics_args, *p)?;
    }
    more(&mut s);
    if let (Some(f), Err(e)) = (&r.settings, s.validate()) {
        return Err(Failure::Input(format!("{f}: {e}")));
    }
    let threads = r.threads.unwrap_or_else(default_threads) as usize;
    Ok((s, threads, thread_pool(threads)?))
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
fn cmd_train(a: args::TrainArgs, quiet: bool) -> Result<String, Failure> {
    use sim_core::ga::stage2::{Stage2, TrainSettings};
    let creature_file = a.creature.as_str();
    let path_file = a.path.as_str();
    let r = &a.run;
    let (settings, threads, pool) = stage_settings(r, &a.physics, |s: &mut TrainSettings| {
        s.hidden_factor = a.hidden_factor.unwrap_or(s.hidden_factor);
    })?;
    let out = r.out.as_str();
    let creature = load_genome(creature_file)?;
    let path = load_path(path_file)?;
    check_out(out)?;
    let start = std::time::Instant::now();
    // More training paths, comma-separated: each brain is scored on all of them.
    let extra: Vec<sim_core::tasks::path::Path> = match &a.also_paths {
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
    let mut bar = progress::Progress::new(settings.generations, quiet);
    generations::run_to_end(&mut run, &pool, &mut bar)?;
    let seconds = start.elapsed().as_secs_f64();
    let champion = run.champion.clone().expect("a finished run has a champion");
    let made_by = format!(
        "evoswim train --creature {creature_file} --path {path_file}{}{} --seed {} --population {} --generations {} --steps {}{}",
        a.also_paths.as_ref().map(|p| format!(" --also-paths {p}")).unwrap_or_default(),
        r.settings.as_ref().map(|f| format!(" --settings {f}")).unwrap_or_default(),
        settings.seed, settings.population, settings.generations, settings.steps,
        physics_flags(&settings.physics)
    );
    let on = sim_core::ga::provenance::TrainedOn { path: path_file, also_paths: a.also_paths.as_deref() };
    let best = sim_core::ga::provenance::stage2_champion(&run, creature.provenance.as_ref(), &made_by, on).expect("a finished run has a champion");
    write_file(out, &(best.to_json() + "\n"))?;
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
        "weights": sim_core::creature::brain::chromosome_length(run.dofs, run.hidden),
        "seed": settings.seed,
        "threads": threads,
        "evaluations": run.total_evaluations,
        "seconds": seconds,
        "history": run.history,
    })))
}

/// How well a creature (with its brain, if it has one) follows a path.
fn cmd_follow(a: args::FollowArgs) -> Result<String, Failure> {
    use sim_core::tasks::follow::{follow, report_json, report_settings};
    let physics = physics(&a.physics, PhysicsSettings::default())?;
    let creature = load_genome(&a.creature)?;
    let path = load_path(&a.path)?;
    let (settings, place) = report_settings(&creature, &path, a.steps, &physics)
        .map_err(|e| Failure::Input(e.to_string()))?;
    struct Trace(Option<String>);
    impl sim_core::tasks::follow::Observer for Trace {
        fn step(&mut self, s: &sim_core::physics::world::Swimmer, target: glam::Vec3, _o: &[f32]) {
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
        a.trace
            .as_ref()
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
    if let (Some(p), Some(buf)) = (&a.trace, trace.0) {
        write_file(p, &buf)?;
    }
    Ok(report_json(&report, &creature, &path, &place, &settings))
}

/// The developed body as a MuJoCo model: to FILE with `--out` (then a JSON summary
/// on stdout), or the XML itself on stdout.
fn cmd_mjcf(a: args::MjcfArgs) -> Result<String, Failure> {
    let path = a.creature.as_str();
    let dt = a.dt;
    let genotype = load_genome(path)?;
    if let Some(out) = &a.out {
        check_out(out)?;
    }
    let ph = sim_core::creature::development::develop(&genotype);
    // MuJoCo's timestep: the physics step. Adaptive steps vary; their typical size
    // is the reference's (`--substeps 50`) unless a count is given.
    let physics = physics(&a.physics, PhysicsSettings::default())?;
    let substeps = match physics.integrator {
        Integrator::Adaptive | Integrator::Rosenbrock => {
            sim_core::physics::world::REFERENCE_SUBSTEPS
        }
        _ => physics.substeps,
    };
    let timestep = dt / substeps as f32;
    let xml = sim_core::outputs::mjcf::to_mjcf(&ph, timestep, path);
    match &a.out {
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
