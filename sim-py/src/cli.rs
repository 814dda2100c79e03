//! `python -m evoswim.ray evolve|train`: the flags of `evoswim evolve` and
//! `evoswim train`, parsed by the CLI's own declarations (`cli/src/args.rs`), and
//! the settings, the champion's record and the JSON made as `cli/src/main.rs`
//! makes them, so the two print the same and write the same `--out` genome (the
//! Python tests compare them with the binary's, bit for bit). Only the
//! evaluation of each generation differs: there a Ray cluster, here a rayon pool.
use crate::args::{self, Command};
use crate::{Evolution, Training};
use pyo3::prelude::*;
use sim_core::creature::genotype::Genotype;
use sim_core::ga::stage1::{EvolveSettings, Stage1};
use sim_core::ga::stage2::{Stage2, TrainSettings};
use sim_core::physics::integrator::Integrator;
use sim_core::physics::world::PhysicsSettings;
use sim_core::tasks::path::Path;

type Fail = String;

/// A parsed command line, its run made and ready to drive.
#[pyclass(module = "evoswim._evoswim")]
pub struct Prepared {
    /// "evolve" or "train".
    #[pyo3(get)]
    command: String,
    #[pyo3(get)]
    quiet: bool,
    #[pyo3(get)]
    out: String,
    /// `--threads` (the cores by default), reported as the CLI reports it.
    #[pyo3(get)]
    threads: usize,
    #[pyo3(get)]
    made_by: String,
    /// The fresh run: an `Evolution` or a `Training`.
    #[pyo3(get)]
    run: Py<PyAny>,
    train: Option<TrainOn>,
}

struct TrainOn {
    creature: Genotype,
    path_file: String,
    also_paths: Option<String>,
}

fn load_genome(path: &str) -> Result<Genotype, Fail> {
    let text = crate::files::read_text_file(std::path::Path::new(path))
        .map_err(|e| format!("{path}: {e}"))?;
    Genotype::from_json(&text).map_err(|e| format!("{path}: {e}"))
}

fn load_path(path: &str) -> Result<Path, Fail> {
    let text = crate::files::read_text_file(std::path::Path::new(path))
        .map_err(|e| format!("{path}: {e}"))?;
    Path::from_json(&text).map_err(|e| format!("{path}: {e}"))
}

/// As `physics` in cli/src/main.rs.
fn physics(a: &args::PhysicsArgs, base: PhysicsSettings) -> Result<PhysicsSettings, Fail> {
    let mut p = base;
    if let Some(integrator) = a.physics {
        p.integrator = integrator;
    }
    if let Some(k) = a.substeps {
        p = p.with_substeps(k);
    }
    p.muscle.stress = a.muscle_stress.unwrap_or(p.muscle.stress);
    p.muscle.time_constant = a.muscle_time.unwrap_or(p.muscle.time_constant);
    p.validate().map_err(|e| e.to_string())?;
    Ok(p)
}

/// As `physics_flags` in cli/src/main.rs.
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

trait StageSettings: serde::de::DeserializeOwned + Default {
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
stage_settings_of!(EvolveSettings, TrainSettings);

/// As `stage_settings` in cli/src/main.rs, without the pool.
fn stage_settings<T: StageSettings>(
    r: &args::RunArgs,
    physics_args: &args::PhysicsArgs,
    more: impl FnOnce(&mut T),
) -> Result<(T, usize), Fail> {
    let (mut s, given): (T, Vec<String>) = match r.settings.as_deref() {
        Some(f) => args::settings_file::<T>(f)?,
        None => (T::default(), Vec::new()),
    };
    if r.seed.is_none() && !given.iter().any(|k| k == "seed") {
        return Err("--seed: required (or a \"seed\" in the --settings file)".into());
    }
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
        return Err(format!("{f}: {e}"));
    }
    let threads = r
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get() as u32))
        as usize;
    Ok((s, threads))
}

fn prepare_evolve(py: Python<'_>, a: args::EvolveArgs, quiet: bool) -> Result<Prepared, Fail> {
    let r = &a.run;
    let (settings, threads) = stage_settings(r, &a.physics, |s: &mut EvolveSettings| {
        s.dt = a.dt.unwrap_or(s.dt);
        s.phase_shift |= a.phase_shift;
        s.interim_cull &= !a.no_cull;
    })?;
    let run = Stage1::new(settings.clone()).map_err(|e| e.to_string())?;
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
    Ok(Prepared {
        command: "evolve".into(),
        quiet,
        out: r.out.clone(),
        threads,
        made_by,
        run: Py::new(py, Evolution(run)).expect("allocates").into_any(),
        train: None,
    })
}

