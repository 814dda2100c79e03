//! Thin PyO3 bindings over `sim-core`: the native module `evoswim._evoswim` of
//! the Python package `evoswim` (built with maturin; `sim-py/python/evoswim/`
//! re-exports it and adds `evoswim.ray`).
//!
//! As in `sim-wasm`, every function converts its arguments, calls one `sim-core`
//! function and converts the result back; no simulation or GA logic lives here.
//! Bad input raises `ValueError` with the one-line message the CLI prints after
//! `error: `. JSON crosses the boundary as text and is read with Python's `json`,
//! so every number is the one the CLI prints, bit for bit.
use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray1};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString, PyTuple};
use sim_core::creature::genotype::Genotype;
use sim_core::ga::evaluation::{evaluate as evaluate_one, EvalSettings, Evaluation};
use sim_core::ga::stage1::{EvolveSettings, Stage1};
use sim_core::ga::stage2::{Stage2, TrainSettings};
use sim_core::ga::strategy::Strategy;
use sim_core::physics::drag::DragForm;
use sim_core::physics::world::{PhysicsSettings, WorldSettings};
use sim_core::tasks::follow::{BrainEvaluator, EvalContext, FollowReport};
use sim_core::tasks::path::Path;
use sim_core::tasks::swim::{swim as swim_run, SwimSettings, MAX_STEPS};

// The command line's own flags and file reading, shared as they are, so that
// `python -m evoswim.ray` takes the flags `evoswim` takes with the same errors.
#[allow(dead_code)]
#[path = "../../cli/src/args.rs"]
mod args;
mod cli;
#[allow(dead_code)]
#[path = "../../cli/src/files.rs"]
mod files;

fn value_error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// Python's `json.loads(text)`.
fn loads<'py>(py: Python<'py>, text: &str) -> PyResult<Bound<'py, PyAny>> {
    py.import("json")?.call_method1("loads", (text,))
}

/// JSON text from a `str` of JSON, a `dict` (or list), or a file (a path `str`
/// or `os.PathLike`); the file's name, if any, for the error messages.
fn json_source(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<(String, Option<String>)> {
    let py = obj.py();
    if obj.is_instance_of::<PyString>() {
        let s: String = obj.extract()?;
        let t = s.trim_start();
        if t.starts_with('{') || t.starts_with('[') {
            return Ok((s.to_string(), None));
        }
        return read_file(&s).map(|text| (text, Some(s.clone())));
    }
    if obj.is_instance_of::<PyDict>() || obj.is_instance_of::<PyList>() {
        let text: String = py
            .import("json")?
            .call_method1("dumps", (obj,))?
            .extract()?;
        return Ok((text, None));
    }
    if obj.hasattr("__fspath__")? {
        let p: String = py.import("os")?.call_method1("fspath", (obj,))?.extract()?;
        return read_file(&p).map(|text| (text, Some(p)));
    }
    Err(PyTypeError::new_err(format!(
        "{what}: a str of JSON, a dict or a file path, not {}",
        obj.get_type().name()?
    )))
}

fn read_file(path: &str) -> PyResult<String> {
    files::read_text_file(std::path::Path::new(path))
        .map_err(|e| value_error(format!("{path}: {e}")))
}

/// A message prefixed with the file it came from, as the CLI words it.
fn named(file: &Option<String>, e: impl std::fmt::Display) -> PyErr {
    match file {
        Some(f) => value_error(format!("{f}: {e}")),
        None => value_error(e),
    }
}

fn genome_from(obj: &Bound<'_, PyAny>) -> PyResult<Genotype> {
    let (text, file) = json_source(obj, "genome")?;
    Genotype::from_json(&text).map_err(|e| named(&file, e))
}

fn path_from(obj: &Bound<'_, PyAny>) -> PyResult<Path> {
    let (text, file) = json_source(obj, "path")?;
    Path::from_json(&text).map_err(|e| named(&file, e))
}

/// A stage's settings from `None` (the paper's values), a `dict` or JSON text.
fn settings_from<T: serde::de::DeserializeOwned + Default>(
    obj: Option<&Bound<'_, PyAny>>,
) -> PyResult<T> {
    match obj {
        None => Ok(T::default()),
        Some(o) if o.is_none() => Ok(T::default()),
        Some(o) => {
            let (text, file) = json_source(o, "settings")?;
            sim_core::error::parse_json(&text).map_err(|e| named(&file, e))
        }
    }
}

/// `whole(lo, hi)` of the CLI's flags, for a keyword argument.
fn check_whole(name: &str, x: u64, lo: u64, hi: u64) -> PyResult<()> {
    if x < lo || x > hi {
        return Err(value_error(format!(
            "{name}: {x} is out of range [{lo}, {hi}]"
        )));
    }
    Ok(())
}

/// The default physics, or `substeps` equal steps of the reference integrator.
fn physics_with(substeps: Option<u32>) -> PyResult<PhysicsSettings> {
    let mut p = PhysicsSettings::default();
    if let Some(k) = substeps {
        check_whole("substeps", k as u64, 1, 1000)?;
        p = p.with_substeps(k);
    }
    p.validate().map_err(value_error)?;
    Ok(p)
}

/// The crate version.
#[pyfunction]
fn version() -> &'static str {
    env!("CARGO_PKG_VERSION")
}

