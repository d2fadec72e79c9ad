//! Planning exactly on a linear constraint: an affine subspace of joint space.
//!
//! A linear equality constraint on the joints (the Katana's fixed tool pitch and roll,
//! `q2 + q3 − q4 = c` and `q5 = c'`, METHOD §3.1) leaves an affine subspace
//! `q = offset + M r`. Planning in the reduced coordinates `r` with an ordinary state space keeps
//! every state *and every straight edge* exactly on the constraint: no projection, no drift,
//! and shortcutting stays valid. Joint limits of the dependent joints become validity
//! conditions, checked by [`SubspaceChecker`].

use nalgebra::{DMatrix, DVector};
use splice_rrt::{Path, RealVectorSpace, ValidityChecker};

use crate::defaults::ON_SUBSPACE_TOLERANCE;
use crate::error::{HybridError, Result};

/// Largest full dimension a [`SubspaceChecker`] maps into (its stack buffer).
pub const MAX_FULL_DIM: usize = 32;

/// `q = offset + M r`, with box bounds on `r`.
#[derive(Debug, Clone, PartialEq)]
pub struct AffineSubspace {
    offset: Vec<f64>,
    /// Row-major, `full × reduced`.
    matrix: Vec<f64>,
    reduced_lower: Vec<f64>,
    reduced_upper: Vec<f64>,
}

impl AffineSubspace {
    /// A subspace from its offset, its row-major `full × reduced` matrix and bounds on the
    /// reduced coordinates.
    ///
    /// # Errors
    /// [`HybridError::DimensionMismatch`] for inconsistent lengths or a full dimension above
    /// [`MAX_FULL_DIM`]; [`HybridError::Plan`] for bad bounds or non-finite entries.
    pub fn new(
        offset: Vec<f64>,
        matrix: Vec<f64>,
        reduced_lower: Vec<f64>,
        reduced_upper: Vec<f64>,
    ) -> Result<Self> {
        let full = offset.len();
        let reduced = reduced_lower.len();
        if full == 0 || full > MAX_FULL_DIM {
            return Err(HybridError::DimensionMismatch {
                what: "subspace offset (1..=MAX_FULL_DIM)",
                expected: MAX_FULL_DIM,
                got: full,
            });
        }
        if matrix.len() != full * reduced {
            return Err(HybridError::DimensionMismatch {
                what: "subspace matrix (full × reduced)",
                expected: full * reduced,
                got: matrix.len(),
            });
        }
        if let Some(index) = offset.iter().chain(&matrix).position(|x| !x.is_finite()) {
            return Err(splice_rrt::PlanError::NonFinite {
                what: "subspace offset or matrix",
                index,
            }
            .into());
        }
        // Validates the bounds (same length, finite, lower < upper).
        RealVectorSpace::new(reduced_lower.clone(), reduced_upper.clone())?;
        Ok(Self {
            offset,
            matrix,
            reduced_lower,
            reduced_upper,
        })
    }

    /// The Katana's upright subspace through `q_ref` (5 URDF joint angles): plans `(q1, q2, q3)`
    /// within their limits, with `q4 = q2 + q3 − (q2 + q3 − q4)_ref` and `q5 = q5_ref`, so the
    /// tool's pitch and roll stay those of `q_ref` exactly (METHOD §3.1).
    ///
    /// # Errors
    /// [`HybridError::DimensionMismatch`] unless `q_ref` and `limits` have 5 entries;
    /// [`HybridError::Plan`] for non-finite values.
    pub fn katana_upright(q_ref: &[f64], limits: &[(f64, f64)]) -> Result<Self> {
        for (what, got) in [("q_ref", q_ref.len()), ("limits", limits.len())] {
            if got != 5 {
                return Err(HybridError::DimensionMismatch {
                    what,
                    expected: 5,
                    got,
                });
            }
        }
        let c_pitch = q_ref[1] + q_ref[2] - q_ref[3];
        let c_roll = q_ref[4];
        #[rustfmt::skip]
        let matrix = vec![
            1.0, 0.0, 0.0,
            0.0, 1.0, 0.0,
            0.0, 0.0, 1.0,
            0.0, 1.0, 1.0,
            0.0, 0.0, 0.0,
        ];
        Self::new(
            vec![0.0, 0.0, 0.0, -c_pitch, c_roll],
            matrix,
            limits[..3].iter().map(|l| l.0).collect(),
            limits[..3].iter().map(|l| l.1).collect(),
        )
    }