fn prepare_train(py: Python<'_>, a: args::TrainArgs, quiet: bool) -> Result<Prepared, Fail> {
    let r = &a.run;
    let (settings, threads) = stage_settings(r, &a.physics, |s: &mut TrainSettings| {
        s.hidden_factor = a.hidden_factor.unwrap_or(s.hidden_factor);
    })?;
    let creature = load_genome(&a.creature)?;
    let path = load_path(&a.path)?;
    let extra: Vec<Path> = match &a.also_paths {
        Some(list) => list
            .split(',')
            .filter(|f| !f.is_empty())
            .map(load_path)
            .collect::<Result<_, _>>()?,
        None => Vec::new(),
    };
    let run = Stage2::new(settings.clone(), &creature, &path)
        .map_err(|e| e.to_string())?
        .with_extra_paths(&extra);
    let made_by = format!(
        "evoswim train --creature {} --path {}{}{} --seed {} --population {} --generations {} --steps {}{}",
        a.creature,
        a.path,
        a.also_paths.as_ref().map(|p| format!(" --also-paths {p}")).unwrap_or_default(),
        r.settings.as_ref().map(|f| format!(" --settings {f}")).unwrap_or_default(),
        settings.seed,
        settings.population,
        settings.generations,
        settings.steps,
        physics_flags(&settings.physics)
    );
    Ok(Prepared {
        command: "train".into(),
        quiet,
        out: r.out.clone(),
        threads,
        made_by,
        run: Py::new(py, Training(run)).expect("allocates").into_any(),
        train: Some(TrainOn {
            creature,
            path_file: a.path.clone(),
            also_paths: a.also_paths.clone(),
        }),
    })
}

/// _cli_prepare(argv) -> (code, text, prepared)
///
/// Parses `evoswim`'s flags (`argv` without the program: `["evolve", ...]`) and
/// makes the run. code -1: go on with `prepared`; 0: print `text` (help) on
/// stdout and exit 0; 2: print `text` (`error: ...`) on stderr and exit 2.
#[pyfunction]
fn _cli_prepare(py: Python<'_>, argv: Vec<String>) -> (i32, String, Option<Prepared>) {
    let raw = std::iter::once("evoswim".to_string())
        .chain(argv)
        .map(std::ffi::OsString::from);
    let cli = match args::parse(raw) {
        Ok(c) => c,
        Err(e) if e.exit_code() == 0 => return (0, e.render().to_string(), None),
        Err(e) => return (2, format!("error: {}", args::one_line(&e)), None),
    };
    let made = match cli.command {
        Command::Evolve(a) => prepare_evolve(py, a, cli.quiet),
        Command::Train(a) => prepare_train(py, a, cli.quiet),
        _ => Err("evoswim.ray runs evolve or train".to_string()),
    };
    match made {
        Ok(p) => (-1, String::new(), Some(p)),
        Err(e) => (2, format!("error: {e}"), None),
    }
}

fn to_json(v: serde_json::Value) -> String {
    serde_json::to_string_pretty(&v).expect("JSON values serialise")
}

#[pymethods]
impl Prepared {
    /// True when `run` (restored from a checkpoint) is a run of these settings
    /// (and, for training, of this creature and these paths).
    fn matches(&self, run: &Bound<'_, PyAny>) -> PyResult<bool> {
        let fresh = self.run.bind(run.py());
        if let (Ok(a), Ok(b)) = (fresh.cast::<Evolution>(), run.cast::<Evolution>()) {
            return Ok(a.borrow().0.settings == b.borrow().0.settings);
        }
        if let (Ok(a), Ok(b)) = (fresh.cast::<Training>(), run.cast::<Training>()) {
            let (a, b) = (&a.borrow().0, &b.borrow().0);
            return Ok(a.settings == b.settings
                && a.creature == b.creature
                && a.path_points == b.path_points
                && a.extra_paths == b.extra_paths);
        }
        Ok(false)
    }

    /// Writes the champion's genome to `--out` and returns `(code, text)`: 0 and
    /// the JSON `evoswim` prints (with `seconds` as given), or 1 and the `error:`
    /// line of a file that cannot be written.
    fn finish(&self, run: &Bound<'_, PyAny>, seconds: f64) -> PyResult<(i32, String)> {
        let out = self.out.as_str();
        let (genome, json) = if let Ok(e) = run.cast::<Evolution>() {
            let run = &e.borrow().0;
            let Some(champion) = run.champion.clone() else {
                return Ok((1, "error: the run has no champion".into()));
            };
            let settings = &run.settings;
            let ph = sim_core::creature::development::develop(&champion.genotype);
            let best =
                sim_core::ga::provenance::stage1_champion(run, &self.made_by).expect("a champion");
            let time = champion.evaluation.steps as f64 * settings.dt as f64;
            let json = to_json(serde_json::json!({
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
                "threads": self.threads,
                "evaluations": run.total_evaluations,
                "seconds": seconds,
                "evaluations_per_second": run.total_evaluations as f64 / seconds,
                "history": run.history,
            }));
            (best, json)
        } else {
            let t = run.cast::<Training>()?;
            let run = &t.borrow().0;
            let on = self.train.as_ref().expect("a training's command line");
            let Some(champion) = run.champion.clone() else {
                return Ok((1, "error: the run has no champion".into()));
            };
            let settings = &run.settings;
            let trained_on = sim_core::ga::provenance::TrainedOn {
                path: &on.path_file,
                also_paths: on.also_paths.as_deref(),
            };
            let best = sim_core::ga::provenance::stage2_champion(
                run,
                on.creature.provenance.as_ref(),
                &self.made_by,
                trained_on,
            )
            .expect("a champion");
            let survivors = run.history.last().map_or(0, |h| h.survivors);
            let json = to_json(serde_json::json!({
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
                "threads": self.threads,
                "evaluations": run.total_evaluations,
                "seconds": seconds,
                "history": run.history,
            }));
            (best, json)
        };
        if let Err(e) = std::fs::write(out, genome.to_json() + "\n") {
            return Ok((1, format!("error: {out}: cannot write: {e}")));
        }
        Ok((0, json))
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(_cli_prepare, m)?)?;
    m.add_class::<Prepared>()?;
    Ok(())
}
