use sim_core::random::random_genotype;
use sim_core::world::{Swimmer, WorldSettings};
fn main() {
    for iters in [1usize, 2, 4] {
    for seed in 0..10u64 {
        let g = random_genotype(seed);
        let ws = WorldSettings { water: false, solver_iterations: iters, ..Default::default() };
        let mut s = Swimmer::new(&g, &ws);
        let start = s.com();
        let mut maxe: f32 = 0.0;
        let mut res = String::from("ok");
        for _ in 0..500 { if let Err(b) = s.step() { res = format!("blew at {}: {}", b.step, b.reason); break; } maxe = maxe.max(s.kinetic_energy()); }
        println!("iters {iters} seed {seed}: parts {} dofs {} drift {:.2e} maxKE {:.1} {}", s.body_parts(), s.phenotype().dofs(), s.com().distance(start), maxe, res);
    }}
}
