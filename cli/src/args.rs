//! The command line's flags, declared with clap: every flag known, every value
//! checked as it is parsed, and each problem one line naming the flag
//! ([`one_line`]) instead of clap's own error with its usage.
use clap::builder::{PossibleValuesParser, TypedValueParser};
use clap::error::{ContextKind, ContextValue, ErrorKind};
use clap::{Args, CommandFactory, FromArgMatches, Parser, Subcommand};
use sim_core::physics::integrator::Integrator;
use sim_core::physics::EngineKind;
use sim_core::tasks::swim::MAX_STEPS;
use sim_core::ga::{GENERATIONS_RANGE, POPULATION_RANGE};

pub type Fail = String;

/// The one-line reminder of the commands, for a missing or unknown command.
pub const USAGE: &str =
    "usage: evoswim <random|drag|swim|evolve|train|follow|mjcf|bench> [options]  (see README.md)";

#[derive(Parser)]
#[command(
    name = "evoswim",
    version,
    about = "Evolved swimming creatures: one JSON object on stdout, progress on stderr \
             (see README.md).",
    subcommand_required = true
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
    /// Print no progress on stderr.
    #[arg(long, global = true)]
    pub quiet: bool,
}

#[derive(Subcommand)]
pub enum Command {
    /// A random valid creature within the paper's Table 1.
    Random(RandomArgs),
    /// The drag force and torque on one capsule (equations 2 to 9), in its local frame.
    Drag(DragArgs),
    /// Straight swimming, brain off: distance, fitness and speed.
    Swim(SwimArgs),
    /// Stage 1: evolves straight swimmers; the champion's genome to --out.
    #[command(
        mut_arg("population", |a| a.help("Creatures a generation [default: 100]")),
        mut_arg("steps", |a| a.help("Steps of each evaluation [default: 500]")),
        mut_arg("out", |a| a.help("Where to write the champion's genome")),
        mut_arg("settings", |a| a.help("The stage's settings as JSON (the page's settings panel exports it); the flags given override it"))
    )]
    Evolve(EvolveArgs),
    /// Stage 2: trains a creature's brain to follow a path; the creature to --out.
    #[command(
        mut_arg("population", |a| a.help("Brains a generation [default: 200]")),
        mut_arg("steps", |a| a.help("Steps of each evaluation [default: 1000]")),
        mut_arg("out", |a| a.help("Where to write the trained creature")),
        mut_arg("settings", |a| a.help("The stage's settings as JSON (k1, k2, k3, drag_form, the GA's rates...); the flags given override it"))
    )]
    Train(TrainArgs),
    /// How well a creature, with its brain, follows a path.
    Follow(FollowArgs),
    /// The developed body as a MuJoCo model.
    Mjcf(MjcfArgs),
    /// Times whole runs of one creature, each in a fresh world.
    Bench(BenchArgs),
}

#[derive(Args)]
pub struct RandomArgs {
    /// The seed: the same seed, the same creature.
    #[arg(long, value_name = "N", value_parser = seed)]
    pub seed: u64,
    /// Where to write the genome.
    #[arg(long, value_name = "FILE")]
    pub out: String,
}

#[derive(Args)]
pub struct DragArgs {
    /// The capsule's radius (m).
    #[arg(long, value_name = "R", value_parser = real(1e-6, 1e3))]
    pub radius: f32,
    /// The length of its cylinder (m).
    #[arg(long, value_name = "L", value_parser = real(0.0, 1e3))]
    pub length: f32,
    /// Its velocity in its local frame (m/s).
    #[arg(long, value_name = "X,Y,Z", default_value = "0,0,0", value_parser = vec3(-1e4, 1e4))]
    pub velocity: [f32; 3],
    /// Its angular velocity in its local frame (rad/s).
    #[arg(long, value_name = "X,Y,Z", default_value = "0,0,0", value_parser = vec3(-1e4, 1e4))]
    pub angular: [f32; 3],
    /// The water's density (kg/m³).
    #[arg(long, value_name = "RHO", default_value_t = sim_core::creature::table1::WATER_DENSITY,
          value_parser = real(1e-6, 1e5))]
    pub density: f32,
    /// The hemisphere torque as the paper prints it, not the consistent form.
    #[arg(long)]
    pub printed: bool,
}

