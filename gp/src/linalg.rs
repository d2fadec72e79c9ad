//! Cholesky with a reported jitter escalation, and the triangular solves built on it.

use faer::linalg::solvers::{DenseSolveCore, Llt, LltError};
use faer::linalg::triangular_solve::{
    solve_lower_triangular_in_place, solve_upper_triangular_in_place,
};
use faer::{Mat, MatRef, Par, Side};

use crate::defaults;
use crate::error::{GpError, Result};

/// How much to add to the diagonal when a Cholesky factorisation fails: relative values times
/// the mean of the diagonal, from `initial`, multiplied by `factor`, up to `max`.
///
/// The jitter actually used is reported in [`crate::FitReport::jitter`], never applied silently.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Jitter {
    /// First relative jitter tried after the plain factorisation fails.
    pub initial: f64,
    /// Largest relative jitter.
    pub max: f64,
    /// Growth factor.
    pub factor: f64,
}

impl Default for Jitter {
    fn default() -> Self {
        Self {
            initial: defaults::JITTER_INITIAL,
            max: defaults::JITTER_MAX,
            factor: defaults::JITTER_FACTOR,
        }
    }
}

fn pivot(e: LltError) -> usize {
    match e {
        LltError::NonPositivePivot { index } => index,
    }
}

/// Factorises `a` (symmetric, lower half read). With `policy = None` one attempt is made;
/// otherwise the jitter escalates. Returns the factor and the absolute jitter added.
pub(crate) fn cholesky(a: &Mat<f64>, policy: Option<&Jitter>) -> Result<(Llt<f64>, f64)> {
    let first = match Llt::new(a.as_ref(), Side::Lower) {
        Ok(l) => return Ok((l, 0.0)),
        Err(e) => pivot(e),
    };
    let Some(p) = policy else {
        return Err(GpError::NotPositiveDefinite {
            pivot: first,
            jitter_tried: 0.0,
        });
    };
    let n = a.nrows();
    let mean_diag = (0..n).map(|i| a[(i, i)].abs()).sum::<f64>() / n.max(1) as f64;
    let scale = if mean_diag.is_finite() && mean_diag > 0.0 {
        mean_diag
    } else {
        1.0
    };
    let mut rel = p.initial;
    let mut last = (first, 0.0);
    while rel <= p.max * (1.0 + 1e-12) && rel > 0.0 {
        let jitter = rel * scale;
        let mut b = a.clone();
        for i in 0..n {
            b[(i, i)] += jitter;
        }
        match Llt::new(b.as_ref(), Side::Lower) {
            Ok(l) => return Ok((l, jitter)),
            Err(e) => last = (pivot(e), jitter),
        }
        if p.factor <= 1.0 {
            break;
        }
        rel *= p.factor;
    }
    Err(GpError::NotPositiveDefinite {
        pivot: last.0,
        jitter_tried: last.1,
    })
}

/// A⁻¹ from its Cholesky factor.
pub(crate) fn inverse(llt: &Llt<f64>) -> Mat<f64> {
    llt.inverse()
}

/// Solves L L^T x = b in place.
pub(crate) fn solve_llt(l: MatRef<'_, f64>, b: &mut Mat<f64>) {
    solve_lower_triangular_in_place(l, b.as_mut(), Par::Seq);
    solve_upper_triangular_in_place(l.transpose(), b.as_mut(), Par::Seq);
}

/// Solves L x = b in place.
pub(crate) fn solve_lower(l: MatRef<'_, f64>, b: &mut Mat<f64>) {
    solve_lower_triangular_in_place(l, b.as_mut(), Par::Seq);
}
