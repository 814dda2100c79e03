//! Selection (section 8): a roulette wheel picks parents in proportion to their
//! fitness, and a tournament of two keeps the fitter with probability 0.9.
use crate::rng::Rng;

/// Index drawn with probability proportional to `weights` (all >= 0). If every
/// weight is zero, uniformly.
pub fn roulette(weights: &[f64], rng: &mut Rng) -> usize {
    let total: f64 = weights.iter().sum();
    if !(total > 0.0 && total.is_finite()) {
        return rng.range_usize(0, weights.len() - 1);
    }
    let mut x = rng.unit_f64() * total;
    for (i, w) in weights.iter().enumerate() {
        if x < *w {
            return i;
        }
        x -= w;
    }
    // Rounding: the last positive weight.
    weights.iter().rposition(|w| *w > 0.0).unwrap_or(0)
}

/// Of `a` and `b`, the one with the higher score with probability `p_fitter`.
pub fn tournament(a: usize, b: usize, scores: &[f64], p_fitter: f32, rng: &mut Rng) -> usize {
    let (fit, weak) = if scores[a] >= scores[b] {
        (a, b)
    } else {
        (b, a)
    };
    if rng.chance(p_fitter) {
        fit
    } else {
        weak
    }
}

/// Roulette weights from fitness: shifted so the worst complete run still has a
/// small chance; runs cut short (`None`) get none.
pub fn roulette_weights(fitness: &[Option<f64>]) -> Vec<f64> {
    let complete: Vec<f64> = fitness.iter().flatten().copied().collect();
    if complete.is_empty() {
        return vec![1.0; fitness.len()];
    }
    let lo = complete.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = complete.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let floor = 0.01 * (hi - lo) + 1e-9;
    fitness
        .iter()
        .map(|f| f.map_or(0.0, |f| f - lo + floor))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn roulette_rates_follow_the_weights() {
        let w = [1.0, 3.0, 0.0, 6.0];
        let mut rng = Rng::new(5);
        let mut counts = [0usize; 4];
        let n = 100_000;
        for _ in 0..n {
            counts[roulette(&w, &mut rng)] += 1;
        }
        assert_eq!(counts[2], 0);
        for (c, want) in counts.iter().zip([0.1, 0.3, 0.0, 0.6]) {
            assert!((*c as f64 / n as f64 - want).abs() < 0.01, "{counts:?}");
        }
    }

    #[test]
    fn tournament_keeps_the_fitter_nine_times_in_ten() {
        let scores = [1.0, 2.0];
        let mut rng = Rng::new(1);
        let n = 100_000;
        let fitter = (0..n)
            .filter(|_| tournament(0, 1, &scores, 0.9, &mut rng) == 1)
            .count();
        assert!((fitter as f64 / n as f64 - 0.9).abs() < 0.01);
    }

    #[test]
    fn weights_rank_cut_runs_last() {
        let w = roulette_weights(&[Some(-2.0), None, Some(3.0), Some(1.0)]);
        assert_eq!(w[1], 0.0);
        assert!(w[0] > 0.0 && w[0] < w[3] && w[3] < w[2]);
        assert_eq!(roulette_weights(&[None, None]), vec![1.0, 1.0]);
    }
}
