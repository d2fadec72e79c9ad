//! Information-form fusion of joint- and task-space steps (7 DOF, 3-D task).

use approx::assert_relative_eq;
use nalgebra::{DMatrix, DVector};
use splice_kinematics::fusion::{FusionInput, fuse_joint_task};
use splice_kinematics::pinv::{PinvParams, damped_pinv};
use splice_kinematics::{KinError, Kinematics, Robot};

fn panda_j() -> DMatrix<f64> {
    let j = Robot::panda()
        .chain
        .position_jacobian(&[0.2, -0.4, 0.1, -2.0, 0.3, 1.7, 0.5])
        .unwrap();
    DMatrix::from_iterator(3, 7, j.iter().copied())
}

#[test]
fn tight_task_limit_equals_nullspace_form() {
    let j = panda_j();
    let dq_hat = DVector::from_column_slice(&[0.01, -0.02, 0.03, 0.0, 0.01, -0.01, 0.02]);
    let dx = DVector::from_column_slice(&[0.005, -0.003, 0.002]);
    let step = fuse_joint_task(&FusionInput {
        joint_mean: &dq_hat,
        joint_cov: &DMatrix::identity(7, 7),
        task_mean: &dx,
        task_cov: &(DMatrix::identity(3, 3) * 1e-10),
        jacobian: &j,
    })
    .unwrap();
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
    let s = fuse_joint_task(&FusionInput {
        joint_mean: &dq_hat,
        joint_cov: &sq,
        task_mean: &dx,
        task_cov: &sx,
        jacobian: &j,
    })
    .unwrap();
    // Gradient of ½(Δq−Δq̂)ᵀΣq⁻¹(Δq−Δq̂) + ½(JΔq−Δx)ᵀΣx⁻¹(JΔq−Δx) vanishes at the mean.
    let sqi = sq.clone().try_inverse().unwrap();
    let sxi = sx.clone().try_inverse().unwrap();
    let grad = &sqi * (&s.mean - &dq_hat) + j.transpose() * &sxi * (&j * &s.mean - &dx);
    assert!(grad.norm() < 1e-9);
    let lambda = &sqi + j.transpose() * &sxi * &j;
    assert_relative_eq!(&lambda * &s.cov, DMatrix::identity(7, 7), epsilon = 1e-9);
}

#[test]
fn fusion_rejects_bad_covariances_and_shapes() {
    let j = panda_j();
    let z7 = DVector::zeros(7);
    let z3 = DVector::zeros(3);
    let i7 = DMatrix::identity(7, 7);
    let mut bad = DMatrix::identity(3, 3);
    bad[(1, 1)] = -1.0;
    let input = FusionInput {
        joint_mean: &z7,
        joint_cov: &i7,
        task_mean: &z3,
        task_cov: &bad,
        jacobian: &j,
    };
    assert_eq!(
        fuse_joint_task(&input),
        Err(KinError::NotPositiveDefinite {
            what: "task covariance"
        })
    );
    let i3 = DMatrix::identity(3, 3);
    let z6 = DVector::zeros(6);
    let wrong = FusionInput {
        joint_mean: &z6,
        task_cov: &i3,
        ..input
    };
    assert!(matches!(
        fuse_joint_task(&wrong),
        Err(KinError::ShapeMismatch { .. })
    ));
}
