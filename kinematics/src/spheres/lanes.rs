//! Lanes: one `f32` per configuration of a batch, in fixed-size arrays that LLVM vectorises:
//! at the default x86-64 target (SSE2) 4 lanes per instruction, in the checker's AVX2 copy
//! (chosen at run time, [`super::SphereCollision`]) all 8. Every helper is a plain loop over
//! [`LANES`] with no branches, so each compiles to a few packed instructions.

#![allow(
    clippy::excessive_precision,
    reason = "coefficients as published by Cephes; they round to the intended f32"
)]

/// Configurations checked at once.
pub const LANES: usize = 8;

/// One value per configuration.
pub(crate) type Lane = [f32; LANES];

/// `a * b + c`. In the kernel's AVX2 copy (`FMA`) fused, with one rounding, which is one
/// instruction where a product and a sum are two and their latency is paid twice on every
/// frame product of the chain; in the portable copy two roundings, as `mul_add` would be a
/// libm call there (no FMA in the baseline target) and stop vectorisation. Either way the
/// error stays far within the kernel's `f32` margin.
#[inline(always)]
pub(crate) fn madd<const FMA: bool>(a: f32, b: f32, c: f32) -> f32 {
    if FMA { a.mul_add(b, c) } else { a * b + c }
}

/// Bit `l` set where lane `l` has its sign bit set (negative, −0 or a negative NaN): one
/// `movmskps` for all lanes in the kernel's copies built with AVX2 (`AVX`: its AVX2 and
/// AVX-512 copies), one per 4 lanes at the x86-64 baseline (SSE), where a shifted fold of
/// comparisons is compiled lane by lane (and made LLVM keep the values it reads as 8
/// scalars).
#[inline(always)]
pub(crate) fn sign_mask<const AVX: bool>(x: &Lane) -> u32 {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{
            _mm_loadu_ps, _mm_movemask_ps, _mm256_loadu_ps, _mm256_movemask_ps,
        };
        if AVX {
            // SAFETY: `AVX` is set only in the kernel's copies compiled with AVX2, which run
            // only on CPUs that have it; the unaligned load reads the 8 lanes of `x`.
            return unsafe { _mm256_movemask_ps(_mm256_loadu_ps(x.as_ptr())) } as u32;
        }
        // SAFETY: SSE is in every x86-64 CPU; the two unaligned loads read lanes 0..4 and
        // 4..8 of `x`.
        let (lo, hi) = unsafe {
            (
                _mm_movemask_ps(_mm_loadu_ps(x.as_ptr())),
                _mm_movemask_ps(_mm_loadu_ps(x.as_ptr().add(4))),
            )
        };
        (lo | hi << 4) as u32
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        (0..LANES).fold(0, |m, l| m | (x[l].to_bits() >> 31) << l)
    }
}

/// A lane with every entry `x`.
#[inline(always)]
pub(crate) fn splat(x: f32) -> Lane {
    [x; LANES]
}

const FRAC_2_PI: f32 = std::f32::consts::FRAC_2_PI;
/// 1.5 · 2²³: adding and subtracting it rounds an `f32` of magnitude below 2²² to an integer
/// (`f32::round` is a libm call at the baseline target and would stop vectorisation).
const ROUND_MAGIC: f32 = 12_582_912.0;
/// π/2 in two parts (Cody–Waite): the first exact in `f32`, the second the remainder.
const PIO2_HI: f32 = 1.570_796_370_506_286_6;
const PIO2_LO: f32 = -4.371_139_000_186_243e-8;
// Cephes `sinf` / `cosf` minimax polynomials on [−π/4, π/4].
const S1: f32 = -1.951_529_589_1e-4;
const S2: f32 = 8.332_160_873_6e-3;
const S3: f32 = -1.666_665_461_1e-1;
const C1: f32 = 2.443_315_711_809_948e-5;
const C2: f32 = -1.388_731_625_493_765e-3;
const C3: f32 = 4.166_664_568_298_827e-2;

/// `(sin x, cos x)` lane by lane, for joint angles (|x| up to about 1e5; within a few `f32`
/// ulp). Branch-free: quadrant selection by masks, from integer bits rather than a float to
/// integer conversion, so the whole loop vectorises.
#[inline(always)]
pub(crate) fn sin_cos<const FMA: bool>(x: &Lane) -> (Lane, Lane) {
    let mut s = [0.0; LANES];
    let mut c = [0.0; LANES];
    for l in 0..LANES {
        let shifted = x[l] * FRAC_2_PI + ROUND_MAGIC;
        let k = shifted - ROUND_MAGIC;
        let r = (x[l] - k * PIO2_HI) - k * PIO2_LO;
        let z = r * r;
        let ps = madd::<FMA>(madd::<FMA>(madd::<FMA>(S1, z, S2), z, S3) * z, r, r);
        let pc = madd::<FMA>(
            madd::<FMA>(madd::<FMA>(C1, z, C2), z, C3) * z,
            z,
            madd::<FMA>(-0.5, z, 1.0),
        );
        // The quadrant k mod 4, from the low mantissa bits of `shifted` (2²² + k there, and 2²²
        // is a multiple of 4): `k as i32` would be a saturating conversion that LLVM does
        // not vectorise.
        let q = shifted.to_bits();
        let swap = q & 1 != 0;
        let (a, b) = if swap { (pc, ps) } else { (ps, pc) };
        let sin_neg = q & 2 != 0;
        let cos_neg = (q + 1) & 2 != 0;
        s[l] = if sin_neg { -a } else { a };
        c[l] = if cos_neg { -b } else { b };
    }
    (s, c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sign_mask_has_the_bits_of_the_negative_lanes() {
        let x: Lane = [
            -1.0,
            2.0,
            -0.0,
            0.0,
            f32::NEG_INFINITY,
            3.0,
            -1e-30,
            f32::INFINITY,
        ];
        let expected = 0b0101_0101;
        assert_eq!(sign_mask::<false>(&x), expected);
        #[cfg(target_arch = "x86_64")]
        if std::is_x86_feature_detected!("avx2") {
            assert_eq!(sign_mask::<true>(&x), expected);
        }
        for l in 0..LANES {
            let mut one = [1.0; LANES];
            one[l] = -2.5;
            assert_eq!(sign_mask::<false>(&one), 1 << l);
        }
    }

    #[test]
    fn sin_cos_is_within_a_few_ulp_of_libm() {
        worst_sin_cos_deviation::<false>();
        worst_sin_cos_deviation::<true>();
    }

    fn worst_sin_cos_deviation<const FMA: bool>() {
        let mut worst = 0.0f64;
        for i in 0..20_000 {
            let base = -7.0 + 14.0 * i as f32 / 20_000.0;
            let x: Lane = std::array::from_fn(|l| base + l as f32 * 1e-4);
            let (s, c) = sin_cos::<FMA>(&x);
            for l in 0..LANES {
                let (s0, c0) = f64::from(x[l]).sin_cos();
                worst = worst
                    .max((f64::from(s[l]) - s0).abs())
                    .max((f64::from(c[l]) - c0).abs());
            }
        }
        assert!(worst < 3e-7, "worst deviation {worst} (fused: {FMA})");
    }
}
