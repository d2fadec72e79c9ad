//! The crate's one error type.

/// Everything that can go wrong when building, fitting or querying a GP.
///
/// Data-dependent problems (NaN, empty input, singular matrices, wrong lengths) are reported
/// here rather than by panicking; each variant names what was wrong and where.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GpError {
    /// No training points (or no test points where at least one is needed).
    #[error("no data: {what} is empty")]
    EmptyData {
        /// Which input was empty.
        what: &'static str,
    },
    /// Two inputs that must agree in size do not.
    #[error("dimension mismatch in {what}: expected {expected}, got {got}")]
    DimensionMismatch {
        /// Expected size.
        expected: usize,
        /// Size found.
        got: usize,
        /// Which quantity.
        what: &'static str,
    },
    /// A NaN or infinite value in the input.
    #[error("non-finite value in {what} at index {index}")]
    NonFinite {
        /// Which input.
        what: &'static str,
        /// Row (for `x`), element (for vectors) or hyperparameter index.
        index: usize,
    },
    /// A noise variance that is not a positive finite number.
    #[error("noise variance at index {index} must be positive and finite, got {value}")]
    InvalidNoise {
        /// Index of the offending point (0 for a homoscedastic variance).
        index: usize,
        /// The value given.
        value: f64,
    },
    /// Cholesky failed even after the largest jitter of the policy.
    #[error("matrix not positive definite (pivot {pivot}) even with jitter {jitter_tried:e}")]
    NotPositiveDefinite {
        /// First failing pivot.
        pivot: usize,
        /// Largest jitter tried (added to the diagonal).
        jitter_tried: f64,
    },
    /// A hyperparameter value or bound that makes no sense.
    #[error("invalid hyperparameter {name} = {value}: {reason}")]
    InvalidHyperparameter {
        /// Hyperparameter name.
        name: &'static str,
        /// The offending value.
        value: f64,
        /// Why it is invalid.
        reason: &'static str,
    },
    /// A theta vector of the wrong length.
    #[error("wrong number of hyperparameters: expected {expected}, got {got}")]
    ThetaLength {
        /// Number of free log-hyperparameters.
        expected: usize,
        /// Length given.
        got: usize,
    },
    /// Random restarts need finite bounds to draw from.
    #[error(
        "random restarts need finite bounds, but hyperparameter {index} has log bounds ({lo}, {hi})"
    )]
    InfiniteBoundsWithRestarts {
        /// Index in theta.
        index: usize,
        /// Lower log bound.
        lo: f64,
        /// Upper log bound.
        hi: f64,
    },
    /// Every optimiser start failed (all evaluations were bad values).
    #[error(
        "hyperparameter optimisation failed after {iterations} iterations (last value {last_value})"
    )]
    OptimizerFailed {
        /// Iterations of the best attempt.
        iterations: usize,
        /// Its last objective value.
        last_value: f64,
    },
    /// The explicit repeated-input reduction cannot be used with this model.
    #[error("the repeated-input reduction is not exact with a white-noise kernel term: {reason}")]
    ReductionUnsupported {
        /// Why.
        reason: &'static str,
    },
    /// A multi-output fit failed on one channel.
    #[error("channel {channel}: {source}")]
    Channel {
        /// Channel index.
        channel: usize,
        /// What went wrong there.
        source: Box<GpError>,
    },
}

/// Result alias with [`GpError`] as the default error.
pub type Result<T, E = GpError> = std::result::Result<T, E>;
