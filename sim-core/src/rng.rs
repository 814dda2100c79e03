//! Seeded, platform-independent random numbers.
//!
//! Every random choice in evoswim comes from a [`Rng`] built from an explicit seed.
//! Seeds for individuals are derived from (run seed, generation, index) with
//! [`derive_seed`], so that the number of threads or workers never changes a result.
//! The generator is xoshiro256** seeded through SplitMix64; it uses only integer
//! arithmetic, so native and wasm builds draw the same numbers.

/// SplitMix64 step: a good 64-bit mixer, used to seed and to derive seeds.
pub fn splitmix64(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The seed of one individual's randomness, from the run seed, its generation and
/// its index in the population. Independent of evaluation order.
pub fn derive_seed(run_seed: u64, generation: u64, index: u64) -> u64 {
    let mut s = run_seed ^ 0x6576_6F73_7769_6D21; // "evoswim!"
    let a = splitmix64(&mut s);
    let mut s = a ^ generation.wrapping_mul(0xD6E8_FEB8_6659_FD93);
    let b = splitmix64(&mut s);
    let mut s = b ^ index.wrapping_mul(0xA076_1D64_78BD_642F);
    splitmix64(&mut s)
}

/// xoshiro256** generator.
#[derive(Clone, Debug)]
pub struct Rng {
    s: [u64; 4],
}

impl Rng {
    pub fn new(seed: u64) -> Self {
        let mut sm = seed;
        let s = [
            splitmix64(&mut sm),
            splitmix64(&mut sm),
            splitmix64(&mut sm),
            splitmix64(&mut sm),
        ];
        Rng { s }
    }

    pub fn next_u64(&mut self) -> u64 {
        let result = self.s[1].wrapping_mul(5).rotate_left(7).wrapping_mul(9);
        let t = self.s[1] << 17;
        self.s[2] ^= self.s[0];
        self.s[3] ^= self.s[1];
        self.s[1] ^= self.s[2];
        self.s[0] ^= self.s[3];
        self.s[2] ^= t;
        self.s[3] = self.s[3].rotate_left(45);
        result
    }

    /// Uniform in [0, 1), 24 bits of precision.
    pub fn unit_f32(&mut self) -> f32 {
        (self.next_u64() >> 40) as f32 * (1.0 / (1u64 << 24) as f32)
    }

    /// Uniform in [0, 1), 53 bits of precision.
    pub fn unit_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in [lo, hi] (hi reachable only through rounding).
    pub fn range_f32(&mut self, lo: f32, hi: f32) -> f32 {
        (lo + (hi - lo) * self.unit_f32()).clamp(lo, hi)
    }

    /// Uniform integer in [lo, hi] inclusive.
    pub fn range_usize(&mut self, lo: usize, hi: usize) -> usize {
        debug_assert!(lo <= hi);
        let span = (hi - lo) as u64 + 1;
        lo + (self.next_u64() % span) as usize
    }

    /// True with probability p.
    pub fn chance(&mut self, p: f32) -> bool {
        self.unit_f32() < p
    }

    /// Standard normal by Box-Muller, with platform-independent math.
    pub fn normal_f32(&mut self) -> f32 {
        let u1 = (1.0 - self.unit_f64()).max(1e-300);
        let u2 = self.unit_f64();
        (libm::sqrt(-2.0 * libm::log(u1)) * libm::cos(2.0 * core::f64::consts::PI * u2)) as f32
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_seed_same_stream() {
        let mut a = Rng::new(42);
        let mut b = Rng::new(42);
        for _ in 0..100 {
            assert_eq!(a.next_u64(), b.next_u64());
        }
        assert_ne!(Rng::new(1).next_u64(), Rng::new(2).next_u64());
    }

    #[test]
    fn derived_seeds_differ_by_each_coordinate() {
        let base = derive_seed(7, 3, 5);
        assert_eq!(base, derive_seed(7, 3, 5));
        assert_ne!(base, derive_seed(8, 3, 5));
        assert_ne!(base, derive_seed(7, 4, 5));
        assert_ne!(base, derive_seed(7, 3, 6));
        assert_ne!(derive_seed(7, 1, 2), derive_seed(7, 2, 1));
    }

    #[test]
    fn ranges_hold() {
        let mut r = Rng::new(9);
        let mut seen = [false; 4];
        for _ in 0..10_000 {
            let x = r.range_f32(-1.0, 1.0);
            assert!((-1.0..=1.0).contains(&x));
            let u = r.unit_f32();
            assert!((0.0..1.0).contains(&u));
            let i = r.range_usize(2, 5);
            seen[i - 2] = true;
        }
        assert!(seen.iter().all(|&s| s));
    }
}