    /// Dimension of the full space.
    pub fn full_dimension(&self) -> usize {
        self.offset.len()
    }

    /// Dimension of the reduced space.
    pub fn reduced_dimension(&self) -> usize {
        self.reduced_lower.len()
    }

    /// The state space of the reduced coordinates.
    ///
    /// # Errors
    /// Never for a subspace built by [`new`](Self::new); the `Result` is `RealVectorSpace`'s.
    pub fn space(&self) -> Result<RealVectorSpace> {
        Ok(RealVectorSpace::new(
            self.reduced_lower.clone(),
            self.reduced_upper.clone(),
        )?)
    }

    /// Writes `offset + M r` into `out` (lengths: reduced, full; extra entries are ignored).
    #[inline]
    pub fn to_full(&self, r: &[f64], out: &mut [f64]) {
        let k = self.reduced_dimension();
        for (i, (o, &c)) in out.iter_mut().zip(&self.offset).enumerate() {
            let row = &self.matrix[i * k..(i + 1) * k];
            *o = c + row.iter().zip(r).map(|(m, x)| m * x).sum::<f64>();
        }
    }

    /// The reduced coordinates of a full configuration that lies on the subspace.
    ///
    /// # Errors
    /// [`HybridError::DimensionMismatch`] for a wrong length; [`HybridError::Upright`] when `q`
    /// is off the subspace (least-squares residual above 1e-9) or `M` has dependent columns.
    pub fn to_reduced(&self, q: &[f64]) -> Result<Vec<f64>> {
        let (n, k) = (self.full_dimension(), self.reduced_dimension());
        if q.len() != n {
            return Err(HybridError::DimensionMismatch {
                what: "configuration",
                expected: n,
                got: q.len(),
            });
        }
        let m = DMatrix::from_row_slice(n, k, &self.matrix);
        let rhs = DVector::from_iterator(n, q.iter().zip(&self.offset).map(|(a, b)| a - b));
        let normal = m.transpose() * &m;
        let r = normal
            .cholesky()
            .ok_or(HybridError::Upright {
                reason: "the subspace matrix has dependent columns",
            })?
            .solve(&(m.transpose() * &rhs));
        let residual = (&m * &r - rhs).amax();
        if residual.is_nan() || residual > ON_SUBSPACE_TOLERANCE {
            return Err(HybridError::Upright {
                reason: "the configuration does not lie on the constraint subspace",
            });
        }
        Ok(r.iter().copied().collect())
    }

    /// A reduced-space path mapped state by state to the full space.
    pub fn lift_path(&self, path: &Path) -> Path {
        let mut out = Path::new(self.full_dimension());
        let mut full = vec![0.0; self.full_dimension()];
        for s in path.states() {
            self.to_full(s, &mut full);
            out.push(&full);
        }
        out
    }
}

/// A checker of reduced states: maps to the full configuration and asks the full checker.
#[derive(Debug, Clone)]
pub struct SubspaceChecker<'a, V> {
    subspace: &'a AffineSubspace,
    inner: &'a V,
}

impl<'a, V: ValidityChecker> SubspaceChecker<'a, V> {
    /// Wraps a full-space checker.
    pub fn new(subspace: &'a AffineSubspace, inner: &'a V) -> Self {
        Self { subspace, inner }
    }
}

impl<V: ValidityChecker> ValidityChecker for SubspaceChecker<'_, V> {
    #[inline]
    fn is_valid(&self, r: &[f64]) -> bool {
        let mut full = [0.0; MAX_FULL_DIM];
        let n = self.subspace.full_dimension();
        self.subspace.to_full(r, &mut full[..n]);
        self.inner.is_valid(&full[..n])
    }

    fn contact(&self, r: &[f64]) -> Option<splice_rrt::Contact> {
        let mut full = [0.0; MAX_FULL_DIM];
        let n = self.subspace.full_dimension();
        self.subspace.to_full(r, &mut full[..n]);
        self.inner.contact(&full[..n])
    }
}
