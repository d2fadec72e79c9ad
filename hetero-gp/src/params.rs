//! Parameters of the EM-like loop.

use std::marker::PhantomData;

use faer::MatRef;
use splice_gp::{FitSpec, LengthScaleKernel, SquaredExponential};

use crate::defaults;
use crate::error::{HeteroError, Result};
use crate::estimator::Estimator;
use crate::model::HeteroGp;

/// Everything a heteroscedastic fit needs besides the data; a builder with defaults, fitted
/// through [`FitSpec`] (one channel) or [`splice_gp::fit_channels`] (many, in parallel).
///
/// `B` is the radial kernel of both the mean GP and the noise GP (σ_f² · B(ℓ)); the spec holds no
/// data, its exact GPs use the paper's data-scaled defaults resolved on each channel.
///
/// Defaults: the automatic E-step ([`Estimator::Auto`]: the replicate estimator on replicated
/// grids, else the bias-corrected closed form), at most [`defaults::MAX_ITER`] iterations, convergence when
/// the G3 likelihood changes by less than [`defaults::TOL_LML`] nats *and* the log-noise at the
/// training inputs by less than [`defaults::TOL_LOG_NOISE`]; G1 with
/// [`defaults::MEAN_RESTARTS`] restarts, G2 fitted fresh every iteration with
/// [`defaults::NOISE_RESTARTS`], G3 warm-started from the previous kernel; noise floor
/// [`defaults::NOISE_FLOOR`] times var(y).
#[derive(Debug, Clone, PartialEq)]
pub struct HeteroParams<B = SquaredExponential> {
    pub(crate) estimator: Estimator,
    pub(crate) max_iter: usize,
    pub(crate) tol_lml: f64,
    pub(crate) tol_log_noise: f64,
    pub(crate) mean_restarts: usize,
    pub(crate) noise_restarts: usize,
    pub(crate) seed: u64,
    pub(crate) noise_floor: f64,
    pub(crate) warm_start: bool,
    pub(crate) keep_best: bool,
    pub(crate) bias_correction: bool,
    kernel: PhantomData<fn() -> B>,
}

impl<B> Default for HeteroParams<B> {
    fn default() -> Self {
        Self {
            estimator: Estimator::default(),
            max_iter: defaults::MAX_ITER,
            tol_lml: defaults::TOL_LML,
            tol_log_noise: defaults::TOL_LOG_NOISE,
            mean_restarts: defaults::MEAN_RESTARTS,
            noise_restarts: defaults::NOISE_RESTARTS,
            seed: defaults::SEED,
            noise_floor: defaults::NOISE_FLOOR,
            warm_start: true,
            keep_best: true,
            bias_correction: defaults::BIAS_CORRECTION,
            kernel: PhantomData,
        }
    }
}

impl<B> HeteroParams<B> {
    /// The defaults listed on the type.
    pub fn new() -> Self {
        Self::default()
    }

    /// Sets the E-step estimator.
    pub fn estimator(mut self, estimator: Estimator) -> Self {
        self.estimator = estimator;
        self
    }

    /// Maximum number of iterations (≥ 1).
    pub fn max_iter(mut self, n: usize) -> Self {
        self.max_iter = n;
        self
    }

    /// Convergence tolerance on the change of the G3 log marginal likelihood (nats).
    pub fn tol_lml(mut self, tol: f64) -> Self {
        self.tol_lml = tol;
        self
    }

    /// Convergence tolerance on the change of ln r at the training inputs.
    pub fn tol_log_noise(mut self, tol: f64) -> Self {
        self.tol_log_noise = tol;
        self
    }

    /// Random restarts of the homoscedastic start G1.
    pub fn mean_restarts(mut self, n: usize) -> Self {
        self.mean_restarts = n;
        self
    }

    /// Random restarts of the noise GP G2 (each iteration).
    pub fn noise_restarts(mut self, n: usize) -> Self {
        self.noise_restarts = n;
        self
    }

    /// Seed of the restart samplers.
    pub fn seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// Noise floor relative to var(y) (ddof 0); see [`defaults::NOISE_FLOOR`].
    pub fn noise_floor(mut self, floor: f64) -> Self {
        self.noise_floor = floor;
        self
    }

    /// Whether G3 starts from the previous iteration's kernel (else from G1's start).
    pub fn warm_start(mut self, warm: bool) -> Self {
        self.warm_start = warm;
        self
    }

    /// Whether to keep the iterate with the highest G3 likelihood (default) or the last one.
    ///
    /// The loop is not monotone in the likelihood, so the last iterate can be worse than an
    /// earlier one; keeping the last reproduces implementations that simply run the loop.
    pub fn keep_best(mut self, keep_best: bool) -> Self {
        self.keep_best = keep_best;
        self
    }

    /// Whether the closed-form E-step subtracts the bias of ln r (default), so that the loop's
    /// fixed point is the noise level itself rather than about 8 % below it in sd, and gives the
    /// noise GP the known variance of ln r as its noise instead of fitting one; `false`
    /// reproduces Kersting et al.'s estimator (and the reference implementations) exactly.
    pub fn bias_correction(mut self, correct: bool) -> Self {
        self.bias_correction = correct;
        self
    }

    /// The E-step estimator.
    pub fn estimator_kind(&self) -> Estimator {
        self.estimator
    }

    pub(crate) fn validate(&self) -> Result<()> {
        let bad = |name, value: f64, reason| {
            Err(HeteroError::InvalidParameter {
                name,
                value,
                reason,
            })
        };
        if self.max_iter == 0 {
            return bad("max_iter", 0.0, "at least one iteration is needed");
        }
        if !(self.tol_lml.is_finite() && self.tol_lml >= 0.0) {
            return bad("tol_lml", self.tol_lml, "must be finite and >= 0");
        }
        if !(self.tol_log_noise.is_finite() && self.tol_log_noise >= 0.0) {
            return bad(
                "tol_log_noise",
                self.tol_log_noise,
                "must be finite and >= 0",
            );
        }
        if !(self.noise_floor.is_finite()
            && self.noise_floor > 0.0
            && self.noise_floor < defaults::NOISE_CEILING)
        {
            return bad(
                "noise_floor",
                self.noise_floor,
                "must be positive, finite and below the ceiling",
            );
        }
        if let Estimator::MonteCarlo { samples: 0, .. } = self.estimator {
            return bad(
                "samples",
                0.0,
                "the Monte-Carlo estimator needs >= 1 sample",
            );
        }
        Ok(())
    }
}

impl<B: LengthScaleKernel> FitSpec for HeteroParams<B> {
    type Model = HeteroGp<B>;
    type Error = HeteroError;

    /// Fits the most-likely heteroscedastic GP (Kersting et al. 2007) with the radial kernel
    /// `B` (σ_f² · B(ℓ)) for both the mean GP and the noise GP; see the crate docs.
    ///
    /// # Errors
    /// [`HeteroError::InvalidParameter`], [`HeteroError::TooFewDistinctInputs`],
    /// [`HeteroError::TooFewReplicates`] (replicate estimator); bad data (NaN/inf or too large
    /// values, empty or mismatched) and a non-finite model in original units as
    /// [`HeteroError::Gp`]; an exact GP's failure (not positive definite, too many restarts, a
    /// non-finite LML or hyperparameter) as [`HeteroError::Stage`], naming G1, G2 or G3 and the
    /// iteration.
    fn fit(&self, x: MatRef<'_, f64>, y: &[f64]) -> Result<HeteroGp<B>> {
        crate::fit::fit(self, x, y)
    }
}
