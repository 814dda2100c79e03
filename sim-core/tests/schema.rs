//! The shipped JSON Schema states the same ranges as the Rust validation, and the
//! shipped creatures validate.
use sim_core::creature::genotype::Genotype;
use sim_core::creature::table1::*;

fn schema() -> serde_json::Value {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../public/schema/genome.schema.json"
    ))
    .unwrap();
    serde_json::from_str(&text).unwrap()
}

fn bounds(v: &serde_json::Value) -> (f64, f64) {
    (
        v["minimum"].as_f64().unwrap(),
        v["maximum"].as_f64().unwrap(),
    )
}

fn same(a: (f64, f64), b: (f32, f32)) {
    assert_eq!((a.0 as f32, a.1 as f32), b);
}

#[test]
fn schema_ranges_match_the_validation() {
    let s = schema();
    let d = &s["$defs"];
    same(bounds(&s["properties"]["cycle_duration"]), CYCLE_DURATION);
    same(bounds(&d["node"]["properties"]["length"]), LENGTH);
    same(bounds(&d["node"]["properties"]["radius"]), RADIUS);
    same(bounds(&d["dof"]["properties"]["min"]), DOF_LIMIT);
    same(bounds(&d["edge"]["properties"]["phi"]), ANGLE);
    same(bounds(&d["edge"]["properties"]["length_scale"]), SCALE);
    same(bounds(&d["controller"]["properties"]["phase"]), PHASE);
    let r = bounds(&d["node"]["properties"]["recursion_limit"]);
    assert_eq!((r.0 as u32, r.1 as u32), RECURSION_LIMIT);
    let pts = &d["controller"]["properties"]["points"];
    assert_eq!(pts["minItems"].as_u64().unwrap() as usize, CONTROL_POINTS.0);
    assert_eq!(pts["maxItems"].as_u64().unwrap() as usize, CONTROL_POINTS.1);
    let dofs = &d["node"]["properties"]["dofs"];
    assert_eq!(dofs["maxItems"].as_u64().unwrap() as usize, DOFS.1);
    assert_eq!(
        s["properties"]["nodes"]["maxItems"].as_u64().unwrap() as usize,
        MAX_NODES
    );
    assert_eq!(
        s["properties"]["edges"]["maxItems"].as_u64().unwrap() as usize,
        MAX_EDGES
    );
}

#[test]
fn shipped_creatures_validate() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../public/creatures");
    let mut n = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let p = entry.unwrap().path();
        if p.extension().is_some_and(|e| e == "json") {
            let text = std::fs::read_to_string(&p).unwrap();
            Genotype::from_json(&text).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
            n += 1;
        }
    }
    assert!(n >= 1);
}