#[derive(Args)]
pub struct SwimArgs {
    /// The creature's genome.
    #[arg(long, value_name = "FILE")]
    pub creature: String,
    /// Steps of --dt to swim.
    #[arg(long, value_name = "N", default_value_t = 500, value_parser = whole(1, MAX_STEPS))]
    pub steps: u32,
    /// The step (s).
    #[arg(long, value_name = "SECONDS", default_value_t = 0.05, value_parser = real(1e-4, 0.2))]
    pub dt: f32,
    /// A CSV of the centre of mass, its velocity and the fitness, a line a step.
    #[arg(long, value_name = "FILE.csv")]
    pub trace: Option<String>,
    /// Every part's pose, a JSON line a step.
    #[arg(long, value_name = "FILE.jsonl")]
    pub poses: Option<String>,
    /// Equation 10's heading: the displacement over this long (s); 0 the last step's velocity.
    #[arg(long, value_name = "SECONDS",
          value_parser = real(0.0, sim_core::tasks::fitness::MAX_HEADING_WINDOW))]
    pub heading_window: Option<f32>,
    /// rapier's solver iterations (--engine rapier only) [default: 1].
    #[arg(long, value_name = "N", value_parser = whole(1, 64))]
    pub solver_iterations: Option<u32>,
    /// The engine that steps the body (rapier: the check of our own).
    #[arg(long, value_name = "ENGINE", default_value = "featherstone", value_parser = engine())]
    pub engine: EngineKind,
    /// The hemisphere torque as the paper prints it.
    #[arg(long)]
    pub printed: bool,
    #[command(flatten)]
    pub physics: PhysicsArgs,
}

/// The flags both stages' runs take: the GA's seed and size, the settings file
/// under them, the threads and the file the result goes to. Each stage words
/// the help of its own (`Command`'s `mut_arg`s).
#[derive(Args)]
pub struct RunArgs {
    /// The seed (or a "seed" in the --settings file).
    #[arg(long, value_name = "N", value_parser = seed)]
    pub seed: Option<u64>,
    /// Individuals a generation.
    #[arg(long, value_name = "N", value_parser = whole(POPULATION_RANGE[0], POPULATION_RANGE[1]))]
    pub population: Option<u32>,
    /// Generations [default: 100].
    #[arg(long, value_name = "N", value_parser = whole(GENERATIONS_RANGE[0], GENERATIONS_RANGE[1]))]
    pub generations: Option<u32>,
    /// Steps of each evaluation.
    #[arg(long, value_name = "N", value_parser = whole(1, MAX_STEPS))]
    pub steps: Option<u32>,
    /// Threads evaluating (never changes a result) [default: the cores].
    #[arg(long, value_name = "T", value_parser = whole(1, 256))]
    pub threads: Option<u32>,
    /// Where to write the result.
    #[arg(long, value_name = "FILE")]
    pub out: String,
    /// The stage's settings as JSON; the flags given override it.
    #[arg(long, value_name = "FILE")]
    pub settings: Option<String>,
}

#[derive(Args)]
pub struct EvolveArgs {
    #[command(flatten)]
    pub run: RunArgs,
    /// The step (s) [default: 0.05].
    #[arg(long, value_name = "SECONDS", value_parser = real(1e-4, 0.2))]
    pub dt: Option<f32>,
    /// Evolve a phase shift per controller (the paper's future work).
    #[arg(long)]
    pub phase_shift: bool,
    /// Do not stop hopeless runs at a quarter of the evaluation.
    #[arg(long)]
    pub no_cull: bool,
    #[command(flatten)]
    pub physics: PhysicsArgs,
}

#[derive(Args)]
pub struct TrainArgs {
    /// The creature whose brain is trained.
    #[arg(long, value_name = "FILE")]
    pub creature: String,
    /// The path to follow.
    #[arg(long, value_name = "FILE")]
    pub path: String,
    /// More training paths, comma-separated: each brain is scored on all of them.
    #[arg(long, value_name = "FILE,...")]
    pub also_paths: Option<String>,
    #[command(flatten)]
    pub run: RunArgs,
    /// Hidden nodes as a multiple of the inputs [default: 1].
    #[arg(long, value_name = "F", value_parser = real(1.0, 2.0))]
    pub hidden_factor: Option<f32>,
    #[command(flatten)]
    pub physics: PhysicsArgs,
}

