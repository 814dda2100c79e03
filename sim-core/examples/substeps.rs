//! How many physics steps a step takes with parts of the model turned off (what
//! makes a creature stiff): `cargo run --release --example substeps -- FILE...`
use sim_core::files::read_text_file;
use sim_core::genotype::Genotype;
use sim_core::world::{Swimmer, WorldSettings};

fn main() {
    for path in std::env::args().skip(1) {
        let g = Genotype::from_json(&read_text_file(std::path::Path::new(&path)).unwrap()).unwrap();
        let tol: f32 = std::env::var("TOL")
            .ok()
            .and_then(|t| t.parse().ok())
            .unwrap_or(sim_core::physics::integrator::TOLERANCE);
        let base = WorldSettings {
            tolerance: tol,
            ..WorldSettings::default()
        };
        let cases = [
            ("all", base.clone()),
            (
                "no contacts",
                WorldSettings {
                    contacts: false,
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
            (
                "vlm 0.1",
                WorldSettings {
                    virtual_link_mass: 0.1,
                    ..base.clone()
                },
            ),
            (
                "slow muscle",
                WorldSettings {
                    muscle: sim_core::mass::Muscle {
                        time_constant: 0.04,
                        ..Default::default()
                    },
                    ..base.clone()
                },
            ),
        ];
        let mut line = format!("{:28}", path.rsplit('/').next().unwrap());
        for (name, ws) in cases {
            let mut s = Swimmer::new(&g, &ws);
            for _ in 0..500 {
                if s.step().is_err() {
                    break;
                }
            }
            let d = s.straight_fitness().distance(s.com());
            line += &format!(
                " {name}: {:.1} ({d:.3})",
                s.physics_steps() as f64 / s.steps_done().max(1) as f64
            );
        }
        println!("{line}");
    }
}
