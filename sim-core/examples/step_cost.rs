//! Where a step's time goes: the reference creature's cost per step with parts of
//! the step switched off (`cargo run --release --example step_cost`).
use sim_core::creature::genotype::Genotype;
use sim_core::physics::world::{Swimmer, WorldSettings};
use std::time::Instant;

fn main() {
    let path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "public/creatures/reference.json".into());
    let g = Genotype::from_json(&std::fs::read_to_string(&path).unwrap()).unwrap();
    let base = WorldSettings::default();
    let cases = [
        ("default", base.clone()),
        (
            "no momentum fix",
            WorldSettings {
                conserve_momentum: false,
                ..base.clone()
            },
        ),
        (
            "no joint limits",
            WorldSettings {
                joint_limits: false,
                ..base.clone()
            },
        ),
        (
            "no water",
            WorldSettings {
                water: false,
                ..base.clone()
            },
        ),
        (
            "no motors",
            WorldSettings {
                motors: false,
                ..base.clone()
            },
        ),
    ];
    for (name, ws) in cases {
        let run = || {
            let mut s = Swimmer::new(&g, &ws);
            for _ in 0..500 {
                let _ = s.step();
            }
        };
        run();
        let t = Instant::now();
        for _ in 0..20 {
            run();
        }
        println!(
            "{name:18} {:6.1} us a step",
            t.elapsed().as_secs_f64() * 1e6 / 10_000.0
        );
    }
}
