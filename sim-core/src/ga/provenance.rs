//! The record a bred creature carries of how it was made: a genome file's
//! `provenance`, written here once for the command line and the page. Stage 1's
//! names the command (or the page) that made it, the engine, the seed, the
//! settings and the champion's figures; stage 2 keeps the creature's record and
//! adds its own under `stage2`, with the path it was trained on.
use crate::creature::genotype::Genotype;
use crate::ga::stage1::Stage1;
use crate::ga::stage2::Stage2;
use crate::physics::EngineKind;
use serde_json::{json, Value};

/// Stage 1's champion with its record; `made_by` is the command that made it
/// (or "evoswim page, stage 1"). None before a generation has ended.
pub fn stage1_champion(run: &Stage1, made_by: &str) -> Option<Genotype> {
    let c = run.champion.as_ref()?;
    let mut g = c.genotype.clone();
    g.provenance = Some(json!({
        "made_by": made_by,
        "engine": EngineKind::default().name(),
        "seed": run.settings.seed,
        "settings": run.settings,
        "fitness": c.evaluation.fitness,
        "distance": c.evaluation.distance,
        "generation": c.generation,
    }));
    Some(g)
}

/// Where a stage-2 run's paths came from, for its record: the training path's
/// file and the `--also-paths` list as given.
pub struct TrainedOn<'a> {
    pub path: &'a str,
    pub also_paths: Option<&'a str>,
}

/// Stage 2's champion (the creature with its best brain) with its record: the
/// creature's own record (`prior`, an empty one if it had none) and, under
/// `stage2`, the command, the engine, the paths, the settings, the champion's
/// fitness and generation, and the placement. None before a generation has ended.
pub fn stage2_champion(run: &Stage2, prior: Option<&Value>, made_by: &str, on: TrainedOn) -> Option<Genotype> {
    let c = run.champion.as_ref()?;
    let mut g = run.champion_genotype()?;
    let mut provenance = prior.cloned().unwrap_or_else(|| json!({}));
    provenance["stage2"] = json!({
        "made_by": made_by,
        "engine": EngineKind::default().name(),
        "path": on.path,
        "also_paths": on.also_paths,
        "settings": run.settings,
        "fitness": c.report.fitness,
        "generation": c.generation,
        "placement": run.placement,
    });
    g.provenance = Some(provenance);
    Some(g)
}
