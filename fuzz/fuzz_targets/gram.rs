//! Kernel Gram matrices (`splice_gp::Kernel`): σ_f² · {SE, Matérn-3/2, Matérn-5/2} with
//! isotropic or ARD length scales, optionally plus white noise, on up to 8 arbitrary points in
//! 1–3 dimensions.
//!
//! Invariants, for hyperparameters the constructors accept and finite points:
//! - the Gram matrix is n × n, finite, symmetric (to 4 ulps of the larger entry), with a
//!   diagonal ≥ 0 equal to `diag`;
//! - every entry obeys Cauchy–Schwarz, |k(a, b)| ≤ √(k(a, a) k(b, b)) (to 4 ulps), as any
//!   covariance does;
//! - `gram_with_grad` returns the same Gram matrix (to 64 ε (1 + r²), the rounding of its
//!   pre-scaled inputs) and one symmetric, finite derivative per free hyperparameter;
//! - the cross-covariance of the points with themselves equals the Gram matrix without the white
//!   term (off the diagonal, with one). Non-finite points only need to give no panic.
#![no_main]

use arbitrary::Arbitrary;
use faer::Mat;
use libfuzzer_sys::fuzz_target;
use splice_fuzz::Num;
use splice_gp::Kernel;
use splice_gp::kernel::{
    Constant, LengthScaleKernel, LengthScales, Matern32, Matern52, SquaredExponential, White,
};

#[derive(Debug, Arbitrary)]
enum Radial {
    Se,
    M32,
    M52,
}

#[derive(Debug, Arbitrary)]
struct Input {
    radial: Radial,
    dim: u8,
    ard: bool,
    signal_variance: Num,
    length_scales: [Num; 3],
    white: Option<Num>,
    points: Vec<[Num; 3]>,
}

const ULPS: f64 = 4.0 * f64::EPSILON;

/// `r2[i * n + j]`: the squared distance of points i and j in units of the length scales.
fn check<K: Kernel>(k: &K, x: &Mat<f64>, r2: &[f64], has_white: bool) {
    let n = x.nrows();
    let g = k.gram(x.as_ref());
    assert_eq!((g.nrows(), g.ncols()), (n, n));
    let finite = (0..n).all(|i| (0..x.ncols()).all(|j| x[(i, j)].is_finite()));
    if !finite {
        let _ = k.gram_with_grad(x.as_ref());
        let _ = k.diag(x.as_ref());
        return;
    }
    let diag = k.diag(x.as_ref());
    for i in 0..n {
        assert!(g[(i, i)] >= 0.0, "diagonal {i}: {}", g[(i, i)]);
        assert!(
            g[(i, i)].to_bits() == diag[i].to_bits()
                || (g[(i, i)] - diag[i]).abs() <= ULPS * g[(i, i)].abs(),
            "diag {i}: gram {} vs diag {}",
            g[(i, i)],
            diag[i]
        );
        for j in 0..n {
            let (a, b) = (g[(i, j)], g[(j, i)]);
            // σ_f² + white may overflow for finite hyperparameters (σ_f² = f64::MAX plus white
            // noise): the diagonal is then +∞, the correctly rounded sum, and `diag` must say
            // the same; every other entry stays finite.
            let overflowed_diagonal = i == j && a == f64::INFINITY && diag[i] == f64::INFINITY;
            assert!(a.is_finite() || overflowed_diagonal, "entry ({i}, {j}) = {a}");
            assert!(
                a.to_bits() == b.to_bits() || (a - b).abs() <= ULPS * a.abs().max(b.abs()),
                "asymmetric ({i}, {j}): {a} vs {b}"
            );
            let bound = g[(i, i)].sqrt() * g[(j, j)].sqrt(); // no underflow of the product
            assert!(
                a.abs() <= bound * (1.0 + ULPS) + f64::MIN_POSITIVE,
                "({i}, {j}) = {a} above √(k_ii k_jj) = {bound}"
            );
        }
    }
    let (g2, grads) = k.gram_with_grad(x.as_ref());
    assert_eq!(grads.len(), k.n_free());
    for i in 0..n {
        for j in 0..n {
            // `gram_with_grad` multiplies the difference by 1/ℓ, `gram` divides it: r² agrees
            // to a few ulps (≤ 4(d + 2) ε ≤ 20 ε relative), and
            // |d ln k / d r²| ≤ 3/2 for these kernels (Matérn-3/2 at r = 0), so k agrees to
            // 30 ε r² relative, plus the rounding of σ_f² · and + white: 64 ε (1 + r²) allowed.
            let r2 = r2[i * n + j];
            let (a, b) = (g[(i, j)], g2[(i, j)]);
            let tol =
                64.0 * f64::EPSILON * (1.0 + r2) * a.abs().max(b.abs()) + 16.0 * f64::MIN_POSITIVE;
            assert!(
                a.to_bits() == b.to_bits() || (a - b).abs() <= tol,
                "gram_with_grad ({i}, {j}): {b} vs gram {a} (r² = {r2})"
            );
        }
    }
    for (p, d) in grads.iter().enumerate() {
        assert_eq!((d.nrows(), d.ncols()), (n, n));
        for i in 0..n {
            for j in 0..n {
                let (a, b) = (d[(i, j)], d[(j, i)]);
                assert!(a.is_finite(), "dK/dθ{p} ({i}, {j}) = {a}");
                assert!(
                    (a - b).abs() <= ULPS * a.abs().max(b.abs()) + f64::MIN_POSITIVE,
                    "dK/dθ{p} asymmetric ({i}, {j})"
                );
            }
        }
    }
    let c = k.cross(x.as_ref(), x.as_ref());
    for i in 0..n {
        for j in 0..n {
            if i != j || !has_white {
                let (a, b) = (g[(i, j)], c[(i, j)]);
                assert!(
                    (a - b).abs() <= ULPS * a.abs().max(b.abs()),
                    "cross ({i}, {j}): {b} vs gram {a}"
                );
            }
        }
    }
}

fn run<B: LengthScaleKernel>(input: &Input, x: &Mat<f64>) {
    let d = x.ncols();
    let ls = if input.ard {
        LengthScales::ard(input.length_scales[..d].iter().map(|n| n.0).collect())
    } else {
        LengthScales::isotropic(input.length_scales[0].0)
    };
    let (Ok(signal), Ok(ls)) = (Constant::new(input.signal_variance.0), ls) else {
        return;
    };
    let n = x.nrows();
    let ell = |k: usize| ls.values()[if ls.is_isotropic() { 0 } else { k }];
    let r2: Vec<f64> = (0..n * n)
        .map(|ij| {
            (0..d)
                .map(|k| ((x[(ij / n, k)] - x[(ij % n, k)]) / ell(k)).powi(2))
                .sum()
        })
        .collect();
    let base = signal * B::from_length_scales(ls.clone());
    match input.white {
        None => check(&base, x, &r2, false),
        Some(w) => {
            let Ok(white) = White::new(w.0) else { return };
            check(&(base + white), x, &r2, true);
        }
    }
}

fuzz_target!(|input: Input| {
    if input.points.len() > 8 {
        return;
    }
    let d = 1 + usize::from(input.dim % 3);
    let p = &input.points;
    let x = Mat::from_fn(p.len(), d, |i, j| p[i][j].0);
    match input.radial {
        Radial::Se => run::<SquaredExponential>(&input, &x),
        Radial::M32 => run::<Matern32>(&input, &x),
        Radial::M52 => run::<Matern52>(&input, &x),
    }
});