#[derive(Args)]
pub struct FollowArgs {
    /// The creature (with its brain, if it has one).
    #[arg(long, value_name = "FILE")]
    pub creature: String,
    /// The path to follow.
    #[arg(long, value_name = "FILE")]
    pub path: String,
    /// Steps to swim [default: enough for the whole path at the creature's straight speed].
    #[arg(long, value_name = "N", value_parser = whole(1, MAX_STEPS))]
    pub steps: Option<u32>,
    /// A CSV of the centre of mass and the target, a line a step.
    #[arg(long, value_name = "FILE.csv")]
    pub trace: Option<String>,
    #[command(flatten)]
    pub physics: PhysicsArgs,
}

#[derive(Args)]
pub struct MjcfArgs {
    /// The creature's genome.
    #[arg(long, value_name = "FILE")]
    pub creature: String,
    /// Where to write the XML (then a JSON summary on stdout); without it, the XML on stdout.
    #[arg(long, value_name = "FILE.xml")]
    pub out: Option<String>,
    /// The step (s); MuJoCo's timestep is its physics step.
    #[arg(long, value_name = "SECONDS", default_value_t = 0.05, value_parser = real(1e-4, 0.2))]
    pub dt: f32,
    #[command(flatten)]
    pub physics: PhysicsArgs,
}

#[derive(Args)]
pub struct BenchArgs {
    /// The creature to time.
    #[arg(
        long,
        value_name = "FILE",
        default_value = "public/creatures/reference.json"
    )]
    pub creature: String,
    /// Timed runs, after one warm-up run.
    #[arg(long, value_name = "N", default_value_t = 20, value_parser = whole(1, 100_000))]
    pub evals: u32,
    /// Steps of each run.
    #[arg(long, value_name = "N", default_value_t = 500, value_parser = whole(1, MAX_STEPS))]
    pub steps: u32,
    /// Threads running them.
    #[arg(long, value_name = "T", default_value_t = 1, value_parser = whole(1, 256))]
    pub threads: u32,
    /// The engine that steps the body.
    #[arg(long, value_name = "ENGINE", default_value = "featherstone", value_parser = engine())]
    pub engine: EngineKind,
    #[command(flatten)]
    pub physics: PhysicsArgs,
}

/// The physics flags every simulating command takes, over the settings file's
/// physics or the defaults.
#[derive(Args)]
pub struct PhysicsArgs {
    /// The integrator [default: adaptive].
    #[arg(long, value_name = "SCHEME", value_parser = integrator())]
    pub physics: Option<Integrator>,
    /// K equal physics steps under each step (50 is the reference).
    #[arg(long, value_name = "K", value_parser = whole(1, 1000))]
    pub substeps: Option<u32>,
    /// The muscles' maximum stress (Pa).
    #[arg(long, value_name = "PA", value_parser = real_in(sim_core::physics::mass::MUSCLE_STRESS_RANGE))]
    pub muscle_stress: Option<f32>,
    /// The muscles' time constant (s).
    #[arg(long, value_name = "SECONDS", value_parser = real_in(sim_core::physics::mass::MUSCLE_TIME_RANGE))]
    pub muscle_time: Option<f32>,
}

/// The command line, or clap's error (help and version among them).
pub fn parse<I: IntoIterator<Item = std::ffi::OsString>>(raw: I) -> Result<Cli, clap::Error> {
    let matches = command().try_get_matches_from(raw)?;
    Cli::from_arg_matches(&matches)
}

/// The parser with the rules of every flag: a value may start with `-` (`--velocity
/// -1,0,0`, `--seed -1` refused by its range rather than taken for a flag), and a
/// switch given twice is still one switch.
fn command() -> clap::Command {
    fn rules(cmd: clap::Command) -> clap::Command {
        cmd.mut_args(|a| {
            if a.get_action().takes_values() {
                a.allow_hyphen_values(true)
            } else {
                let id = a.get_id().clone();
                a.overrides_with(id)
            }
        })
        .mut_subcommands(rules)
    }
    rules(Cli::command())
}

