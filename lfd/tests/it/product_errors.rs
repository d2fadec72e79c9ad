//! Every error of the product names the factor and the cause.

use nalgebra::{DMatrix, DVector, dmatrix, dvector};
use splice_lfd::product::{Factor, Gaussian, Information, product, product_of};
use splice_lfd::{Part, ProductError};

fn unit(n: usize) -> Gaussian {
    Gaussian::new(DVector::zeros(n), DMatrix::identity(n, n))
}

#[test]
fn no_factors() {
    assert_eq!(product(&[]).unwrap_err(), ProductError::NoFactors);
    assert_eq!(product_of(&[]).unwrap_err(), ProductError::NoFactors);
}

#[test]
fn zero_dimension() {
    let g = Gaussian::new(DVector::zeros(0), DMatrix::zeros(0, 0));
    assert_eq!(
        product(&[g]).unwrap_err(),
        ProductError::ZeroDimension { factor: 0 }
    );
}

#[test]
fn mismatched_dimensions_name_factor_expected_and_got() {
    let err = product(&[unit(2), unit(2), unit(3)]).unwrap_err();
    assert_eq!(
        err,
        ProductError::DimensionMismatch {
            factor: 2,
            part: Part::Mean,
            expected: 2,
            rows: 3,
            cols: 1
        }
    );
    let bad_cov = Gaussian::new(DVector::zeros(2), DMatrix::identity(2, 3));
    let err = product(&[unit(2), bad_cov]).unwrap_err();
    assert_eq!(
        err,
        ProductError::DimensionMismatch {
            factor: 1,
            part: Part::Covariance,
            expected: 2,
            rows: 2,
            cols: 3
        }
    );
    assert!(
        err.to_string()
            .contains("factor 1: covariance is 2×3, expected dimension 2"),
        "{err}"
    );
}

#[test]
fn non_finite_names_part_and_entry() {
    let mut g = unit(3);
    g.cov[(2, 1)] = f64::INFINITY;
    g.cov[(1, 2)] = f64::INFINITY;
    let err = product(&[unit(3), g]).unwrap_err();
    assert!(
        matches!(
            err,
            ProductError::NonFinite {
                factor: 1,
                part: Part::Covariance,
                row: 2,
                col: 1,
                ..
            }
        ),
        "{err:?}"
    );
    let info = Information::new(DMatrix::identity(2, 2), dvector![0.0, f64::NAN]);
    let err = product_of(&[unit(2).into(), info.into()]).unwrap_err();
    assert!(
        matches!(
            err,
            ProductError::NonFinite {
                factor: 1,
                part: Part::Information,
                row: 1,
                col: 0,
                ..
            }
        ),
        "{err:?}"
    );
}

#[test]
fn not_symmetric_and_not_positive_definite() {
    let asym = Gaussian::new(dvector![0.0, 0.0], dmatrix![2.0, 1.0; 0.0, 2.0]);
    assert!(matches!(
        product(&[asym]).unwrap_err(),
        ProductError::NotSymmetric {
            factor: 0,
            part: Part::Covariance,
            ..
        }
    ));
    let indefinite = Gaussian::new(dvector![0.0, 0.0], dmatrix![1.0, 2.0; 2.0, 1.0]);
    assert_eq!(
        product(&[unit(2), indefinite]).unwrap_err(),
        ProductError::NotPositiveDefinite { factor: 1 }
    );
}

#[test]
fn indefinite_precision_is_rejected_but_semidefinite_is_fine() {
    let psd = Information::new(dmatrix![1.0, 0.0; 0.0, 0.0], dvector![1.0, 0.0]);
    let p = product_of(&[unit(2).into(), psd.into()]).unwrap();
    assert!((p.mean[0] - 0.5).abs() < 1e-15 && p.mean[1].abs() < 1e-15);
    let indefinite = Information::new(dmatrix![1.0, 0.0; 0.0, -0.5], dvector![0.0, 0.0]);
    let err = product_of(&[unit(2).into(), indefinite.into()]).unwrap_err();
    assert!(
        matches!(err, ProductError::NotPositiveSemidefinite { factor: 1, .. }),
        "{err:?}"
    );
}

#[test]
fn unconstrained_direction_is_a_singular_sum() {
    let only_x = Information::new(dmatrix![1.0, 0.0; 0.0, 0.0], dvector![1.0, 0.0]);
    let factors: Vec<Factor> = vec![only_x.clone().into(), only_x.into()];
    assert_eq!(
        product_of(&factors).unwrap_err(),
        ProductError::SumNotPositiveDefinite { factors: 2 }
    );
}

#[test]
fn jacobian_with_wrong_rows_is_named() {
    let task = unit(2);
    let err = Information::through_jacobian(&DMatrix::zeros(3, 4), &task).unwrap_err();
    assert_eq!(
        err,
        ProductError::DimensionMismatch {
            factor: 0,
            part: Part::Jacobian,
            expected: 2,
            rows: 3,
            cols: 4
        }
    );
}
