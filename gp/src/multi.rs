//! Many independent outputs (channels), each with its own hyperparameters, fitted in parallel.

use faer::MatRef;
use rayon::prelude::*;

use crate::error::{GpError, Result};
use crate::gpr::{ExactGp, GpParams};
use crate::kernel::Kernel;

fn channel(ys: MatRef<'_, f64>, c: usize) -> Vec<f64> {
    (0..ys.nrows()).map(|i| ys[(i, c)]).collect()
}

/// Fits one GP per column of `ys` (N × C) on the shared inputs `x`, in parallel, building each
/// channel's parameters with `params_for(channel, y)` (e.g. [`GpParams::paper`], whose start and
/// bounds depend on the channel's data).
///
/// # Errors
/// [`GpError::EmptyData`] for no channels, [`GpError::DimensionMismatch`] for row counts that
/// differ, and the first failing channel's error wrapped in [`GpError::Channel`].
pub fn fit_channels<K, F>(
    x: MatRef<'_, f64>,
    ys: MatRef<'_, f64>,
    params_for: F,
) -> Result<Vec<ExactGp<K>>>
where
    K: Kernel,
    F: Fn(usize, &[f64]) -> Result<GpParams<K>> + Sync,
{
    if ys.ncols() == 0 {
        return Err(GpError::EmptyData {
            what: "output channels",
        });
    }
    if ys.nrows() != x.nrows() {
        return Err(GpError::DimensionMismatch {
            expected: x.nrows(),
            got: ys.nrows(),
            what: "rows of outputs vs rows of x",
        });
    }
    let results: Vec<Result<ExactGp<K>>> = (0..ys.ncols())
        .into_par_iter()
        .map(|c| {
            let y = channel(ys, c);
            params_for(c, &y).and_then(|p| p.fit(x, &y))
        })
        .collect();
    results
        .into_iter()
        .enumerate()
        .map(|(c, r)| {
            r.map_err(|e| GpError::Channel {
                channel: c,
                source: Box::new(e),
            })
        })
        .collect()
}

impl<K: Kernel> GpParams<K> {
    /// Fits one GP per column of `ys` (N × C), all from these parameters, in parallel.
    ///
    /// # Errors
    /// As [`fit_channels`].
    pub fn fit_many(&self, x: MatRef<'_, f64>, ys: MatRef<'_, f64>) -> Result<Vec<ExactGp<K>>> {
        fit_channels(x, ys, |_, _| Ok(self.clone()))
    }

    /// Fits the channels one after another (the baseline of the parallel version).
    ///
    /// # Errors
    /// As [`fit_channels`].
    pub fn fit_many_sequential(
        &self,
        x: MatRef<'_, f64>,
        ys: MatRef<'_, f64>,
    ) -> Result<Vec<ExactGp<K>>> {
        if ys.ncols() == 0 {
            return Err(GpError::EmptyData {
                what: "output channels",
            });
        }
        (0..ys.ncols())
            .map(|c| {
                self.fit(x, &channel(ys, c)).map_err(|e| GpError::Channel {
                    channel: c,
                    source: Box::new(e),
                })
            })
            .collect()
    }
}