/// One line for clap's error (after `error: `), naming the flag: how it was said
/// before clap parsed the flags, so scripts that read the message keep working.
pub fn one_line(e: &clap::Error) -> String {
    let text = |kind| match e.get(kind) {
        Some(ContextValue::String(s)) => s.clone(),
        Some(ContextValue::Strings(v)) => v.first().cloned().unwrap_or_default(),
        _ => String::new(),
    };
    // "--steps <N>" -> "--steps".
    let flag = || {
        let a = text(ContextKind::InvalidArg);
        a.split(' ').next().unwrap_or_default().to_string()
    };
    match e.kind() {
        ErrorKind::ValueValidation => {
            let why = std::error::Error::source(e).map_or(String::new(), |s| s.to_string());
            format!("{}: {why}", flag())
        }
        ErrorKind::InvalidValue if text(ContextKind::InvalidValue).is_empty() => {
            format!("{}: needs a value", flag())
        }
        ErrorKind::InvalidValue => {
            let valid = match e.get(ContextKind::ValidValue) {
                Some(ContextValue::Strings(v)) => v.clone(),
                _ => Vec::new(),
            };
            format!(
                "{} must be {}, not {:?}",
                flag(),
                one_of(&valid),
                text(ContextKind::InvalidValue)
            )
        }
        ErrorKind::UnknownArgument => {
            let a = text(ContextKind::InvalidArg);
            if a.starts_with('-') {
                format!("{a}: unknown option")
            } else {
                format!("{a}: unexpected argument")
            }
        }
        ErrorKind::TooManyValues => format!(
            "{}: takes no value, not {:?}",
            flag(),
            text(ContextKind::InvalidValue)
        ),
        // No two flags conflict: this is one given twice.
        ErrorKind::ArgumentConflict => format!("{}: given twice", flag()),
        ErrorKind::MissingRequiredArgument => format!("{}: required", flag()),
        ErrorKind::InvalidSubcommand => format!(
            "{}: unknown command; {USAGE}",
            text(ContextKind::InvalidSubcommand)
        ),
        ErrorKind::MissingSubcommand | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => {
            USAGE.to_string()
        }
        _ => {
            let all = e.render().to_string();
            let first = all.lines().next().unwrap_or_default();
            first.strip_prefix("error: ").unwrap_or(first).to_string()
        }
    }
}

/// "a", "a or b", "a, b or c".
fn one_of(names: &[String]) -> String {
    match names {
        [] => String::new(),
        [one] => one.clone(),
        [init @ .., last] => format!("{} or {last}", init.join(", ")),
    }
}

/// A whole number in `[lo, hi]`.
fn whole(lo: u32, hi: u32) -> impl Fn(&str) -> Result<u32, Fail> + Clone + Send + Sync + 'static {
    move |v| {
        let x = seed(v)?;
        if x < lo as u64 || x > hi as u64 {
            return Err(format!("{x} is out of range [{lo}, {hi}]"));
        }
        Ok(x as u32)
    }
}

/// A whole number >= 0, as `--seed` takes.
fn seed(v: &str) -> Result<u64, Fail> {
    v.parse::<u64>()
        .map_err(|_| format!("{v:?} is not a whole number >= 0"))
}

/// A finite number in `[lo, hi]`.
fn real(lo: f32, hi: f32) -> impl Fn(&str) -> Result<f32, Fail> + Clone + Send + Sync + 'static {
    move |v| parse_f32(v, lo, hi)
}

fn real_in(
    (lo, hi): (f32, f32),
) -> impl Fn(&str) -> Result<f32, Fail> + Clone + Send + Sync + 'static {
    real(lo, hi)
}

/// Three finite numbers `X,Y,Z`, each in `[lo, hi]`.
fn vec3(
    lo: f32,
    hi: f32,
) -> impl Fn(&str) -> Result<[f32; 3], Fail> + Clone + Send + Sync + 'static {
    move |v| {
        let parts: Vec<&str> = v.split(',').collect();
        if parts.len() != 3 {
            return Err(format!("{v:?} is not three numbers X,Y,Z"));
        }
        let mut out = [0.0; 3];
        for (k, p) in parts.iter().enumerate() {
            out[k] = parse_f32(p.trim(), lo, hi)?;
        }
        Ok(out)
    }
}

fn parse_f32(v: &str, lo: f32, hi: f32) -> Result<f32, Fail> {
    let x: f32 = v.parse().map_err(|_| format!("{v:?} is not a number"))?;
    if !x.is_finite() {
        return Err(format!("{v} is not finite"));
    }
    if x < lo || x > hi {
        return Err(format!("{x} is out of range [{lo}, {hi}]"));
    }
    Ok(x)
}

