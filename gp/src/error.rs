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
    /// A data value too large for the kernel and likelihood arithmetic (see
    /// [`crate::defaults::MAX_ABS_VALUE`]), found before any computation.
    #[error(
        "{what} value {value:e} at index {index} is too large: values above {max:e} overflow f64 \
         when squared or summed in the kernel and likelihood; rescale {what} (e.g. standardise, \
         or change the units)"
    )]
    ValueTooLarge {
        /// Which input (`x`, `y`, `test inputs`).
        what: &'static str,
        /// Row (for `x`) or element (for `y`).
        index: usize,
        /// The value found.
        value: f64,
        /// The largest magnitude accepted.
        max: f64,
    },
    /// A fit or a prediction produced a NaN or an infinite value: the backstop behind the
    /// up-front data checks, so that no non-finite number is ever returned as a result.
    #[error(
        "{quantity} at index {index} is not finite ({value}): the data's scale overflows f64 \
         arithmetic in the kernel or the likelihood; rescale x and y (e.g. standardise them)"
    )]
    NonFiniteResult {
        /// Which result (`log marginal likelihood`, `hyperparameter`, `predictive mean`, ...).
        quantity: &'static str,
        /// Hyperparameter index in theta, test-input index, or 0 for a scalar.
        index: usize,
        /// The value produced.
        value: f64,
    },
    /// More random restarts than [`crate::defaults::MAX_RESTARTS`].
    #[error(
        "{requested} random restarts requested, at most {max} are allowed: each restart is a \
         full optimisation of up to a few hundred likelihood evaluations; use fewer restarts"
    )]
    TooManyRestarts {
        /// The count asked for.
        requested: usize,
        /// The documented maximum.
        max: usize,
    },
    /// More distinct inputs than the dense solver holds ([`crate::defaults::MAX_DENSE_POINTS`]).
    #[error(
        "{points} distinct inputs are too many for the dense GP solver (at most {max}: it holds \
         N × N matrices and factorises them at every step); use fewer points, or a Matérn kernel \
         on one input, which is solved in state-space form"
    )]
    TooManyPoints {
        /// Distinct inputs given.
        points: usize,
        /// The documented maximum.
        max: usize,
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
        "hyperparameter optimisation failed: the log marginal likelihood was {last_value} at every \
         start (best start: {iterations} iterations); the kernel matrix could not be factorised at \
         any hyperparameters tried: check the data's scale (rescale y, e.g. standardise it) and \
         the bounds"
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