/// Straight swimming, brain off: distance, fitness and speed. The fields of
/// `evoswim swim --creature FILE [--steps N] [--substeps K]`, the same numbers bit
/// for bit: distance (m, start to end of the centre of mass), fitness (eq 10),
/// mean_speed (m/s), body_length (m), body_parts, dofs, blew_up, steps,
/// substeps, max_penetration (m).
///
/// genome: a str of genome JSON, a dict, or a file path. steps: steps of dt to
/// swim. substeps: K equal physics steps under each step (50 is the reference);
/// None: the default, adaptive scheme. dt: the step (s).
/// Bad input raises ValueError with the CLI's one-line message.
#[pyfunction]
#[pyo3(signature = (genome, steps=500, substeps=None, *, dt=0.05))]
fn swim<'py>(
    py: Python<'py>,
    genome: &Bound<'py, PyAny>,
    steps: u64,
    substeps: Option<u32>,
    dt: f32,
) -> PyResult<Bound<'py, PyAny>> {
    let g = genome_from(genome)?;
    check_whole("steps", steps, 1, MAX_STEPS as u64)?;
    let mut settings = SwimSettings::new(steps as u32, dt).map_err(value_error)?;
    settings.world = WorldSettings {
        heading: settings.world.heading,
        ..physics_with(substeps)?.world(dt, DragForm::Consistent)
    };
    let report = py.detach(|| swim_run(&g, &settings));
    loads(py, &report.to_json())
}

/// How well a creature, with its brain, follows a path. The fields of `evoswim
/// follow --creature FILE --path FILE [--steps N]`, bit for bit: mean_dmin,
/// max_dmin (m, distance to the path), progress (0 to 1), mean_path_speed (m/s
/// along the path), heading_failure, blew_up, steps, body_length, ...
///
/// genome, path: a str of JSON, a dict, or a file path. steps: steps to swim
/// (None: enough for the whole path at the creature's straight speed).
/// Bad input raises ValueError with the CLI's one-line message.
#[pyfunction]
#[pyo3(signature = (genome, path, steps=None, *, substeps=None))]
fn follow<'py>(
    py: Python<'py>,
    genome: &Bound<'py, PyAny>,
    path: &Bound<'py, PyAny>,
    steps: Option<u64>,
    substeps: Option<u32>,
) -> PyResult<Bound<'py, PyAny>> {
    use sim_core::tasks::follow::{follow, report_json, report_settings};
    let physics = physics_with(substeps)?;
    let g = genome_from(genome)?;
    let p = path_from(path)?;
    if let Some(s) = steps {
        check_whole("steps", s, 1, MAX_STEPS as u64)?;
    }
    let (settings, place) =
        report_settings(&g, &p, steps.map(|s| s as u32), &physics).map_err(value_error)?;
    let text = py.detach(|| {
        let r = follow(&g, g.brain.as_ref(), &p, &place, &settings, &mut ());
        report_json(&r, &g, &p, &place, &settings)
    });
    loads(py, &text)
}

/// What a generation's evaluations share, from `Evolution.context()` or
/// `Training.context()`; pass it to `evaluate` with the candidates. Picklable
/// (as JSON), so a cluster ships it once to each worker.
#[pyclass(module = "evoswim._evoswim", frozen)]
pub struct Context(Ctx);

