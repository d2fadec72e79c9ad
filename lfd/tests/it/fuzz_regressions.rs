//! Inputs the fuzzer (`fuzz/`) found, kept as tests: each failed before its fix.

use nalgebra::{DMatrix, DVector, dvector};
use splice_lfd::ProductError;
use splice_lfd::product::{Factor, Gaussian, Information, product_of};

/// Target `gaussian_product`: an information factor whose precision has eigenvalues
/// 1.089e11 and three of −0.0625, within the semidefinite tolerance (1e-10 relative) and so
/// accepted, was summed as it was: it *removed* precision along three directions, and the
/// product's variance there (2.29) exceeded the moment factor's own (2). The accepted precision
/// is now projected onto the semidefinite cone, so every factor only adds information.
#[test]
fn an_accepted_semidefinite_precision_never_removes_information() {
    let precision = DMatrix::from_diagonal(&dvector![1.089e11 - 0.0625, -0.0625, -0.0625, -0.0625]);
    let factors = [
        Factor::Information(Information::new(precision, DVector::zeros(4))),
        Factor::Moments(Gaussian::new(
            dvector![0.25, -1e-13, 0.0, 0.0],
            DMatrix::identity(4, 4) * 2.0,
        )),
        Factor::Information(Information::new(
            DMatrix::zeros(4, 4),
            dvector![-9.6e7, 0.0, 0.0, 0.0],
        )),
    ];
    let p = product_of(&factors).unwrap();
    for k in 1..4 {
        let v = p.cov[(k, k)];
        assert!(
            v <= 2.0 * (1.0 + 1e-12),
            "variance {v} along {k} above the factor's 2"
        );
        assert!(
            (v - 2.0).abs() <= 1e-9,
            "variance {v} along {k}: only factor 1 constrains it"
        );
    }
    let diff = DMatrix::identity(4, 4) * 2.0 - &p.cov;
    let min = diff.symmetric_eigenvalues().min();
    assert!(min >= -1e-9, "Σ₁ − Σ has eigenvalue {min}");
}

/// Target `gaussian_product`: one information factor Λ = A Aᵀ (4 × 4) so close to singular
/// (κ ≈ 10¹⁶) that its Cholesky pivots pass the floor but the computed Σ = Λ⁻¹ was not positive
/// definite (entries of 4.6e15 with the wrong curvature). Now the product either has a positive
/// definite covariance or reports the sum as not positive definite.
#[test]
fn a_product_is_never_an_indefinite_covariance() {
    let a: Vec<f64> = vec![
        -1.9375,
        -1.9375,
        -1.9375,
        -1.9375,
        -3.9375,
        -5.8e-7,
        -4e-12,
        -5.8e-7,
        -5.8e-7,
        -5.8e-7,
        -0.0,
        -0.059000000000000004,
        -5.022317946523421e-166,
        7.90541001e-315,
        0.0,
        0.0,
    ];
    let a = DMatrix::from_vec(4, 4, a);
    let precision = &a * a.transpose();
    let factors = [Factor::Information(Information::new(
        precision,
        DVector::zeros(4),
    ))];
    match product_of(&factors) {
        Ok(p) => assert!(
            p.cov.clone().cholesky().is_some(),
            "indefinite covariance {}",
            p.cov
        ),
        Err(e) => assert_eq!(e, ProductError::SumNotPositiveDefinite { factors: 1 }),
    }
}
