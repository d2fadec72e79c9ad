//! Damped least-squares pseudoinverse, null-space projector and the differential step
//! `dq = J⁺ dx + (I − J⁺J) z`.

use nalgebra::{DMatrix, DVector, Dim, Matrix, storage::Storage};

use crate::defaults;
use crate::error::{KinError, Result};

/// Damping policy of [`damped_pinv`] (Maciejewski & Klein 1988 / Nakamura): no damping while the
/// smallest singular value σ_min ≥ ε; inside the singular region
/// `λ² = (1 − (σ_min/ε)²) · λ_max²`, so λ grows smoothly to `λ_max` at a singularity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PinvParams {
    /// ε: the singular region's size in singular-value units.
    pub singular_region: f64,
    /// λ_max: damping at an exact singularity.
    pub max_damping: f64,
    /// Relative threshold below which a singular value counts as zero (null-space projector).
    pub rank_tol: f64,
}

impl Default for PinvParams {
    fn default() -> Self {
        Self {
            singular_region: defaults::PINV_SINGULAR_REGION,
            max_damping: defaults::PINV_MAX_DAMPING,
            rank_tol: defaults::RANK_TOLERANCE,
        }
    }
}

/// The damped pseudoinverse of an m × n matrix, with what the caller needs to judge it.
#[derive(Debug, Clone, PartialEq)]
pub struct DampedPinv {
    /// `J⁺ = V diag(σ / (σ² + λ²)) Uᵀ` (n × m).
    pub pinv: DMatrix<f64>,
    /// Exact null-space projector `I − V_r V_rᵀ` (n × n) over the numerically non-zero singular
    /// directions: `J · N = 0` even while damping is active.
    pub nullspace: DMatrix<f64>,
    /// The damping λ actually used (0 away from singularities).
    pub damping: f64,
    /// Smallest of the min(m, n) singular values.
    pub sigma_min: f64,
    /// Largest singular value.
    pub sigma_max: f64,
    /// Numerical rank.
    pub rank: usize,
}

/// Damped least-squares pseudoinverse of `j` (any nalgebra matrix, e.g. a 6 × n or 3 × n
/// Jacobian), via the SVD.
///
/// # Errors
/// [`KinError::ShapeMismatch`] for an empty matrix,
/// [`KinError::NonFiniteInput`] (index in column-major order) for NaN/∞ entries, [`KinError::InvalidModel`] for invalid parameters.
///
/// # Examples
/// ```
/// use nalgebra::DMatrix;
/// use splice_kinematics::pinv::{damped_pinv, PinvParams};
/// let j = DMatrix::from_row_slice(2, 3, &[1.0, 0.0, 1.0, 0.0, 2.0, 0.0]);
/// let p = damped_pinv(&j, &PinvParams::default()).unwrap();
/// assert!(p.damping.abs() < f64::EPSILON);
/// assert!((&j * &p.pinv - DMatrix::identity(2, 2)).norm() < 1e-12);
/// assert!((&j * &p.nullspace).norm() < 1e-12);
/// ```
pub fn damped_pinv<R: Dim, C: Dim, S: Storage<f64, R, C>>(
    j: &Matrix<f64, R, C, S>,
    params: &PinvParams,
) -> Result<DampedPinv> {
    let (m, n) = j.shape();
    if m == 0 || n == 0 {
        return Err(KinError::ShapeMismatch {
            what: "matrix to invert (rows × columns)",
            expected: 1,
            got: 0,
        });
    }
    if let Some((index, &value)) = j.iter().enumerate().find(|(_, x)| !x.is_finite()) {
        return Err(KinError::NonFiniteInput {
            what: "matrix to invert",
            index,
            value,
        });
    }
    let valid = |x: f64| x.is_finite() && x >= 0.0;
    if !valid(params.singular_region) || !valid(params.max_damping) || !valid(params.rank_tol) {
        return Err(KinError::InvalidModel {
            what: "pseudoinverse parameter",
            index: 0,
            reason: "must be finite and non-negative",
        });
    }
    let a = DMatrix::from_iterator(m, n, j.iter().copied());
    let svd = a.svd(true, true);
    let (Some(u), Some(vt)) = (svd.u, svd.v_t) else {
        return Err(KinError::InvalidModel {
            what: "SVD",
            index: 0,
            reason: "singular vectors were not computed",
        });
    };
    let s = svd.singular_values;
    let sigma_max = s.max();
    let sigma_min = s.min();
    let eps = params.singular_region;
    let lambda2 = if eps > 0.0 && sigma_min < eps {
        (1.0 - (sigma_min / eps).powi(2)) * params.max_damping.powi(2)
    } else {
        0.0
    };
    let k = s.len();
    let mut pinv = DMatrix::zeros(n, m);
    let mut nullspace = DMatrix::identity(n, n);
    let cutoff = params.rank_tol * sigma_max.max(f64::MIN_POSITIVE);
    let mut rank = 0;
    for i in 0..k {
        let si = s[i];
        let denom = si * si + lambda2;
        let v = vt.row(i).transpose();
        if si > cutoff {
            rank += 1;
            nullspace -= &v * v.transpose();
        }
        if denom > 0.0 {
            pinv += (&v * u.column(i).transpose()) * (si / denom);
        }
    }
    Ok(DampedPinv {
        pinv,
        nullspace,
        damping: lambda2.sqrt(),
        sigma_min,
        sigma_max,
        rank,
    })
}

impl DampedPinv {
    /// The differential step `dq = J⁺ dx + N z`: track the task increment `dx` and use the
    /// redundancy to move toward the joint-space increment `z` (method notes §2.2, Σ^θ = I limit).
    ///
    /// # Errors
    /// [`KinError::ShapeMismatch`] when `dx` has not m or `z` not n entries.
    pub fn step(&self, dx: &DVector<f64>, z: &DVector<f64>) -> Result<DVector<f64>> {
        let (n, m) = self.pinv.shape();
        if dx.len() != m {
            return Err(KinError::ShapeMismatch {
                what: "task increment dx",
                expected: m,
                got: dx.len(),
            });
        }
        if z.len() != n {
            return Err(KinError::ShapeMismatch {
                what: "null-space target z",
                expected: n,
                got: z.len(),
            });
        }
        Ok(&self.pinv * dx + &self.nullspace * z)
    }
}
