//! The crate's one error type.

use splice_gp::GpError;

/// Everything that can go wrong when fitting or querying a heteroscedastic GP.
///
/// Problems of the underlying exact GPs (NaN in the data, mismatched lengths, a matrix that is
/// not positive definite even with jitter) arrive wrapped in [`HeteroError::Gp`].
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum HeteroError {
    /// An error of one of the exact GPs (G1, G2 or G3).
    #[error(transparent)]
    Gp(#[from] GpError),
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

/// Result alias with [`HeteroError`] as the default error.
pub type Result<T, E = HeteroError> = std::result::Result<T, E>;
