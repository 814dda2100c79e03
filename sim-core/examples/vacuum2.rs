use sim_core::genotype::*;
use sim_core::random::random_genotype;
use sim_core::world::{Swimmer, WorldSettings};
fn chain(n: u32, dofs: usize, phi: f32) -> Genotype {
    let mut g = random_genotype(0);
    g.nodes = vec![NodeGene { length: 0.5, radius: 0.12, recursion_limit: n, dofs: (0..dofs).map(|k| DofGene { min: -0.6, max: 0.6, controller: ControllerGene { points: vec![1.0, -1.0 * (k as f32 - 0.5)], phase: 0.0 } }).collect() }];
    g.edges = vec![EdgeGene { from: 0, to: 0, l_percent: 1.0, theta: 0.0, phi, delta: 0.0, length_scale: 1.0, radius_scale: 1.0 }];
    g
}
fn main() {
    for dt in [0.05f32, 0.01] {
    for (name, g) in [("chain5 1dof", chain(5,1,0.0)), ("chain5 1dof bent", chain(5,1,0.8)), ("chain5 2dof", chain(5,2,0.3)), ("chain5 3dof", chain(5,3,0.3)), ("rand3", random_genotype(3))] {
        let ws = WorldSettings { water: false, dt, ..Default::default() };
        let mut s = Swimmer::new(&g, &ws);
        let start = s.com();
        let mut maxe: f32 = 0.0;
        let mut res = String::from("ok");
        let n = (25.0 / dt) as usize;
        for _ in 0..n { if let Err(b) = s.step() { res = format!("blew at {}: {}", b.step, b.reason); break; } maxe = maxe.max(s.kinetic_energy()); }
        println!("dt {dt} {name}: drift {:.2e} maxKE {:.1} {}", s.com().distance(start), maxe, res);
    }}
}
