//! Measures how rapier's solver iterations (substeps) change cost, joint gap and swimming
//! over 40 random creatures: `cargo run --release --example solver_iterations`.
use sim_core::creature::random::random_genotype;
use sim_core::physics::world::{Swimmer, WorldSettings};
use std::time::Instant;
fn main() {
    for iters in [1usize, 2, 4, 8] {
        let mut total_steps = 0u64;
        let mut blow = 0;
        let mut gap = 0.0f32;
        let mut dist = Vec::new();
        let t0 = Instant::now();
        let mut parts = 0;
        for seed in 0..40u64 {
            let g = random_genotype(seed);
            let ws = WorldSettings {
                solver_iterations: iters,
                joint_limits: std::env::var("LIMITS").is_ok(),
                ..Default::default()
            };
            let mut s = Swimmer::new(&g, &ws);
            parts += s.body_parts();
            for _ in 0..500 {
                if s.step().is_err() {
                    blow += 1;
                    break;
                }
                gap = gap.max(s.max_joint_gap());
                total_steps += 1;
            }
            dist.push(s.straight_fitness().distance(s.com()));
        }
        let us = t0.elapsed().as_secs_f64() * 1e6 / total_steps as f64;
        dist.sort_by(f64::total_cmp);
        println!("iters {iters}: {us:.1} us/step (mean parts {:.1}), blowups {blow}, max gap {gap:.2e}, median dist {:.3} max {:.3}", parts as f64/40.0, dist[20], dist[39]);
    }
}
