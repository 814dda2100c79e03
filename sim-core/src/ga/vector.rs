//! Operators on the brain's weight vector (stage 2): crossover at 1 to 4 points
//! (section 8) and Gaussian mutation. Each takes the RNG it uses.
use crate::rng::Rng;

/// Child of `a` and `b` swapping source at 1 to `max_points` random cut points.
pub fn crossover_points(a: &[f32], b: &[f32], max_points: usize, rng: &mut Rng) -> Vec<f32> {
    debug_assert_eq!(a.len(), b.len());
    let n = a.len();
    if n < 2 {
        return a.to_vec();
    }
    let k = rng.range_usize(1, max_points.clamp(1, n - 1));
    let mut cuts: Vec<usize> = (0..k).map(|_| rng.range_usize(1, n - 1)).collect();
    cuts.sort_unstable();
    let mut child = Vec::with_capacity(n);
    let mut from_a = true;
    let mut next = 0;
    for i in 0..n {
        while next < cuts.len() && cuts[next] == i {
            from_a = !from_a;
            next += 1;
        }
        child.push(if from_a { a[i] } else { b[i] });
    }
    child
}

/// Adds N(0, sigma) to each weight with probability `expected / len`, clamped to `limit`.
pub fn mutate_weights(w: &mut [f32], expected: f32, sigma: f32, limit: f32, rng: &mut Rng) {
    let p = (expected / w.len().max(1) as f32).min(1.0);
    for x in w.iter_mut() {
        if rng.chance(p) {
            *x = (*x + sigma * rng.normal_f32()).clamp(-limit, limit);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crossover_takes_each_weight_from_a_parent_in_runs() {
        let a = vec![0.0f32; 50];
        let b = vec![1.0f32; 50];
        let mut rng = Rng::new(4);
        let mut seen_points = [false; 5];
        for _ in 0..2000 {
            let c = crossover_points(&a, &b, 4, &mut rng);
            assert_eq!(c.len(), 50);
            assert_eq!(c[0], 0.0, "starts with the first parent");
            let switches = c.windows(2).filter(|w| w[0] != w[1]).count();
            assert!(switches <= 4);
            seen_points[switches] = true;
        }
        assert!(seen_points[1] && seen_points[4]);
    }

    #[test]
    fn mutation_changes_about_the_expected_number() {
        let mut rng = Rng::new(8);
        let mut changed = 0;
        for _ in 0..1000 {
            let mut w = vec![0.0f32; 100];
            mutate_weights(&mut w, 3.0, 0.5, 1.0, &mut rng);
            changed += w.iter().filter(|x| **x != 0.0).count();
            assert!(w.iter().all(|x| x.abs() <= 1.0));
        }
        assert!((changed as f64 / 1000.0 - 3.0).abs() < 0.3, "{changed}");
    }
}
