//! One way to fit: a spec built once without data ([`FitSpec`]), fitted to any channel, and the
//! parallel multi-channel fit every spec shares ([`fit_channels`]).

use std::marker::PhantomData;

use faer::MatRef;
use rayon::prelude::*;

use crate::error::GpError;
use crate::model::Regressor;

/// Everything a fit needs besides the data, and the fit itself: implemented by
/// [`crate::GpParams`], [`crate::StateSpaceParams`] and `splice_hetero_gp::HeteroParams`.
///
/// A spec holds no data: defaults that depend on the data (the paper's starts and bounds, in
/// units of var(y) and span(x)) are resolved by [`FitSpec::fit`] from the data it is given, so
/// one spec fits channels of any scale, each with its own data-scaled start.
///
/// The trait is object safe: `Box<dyn FitSpec<Model = M, Error = E>>` works, and
/// [`FitSpec::erased`] turns specs of different model types (exact, state-space,
/// heteroscedastic) into one type, `dyn FitSpec<Model = Box<dyn Regressor + Send + Sync>,
/// Error = E>`, so a caller can choose the model per channel at run time.
pub trait FitSpec: Sync {
    /// The fitted model.
    type Model: Regressor + Send;
    /// What a fit can fail with.
    type Error: FitError;

    /// Fits the model to inputs `x` (rows are samples) and targets `y`.
    ///
    /// # Errors
    /// The spec's own (see the implementations); bad data is always an error, never a panic.
    fn fit(&self, x: MatRef<'_, f64>, y: &[f64]) -> Result<Self::Model, Self::Error>;

    /// This spec with its model boxed as a [`Regressor`] trait object and its error converted
    /// into `E`: specs of different model types then share one type.
    fn erased<E>(self) -> Erased<Self, E>
    where
        Self: Sized,
        Self::Model: Sync + 'static,
        E: FitError + From<Self::Error>,
    {
        Erased {
            spec: self,
            error: PhantomData,
        }
    }
}

/// The error of a [`FitSpec`]: it takes the shared data errors of [`GpError`] (what
/// [`fit_channels`] checks before any fit) and can say which channel failed.
pub trait FitError: From<GpError> + Send {
    /// `source`, the error of channel `channel` of a multi-channel fit.
    fn in_channel(channel: usize, source: Self) -> Self;
}

impl FitError for GpError {
    fn in_channel(channel: usize, source: Self) -> Self {
        Self::Channel {
            channel,
            source: Box::new(source),
        }
    }
}

/// A spec whose model is a boxed [`Regressor`] and whose error is `E` ([`FitSpec::erased`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Erased<S, E> {
    spec: S,
    error: PhantomData<fn() -> E>,
}

impl<S, E> Erased<S, E> {
    /// The spec inside.
    pub fn spec(&self) -> &S {
        &self.spec
    }
}

impl<S, E> FitSpec for Erased<S, E>
where
    S: FitSpec,
    S::Model: Sync + 'static,
    E: FitError + From<S::Error>,
{
    type Model = Box<dyn Regressor + Send + Sync>;
    type Error = E;

    fn fit(&self, x: MatRef<'_, f64>, y: &[f64]) -> Result<Self::Model, E> {
        Ok(Box::new(self.spec.fit(x, y)?))
    }
}

/// Fits one model per column of `ys` (N × C) on the shared inputs `x`, all from `spec`, the
/// channels in parallel (rayon). Each channel resolves the spec's data-scaled defaults from its
/// own targets, so the result equals fitting the channels one by one, bit for bit.
///
/// # Errors
/// [`GpError::EmptyData`] for no channels and [`GpError::DimensionMismatch`] for row counts
/// that differ (converted into the spec's error), and the first failing channel's error wrapped
/// by [`FitError::in_channel`] ([`GpError::Channel`], `HeteroError::Channel`).
pub fn fit_channels<S: FitSpec + ?Sized>(
    spec: &S,
    x: MatRef<'_, f64>,
    ys: MatRef<'_, f64>,
) -> Result<Vec<S::Model>, S::Error> {
    if ys.ncols() == 0 {
        return Err(GpError::EmptyData {
            what: "output channels",
        }
        .into());
    }
    if ys.nrows() != x.nrows() {
        return Err(GpError::DimensionMismatch {
            expected: x.nrows(),
            got: ys.nrows(),
            what: "rows of outputs vs rows of x",
        }
        .into());
    }
    let fits: Vec<Result<S::Model, S::Error>> = (0..ys.ncols())
        .into_par_iter()
        .map(|c| {
            let y: Vec<f64> = (0..ys.nrows()).map(|i| ys[(i, c)]).collect();
            spec.fit(x, &y)
        })
        .collect();
    fits.into_iter()
        .enumerate()
        .map(|(c, r)| r.map_err(|e| S::Error::in_channel(c, e)))
        .collect()
}