/// `--physics adaptive|rosenbrock|fixed|paper`.
fn integrator() -> impl TypedValueParser<Value = Integrator> {
    let all = [
        Integrator::Adaptive,
        Integrator::Rosenbrock,
        Integrator::Fixed,
        Integrator::Paper,
    ];
    PossibleValuesParser::new(all.map(Integrator::name))
        .map(|name| Integrator::from_name(&name).expect("one of the names listed"))
}

/// `--engine featherstone|rapier` (see `sim_core::physics`).
fn engine() -> impl TypedValueParser<Value = EngineKind> {
    let all = [EngineKind::Featherstone, EngineKind::Rapier];
    PossibleValuesParser::new(all.map(EngineKind::name))
        .map(|name| EngineKind::from_name(&name).expect("one of the names listed"))
}

/// Reads a settings file (`evolve --settings`, `train --settings`): JSON of the
/// command's settings, missing fields taking the paper's values. Returns the
/// settings and the names of the fields the file gave. Errors name the file and
/// the field, in one line.
pub fn settings_file<T: serde::de::DeserializeOwned>(path: &str) -> Result<(T, Vec<String>), Fail> {
    let text = crate::files::read_text_file(std::path::Path::new(path))
        .map_err(|e| format!("{path}: {e}"))?;
    // Settings are named fields: an array (which serde would read by position) or
    // any other JSON value is refused before it is read as settings.
    let value: serde_json::Value =
        sim_core::error::parse_json(&text).map_err(|e| format!("{path}: {e}"))?;
    let given = match &value {
        serde_json::Value::Object(m) => m.keys().cloned().collect(),
        other => {
            let kind = match other {
                serde_json::Value::Array(_) => "an array",
                serde_json::Value::String(_) => "a string",
                serde_json::Value::Number(_) => "a number",
                serde_json::Value::Bool(_) => "a boolean",
                _ => "null",
            };
            return Err(format!(
                "{path}: must be a JSON object of settings fields, not {kind}"
            ));
        }
    };
    let settings: T = sim_core::error::parse_json(&text).map_err(|e| format!("{path}: {e}"))?;
    Ok((settings, given))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_flags_are_declared_consistently() {
        command().debug_assert();
    }

    fn error(args: &[&str]) -> String {
        let raw = std::iter::once("evoswim")
            .chain(args.iter().copied())
            .map(Into::into);
        match parse(raw) {
            Ok(_) => panic!("{args:?} parsed"),
            Err(e) => one_line(&e),
        }
    }

    #[test]
    fn clap_errors_become_one_line_naming_the_flag() {
        let c = ["swim", "--creature", "c.json"];
        let with = |more: &[&'static str]| [&c[..], more].concat();
        for (args, line) in [
            (
                with(&["--steps", "0"]),
                "--steps: 0 is out of range [1, 1000000]",
            ),
            (
                with(&["--steps", "-5"]),
                "--steps: \"-5\" is not a whole number >= 0",
            ),
            (with(&["--dt", "NaN"]), "--dt: NaN is not finite"),
            (
                with(&["--steps", "5", "--steps", "6"]),
                "--steps: given twice",
            ),
            (with(&["--wat"]), "--wat: unknown option"),
            (with(&["extra"]), "extra: unexpected argument"),
            (
                with(&["--physics", "exact"]),
                "--physics must be adaptive, rosenbrock, fixed or paper, not \"exact\"",
            ),
            (
                with(&["--engine", "x"]),
                "--engine must be featherstone or rapier, not \"x\"",
            ),
            (vec!["swim", "--creature"], "--creature: needs a value"),
            (vec!["swim"], "--creature: required"),
            (vec!["fly"], &format!("fly: unknown command; {USAGE}")),
            (vec![], USAGE),
        ] {
            assert_eq!(error(&args), line, "{args:?}");
        }
    }

    #[test]
    fn values_may_start_with_a_hyphen_and_switches_repeat() {
        let raw = [
            "evoswim",
            "drag",
            "--radius",
            "0.1",
            "--length",
            "1",
            "--velocity",
            "-1,0,2",
        ];
        let Command::Drag(d) = parse(raw.map(Into::into)).unwrap().command else {
            panic!("not drag")
        };
        assert_eq!(d.velocity, [-1.0, 0.0, 2.0]);
        let raw = [
            "evoswim", "random", "--seed", "1", "--out", "x", "--quiet", "--quiet",
        ];
        assert!(parse(raw.map(Into::into)).unwrap().quiet);
    }
}
