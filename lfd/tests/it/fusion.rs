//! One reproduction step: joint- and task-space estimates fused through the Jacobian (7 DOF Panda,
//! 3-D tasks), against the null-space form, the weighted least-squares optimum and the
//! equivalence of fusing objects before or after the projection.

use approx::assert_relative_eq;
use nalgebra::{DMatrix, DVector};
use splice_kinematics::pinv::{PinvParams, damped_pinv};
use splice_kinematics::{Kinematics, Robot};
use splice_lfd::fusion::{Estimate, FusionError, TaskEstimate, fuse_step};
use splice_lfd::{Gaussian, ProductError, product};

fn panda_j() -> DMatrix<f64> {
    let j = Robot::panda()
        .chain
        .position_jacobian(&[0.2, -0.4, 0.1, -2.0, 0.3, 1.7, 0.5])
        .unwrap();
    DMatrix::from_iterator(3, 7, j.iter().copied())
}

fn task<'a>(j: &'a DMatrix<f64>, g: &'a Gaussian) -> TaskEstimate<'a> {
    TaskEstimate {
        jacobian: j,
        increment: g,
    }
}

#[test]
fn tight_task_limit_equals_nullspace_form() {
    let j = panda_j();
    let dq_hat = DVector::from_column_slice(&[0.01, -0.02, 0.03, 0.0, 0.01, -0.01, 0.02]);
    let dx = DVector::from_column_slice(&[0.005, -0.003, 0.002]);
    let joint = Gaussian::new(dq_hat.clone(), DMatrix::identity(7, 7));
    let tight = Gaussian::new(dx.clone(), DMatrix::identity(3, 3) * 1e-10);
    let step = fuse_step(Some(&joint), &[task(&j, &tight)]).unwrap();
    let p = damped_pinv(&j, &PinvParams::default()).unwrap();
    assert!(p.damping.abs() < f64::EPSILON);
    let want = p.step(&dx, &dq_hat).unwrap();
    assert_relative_eq!(step.mean, want, epsilon = 1e-8);
    // The fused covariance is singular in task directions only: J Cov Jᵀ ≈ Σ_x → 0.
    assert!((&j * &step.cov * j.transpose()).norm() < 1e-9);
}

#[test]
fn fusion_solves_the_weighted_least_squares_problem() {
    let j = panda_j();
    let dq_hat = DVector::from_fn(7, |i, _| 0.01 * i as f64);
    let dx = DVector::from_column_slice(&[0.01, 0.0, -0.01]);
    let sq = DMatrix::from_diagonal(&DVector::from_fn(7, |i, _| 0.1 + 0.05 * i as f64));
    let sx = DMatrix::from_row_slice(3, 3, &[0.02, 0.005, 0.0, 0.005, 0.03, 0.0, 0.0, 0.0, 0.01]);
    let joint = Gaussian::new(dq_hat.clone(), sq.clone());
    let t = Gaussian::new(dx.clone(), sx.clone());
    let s = fuse_step(Some(&joint), &[task(&j, &t)]).unwrap();
    // Gradient of ½(Δq−Δq̂)ᵀΣq⁻¹(Δq−Δq̂) + ½(JΔq−Δx)ᵀΣx⁻¹(JΔq−Δx) vanishes at the mean.
    let sqi = sq.clone().try_inverse().unwrap();
    let sxi = sx.clone().try_inverse().unwrap();
    let grad = &sqi * (&s.mean - &dq_hat) + j.transpose() * &sxi * (&j * &s.mean - &dx);
    assert!(grad.norm() < 1e-9, "gradient {grad}");
    let lambda = &sqi + j.transpose() * &sxi * &j;
    assert_relative_eq!(&lambda * &s.cov, DMatrix::identity(7, 7), epsilon = 1e-9);
}

#[test]
fn fusing_objects_before_or_after_the_projection_agrees() {
    // Method notes §2.3: information terms add, so projecting each object's estimate and fusing
    // in joint space equals fusing the objects in task space and projecting the product.
    let j = panda_j();
    let joint = Gaussian::new(
        DVector::from_element(7, 0.01),
        DMatrix::identity(7, 7) * 0.5,
    );
    let cup = Gaussian::new(
        DVector::from_column_slice(&[0.01, 0.0, 0.0]),
        DMatrix::from_diagonal(&DVector::from_column_slice(&[1e-4, 4e-4, 1e-3])),
    );
    let trash = Gaussian::new(
        DVector::from_column_slice(&[0.0, 0.02, -0.01]),
        DMatrix::from_diagonal(&DVector::from_column_slice(&[2e-3, 1e-4, 5e-4])),
    );
    let each = fuse_step(Some(&joint), &[task(&j, &cup), task(&j, &trash)]).unwrap();
    let fused_task = product(&[cup, trash]).unwrap();
    let after = fuse_step(Some(&joint), &[task(&j, &fused_task)]).unwrap();
    assert_relative_eq!(each.mean, after.mean, epsilon = 1e-12);
    assert_relative_eq!(each.cov, after.cov, epsilon = 1e-12);
}

#[test]
fn errors_name_the_estimate() {
    let j = panda_j();
    let joint = Gaussian::new(DVector::zeros(7), DMatrix::identity(7, 7));
    let good = Gaussian::new(DVector::zeros(3), DMatrix::identity(3, 3));
    let mut bad_cov = DMatrix::identity(3, 3);
    bad_cov[(1, 1)] = -1.0;
    let bad = Gaussian::new(DVector::zeros(3), bad_cov);
    let err = fuse_step(Some(&joint), &[task(&j, &good), task(&j, &bad)]).unwrap_err();
    assert_eq!(err.estimate, Estimate::Task(1), "{err}");
    assert!(
        matches!(err.source, ProductError::NotPositiveDefinite { .. }),
        "{err}"
    );
    let short = Gaussian::new(DVector::zeros(6), DMatrix::identity(6, 6));
    let err = fuse_step(Some(&short), &[task(&j, &good)]).unwrap_err();
    assert!(
        matches!(err.source, ProductError::DimensionMismatch { .. }),
        "{err}"
    );
    // Task only on a redundant arm: four joint directions are left to nothing.
    let err: FusionError = fuse_step(None, &[task(&j, &good)]).unwrap_err();
    assert_eq!(err.estimate, Estimate::Fused, "{err}");
    assert!(
        matches!(err.source, ProductError::SumNotPositiveDefinite { .. }),
        "{err}"
    );
    let err = fuse_step(None, &[]).unwrap_err();
    assert_eq!(err.source, ProductError::NoFactors, "{err}");
}