enum Ctx {
    /// Stage 1: equation 10's run, with this generation's interim cull.
    Swim {
        settings: EvalSettings,
        cull: Option<f64>,
    },
    /// Stage 2: the brains' runs, built once.
    Follow {
        context: EvalContext,
        brains: BrainEvaluator,
    },
}

impl Context {
    fn swim(run: &Stage1) -> Context {
        Context(Ctx::Swim {
            settings: run.settings.eval(),
            cull: run.cull_threshold(),
        })
    }
    fn follow(run: &Stage2) -> Context {
        Context(Ctx::Follow {
            context: run.context(),
            brains: run.brain_evaluator(),
        })
    }
}

#[pymethods]
impl Context {
    /// The context as JSON: `{"stage": 1, "settings", "cull"}` or `{"stage": 2, "context"}`.
    fn to_json(&self) -> String {
        let v = match &self.0 {
            Ctx::Swim { settings, cull } => {
                serde_json::json!({"stage": 1, "settings": settings, "cull": cull})
            }
            Ctx::Follow { context, .. } => serde_json::json!({"stage": 2, "context": context}),
        };
        serde_json::to_string(&v).expect("serialises")
    }

    #[staticmethod]
    fn from_json(text: &str) -> PyResult<Context> {
        #[derive(serde::Deserialize)]
        #[serde(untagged)]
        enum Wire {
            Swim {
                settings: EvalSettings,
                cull: Option<f64>,
            },
            Follow {
                context: EvalContext,
            },
        }
        let w: Wire = sim_core::error::parse_json(text).map_err(value_error)?;
        Ok(Context(match w {
            Wire::Swim { settings, cull } => Ctx::Swim { settings, cull },
            Wire::Follow { context } => {
                let brains = BrainEvaluator::new(&context).map_err(value_error)?;
                Ctx::Follow { context, brains }
            }
        }))
    }

    /// 1 (stage 1: genomes) or 2 (stage 2: brains' weights).
    #[getter]
    fn stage(&self) -> u32 {
        match self.0 {
            Ctx::Swim { .. } => 1,
            Ctx::Follow { .. } => 2,
        }
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let from = py.get_type::<Context>().getattr("from_json")?;
        let text = slf.get().to_json();
        PyTuple::new(py, [from, PyTuple::new(py, [text])?.into_any()])
    }
}

/// A batch's outcomes, in the order of its candidates: a sequence of dicts (stage
/// 1: `{fitness, distance, steps, outcome}`; stage 2: the follow report), with
/// the numbers as numpy arrays (`fitness`, `steps`). Picklable (as JSON).
#[pyclass(module = "evoswim._evoswim", frozen, sequence)]
pub struct Outcomes(Outs);

enum Outs {
    Swim(Vec<Evaluation>),
    Follow(Vec<FollowReport>),
}

impl Outcomes {
    fn item_json(&self, i: usize) -> String {
        match &self.0 {
            Outs::Swim(v) => serde_json::to_string(&v[i]),
            Outs::Follow(v) => serde_json::to_string(&v[i]),
        }
        .expect("serialises")
    }
    fn len(&self) -> usize {
        match &self.0 {
            Outs::Swim(v) => v.len(),
            Outs::Follow(v) => v.len(),
        }
    }
}

#[pymethods]
impl Outcomes {
    fn __len__(&self) -> usize {
        self.len()
    }

