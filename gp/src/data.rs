//! Input validation shared by fitting, grouping and prediction.

use faer::MatRef;

use crate::error::{GpError, Result};

/// Checks training inputs and targets: non-empty, same length, all finite.
pub(crate) fn validate_xy(x: MatRef<'_, f64>, y: &[f64]) -> Result<()> {
    if x.nrows() == 0 || y.is_empty() {
        return Err(GpError::EmptyData {
            what: "training data",
        });
    }
    if x.ncols() == 0 {
        return Err(GpError::EmptyData {
            what: "input dimensions",
        });
    }
    if y.len() != x.nrows() {
        return Err(GpError::DimensionMismatch {
            expected: x.nrows(),
            got: y.len(),
            what: "y length vs rows of x",
        });
    }
    validate_x(x, "x")?;
    if let Some(index) = y.iter().position(|v| !v.is_finite()) {
        return Err(GpError::NonFinite { what: "y", index });
    }
    Ok(())
}

/// Checks that every entry of `x` is finite; the error names the row.
pub(crate) fn validate_x(x: MatRef<'_, f64>, what: &'static str) -> Result<()> {
    for i in 0..x.nrows() {
        for j in 0..x.ncols() {
            if !x[(i, j)].is_finite() {
                return Err(GpError::NonFinite { what, index: i });
            }
        }
    }
    Ok(())
}

/// Checks a per-point noise vector: right length, positive, finite.
pub(crate) fn validate_noise(noise: &[f64], n: usize) -> Result<()> {
    if noise.len() != n {
        return Err(GpError::DimensionMismatch {
            expected: n,
            got: noise.len(),
            what: "noise length vs number of points",
        });
    }
    if let Some(index) = noise.iter().position(|v| !v.is_finite() || *v <= 0.0) {
        return Err(GpError::InvalidNoise {
            index,
            value: noise[index],
        });
    }
    Ok(())
}
