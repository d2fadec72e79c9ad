//! Inputs the fuzzer (`fuzz/`, target `gram`) found, kept as tests: each failed before its fix.

use faer::Mat;
use splice_gp::{Constant, Kernel, Matern32, Matern52, SquaredExponential};

fn column(x: &[f64]) -> Mat<f64> {
    Mat::from_fn(x.len(), 1, |i, _| x[i])
}

fn assert_same_gram<K: Kernel>(k: &K, x: &Mat<f64>) {
    let g = k.gram(x.as_ref());
    let (g2, grads) = k.gram_with_grad(x.as_ref());
    for i in 0..x.nrows() {
        for j in 0..x.nrows() {
            assert!(g[(i, j)].is_finite(), "gram ({i}, {j}) = {}", g[(i, j)]);
            assert_eq!(
                g[(i, j)].to_bits(),
                g2[(i, j)].to_bits(),
                "gram_with_grad ({i}, {j}): {} vs {}",
                g2[(i, j)],
                g[(i, j)]
            );
            for (p, d) in grads.iter().enumerate() {
                assert!(d[(i, j)].is_finite(), "dK/dθ{p} ({i}, {j}) = {}", d[(i, j)]);
            }
        }
    }
}

/// σ_f² = 6.875 · Matérn-3/2 with ℓ = 5e-324 (the smallest subnormal, which the constructor
/// accepts as positive and finite) at one point: 1/ℓ is infinite, and the pre-scaled inputs of
/// `gram_with_grad` were 0 · ∞ = NaN where `gram` gives 6.875.
#[test]
fn gram_with_grad_of_a_subnormal_length_scale_is_finite() {
    let k = Constant::new(6.875).unwrap() * Matern32::new(5e-324).unwrap();
    let x = column(&[0.0]);
    assert_same_gram(&k, &x);
    assert_eq!(
        k.gram_with_grad(x.as_ref()).0[(0, 0)].to_bits(),
        6.875f64.to_bits()
    );
}

/// Finite inputs whose scaled value overflows (1e300 / 1e-10): ∞ − ∞ on the diagonal.
#[test]
fn gram_with_grad_of_huge_inputs_is_finite() {
    let k = Matern52::new(1e-10).unwrap();
    assert_same_gram(&k, &column(&[1e300, -1e300, 0.0]));
    let se = SquaredExponential::new(1e-10).unwrap();
    assert_same_gram(&se, &column(&[1e300, 1e300]));
}

/// Points infinitely far apart in units of ℓ (r² overflows to ∞): Matérn's (1 + √3 r) e^{−√3 r}
/// was ∞ · 0 = NaN; its limit, 0, is the covariance, and the derivatives are 0 too.
#[test]
fn matern_at_infinite_scaled_distance_is_zero() {
    for x in [column(&[0.0, 1e300]), column(&[-1e200, 1e200])] {
        let m32 = Matern32::new(1e-5).unwrap();
        let m52 = Matern52::new(1e-5).unwrap();
        assert_eq!(m32.gram(x.as_ref())[(0, 1)].to_bits(), 0.0f64.to_bits());
        assert_eq!(m52.gram(x.as_ref())[(1, 0)].to_bits(), 0.0f64.to_bits());
        assert_same_gram(&m32, &x);
        assert_same_gram(&m52, &x);
        assert_same_gram(&SquaredExponential::new(1e-5).unwrap(), &x);
    }
}

/// Matérn-5/2 at a finite r² of 9.8e307 (inputs 0 and 7.06e154, ℓ = 7.125): 5 r²/3 overflowed
/// to ∞ while e^{−√5 r} underflowed to 0, and the entry was ∞ · 0 = NaN. Where the exponential
/// underflows the covariance is its limit, 0.
#[test]
fn matern52_where_the_polynomial_overflows_is_zero() {
    let x = column(&[0.0, 7.062851345455384e154]);
    let k = Constant::new(0.625).unwrap() * Matern52::new(7.125).unwrap();
    assert_eq!(k.gram(x.as_ref())[(0, 1)].to_bits(), 0.0f64.to_bits());
    assert_same_gram(&k, &x);
}

/// Two close points far from the origin, ℓ = 0.7 (found by `fuzz/gram` in the CI smoke):
/// `gram_with_grad` pre-scaled the inputs, x/ℓ, before subtracting them, and lost ~10 digits
/// of r² to cancellation (2e-10 relative in k at r² = 2.6), where `gram` subtracts first.
#[test]
fn gram_with_grad_of_close_points_far_from_the_origin_matches_gram() {
    let x = column(&[123_456.789, 123_457.9, 123_456.1]);
    let m52 = Constant::new(1.3).unwrap() * Matern52::new(0.7).unwrap();
    let se = SquaredExponential::new(0.7).unwrap();
    for (g, g2) in [
        (m52.gram(x.as_ref()), m52.gram_with_grad(x.as_ref()).0),
        (se.gram(x.as_ref()), se.gram_with_grad(x.as_ref()).0),
    ] {
        for i in 0..3 {
            for j in 0..3 {
                let (a, b) = (g[(i, j)], g2[(i, j)]);
                assert!(
                    (a - b).abs() <= 16.0 * f64::EPSILON * a.abs().max(b.abs()),
                    "({i}, {j}): gram_with_grad {b} vs gram {a}"
                );
            }
        }
    }
}

/// σ_f² = f64::MAX · Matérn-5/2 (ℓ = 3.5) at two points 3e-8 apart (found by `fuzz/gram` in
/// the CI smoke, 2026-12-25): the profile (1 + √5 r + 5r²/3) e^{−√5 r}, mathematically just
/// below 1, rounded to 1 + 2⁻⁵², and σ_f² times it overflowed to ∞ off the diagonal. A
/// correlation never exceeds its value at r = 0, so the profiles are capped at 1.
#[test]
fn matern_just_off_the_diagonal_stays_at_or_below_the_variance() {
    let x = column(&[-3e-8, 1e-13]);
    for k in [
        Constant::new(f64::MAX).unwrap() * Matern52::new(3.5).unwrap(),
        Constant::new(f64::MAX).unwrap() * Matern52::ard(vec![3.5]).unwrap(),
    ] {
        let g = k.gram(x.as_ref());
        assert!(g[(0, 1)] <= f64::MAX && g[(1, 0)] <= f64::MAX, "{:?}", g);
        assert_same_gram(&k, &x);
    }
    let tiny: Vec<f64> = (1..200).map(|i| f64::from(i) * 1e-9).collect();
    for r in tiny {
        let m32 = Matern32::new(1.0).unwrap();
        let m52 = Matern52::new(1.0).unwrap();
        let x = column(&[0.0, r]);
        assert!(m32.gram(x.as_ref())[(0, 1)] <= 1.0, "Matérn-3/2 at r = {r}");
        assert!(m52.gram(x.as_ref())[(0, 1)] <= 1.0, "Matérn-5/2 at r = {r}");
    }
}
