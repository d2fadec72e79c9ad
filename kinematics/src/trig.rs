//! A fast `sin_cos` for joint angles: one shared range reduction and two short polynomials.
//!
//! `f64::sin_cos` calls libm's `sin` and `cos` separately; for a 7-joint arm that is most of the
//! FK time. Here: reduce by π/2 with a three-part Cody–Waite constant (exact for |x| < 1e5),
//! then evaluate the fdlibm `__kernel_sin` / `__kernel_cos` minimax polynomials on [−π/4, π/4].
//! Error is within a few ulp of the libm result; |x| ≥ 1e5 and non-finite inputs fall back to
//! `f64::sin_cos`.

#![allow(
    clippy::excessive_precision,
    reason = "coefficients as published by fdlibm; they round to the intended f64"
)]

const FRAC_2_PI: f64 = std::f64::consts::FRAC_2_PI;
const ROUND_MAGIC: f64 = 6_755_399_441_055_744.0;
// π/2 split into three parts of 33 significant bits each (fdlibm `pio2_1`, `pio2_2`, `pio2_3`).
const PIO2_1: f64 = f64::from_bits(0x3FF9_21FB_5440_0000);
const PIO2_2: f64 = f64::from_bits(0x3DD0_B461_1A60_0000);
const PIO2_3: f64 = f64::from_bits(0x3BA3_198A_2E00_0000);

const S1: f64 = -1.666_666_666_666_663_243_48e-01;
const S2: f64 = 8.333_333_333_322_489_461_24e-03;
const S3: f64 = -1.984_126_982_985_794_931_34e-04;
const S4: f64 = 2.755_731_370_707_006_767_89e-06;
const S5: f64 = -2.505_076_025_340_686_341_95e-08;
const S6: f64 = 1.589_690_995_211_550_102_21e-10;

const C1: f64 = 4.166_666_666_666_660_190_37e-02;
const C2: f64 = -1.388_888_888_887_410_957_49e-03;
const C3: f64 = 2.480_158_728_947_672_941_78e-05;
const C4: f64 = -2.755_731_435_139_066_330_35e-07;
const C5: f64 = 2.087_572_321_298_174_827_90e-09;
const C6: f64 = -1.135_964_755_778_819_482_65e-11;

/// `(sin x, cos x)`.
#[inline(always)]
pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
    if x.is_nan() || x.abs() >= 1e5 {
        return x.sin_cos();
    }
    // Round to nearest with the 1.5·2⁵² trick: `f64::round` is a libm call on baseline x86-64.
    let k = (x * FRAC_2_PI + ROUND_MAGIC) - ROUND_MAGIC;
    let r = ((x - k * PIO2_1) - k * PIO2_2) - k * PIO2_3;
    let z = r * r;
    let s = r + r * z * (S1 + z * (S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)))));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    let c =
        w + (((1.0 - w) - hz) + z * z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6))))));
    match (k as i64) & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn matches_libm() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let mut worst: f64 = 0.0;
        for i in 0..200_000 {
            let x = if i % 2 == 0 {
                rng.random_range(-7.0..7.0)
            } else {
                rng.random_range(-1e4..1e4)
            };
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            worst = worst.max((s - s0).abs()).max((c - c0).abs());
        }
        assert!(worst < 4e-16, "worst deviation {worst}");
        for x in [
            0.0,
            -0.0,
            std::f64::consts::FRAC_PI_2,
            std::f64::consts::PI,
            1e6,
            -3e7,
        ] {
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            assert!((s - s0).abs() < 1e-15 && (c - c0).abs() < 1e-15, "{x}");
        }
        assert!(sin_cos(f64::NAN).0.is_nan());
    }
}
