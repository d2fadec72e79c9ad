//! Named, documented constants (OMPL's `magic`): every default lives here.

/// First jitter tried (relative to the mean of the diagonal) when Cholesky fails.
pub const JITTER_INITIAL: f64 = 1e-10;
/// Largest relative jitter before giving up with `NotPositiveDefinite`.
pub const JITTER_MAX: f64 = 1e-4;
/// Growth factor between jitter attempts.
pub const JITTER_FACTOR: f64 = 10.0;

/// Lower bound factor of the default model (scikit-learn's 1e-5).
///
/// For variances it multiplies the data variance, which is what scikit-learn's
/// `normalize_y=True` amounts to; for length scales it multiplies the span of the inputs.
pub const BOUND_LO: f64 = 1e-5;
/// Upper bound factor of the default model (scikit-learn's 1e5).
pub const BOUND_HI: f64 = 1e5;
/// Start of the signal variance, as a fraction of the data variance (scikit-learn's 1.0).
pub const SIGNAL_VARIANCE_START: f64 = 1.0;
/// Start of the length scale as a fraction of the input span (scikit-learn's 0.1 on [0, 1]).
pub const LENGTH_SCALE_START: f64 = 0.1;
/// Start of the noise variance as a fraction of the data variance (scikit-learn's 0.1).
pub const NOISE_VARIANCE_START: f64 = 0.1;
/// Random restarts of the default model, in addition to the documented start.
pub const RESTARTS: usize = 3;
/// Most random restarts one fit accepts; more is [`crate::GpError::TooManyRestarts`].
///
/// Every restart is a full optimisation (up to [`MAX_EVAL`] likelihood evaluations, each
/// O(N³) dense or O(N) state-space), and the report keeps one record per restart: ten thousand
/// already take minutes on a few hundred points, while the best LML stops improving after a
/// few dozen starts on the project's data. The limit turns a mistyped count (10¹²) into an
/// immediate error instead of hours of work or an out-of-memory abort.
pub const MAX_RESTARTS: usize = 10_000;
/// Most distinct inputs the dense solver accepts; more is [`crate::GpError::TooManyPoints`].
///
/// The dense fit holds a few N × N matrices (N = distinct inputs after the repeated-input
/// reduction): 10 000 is 800 MB each, and every likelihood evaluation is an O(N³) Cholesky.
/// A CSV of 10⁵ rows asked for an 80 GB allocation, an abort or the kernel's out-of-memory
/// killer. One-dimensional Matérn fits take the O(N) state-space solver and have no such limit.
pub const MAX_DENSE_POINTS: usize = 10_000;
/// Largest magnitude of a data value (x, y, test inputs) a fit or prediction accepts; larger is
/// [`crate::GpError::ValueTooLarge`].
///
/// The kernel squares differences of inputs and the likelihood squares targets and sums the
/// squares over all points; f64 overflows above ≈ 1.8e308, so values beyond ≈ 1.3e154 cannot be
/// squared at all, and 1e150 leaves headroom for sums over up to 10⁸ points and for the
/// data-scaled bounds (1e5 × the data variance).
pub const MAX_ABS_VALUE: f64 = 1e150;
/// Seed of the restart sampler.
pub const SEED: u64 = 0;

/// Optimiser: stop when the projected gradient's infinity norm falls below this.
pub const GTOL: f64 = 1e-5;
/// Optimiser: stop when the relative decrease of the objective falls below this
/// (scikit-learn's L-BFGS-B `factr = 1e7` times machine epsilon).
pub const FTOL: f64 = 1e7 * f64::EPSILON;
/// Optimiser: iteration cap per start.
pub const MAX_ITER: usize = 200;
/// Optimiser: evaluation cap per start.
pub const MAX_EVAL: usize = 400;
/// L-BFGS memory.
pub const LBFGS_MEMORY: usize = 10;
/// Line search sufficient-decrease constant (Armijo).
pub const WOLFE_C1: f64 = 1e-4;
/// Line search curvature constant for L-BFGS.
pub const WOLFE_C2_LBFGS: f64 = 0.9;
/// Line search curvature constant for conjugate gradient (needs a more exact search).
pub const WOLFE_C2_CG: f64 = 0.1;
/// Line search evaluation cap.
pub const LINE_SEARCH_MAX_EVAL: usize = 20;

/// Central finite-difference step (log space) of the conformance checks.
pub const FD_STEP: f64 = 1e-5;
