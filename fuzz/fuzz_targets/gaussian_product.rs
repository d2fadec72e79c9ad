//! The Gaussian product (`splice_lfd::product::product_of`) on up to 4 arbitrary factors of
//! dimension 1–4, each in moment form N(μ, Σ) or information form (Λ, η).
//!
//! Matrices are either raw arbitrary entries (NaN, ∞, asymmetric, indefinite, huge) or built as
//! A Aᵀ + δ I from arbitrary A and δ (symmetric positive semidefinite by construction, definite
//! for δ > 0, with any conditioning), so both the rejections and the accepted products are
//! exercised.
//!
//! Invariants: `Ok` or an error with a message. `Ok` only with a finite mean and a finite,
//! symmetric, positive-definite covariance Σ (its Cholesky factorisation succeeds) whose
//! precision Σ⁻¹ dominates each factor's: Σᵢ − Σ ⪰ 0 for a moment factor, and
//! Lᵀ Λᵢ L ⪯ I (Σ = L Lᵀ) for an information factor. A single moment factor's product is itself.
//!
//! Tolerances: Σ is Λ⁻¹ with Λ = ∑ Σᵢ⁻¹ formed from Cholesky factors, so its relative error is
//! of order n ε κ(Σ) (1 + κ(Σᵢ)) (the error of Σᵢ⁻¹, relative to ‖Λ‖, amplified by κ(Λ) =
//! κ(Σ)); the checks allow 64 times that, relative to the factor's scale. They are strict for
//! well-conditioned factors and loosen exactly as conditioning does. (The mean of a single factor
//! goes through η = Σ⁻¹μ and back, so its check allows κ(Σ)² instead: the information form's
//! known loss of accuracy, visible only for κ ≳ 10⁸.)
#![no_main]

use arbitrary::Arbitrary;
use libfuzzer_sys::fuzz_target;
use nalgebra::{DMatrix, DVector};
use splice_fuzz::{Num, check_message, sym_eigenvalues};
use splice_lfd::product::{Factor, Gaussian, Information, product_of};

#[derive(Debug, Arbitrary)]
enum MatrixInput {
    Raw(Vec<Num>),
    /// A Aᵀ + δ I.
    Gram {
        a: Vec<Num>,
        delta: Num,
    },
}

#[derive(Debug, Arbitrary)]
struct FactorInput {
    information: bool,
    vector: Vec<Num>,
    matrix: MatrixInput,
}

#[derive(Debug, Arbitrary)]
struct Input {
    dim: u8,
    factors: Vec<FactorInput>,
}

fn take(v: &[Num], n: usize) -> Vec<f64> {
    (0..n).map(|i| v.get(i).map_or(0.0, |x| x.0)).collect()
}

fn matrix(m: &MatrixInput, d: usize) -> DMatrix<f64> {
    match m {
        MatrixInput::Raw(v) => DMatrix::from_vec(d, d, take(v, d * d)),
        MatrixInput::Gram { a, delta } => {
            let a = DMatrix::from_vec(d, d, take(a, d * d));
            &a * a.transpose() + DMatrix::identity(d, d) * delta.0
        }
    }
}

fn condition(m: &DMatrix<f64>) -> f64 {
    match sym_eigenvalues(m) {
        Some(ev) if ev[0] > 0.0 => ev[ev.len() - 1] / ev[0],
        _ => f64::INFINITY,
    }
}

fn norm(m: &DMatrix<f64>) -> f64 {
    m.iter().fold(0.0f64, |a, x| a.max(x.abs()))
}

fuzz_target!(|input: Input| {
    let d = 1 + usize::from(input.dim % 4);
    if input.factors.is_empty() || input.factors.len() > 4 {
        return;
    }
    let factors: Vec<Factor> = input
        .factors
        .iter()
        .map(|f| {
            // A wrong length now and then: dimension mismatches are inputs too.
            let n = if f.vector.len() == 7 { d + 1 } else { d };
            let v = DVector::from_vec(take(&f.vector, n));
            let m = matrix(&f.matrix, d);
            if f.information {
                Factor::Information(Information::new(m, v))
            } else {
                Factor::Moments(Gaussian::new(v, m))
            }
        })
        .collect();
    let product = match product_of(&factors) {
        Ok(p) => p,
        Err(e) => return check_message(&e),
    };
    let (mean, cov) = (&product.mean, &product.cov);
    assert_eq!(mean.len(), d);
    assert_eq!((cov.nrows(), cov.ncols()), (d, d));
    assert!(mean.iter().all(|x| x.is_finite()), "mean {mean}");
    assert!(cov.iter().all(|x| x.is_finite()), "cov {cov}");
    assert_eq!(cov, &cov.transpose(), "covariance not symmetric");
    let Some(chol) = cov.clone().cholesky() else {
        panic!("covariance not positive definite: {cov}");
    };
    let l = chol.l();
    let kappa = condition(cov);
    let eps = 64.0 * d as f64 * f64::EPSILON;
    for (i, f) in factors.iter().enumerate() {
        match f {
            Factor::Moments(g) => {
                let sym = &g.cov * 0.5 + g.cov.transpose() * 0.5; // no overflow near f64::MAX
                let tol = eps * kappa * (1.0 + condition(&sym)) * norm(&sym);
                // (Entries within a factor 2 of f64::MAX may leave nothing computable to check.)
                let Some(ev) = sym_eigenvalues(&(&sym - cov)) else {
                    continue;
                };
                assert!(
                    ev[0] >= -tol,
                    "factor {i}: Σᵢ − Σ has eigenvalue {} (tolerance {tol})",
                    ev[0]
                );
                if factors.len() == 1 {
                    let dm = (&g.mean - mean).amax();
                    let scale = g.mean.amax() + 1.0;
                    // μ goes through η = Σ⁻¹μ and back: its error grows as κ(Σ)², not κ(Σ).
                    assert!(
                        dm <= eps * kappa * (1.0 + kappa) * scale,
                        "single factor: mean moved by {dm}"
                    );
                    assert!(
                        norm(&(&sym - cov)) <= tol.max(eps * norm(&sym)),
                        "single factor: covariance changed"
                    );
                }
            }
            Factor::Information(info) => {
                let sym = &info.precision * 0.5 + info.precision.transpose() * 0.5;
                let t = l.transpose() * &sym * &l;
                let tol = eps * kappa * (1.0 + norm(&sym) * norm(cov) * d as f64);
                let Some(ev) = sym_eigenvalues(&t) else {
                    continue;
                };
                assert!(
                    ev[ev.len() - 1] <= 1.0 + tol,
                    "factor {i}: Lᵀ Λᵢ L has eigenvalue {} (tolerance {tol})",
                    ev[ev.len() - 1]
                );
            }
        }
    }
});
