//! Information-form fusion of a joint-space and a task-space Gaussian step (method notes §2.2).
//!
//! ```text
//! Λ   = Σ_q⁻¹ + Jᵀ Σ_x⁻¹ J
//! Δq  = Λ⁻¹ [ Σ_q⁻¹ Δq̂ + Jᵀ Σ_x⁻¹ Δx ]
//! Cov = Λ⁻¹
//! ```
//! No singular matrix is inverted, so it works for redundant arms (n > m) where the projected
//! task covariance `J⁺ Σ_x J⁺ᵀ` has rank m < n.

use nalgebra::{DMatrix, DVector};

use crate::error::{KinError, Result};

/// Inputs of [`fuse_joint_task`]: two Gaussian estimates of the next step.
#[derive(Debug, Clone, Copy)]
pub struct FusionInput<'a> {
    /// Joint-space increment estimate Δq̂ (n).
    pub joint_mean: &'a DVector<f64>,
    /// Its covariance Σ_q (n × n, SPD).
    pub joint_cov: &'a DMatrix<f64>,
    /// Task-space increment estimate Δx (m).
    pub task_mean: &'a DVector<f64>,
    /// Its covariance Σ_x (m × m, SPD).
    pub task_cov: &'a DMatrix<f64>,
    /// Task Jacobian J (m × n) at the current configuration.
    pub jacobian: &'a DMatrix<f64>,
}

/// A Gaussian joint-space step.
#[derive(Debug, Clone, PartialEq)]
pub struct GaussianStep {
    /// Mean increment (n).
    pub mean: DVector<f64>,
    /// Covariance (n × n).
    pub cov: DMatrix<f64>,
}

fn check_finite(what: &'static str, it: impl Iterator<Item = f64>) -> Result<()> {
    for (index, value) in it.enumerate() {
        if !value.is_finite() {
            return Err(KinError::NonFiniteInput { what, index, value });
        }
    }
    Ok(())
}

fn spd_inverse(a: &DMatrix<f64>, what: &'static str) -> Result<DMatrix<f64>> {
    let sym_err = (a - a.transpose()).abs().max();
    if sym_err > 1e-10 * a.abs().max().max(1.0) {
        return Err(KinError::NotPositiveDefinite { what });
    }
    let chol = a
        .clone()
        .cholesky()
        .ok_or(KinError::NotPositiveDefinite { what })?;
    Ok(chol.inverse())
}

/// Fuses the two estimates in information form (see the module docs).
///
/// # Errors
/// [`KinError::ShapeMismatch`] naming the operand whose size does not fit,
/// [`KinError::NonFiniteInput`] naming the operand, and [`KinError::NotPositiveDefinite`] naming the covariance (or the
/// information matrix Λ) that is not SPD.
///
/// # Examples
/// ```
/// use nalgebra::{DMatrix, DVector};
/// use splice_kinematics::fusion::{fuse_joint_task, FusionInput};
/// // 3 joints, 1-D task x = q0 + q1 + q2.
/// let j = DMatrix::from_row_slice(1, 3, &[1.0, 1.0, 1.0]);
/// let step = fuse_joint_task(&FusionInput {
///     joint_mean: &DVector::zeros(3),
///     joint_cov: &DMatrix::identity(3, 3),
///     task_mean: &DVector::from_element(1, 0.3),
///     task_cov: &DMatrix::from_element(1, 1, 1e-12),
///     jacobian: &j,
/// }).unwrap();
/// assert!(((&j * &step.mean)[0] - 0.3).abs() < 1e-9);
/// ```
pub fn fuse_joint_task(input: &FusionInput<'_>) -> Result<GaussianStep> {
    let n = input.joint_mean.len();
    let m = input.task_mean.len();
    let shape = |what, expected, got| {
        if expected == got {
            Ok(())
        } else {
            Err(KinError::ShapeMismatch {
                what,
                expected,
                got,
            })
        }
    };
    shape("joint covariance rows", n, input.joint_cov.nrows())?;
    shape("joint covariance columns", n, input.joint_cov.ncols())?;
    shape("task covariance rows", m, input.task_cov.nrows())?;
    shape("task covariance columns", m, input.task_cov.ncols())?;
    shape("jacobian rows", m, input.jacobian.nrows())?;
    shape("jacobian columns", n, input.jacobian.ncols())?;
    check_finite("joint mean", input.joint_mean.iter().copied())?;
    check_finite("joint covariance", input.joint_cov.iter().copied())?;
    check_finite("task mean", input.task_mean.iter().copied())?;
    check_finite("task covariance", input.task_cov.iter().copied())?;
    check_finite("jacobian", input.jacobian.iter().copied())?;
    let pq = spd_inverse(input.joint_cov, "joint covariance")?;
    let px = spd_inverse(input.task_cov, "task covariance")?;
    let jt_px = input.jacobian.transpose() * &px;
    let mut lambda = &pq + &jt_px * input.jacobian;
    lambda = (&lambda + lambda.transpose()) * 0.5;
    let rhs = &pq * input.joint_mean + &jt_px * input.task_mean;
    let chol = lambda.cholesky().ok_or(KinError::NotPositiveDefinite {
        what: "information matrix Λ",
    })?;
    Ok(GaussianStep {
        mean: chol.solve(&rhs),
        cov: chol.inverse(),
    })
}