    fn __getitem__<'py>(&self, py: Python<'py>, i: isize) -> PyResult<Bound<'py, PyAny>> {
        let n = self.len() as isize;
        let k = if i < 0 { i + n } else { i };
        if k < 0 || k >= n {
            return Err(pyo3::exceptions::PyIndexError::new_err(format!(
                "outcome {i} of {n}"
            )));
        }
        loads(py, &self.item_json(k as usize))
    }

    /// Each outcome's fitness (stage 1: equation 10, higher is better; stage 2:
    /// equation 11, lower is better).
    #[getter]
    fn fitness<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let v: Vec<f64> = match &self.0 {
            Outs::Swim(v) => v.iter().map(|e| e.fitness).collect(),
            Outs::Follow(v) => v.iter().map(|r| r.fitness).collect(),
        };
        PyArray1::from_vec(py, v)
    }

    /// The steps each run lasted.
    #[getter]
    fn steps<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<u32>> {
        let v: Vec<u32> = match &self.0 {
            Outs::Swim(v) => v.iter().map(|e| e.steps).collect(),
            Outs::Follow(v) => v.iter().map(|r| r.steps).collect(),
        };
        PyArray1::from_vec(py, v)
    }

    /// The outcomes as a JSON array.
    fn to_json(&self) -> String {
        let v = match &self.0 {
            Outs::Swim(v) => serde_json::json!({"stage": 1, "outcomes": v}),
            Outs::Follow(v) => serde_json::json!({"stage": 2, "outcomes": v}),
        };
        serde_json::to_string(&v).expect("serialises")
    }

    #[staticmethod]
    fn from_json(text: &str) -> PyResult<Outcomes> {
        #[derive(serde::Deserialize)]
        struct Wire {
            stage: u32,
            outcomes: serde_json::Value,
        }
        let w: Wire = sim_core::error::parse_json(text).map_err(value_error)?;
        let list = w.outcomes.to_string();
        Ok(Outcomes(match w.stage {
            1 => Outs::Swim(sim_core::error::parse_json(&list).map_err(value_error)?),
            _ => Outs::Follow(sim_core::error::parse_json(&list).map_err(value_error)?),
        }))
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let from = py.get_type::<Outcomes>().getattr("from_json")?;
        let text = slf.get().to_json();
        PyTuple::new(py, [from, PyTuple::new(py, [text])?.into_any()])
    }
}

/// Evaluates a batch of candidates under a generation's context, the GIL
/// released while it runs, and returns their outcomes in order. Stage 1's
/// candidates are genome JSON strings (from `Evolution.ask()`), stage 2's
/// weight vectors (numpy float32 arrays, from `Training.ask()`). Each outcome is
/// a function of its candidate and the context alone, so any process on any
/// machine gives the same one: this is the map a framework spreads.
#[pyfunction]
fn evaluate(
    py: Python<'_>,
    candidates: &Bound<'_, PyAny>,
    context: &Context,
) -> PyResult<Outcomes> {
    match &context.0 {
        Ctx::Swim { settings, cull } => {
            let texts: Vec<String> = candidates
                .try_iter()?
                .map(|c| c.and_then(|c| c.extract::<String>()))
                .collect::<PyResult<_>>()?;
            let out = py.detach(|| {
                texts
                    .iter()
                    .enumerate()
                    .map(|(k, t)| {
                        let g =
                            Genotype::from_json(t).map_err(|e| format!("candidate {k}: {e}"))?;
                        Ok(evaluate_one(&g, settings, *cull))
                    })
                    .collect::<Result<Vec<_>, String>>()
            });
            out.map(|v| Outcomes(Outs::Swim(v))).map_err(value_error)
        }
        Ctx::Follow { brains, .. } => {
            let weights: Vec<Vec<f32>> = candidates
                .try_iter()?
                .map(|c| {
                    let c = c?;
                    match c.extract::<PyReadonlyArray1<f32>>() {
                        Ok(a) => Ok(a
                            .as_slice()
                            .map(|s| s.to_vec())
                            .unwrap_or_else(|_| a.to_vec().expect("1-d"))),
                        Err(_) => c.extract::<Vec<f32>>(),
                    }
                })
                .collect::<PyResult<_>>()?;
            let out = py.detach(|| {
                weights
                    .iter()
                    .enumerate()
                    .map(|(k, w)| {
                        brains
                            .evaluate(w)
                            .map_err(|e| format!("candidate {k}: {e}"))
                    })
                    .collect::<Result<Vec<_>, String>>()
            });
            out.map(|v| Outcomes(Outs::Follow(v))).map_err(value_error)
        }
    }
}

/// Evolution(settings=None)
///
/// Stage 1's genetic algorithm, ask/tell (`sim_core::ga::stage1`): evolves
/// straight swimmers. settings: the stage's settings (`EvolveSettings`) as a
/// dict, JSON text or a file; missing fields take the paper's values, and a seed
/// is 0 unless given. `ask()` gives this generation's `(index, genome JSON)`
/// pairs still to evaluate; `tell(index, outcome)` takes their outcomes back in
/// any order; `state()` and `Evolution.restore(state)` save and resume the run.
#[pyclass(module = "evoswim._evoswim")]
pub struct Evolution(pub(crate) Stage1);

