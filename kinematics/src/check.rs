//! Public conformance checkers: run them on any [`Kinematics`] implementation.

use nalgebra::Matrix6xX;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::ik::{IkSolver, IkTarget};

use crate::error::{KinError, Result};
use crate::kinematics::Kinematics;

/// Compares the geometric Jacobian at `q` with central finite differences of
/// [`Kinematics::forward`] (position and orientation); returns the largest absolute deviation.
///
/// The angular column j is `log(R(q + h e_j) R(q − h e_j)ᵀ) / 2h` (base frame), the linear one
/// `(p(q + h e_j) − p(q − h e_j)) / 2h`. Both have O(h²) truncation error.
///
/// # Errors
/// [`KinError::JacobianMismatch`] naming the first entry off by more than `tol`; errors of the
/// kinematics themselves are passed through.
///
/// # Examples
/// ```
/// use splice_kinematics::{Robot, check};
/// let panda = Robot::panda();
/// let q = [0.1, -0.5, 0.3, -2.0, 0.2, 1.6, 0.7];
/// assert!(check::jacobian_matches_fd(&panda.chain, &q, 1e-6, 1e-7).unwrap() < 1e-7);
/// ```
pub fn jacobian_matches_fd<K: Kinematics + ?Sized>(
    k: &K,
    q: &[f64],
    h: f64,
    tol: f64,
) -> Result<f64> {
    let mut jac = Matrix6xX::zeros(k.dof());
    k.jacobian_into(q, &mut jac)?;
    let mut qp = q.to_vec();
    let mut qm = q.to_vec();
    let mut worst: f64 = 0.0;
    for col in 0..k.dof() {
        qp[col] = q[col] + h;
        qm[col] = q[col] - h;
        let (tp, tm) = (k.forward(&qp)?, k.forward(&qm)?);
        qp[col] = q[col];
        qm[col] = q[col];
        let lin = (tp.translation.vector - tm.translation.vector) / (2.0 * h);
        let ang = (tp.rotation * tm.rotation.inverse()).scaled_axis() / (2.0 * h);
        for row in 0..6 {
            let numeric = if row < 3 { lin[row] } else { ang[row - 3] };
            let analytic = jac[(row, col)];
            let err = (numeric - analytic).abs();
            if err.is_nan() || err > tol {
                return Err(KinError::JacobianMismatch {
                    row,
                    col,
                    analytic,
                    numeric,
                });
            }
            worst = worst.max(err);
        }
    }
    Ok(worst)
}

/// Which kind of target [`ik_round_trip`] builds from FK.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TargetKind {
    /// [`IkTarget::Position`].
    Position,
    /// [`IkTarget::Pose`].
    Pose,
    /// [`IkTarget::Upright`] via [`IkTarget::upright_like`].
    Upright,
}

/// Outcome of [`ik_round_trip`].
#[derive(Debug, Clone, PartialEq)]
pub struct RoundTripReport {
    /// Trials run.
    pub trials: usize,
    /// Trials whose solution is within the limits and reproduces the target to the tolerances.
    pub successes: usize,
    /// Largest position residual among the successes (m), re-measured by FK.
    pub worst_pos_err: f64,
    /// Largest rotation residual among the successes (rad).
    pub worst_rot_err: f64,
}

/// FK → IK round trip: `trials` random configurations inside the limits, targets from FK, IK
/// from the configuration perturbed by up to ±`perturbation` rad per joint (clamped to limits).
/// A trial succeeds when the solver returns `Ok`, the solution lies in the limits and FK of it
/// meets the target within `pos_tol` / `rot_tol` (independently re-measured).
///
/// # Errors
/// Kinematics errors (e.g. infinite limits, which cannot be sampled, give
/// [`KinError::InvalidModel`]).
pub fn ik_round_trip<K: Kinematics + ?Sized, S: IkSolver<K>>(
    solver: &S,
    k: &K,
    kind: TargetKind,
    trials: usize,
    perturbation: f64,
    tols: (f64, f64),
    seed: u64,
) -> Result<RoundTripReport> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let limits = k.limits();
    if let Some(index) = limits.iter().position(|l| !l.is_finite()) {
        return Err(KinError::InvalidModel {
            what: "joint limit",
            index,
            reason: "round trips need finite limits to sample from",
        });
    }
    let mut rep = RoundTripReport {
        trials,
        successes: 0,
        worst_pos_err: 0.0,
        worst_rot_err: 0.0,
    };
    for _ in 0..trials {
        let q: Vec<f64> = limits
            .iter()
            .map(|l| rng.random_range(l.lo..=l.hi))
            .collect();
        let seed_q: Vec<f64> = q
            .iter()
            .zip(limits)
            .map(|(&x, l)| l.clamp(x + rng.random_range(-perturbation..=perturbation)))
            .collect();
        let goal = k.forward(&q)?;
        let target = match kind {
            TargetKind::Position => IkTarget::Position(goal.translation.vector),
            TargetKind::Pose => IkTarget::Pose(goal),
            TargetKind::Upright => IkTarget::upright_like(&goal),
        };
        let Ok(sol) = solver.solve(k, &target, &seed_q) else {
            continue;
        };
        if k.check_limits(&sol.q).is_err() {
            continue;
        }
        let got = k.forward(&sol.q)?;
        let pos_err = (got.translation.vector - goal.translation.vector).norm();
        let rot_err = match kind {
            TargetKind::Position => 0.0,
            TargetKind::Pose => got.rotation.angle_to(&goal.rotation),
            TargetKind::Upright => {
                let up = |p: &crate::Pose| p.rotation.inverse() * nalgebra::Vector3::z();
                up(&got).angle(&up(&goal))
            }
        };
        if pos_err <= tols.0 && rot_err <= tols.1 {
            rep.successes += 1;
            rep.worst_pos_err = rep.worst_pos_err.max(pos_err);
            rep.worst_rot_err = rep.worst_rot_err.max(rot_err);
        }
    }
    Ok(rep)
}
