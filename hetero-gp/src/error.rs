//! The crate's one error type.

use splice_gp::{FitError, GpError};

/// Everything that can go wrong when fitting or querying a heteroscedastic GP.
///
/// Problems of the data found by `splice-gp`'s checks (NaN or too large values, mismatched
/// lengths) arrive wrapped in [`HeteroError::Gp`], as does a model whose likelihood or scale in
/// original units is not finite; an error inside one of the exact GPs G1, G2, G3 (a matrix that
/// is not positive definite even with jitter, too many restarts, a non-finite LML) arrives in
/// [`HeteroError::Stage`], which names the GP and the iteration.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum HeteroError {
    /// An error of the data checks shared with the exact GPs (empty, mismatched, NaN/inf or
    /// too large values) before any GP is fitted, or a non-finite result in original units.
    #[error(transparent)]
    Gp(#[from] GpError),
    /// An error of one of the exact GPs (G1, G2 or G3), with where in the loop it happened.
    #[error("{stage}{}: {source}", iteration_suffix(*.iteration))]
    Stage {
        /// Which GP.
        stage: Stage,
        /// The 1-based iteration (0 for the homoscedastic start G1).
        iteration: usize,
        /// What went wrong there.
        source: GpError,
    },
    /// The noise GP needs a few distinct inputs to say anything about how the noise varies.
    #[error("too few distinct inputs for a noise GP: {distinct} (need at least {required})")]
    TooFewDistinctInputs {
        /// Distinct inputs in the data.
        distinct: usize,
        /// The minimum ([`crate::defaults::MIN_DISTINCT_INPUTS`]).
        required: usize,
    },
    /// The replicate estimator needs at least two observations at every distinct input.
    #[error(
        "the replicate noise estimator needs >= 2 observations per input; input {input} has {count}"
    )]
    TooFewReplicates {
        /// Index of the distinct input (order of first appearance).
        input: usize,
        /// Its number of observations.
        count: usize,
    },
    /// A multi-output fit failed on one channel.
    #[error("channel {channel}: {source}")]
    Channel {
        /// Channel index (column of the outputs).
        channel: usize,
        /// What went wrong there.
        source: Box<HeteroError>,
    },
    /// A parameter of [`crate::HeteroParams`] that makes no sense.
    #[error("invalid parameter {name} = {value}: {reason}")]
    InvalidParameter {
        /// Parameter name.
        name: &'static str,
        /// The value given.
        value: f64,
        /// Why it is invalid.
        reason: &'static str,
    },
}

/// A multi-channel fit ([`splice_gp::fit_channels`]) names the failing channel with
/// [`HeteroError::Channel`].
impl FitError for HeteroError {
    fn in_channel(channel: usize, source: Self) -> Self {
        Self::Channel {
            channel,
            source: Box::new(source),
        }
    }
}

/// The three exact GPs of the EM-like loop.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    /// G1, the homoscedastic start.
    Homoscedastic,
    /// G2, the noise GP on the log-noise estimates.
    Noise,
    /// G3, the mean GP with the fixed per-point noise.
    Mean,
}

impl std::fmt::Display for Stage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::Homoscedastic => "homoscedastic start G1",
            Self::Noise => "noise GP G2",
            Self::Mean => "mean GP G3",
        })
    }
}

fn iteration_suffix(iteration: usize) -> String {
    if iteration == 0 {
        String::new()
    } else {
        format!(" (iteration {iteration})")
    }
}

/// Result alias with [`HeteroError`] as the default error.
pub type Result<T, E = HeteroError> = std::result::Result<T, E>;