/// Training(settings, creature, path, also_paths=None)
///
/// Stage 2's genetic algorithm, ask/tell (`sim_core::ga::stage2`): trains a
/// creature's brain to follow a path. settings: `TrainSettings` as a dict, JSON
/// text or a file (None: the paper's values); creature and path: JSON text, a
/// dict or a file; also_paths: more training paths, each brain scored on all.
/// `ask()` gives `(index, weights)` pairs, weights a numpy float32 array.
#[pyclass(module = "evoswim._evoswim")]
pub struct Training(pub(crate) Stage2);

fn tell_of<S: Strategy>(run: &mut S, index: usize, outcome: &Bound<'_, PyAny>) -> PyResult<bool>
where
    S::Outcome: serde::de::DeserializeOwned,
{
    let text: String = outcome
        .py()
        .import("json")?
        .call_method1("dumps", (outcome,))?
        .extract()?;
    let o: S::Outcome = sim_core::error::parse_json(&text).map_err(value_error)?;
    run.tell(vec![(index, o)]).map_err(value_error)
}

fn history_of<'py, S: Strategy>(py: Python<'py>, run: &S) -> PyResult<Bound<'py, PyAny>> {
    loads(py, &run.history_json())
}

#[pymethods]
impl Evolution {
    #[new]
    #[pyo3(signature = (settings=None))]
    fn new(settings: Option<&Bound<'_, PyAny>>) -> PyResult<Evolution> {
        let s: EvolveSettings = settings_from(settings)?;
        Stage1::new(s).map(Evolution).map_err(value_error)
    }

    /// The run saved by `state()`.
    #[staticmethod]
    fn restore(state: &str) -> PyResult<Evolution> {
        Stage1::from_json(state).map(Evolution).map_err(value_error)
    }

    /// The whole state as JSON, to save after a generation and resume from.
    fn state(&self) -> String {
        Strategy::state_json(&self.0)
    }

    /// This generation's candidates still to evaluate: `[(index, genome JSON)]`.
    fn ask(&self) -> Vec<(usize, String)> {
        self.0
            .ask()
            .into_iter()
            .map(|(i, g)| (i, g.to_json()))
            .collect()
    }

    /// What this generation's evaluations share (its settings and interim cull).
    fn context(&self) -> Context {
        Context::swim(&self.0)
    }

    /// Takes back one outcome (a dict, e.g. an item of `evaluate`'s result) of
    /// individual `index`; true when a generation ended.
    fn tell(&mut self, index: usize, outcome: &Bound<'_, PyAny>) -> PyResult<bool> {
        tell_of(&mut self.0, index, outcome)
    }

    /// Takes back a batch: `indices[k]`'s outcome is `outcomes[k]`; true when a
    /// generation ended.
    fn tell_batch(&mut self, indices: Vec<usize>, outcomes: &Outcomes) -> PyResult<bool> {
        let Outs::Swim(v) = &outcomes.0 else {
            return Err(value_error("outcomes: stage 2's, not stage 1's"));
        };
        if v.len() != indices.len() {
            return Err(value_error(format!(
                "outcomes: {} for {} indices",
                v.len(),
                indices.len()
            )));
        }
        self.0
            .tell(indices.into_iter().zip(v.iter().cloned()).collect())
            .map_err(value_error)
    }

    /// True once the last generation has ended.
    #[getter]
    fn done(&self) -> bool {
        Strategy::is_done(&self.0)
    }

    /// The generation being evaluated (0-based).
    #[getter]
    fn generation(&self) -> u32 {
        Strategy::generation(&self.0)
    }

    #[getter]
    fn generations(&self) -> u32 {
        Strategy::generations(&self.0)
    }

    #[getter]
    fn evaluations(&self) -> u64 {
        self.0.total_evaluations
    }

    /// The settings in force, every field.
    fn settings<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        loads(
            py,
            &serde_json::to_string(&self.0.settings).expect("serialises"),
        )
    }

    /// The best creature so far, `{genome, evaluation, generation}` (genome as
    /// JSON with its provenance), or None before a generation has ended.
    #[pyo3(signature = (made_by="evoswim (Python)"))]
    fn best<'py>(&self, py: Python<'py>, made_by: &str) -> PyResult<Option<Bound<'py, PyAny>>> {
        let (Some(c), Some(g)) = (
            &self.0.champion,
            sim_core::ga::provenance::stage1_champion(&self.0, made_by),
        ) else {
            return Ok(None);
        };
        let v = serde_json::json!({"evaluation": c.evaluation, "generation": c.generation});
        let d = loads(py, &v.to_string())?;
        d.set_item("genome", g.to_json())?;
        Ok(Some(d))
    }

    /// Every finished generation's `{generation, best, mean, complete, culled, blew_up, evaluated}`.
    fn history<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        history_of(py, &self.0)
    }
}

