//! The page's TypeScript view of the core's settings: generates
//! `web/src/shared/core-types.ts` from the Rust types (ts-rs, sim-core's `ts`
//! feature) and the core's defaults and caps, and fails if the committed file is
//! not what the Rust gives, so the two cannot drift. With `EVOSWIM_WRITE_TS=1`
//! (`npm run types`) it writes the file instead.
use sim_core::physics::drag::DragForm;
use sim_core::ga::mutation::MutationRates;
use sim_core::ga::stage1::EvolveSettings;
use sim_core::ga::stage2::{TrainSettings, K_MAX};
use sim_core::creature::gene_ranges::GenerationRanges;
use sim_core::physics::mass::{Muscle, MUSCLE_STRESS_RANGE, MUSCLE_TIME_RANGE};
use sim_core::physics::integrator::Integrator;
use sim_core::physics::world::PhysicsSettings;
use std::path::PathBuf;
use ts_rs::{Config, TS};

const REGENERATE: &str = "npm run types";

fn target() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../web/src/shared/core-types.ts")
}

/// `export type Name = ...;` with its doc comment.
fn decl<T: TS>(cfg: &Config) -> String {
    format!("{}export {}\n", T::docs().unwrap_or_default(), T::decl(cfg))
}

/// `export const NAME: Type = <JSON>;` with a doc comment: the JSON of `value`,
/// its fields in the Rust order, one a line, each `[min, max]` on one.
fn constant(doc: &str, name: &str, ty: &str, value: &impl serde::Serialize) -> String {
    let pretty = serde_json::to_string_pretty(value).expect("constants serialise");
    let mut json = String::with_capacity(pretty.len());
    let mut in_array = false;
    for c in pretty.chars() {
        match c {
            '[' => in_array = true,
            ']' => in_array = false,
            _ if in_array && c.is_whitespace() => continue,
            ',' if in_array => {
                json.push_str(", ");
                continue;
            }
            _ => {}
        }
        json.push(c);
    }
    format!("/** {doc} */\nexport const {name}: {ty} = {json};\n")
}

fn generate() -> String {
    // u64 (the seed) as `number`: the page sends the JSON number, as the CLI reads it.
    let cfg = Config::new().with_large_int("number");
    let mut out = String::from(
        "// Generated: do not edit. The TypeScript of sim-core's settings types\n\
         // (EvolveSettings, TrainSettings, PhysicsSettings, Integrator, Muscle,\n\
         // MutationRates, GenerationRanges, DragForm), written by ts-rs from the Rust,\n\
         // and the core's defaults and caps, from sim-core/tests/ts_types.rs.\n\
         // Regenerate with `npm run types` (EVOSWIM_WRITE_TS=1 cargo test -p sim-core --test ts_types);\n\
         // `cargo test` fails while this file is not what the Rust gives.\n\
         // These are the core's full values (what it writes); what the page sends may\n\
         // leave out any field with a default (`shared/protocol.ts`).\n\n",
    );
    for d in [
        decl::<EvolveSettings>(&cfg),
        decl::<TrainSettings>(&cfg),
        decl::<PhysicsSettings>(&cfg),
        decl::<Integrator>(&cfg),
        decl::<Muscle>(&cfg),
        decl::<MutationRates>(&cfg),
        decl::<GenerationRanges>(&cfg),
        decl::<DragForm>(&cfg),
    ] {
        out.push_str(&d);
        out.push('\n');
    }
    for c in [
        constant(
            "`EvolveSettings::default()`: the paper's stage-1 values.",
            "EVOLVE_DEFAULTS",
            "EvolveSettings",
            &EvolveSettings::default(),
        ),
        constant(
            "`TrainSettings::default()`: the paper's stage-2 values.",
            "TRAIN_DEFAULTS",
            "TrainSettings",
            &TrainSettings::default(),
        ),
        constant(
            "`GenerationRanges::CAPS`: the hard cap of each range (what `ranges` must lie within).",
            "RANGE_CAPS",
            "GenerationRanges",
            &GenerationRanges::CAPS,
        ),
        constant(
            "`mass::MUSCLE_STRESS_RANGE`: the muscle's peak stress the core accepts (Pa).",
            "MUSCLE_STRESS_RANGE",
            "[number, number]",
            &MUSCLE_STRESS_RANGE,
        ),
        constant(
            "`mass::MUSCLE_TIME_RANGE`: the muscle's time constant the core accepts (s).",
            "MUSCLE_TIME_RANGE",
            "[number, number]",
            &MUSCLE_TIME_RANGE,
        ),
        constant(
            "`fitness::MAX_HEADING_WINDOW`: the longest heading window of equation 10 (s).",
            "MAX_HEADING_WINDOW",
            "number",
            &sim_core::tasks::fitness::MAX_HEADING_WINDOW,
        ),
        constant(
            "`stage2::K_MAX`: the largest of equation 11's weights k1, k2, k3.",
            "K_MAX",
            "number",
            &K_MAX,
        ),
        constant(
            "`ga::POPULATION_RANGE`: the population a run may have.",
            "POPULATION_RANGE",
            "[number, number]",
            &sim_core::ga::POPULATION_RANGE,
        ),
        constant(
            "`ga::GENERATIONS_RANGE`: the generations a run may have.",
            "GENERATIONS_RANGE",
            "[number, number]",
            &sim_core::ga::GENERATIONS_RANGE,
        ),
        constant(
            "`swim::MAX_STEPS`: the most steps of one run.",
            "MAX_STEPS",
            "number",
            &sim_core::tasks::swim::MAX_STEPS,
        ),
        constant(
            "`world::DT`: the paper's step (s), of the controllers, the brain, the fitness and the files.",
            "DT",
            "number",
            &sim_core::physics::world::DT,
        ),
        constant(
            "`inspect::OVERLAY_HEADER`: floats before the parts in an overlay buffer (web/src/shared/overlay.ts reads it).",
            "OVERLAY_HEADER",
            "number",
            &sim_core::outputs::inspect::OVERLAY_HEADER,
        ),
        constant(
            "`inspect::PART_FLOATS`: floats per body part in an overlay buffer.",
            "PART_FLOATS",
            "number",
            &sim_core::outputs::inspect::PART_FLOATS,
        ),
        constant(
            "`inspect::DOF_FLOATS`: floats per DOF in an overlay buffer.",
            "DOF_FLOATS",
            "number",
            &sim_core::outputs::inspect::DOF_FLOATS,
        ),
    ] {
        out.push_str(&c);
        out.push('\n');
    }
    out.pop();
    out
}

#[test]
fn core_types_ts_is_current() {
    let text = generate();
    let path = target();
    if std::env::var_os("EVOSWIM_WRITE_TS").is_some_and(|v| v == "1") {
        std::fs::write(&path, &text).expect("write web/src/shared/core-types.ts");
        return;
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        committed == text,
        "web/src/shared/core-types.ts is not what sim-core's types give: run `{REGENERATE}`"
    );
}
