//! Does a creature swim the same at dt 0.05 as at finer steps? Distance and mean
//! kinetic energy under several world settings: `cargo run --release --example dt_transfer -- FILE`.
use sim_core::creature::genotype::Genotype;
use sim_core::physics::world::{Swimmer, WorldSettings};
fn main() {
    let path = std::env::args().nth(1).unwrap();
    let g = Genotype::from_json(&std::fs::read_to_string(&path).unwrap()).unwrap();
    let base = WorldSettings::default();
    let cases: Vec<(&str, WorldSettings)> = vec![
        ("default dt .05", base.clone()),
        (
            "dt .01",
            WorldSettings {
                dt: 0.01,
                ..base.clone()
            },
        ),
        (
            "dt .025",
            WorldSettings {
                dt: 0.025,
                ..base.clone()
            },
        ),
        (
            "iters 4",
            WorldSettings {
                solver_iterations: 4,
                ..base.clone()
            },
        ),
        (
            "no momentum fix",
            WorldSettings {
                conserve_momentum: false,
                ..base.clone()
            },
        ),
        (
            "no momentum fix dt .01",
            WorldSettings {
                conserve_momentum: false,
                dt: 0.01,
                ..base.clone()
            },
        ),
        (
            "virtual 0.2",
            WorldSettings {
                virtual_link_mass: 0.2,
                ..base.clone()
            },
        ),
        (
            "no limits",
            WorldSettings {
                joint_limits: false,
                ..base.clone()
            },
        ),
        (
            "no limits dt .01",
            WorldSettings {
                joint_limits: false,
                dt: 0.01,
                ..base.clone()
            },
        ),
        (
            "rapier",
            WorldSettings {
                engine: sim_core::physics::EngineKind::Rapier,
                ..base.clone()
            },
        ),
        (
            "rapier dt .01",
            WorldSettings {
                engine: sim_core::physics::EngineKind::Rapier,
                dt: 0.01,
                ..base.clone()
            },
        ),
    ];
    for (name, ws) in cases {
        let mut s = Swimmer::new(&g, &ws);
        let n = (25.0 / ws.dt) as usize;
        let mut e = 0.0f64;
        for _ in 0..n {
            if let Err(b) = s.step() {
                println!("   blew at {}: {}", b.step, b.reason);
                break;
            }
            e += s.kinetic_energy() as f64;
        }
        let d = s.straight_fitness().distance(s.com());
        println!(
            "{name:28}: distance {d:6.2} m, mean KE {:8.0} J",
            e / n as f64
        );
    }
}
