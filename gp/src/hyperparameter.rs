//! Named hyperparameter specifications: natural-scale bounds, optimised in log space.

use crate::error::{GpError, Result};

/// Box bounds of one hyperparameter, on its natural (positive) scale.
///
/// The optimiser works on `ln(value)`, so `Interval { lo, hi }` becomes `(ln lo, ln hi)`;
/// `lo = 0` or `hi = inf` give an unbounded side (allowed for optimisation, not for restarts).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Bounds {
    /// Not optimised: the parameter keeps its value and has no entry in theta.
    Fixed,
    /// Free within `[lo, hi]` (natural scale, `0 <= lo < hi`).
    Interval {
        /// Lower bound (natural scale).
        lo: f64,
        /// Upper bound (natural scale).
        hi: f64,
    },
}

impl Bounds {
    /// `Interval { lo, hi }`, a shorthand.
    pub const fn interval(lo: f64, hi: f64) -> Self {
        Self::Interval { lo, hi }
    }

    /// Whether the parameter is optimised.
    pub const fn is_free(&self) -> bool {
        matches!(self, Self::Interval { .. })
    }

    /// The bounds multiplied by `factor` (fixed stays fixed): how data-scaled defaults
    /// ([`crate::Units::Data`]) become absolute.
    pub fn scaled(&self, factor: f64) -> Self {
        match *self {
            Self::Fixed => Self::Fixed,
            Self::Interval { lo, hi } => Self::Interval {
                lo: lo * factor,
                hi: hi * factor,
            },
        }
    }

    /// The bounds in log space, `None` when fixed.
    pub fn log(&self) -> Option<(f64, f64)> {
        match *self {
            Self::Fixed => None,
            Self::Interval { lo, hi } => Some((lo.ln(), hi.ln())),
        }
    }

    /// Checks that an interval is non-empty and not NaN.
    ///
    /// # Errors
    /// [`GpError::InvalidHyperparameter`] when `lo` is negative or NaN, `hi <= lo`, or `hi` is NaN.
    pub fn validate(&self, name: &'static str) -> Result<()> {
        if let Self::Interval { lo, hi } = *self {
            if lo.is_nan() || lo < 0.0 {
                return Err(GpError::InvalidHyperparameter {
                    name,
                    value: lo,
                    reason: "lower bound must be >= 0",
                });
            }
            if hi.is_nan() || hi <= lo {
                return Err(GpError::InvalidHyperparameter {
                    name,
                    value: hi,
                    reason: "upper bound must exceed the lower bound",
                });
            }
        }
        Ok(())
    }
}

/// Specification of one (possibly vector-valued) hyperparameter of a kernel.
#[derive(Debug, Clone, PartialEq)]
pub struct Hyperparameter {
    /// Name (scikit-learn's, where one exists).
    pub name: &'static str,
    /// Bounds shared by every entry.
    pub bounds: Bounds,
    /// Number of entries (e.g. one length scale per input dimension for ARD).
    pub len: usize,
    /// Current values, natural scale.
    pub values: Vec<f64>,
}

/// Checks a positive, finite hyperparameter value.
pub(crate) fn check_positive(name: &'static str, value: f64) -> Result<()> {
    if !value.is_finite() || value <= 0.0 {
        return Err(GpError::InvalidHyperparameter {
            name,
            value,
            reason: "must be positive and finite",
        });
    }
    Ok(())
}

/// Checks a theta slice: right length, all finite.
pub(crate) fn check_theta(theta: &[f64], expected: usize) -> Result<()> {
    if theta.len() != expected {
        return Err(GpError::ThetaLength {
            expected,
            got: theta.len(),
        });
    }
    if let Some(index) = theta.iter().position(|v| !v.is_finite()) {
        return Err(GpError::NonFinite {
            what: "theta",
            index,
        });
    }
    Ok(())
}
