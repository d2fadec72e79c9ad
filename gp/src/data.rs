//! Input validation shared by fitting, grouping and prediction.

use faer::MatRef;

use crate::defaults;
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
    for (index, &v) in y.iter().enumerate() {
        check_value(v, "y", index)?;
    }
    Ok(())
}

/// Checks that every entry of `x` is finite and not too large; the error names the row.
pub(crate) fn validate_x(x: MatRef<'_, f64>, what: &'static str) -> Result<()> {
    for i in 0..x.nrows() {
        for j in 0..x.ncols() {
            check_value(x[(i, j)], what, i)?;
        }
    }
    Ok(())
}

/// One data value: finite, and small enough to be squared and summed
/// ([`defaults::MAX_ABS_VALUE`]); a cheap check that names the value, before any arithmetic
/// could turn it into an infinite variance or a likelihood of −inf.
pub(crate) fn check_value(v: f64, what: &'static str, index: usize) -> Result<()> {
    if !v.is_finite() {
        return Err(GpError::NonFinite { what, index });
    }
    if v.abs() > defaults::MAX_ABS_VALUE {
        return Err(GpError::ValueTooLarge {
            what,
            index,
            value: v,
            max: defaults::MAX_ABS_VALUE,
        });
    }
    Ok(())
}

/// The backstop after a fit or a prediction: every value of `values` must be finite.
pub(crate) fn check_result(values: &[f64], quantity: &'static str) -> Result<()> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(GpError::NonFiniteResult {
            quantity,
            index,
            value: values[index],
        }),
        None => Ok(()),
    }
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

/// The scales of a spec in data units ([`crate::Units::Data`]): var(y) (ddof 0) and the largest
/// span of the input columns, each 1 where degenerate (constant targets, one distinct input),
/// so that a default start never becomes 0.
pub(crate) fn data_scale(x: MatRef<'_, f64>, y: &[f64]) -> (f64, f64) {
    let n = y.len() as f64;
    let mean = y.iter().sum::<f64>() / n;
    let var = y.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n;
    let v = if var.is_finite() && var > 0.0 {
        var
    } else {
        1.0
    };
    let mut span: f64 = 0.0;
    for j in 0..x.ncols() {
        let col = (0..x.nrows()).map(|i| x[(i, j)]);
        let (lo, hi) = col.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), c| {
            (a.min(c), b.max(c))
        });
        span = span.max(hi - lo);
    }
    let s = if span.is_finite() && span > 0.0 {
        span
    } else {
        1.0
    };
    (v, s)
}
