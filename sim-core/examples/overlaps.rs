//! Which parts of a creature overlap at birth and after a swim:
//! `cargo run --release --example overlaps -- FILE...`
use sim_core::creature::genotype::Genotype;
use sim_core::physics::contact::overlap;
use sim_core::physics::world::{Swimmer, WorldSettings};

fn main() {
    for path in std::env::args().skip(1) {
        let g = Genotype::from_json(&std::fs::read_to_string(&path).unwrap()).unwrap();
        let mut s = Swimmer::new(&g, &WorldSettings::default());
        let parents: Vec<Option<usize>> = s.phenotype().parts.iter().map(|p| p.parent).collect();
        let show = |s: &Swimmer, when: &str| {
            let c = s.capsules();
            for a in 0..c.len() {
                for b in (a + 1)..c.len() {
                    if parents[a] == Some(b) || parents[b] == Some(a) {
                        continue;
                    }
                    if let Some((d, _, _)) = overlap(&c[a], &c[b]) {
                        println!("{path} {when}: parts {a} (parent {:?}) and {b} (parent {:?}) overlap {d:.3} m", parents[a], parents[b]);
                    }
                }
            }
        };
        show(&s, "birth");
        for _ in 0..200 {
            if s.step().is_err() {
                break;
            }
        }
        show(&s, "after 10 s");
    }
}