#[pymethods]
impl Training {
    #[new]
    #[pyo3(signature = (settings, creature, path, also_paths=None))]
    fn new(
        settings: Option<&Bound<'_, PyAny>>,
        creature: &Bound<'_, PyAny>,
        path: &Bound<'_, PyAny>,
        also_paths: Option<Vec<Bound<'_, PyAny>>>,
    ) -> PyResult<Training> {
        let s: TrainSettings = settings_from(settings)?;
        s.validate().map_err(value_error)?;
        let g = genome_from(creature)?;
        let p = path_from(path)?;
        let extra: Vec<Path> = also_paths
            .unwrap_or_default()
            .iter()
            .map(path_from)
            .collect::<PyResult<_>>()?;
        Stage2::new(s, &g, &p)
            .map(|r| Training(r.with_extra_paths(&extra)))
            .map_err(value_error)
    }

    #[staticmethod]
    fn restore(state: &str) -> PyResult<Training> {
        Stage2::from_json(state).map(Training).map_err(value_error)
    }

    fn state(&self) -> String {
        Strategy::state_json(&self.0)
    }

    /// This generation's brains still to evaluate: `[(index, weights)]`.
    fn ask<'py>(&self, py: Python<'py>) -> Vec<(usize, Bound<'py, PyArray1<f32>>)> {
        self.0
            .ask()
            .into_iter()
            .map(|(i, w)| (i, PyArray1::from_slice(py, w)))
            .collect()
    }

    /// What this generation's evaluations share (creature, paths, checktime).
    fn context(&self) -> Context {
        Context::follow(&self.0)
    }

    fn tell(&mut self, index: usize, outcome: &Bound<'_, PyAny>) -> PyResult<bool> {
        tell_of(&mut self.0, index, outcome)
    }

    fn tell_batch(&mut self, indices: Vec<usize>, outcomes: &Outcomes) -> PyResult<bool> {
        let Outs::Follow(v) = &outcomes.0 else {
            return Err(value_error("outcomes: stage 1's, not stage 2's"));
        };
        if v.len() != indices.len() {
            return Err(value_error(format!(
                "outcomes: {} for {} indices",
                v.len(),
                indices.len()
            )));
        }
        self.0
            .tell(indices.into_iter().zip(v.iter().cloned()).collect())
            .map_err(value_error)
    }

    #[getter]
    fn done(&self) -> bool {
        Strategy::is_done(&self.0)
    }

    #[getter]
    fn generation(&self) -> u32 {
        Strategy::generation(&self.0)
    }

    #[getter]
    fn generations(&self) -> u32 {
        Strategy::generations(&self.0)
    }

    #[getter]
    fn evaluations(&self) -> u64 {
        self.0.total_evaluations
    }

    fn settings<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        loads(
            py,
            &serde_json::to_string(&self.0.settings).expect("serialises"),
        )
    }

    /// The best brain so far, `{genome, report, weights, generation}` (genome: the
    /// creature with that brain, as JSON), or None before a generation has ended.
    fn best<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        let (Some(c), Some(g)) = (&self.0.champion, self.0.champion_genotype()) else {
            return Ok(None);
        };
        let v = serde_json::json!({"report": c.report, "generation": c.generation});
        let d = loads(py, &v.to_string())?;
        d.set_item("genome", g.to_json())?;
        d.set_item("weights", PyArray1::from_slice(py, &c.weights))?;
        Ok(Some(d))
    }

    /// Every finished generation's `{generation, best, mean, survivors, heading_failures, blew_up, checktime}`.
    fn history<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        history_of(py, &self.0)
    }
}

#[pymodule]
fn _evoswim(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(version, m)?)?;
    m.add_function(wrap_pyfunction!(swim, m)?)?;
    m.add_function(wrap_pyfunction!(follow, m)?)?;
    m.add_function(wrap_pyfunction!(evaluate, m)?)?;
    m.add_class::<Evolution>()?;
    m.add_class::<Training>()?;
    m.add_class::<Context>()?;
    m.add_class::<Outcomes>()?;
    cli::register(m)?;
    Ok(())
}
