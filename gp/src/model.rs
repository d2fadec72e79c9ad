//! What every GP of the crate shares, below both solvers (dense and state-space): the noise
//! model, the prior mean, the fit report, predictions, and the fitted-model trait.

use faer::MatRef;

use crate::data::check_value;
use crate::defaults;
use crate::error::Result;
use crate::hyperparameter::Bounds;
use crate::optimize::OptimizationReport;

/// Observation noise, kept apart from the kernel (GPyTorch's likelihood idea), so that latent
/// and noise variances are reported separately and repeated inputs can be reduced exactly.
#[derive(Debug, Clone, PartialEq)]
pub enum Noise {
    /// One variance σ² for every observation, a hyperparameter unless `bounds` is `Fixed`.
    Homoscedastic {
        /// σ² (start value before the fit, fitted value after).
        variance: f64,
        /// Bounds of σ² (natural scale).
        bounds: Bounds,
    },
    /// A known variance per observation (the diagonal R of a heteroscedastic GP); not optimised.
    Fixed(Vec<f64>),
}

impl Noise {
    /// Homoscedastic noise starting at `variance`, bounds `[1e-5, 1e5]` (scikit-learn's).
    pub fn homoscedastic(variance: f64) -> Self {
        Self::Homoscedastic {
            variance,
            bounds: Bounds::interval(defaults::BOUND_LO, defaults::BOUND_HI),
        }
    }

    /// The homoscedastic variance, `None` for per-point noise.
    pub fn variance(&self) -> Option<f64> {
        match self {
            Self::Homoscedastic { variance, .. } => Some(*variance),
            Self::Fixed(_) => None,
        }
    }

    /// Whether σ² is a free hyperparameter (it then ends theta).
    pub(crate) fn is_free(&self) -> bool {
        matches!(self, Self::Homoscedastic { bounds, .. } if bounds.is_free())
    }

    /// A homoscedastic σ² (start and bounds) in units of var(y) made absolute; a known
    /// per-point vector is data, already absolute, and stays as it is.
    pub(crate) fn scaled(&self, variance: f64) -> Self {
        match self {
            Self::Homoscedastic {
                variance: v,
                bounds,
            } => Self::Homoscedastic {
                variance: v * variance,
                bounds: bounds.scaled(variance),
            },
            Self::Fixed(r) => Self::Fixed(r.clone()),
        }
    }
}

/// The prior mean function m(x).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PriorMean {
    /// m = 0.
    Zero,
    /// m = c.
    Constant(f64),
    /// m = the mean of the training targets (scikit-learn's `normalize_y` centring).
    DataMean,
}

impl PriorMean {
    /// The value m for targets `y` (non-empty, checked).
    ///
    /// # Errors
    /// [`crate::GpError::NonFinite`] or [`crate::GpError::ValueTooLarge`] for a bad constant.
    pub(crate) fn resolve(self, y: &[f64]) -> Result<f64> {
        match self {
            Self::Zero => Ok(0.0),
            Self::Constant(c) => check_value(c, "prior mean", 0).map(|()| c),
            Self::DataMean => Ok(y.iter().sum::<f64>() / y.len() as f64),
        }
    }
}

/// How a fit went: never-silent numerical fixes and the optimiser's account.
#[derive(Debug, Clone, PartialEq)]
pub struct FitReport {
    /// Absolute jitter added to the diagonal in the final factorisation (0 if none was needed).
    pub jitter: f64,
    /// Whether the repeated-input reduction was used.
    pub reduced: bool,
    /// Number of observations N.
    pub n_points: usize,
    /// Size of the system actually factorised (T when reduced, else N).
    pub n_distinct: usize,
    /// The hyperparameter optimisation, `None` if nothing was optimised.
    pub optimization: Option<OptimizationReport>,
}

/// Predictive marginals at test inputs.
#[derive(Debug, Clone, PartialEq)]
pub struct Prediction {
    /// Posterior mean of the latent function (plus the prior mean).
    pub mean: Vec<f64>,
    /// Posterior variance of the latent function.
    pub latent_var: Vec<f64>,
    /// Observation-noise variance at each input (0 where the model does not know it, e.g. a
    /// fixed per-point noise vector at new inputs).
    pub noise_var: Vec<f64>,
}

impl Prediction {
    /// Variance of a new observation: latent plus noise.
    pub fn total_var(&self) -> Vec<f64> {
        self.latent_var
            .iter()
            .zip(&self.noise_var)
            .map(|(a, b)| a + b)
            .collect()
    }
}

/// A fitted regression model; implemented by [`crate::ExactGp`], [`crate::StateSpaceGp`] and
/// the heteroscedastic GP of `splice-hetero-gp`, and by a `Box` of any of them (what a
/// type-erased fit, [`crate::FitSpec::erased`], returns).
pub trait Regressor {
    /// Predictive marginals at the rows of `x`.
    ///
    /// # Errors
    /// [`crate::GpError::DimensionMismatch`] (columns of `x`), [`crate::GpError::NonFinite`]
    /// and [`crate::GpError::ValueTooLarge`] (a test input), [`crate::GpError::NonFiniteResult`]
    /// (a mean or variance that is not finite: never returned as a number).
    fn predict(&self, x: MatRef<'_, f64>) -> Result<Prediction>;
    /// The log marginal likelihood of the training data at the fitted hyperparameters.
    fn log_marginal_likelihood(&self) -> f64;
    /// Number of training observations.
    fn n_points(&self) -> usize;
}

impl<R: Regressor + ?Sized> Regressor for Box<R> {
    fn predict(&self, x: MatRef<'_, f64>) -> Result<Prediction> {
        (**self).predict(x)
    }
    fn log_marginal_likelihood(&self) -> f64 {
        (**self).log_marginal_likelihood()
    }
    fn n_points(&self) -> usize {
        (**self).n_points()
    }
}
