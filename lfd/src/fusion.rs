//! One reproduction step: the joint-space estimate and every object's task-space estimate of the
//! next increment, fused into one joint-space Gaussian (method notes §2.2–2.4).
//!
//! Each object's estimate N(Δx_m, Σ_m) of the end effector's next displacement is seen in joint
//! space through the arm's position Jacobian J as an information-form factor (precision
//! `Jᵀ Σ_m⁻¹ J`, rank 3 for a 3-D task), and the product with the joint estimate N(Δθ̂, Σ^θ) is
//!
//! ```text
//! Λ  = (Σ^θ)⁻¹ + ∑_m Jᵀ Σ_m⁻¹ J
//! Δθ = Λ⁻¹ [ (Σ^θ)⁻¹ Δθ̂ + ∑_m Jᵀ Σ_m⁻¹ Δx_m ],    Cov = Λ⁻¹
//! ```
//!
//! No singular matrix is inverted, so a redundant arm (7 joints, 3-D task) works: the null space
//! of the task is pulled toward the joint estimate, and in the limit of tight task variances the
//! step becomes the classic `J⁺Δx + (I − J⁺J)Δθ̂`. Fusing the objects in task space first and
//! then projecting gives the same answer (information terms add), so the objects are never fused
//! separately. The three spaces of the paper are the three choices of inputs: joint only (no
//! task estimates), task only (no joint estimate: then the task estimates must constrain every
//! joint, else the step is undetermined and reported as such), and both.

use nalgebra::DMatrix;
use thiserror::Error;

use crate::error::ProductError;
use crate::product::{Factor, Gaussian, Information, product_of};

/// Which estimate of a step is wrong.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Estimate {
    /// The joint-space estimate.
    Joint,
    /// The task-space estimate of the object with this index (in the order given).
    Task(usize),
    /// The fused step (the estimates together leave a joint direction unconstrained).
    Fused,
}

impl std::fmt::Display for Estimate {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Estimate::Joint => write!(f, "joint-space estimate"),
            Estimate::Task(m) => write!(f, "task-space estimate {m}"),
            Estimate::Fused => write!(f, "fused step"),
        }
    }
}

/// A step that cannot be fused, and which estimate is at fault.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{estimate}: {source}")]
pub struct FusionError {
    /// The estimate at fault.
    pub estimate: Estimate,
    /// What is wrong with it.
    pub source: ProductError,
}

/// A task-space estimate of the next end-effector displacement and the Jacobian that maps joint
/// increments to it at the current configuration (rows = task dimensions, columns = joints).
#[derive(Debug, Clone, Copy)]
pub struct TaskEstimate<'a> {
    /// Position Jacobian (m × n).
    pub jacobian: &'a DMatrix<f64>,
    /// N(Δx, Σ) of the displacement (m).
    pub increment: &'a Gaussian,
}

/// Fuses the joint-space estimate (if any) and the task-space estimates of one step into the
/// joint-space increment N(Δθ, Cov); see the module docs.
///
/// # Errors
/// [`FusionError`] naming the estimate: no estimate at all, sizes that do not fit, values that
/// are not finite, a covariance that is not positive definite ([`Estimate::Joint`] or
/// [`Estimate::Task`]), or estimates that together leave a joint direction unconstrained
/// ([`Estimate::Fused`]: task-only reproduction of a redundant arm).
///
/// # Examples
/// ```
/// use nalgebra::{dmatrix, dvector, DMatrix, DVector};
/// use splice_lfd::fusion::{fuse_step, TaskEstimate};
/// use splice_lfd::Gaussian;
/// // Two joints, a 1-D task x = q0 + q1 that must move by 0.3 (tight), and a joint estimate
/// // that prefers no motion: the step moves both joints equally (the least-norm step).
/// let j = dmatrix![1.0, 1.0];
/// let task = Gaussian::new(dvector![0.3], dmatrix![1e-6]);
/// let joint = Gaussian::new(DVector::zeros(2), DMatrix::identity(2, 2));
/// let step = fuse_step(Some(&joint), &[TaskEstimate { jacobian: &j, increment: &task }])?;
/// // Exactly Σ^θJᵀ(JΣ^θJᵀ + Σ^x)⁻¹Δx = 0.3 / (2 + 1e-6) per joint.
/// assert!((step.mean[0] - 0.15).abs() < 1e-6 && (step.mean[1] - 0.15).abs() < 1e-6);
/// # Ok::<(), splice_lfd::fusion::FusionError>(())
/// ```
pub fn fuse_step(
    joint: Option<&Gaussian>,
    tasks: &[TaskEstimate<'_>],
) -> Result<Gaussian, FusionError> {
    let mut factors = Vec::with_capacity(tasks.len() + 1);
    let mut owners = Vec::with_capacity(tasks.len() + 1);
    if let Some(j) = joint {
        factors.push(Factor::from(j.clone()));
        owners.push(Estimate::Joint);
    }
    for (m, t) in tasks.iter().enumerate() {
        let factor = Information::through_jacobian(t.jacobian, t.increment).map_err(|source| {
            FusionError {
                estimate: Estimate::Task(m),
                source,
            }
        })?;
        factors.push(Factor::from(factor));
        owners.push(Estimate::Task(m));
    }
    product_of(&factors).map_err(|source| FusionError {
        estimate: source
            .factor()
            .and_then(|i| owners.get(i).copied())
            .unwrap_or(Estimate::Fused),
        source,
    })
}
