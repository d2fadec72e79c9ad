//! The [`Kinematics`] trait.

use nalgebra::{Matrix3xX, Matrix6xX};

use crate::Pose;
use crate::error::{KinError, Result};
use crate::joint::JointLimit;

/// Forward kinematics and Jacobians of a serial mechanism.
///
/// Implementations are pure: no interior mutability, `&self` everywhere, so one instance can be
/// shared by many threads. Methods accept any finite configuration, inside the limits or not
/// (IK and finite differences need that); call [`Kinematics::check_limits`] to enforce them.
///
/// Jacobian rows are `[v; ω]`: linear velocity of the tool-frame origin, then angular velocity,
/// both in the base frame (the *geometric* Jacobian).
pub trait Kinematics: Send + Sync {
    /// Number of actuated joints.
    fn dof(&self) -> usize;

    /// Joint position limits, one per joint.
    fn limits(&self) -> &[JointLimit];

    /// Pose of the tool frame in the base frame.
    ///
    /// # Errors
    /// [`KinError::DofMismatch`], [`KinError::NonFinite`].
    fn forward(&self, q: &[f64]) -> Result<Pose>;

    /// All link frames into a caller buffer of length `dof + 1`: the child link of each joint,
    /// then the tool frame. No allocation.
    ///
    /// # Errors
    /// As [`Kinematics::forward`], plus [`KinError::BufferSize`].
    fn frames_into(&self, q: &[f64], out: &mut [Pose]) -> Result<()>;

    /// Geometric Jacobian (6 × dof) into `out` (which must have `dof` columns); returns the tool
    /// pose computed on the way. No allocation.
    ///
    /// # Errors
    /// As [`Kinematics::forward`], plus [`KinError::BufferSize`].
    fn jacobian_into(&self, q: &[f64], out: &mut Matrix6xX<f64>) -> Result<Pose>;

    /// Geometric Jacobian (6 × dof), allocating the result.
    ///
    /// # Errors
    /// As [`Kinematics::forward`].
    fn jacobian(&self, q: &[f64]) -> Result<Matrix6xX<f64>> {
        let mut j = Matrix6xX::zeros(self.dof());
        self.jacobian_into(q, &mut j)?;
        Ok(j)
    }

    /// Position Jacobian (3 × dof): the linear rows of [`Kinematics::jacobian`].
    ///
    /// # Errors
    /// As [`Kinematics::forward`].
    fn position_jacobian(&self, q: &[f64]) -> Result<Matrix3xX<f64>> {
        let j = self.jacobian(q)?;
        Ok(j.fixed_rows::<3>(0).into_owned())
    }

    /// Position Jacobian (3 × dof) into `out`; returns the tool pose. The default allocates a
    /// 6 × dof temporary; [`crate::SerialChain`] overrides it allocation-free.
    ///
    /// # Errors
    /// As [`Kinematics::forward`], plus [`KinError::BufferSize`].
    fn position_jacobian_into(&self, q: &[f64], out: &mut Matrix3xX<f64>) -> Result<Pose> {
        if out.ncols() != self.dof() {
            return Err(KinError::BufferSize {
                what: "position jacobian columns",
                expected: self.dof(),
                got: out.ncols(),
            });
        }
        let mut j = Matrix6xX::zeros(self.dof());
        let pose = self.jacobian_into(q, &mut j)?;
        out.copy_from(&j.fixed_rows::<3>(0));
        Ok(pose)
    }

    /// All link frames, allocating the result (see [`Kinematics::frames_into`]).
    ///
    /// # Errors
    /// As [`Kinematics::forward`].
    fn frames(&self, q: &[f64]) -> Result<Vec<Pose>> {
        let mut out = vec![Pose::identity(); self.dof() + 1];
        self.frames_into(q, &mut out)?;
        Ok(out)
    }

    /// Checks the length, finiteness and limits of `q`.
    ///
    /// # Errors
    /// [`KinError::DofMismatch`], [`KinError::NonFinite`] (checked first),
    /// [`KinError::OutOfLimits`].
    fn check_limits(&self, q: &[f64]) -> Result<()> {
        let limits = self.limits();
        if q.len() != limits.len() {
            return Err(KinError::DofMismatch {
                expected: limits.len(),
                got: q.len(),
            });
        }
        for (index, &value) in q.iter().enumerate() {
            if !value.is_finite() {
                return Err(KinError::NonFinite { index, value });
            }
        }
        for (joint, (&value, l)) in q.iter().zip(limits).enumerate() {
            if !l.contains(value) {
                return Err(KinError::OutOfLimits {
                    joint,
                    value,
                    lo: l.lo,
                    hi: l.hi,
                });
            }
        }
        Ok(())
    }
}
