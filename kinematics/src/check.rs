//! Public conformance checkers: run them on any [`Kinematics`] implementation.

use nalgebra::Matrix6xX;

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
