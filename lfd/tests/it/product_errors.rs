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

#[test]
fn overflow_names_the_factor() {
    let tiny = Gaussian::new(dvector![1.0], dmatrix![1e-320]);
    assert_eq!(
        product(&[unit(1), tiny]).unwrap_err(),
        ProductError::Overflow { factor: 1 }
    );
}

/// Arbitrary factors, including NaN, ±∞, huge, tiny, asymmetric and indefinite entries (the
/// `gaussian_fuse` fuzz target of STYLE.md G4 as a proptest): never a panic; `Ok` only with a
/// finite symmetric covariance that is below every moment-form factor's in the Loewner order.
mod arbitrary {
    use super::*;
    use proptest::prelude::*;

    fn entry() -> impl Strategy<Value = f64> {
        prop_oneof![
            24 => -10.0..10.0f64,
            1 => Just(f64::NAN),
            1 => Just(f64::INFINITY),
            1 => prop_oneof![Just(1e300), Just(-1e300), Just(1e-300), Just(0.0)],
        ]
    }

    fn vector(n: usize) -> impl Strategy<Value = DVector<f64>> {
        proptest::collection::vec(entry(), n).prop_map(DVector::from_vec)
    }

    /// Mostly SPD (A·Aᵀ), sometimes garbage (NaN, ∞, overflow, singular).
    fn gram(n: usize) -> impl Strategy<Value = DMatrix<f64>> {
        proptest::collection::vec(entry(), n * n).prop_map(move |v| {
            let a = DMatrix::from_vec(n, n, v);
            &a * a.transpose()
        })
    }

    fn raw(n: usize) -> impl Strategy<Value = DMatrix<f64>> {
        proptest::collection::vec(entry(), n * n).prop_map(move |v| DMatrix::from_vec(n, n, v))
    }

    fn factor(n: usize) -> impl Strategy<Value = Factor> {
        prop_oneof![
            (vector(n), gram(n)).prop_map(|(m, c)| Factor::Moments(Gaussian::new(m, c))),
            (vector(n), raw(n)).prop_map(|(m, c)| Factor::Moments(Gaussian::new(m, c))),
            (vector(n), gram(n)).prop_map(|(i, p)| Factor::Information(Information::new(p, i))),
        ]
    }

    proptest! {
        #[test]
        fn never_panics_and_ok_is_sound(
            fs in (1usize..=4).prop_flat_map(|n| proptest::collection::vec(
                prop_oneof![4 => factor(n), 1 => factor(n + 1)], 0..=4))
        ) {
            if let Ok(p) = product_of(&fs) {
                prop_assert!(p.mean.iter().chain(p.cov.iter()).all(|v| v.is_finite()));
                prop_assert!((&p.cov - p.cov.transpose()).amax() == 0.0);
                for f in &fs {
                    if let Factor::Moments(g) = f {
                        let min = (&g.cov - &p.cov).symmetric_eigenvalues().min();
                        prop_assert!(min >= -1e-8 * g.cov.amax().max(p.cov.amax()), "{min}");
                    }
                }
            }
        }
    }
}
