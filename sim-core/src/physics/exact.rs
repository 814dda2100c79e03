//! Square roots that are fast on every target and identical on all of them.
//!
//! `f32::sqrt` is IEEE 754 correctly rounded and one instruction natively (SSE) and
//! in wasm (`f32.sqrt`). glam's `length()` and `normalize()` call `libm::sqrtf`
//! (glam's `libm` feature, which keeps its sin and cos portable; `scalar-math`, so
//! no SIMD), and libm computes that in software on wasm32 unless built with nightly
//! intrinsics: the same bits, many times the cost. The step's hot paths use these
//! instead; being correctly rounded, they give the very bits glam's would.
use glam::{Quat, Vec3};

/// `v.length()`.
#[inline]
pub fn length(v: Vec3) -> f32 {
    v.dot(v).sqrt()
}

/// `q.normalize()`.
#[inline]
pub fn normalize(q: Quat) -> Quat {
    let v = glam::Vec4::from(q);
    Quat::from_vec4(v * (1.0 / v.dot(v).sqrt()))
}

/// `Quat::from_scaled_axis(v)`: a turn of `|v|` about `v`.
#[inline]
pub fn from_scaled_axis(v: Vec3) -> Quat {
    let angle = length(v);
    if angle == 0.0 {
        Quat::IDENTITY
    } else {
        Quat::from_axis_angle(v / angle, angle)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gives_the_bits_glam_gives() {
        let mut seed = 0x2545_f491_u32;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 17;
            seed ^= seed << 5;
            (seed as f32 / u32::MAX as f32 - 0.5) * 20.0
        };
        for _ in 0..10_000 {
            let v = Vec3::new(next(), next(), next());
            assert_eq!(length(v).to_bits(), v.length().to_bits());
            let q = Quat::from_xyzw(next(), next(), next(), next());
            assert_eq!(normalize(q), q.normalize());
            let s = v * 0.05;
            assert_eq!(from_scaled_axis(s), Quat::from_scaled_axis(s));
        }
        assert_eq!(from_scaled_axis(Vec3::ZERO), Quat::IDENTITY);
    }
}
