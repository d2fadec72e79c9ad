//! The fitted heteroscedastic GP and its predictions.

use faer::{Mat, MatRef};
use splice_gp::{
    ExactGp, GpError, LengthScaleKernel, PaperKernel, Prediction, Regressor, SquaredExponential,
};

use crate::estimator::Estimator;

/// One iteration of the EM-like loop.
#[derive(Debug, Clone, PartialEq)]
pub struct IterationRecord {
    /// 1-based iteration number.
    pub iteration: usize,
    /// Log marginal likelihood of G3 (the mean GP with fixed per-point noise), original units.
    pub lml: f64,
    /// Log marginal likelihood of the noise GP G2 on its log-noise targets.
    pub noise_lml: f64,
    /// Largest change of ln r at the distinct training inputs since the previous iteration.
    pub max_log_noise_change: Option<f64>,
    /// Absolute change of `lml` since the previous iteration.
    pub lml_change: Option<f64>,
}

/// What the EM-like loop did.
#[derive(Debug, Clone, PartialEq)]
pub struct EmReport {
    /// The E-step estimator used.
    pub estimator: Estimator,
    /// Iterations run.
    pub iterations: usize,
    /// Every iteration, in order.
    pub history: Vec<IterationRecord>,
    /// The iteration whose (G2, G3) pair was kept: the one with the highest G3 likelihood (the
    /// method is not monotone and can oscillate).
    pub best_iteration: usize,
    /// Whether both tolerances were met before the iteration cap.
    pub converged: bool,
    /// Log marginal likelihood of the homoscedastic start G1, original units.
    pub homoscedastic_lml: f64,
}

impl EmReport {
    /// The kept iteration's record.
    pub fn best(&self) -> Option<&IterationRecord> {
        self.history.get(self.best_iteration.wrapping_sub(1))
    }
}

/// A most-likely heteroscedastic GP: a mean GP G3 with per-point noise exp(G2 mean) and the
/// noise GP G2 on the log noise.
///
/// Both GPs work on standardised targets (y − mean)/sd; predictions are mapped back to the
/// original units.
#[derive(Debug, Clone)]
pub struct HeteroGp<B: LengthScaleKernel = SquaredExponential> {
    pub(crate) mean_gp: ExactGp<PaperKernel<B>>,
    pub(crate) noise_gp: ExactGp<PaperKernel<B>>,
    pub(crate) homoscedastic: ExactGp<PaperKernel<B>>,
    pub(crate) y_mean: f64,
    pub(crate) y_scale: f64,
    pub(crate) log_noise_bounds: (f64, f64),
    pub(crate) n_points: usize,
    pub(crate) em: EmReport,
}

impl<B: LengthScaleKernel> HeteroGp<B> {
    /// The mean GP G3 (standardised units; its noise is the fixed per-point vector).
    pub fn mean_gp(&self) -> &ExactGp<PaperKernel<B>> {
        &self.mean_gp
    }

    /// The noise GP G2 on z = ln r (r in standardised units).
    pub fn noise_gp(&self) -> &ExactGp<PaperKernel<B>> {
        &self.noise_gp
    }

    /// The homoscedastic start G1 (standardised units), for comparison.
    pub fn homoscedastic_gp(&self) -> &ExactGp<PaperKernel<B>> {
        &self.homoscedastic
    }

    /// The EM report: iterations, likelihood history, convergence.
    pub fn em(&self) -> &EmReport {
        &self.em
    }

    /// Mean of the training targets (the standardisation offset).
    pub fn y_mean(&self) -> f64 {
        self.y_mean
    }

    /// The standardisation scale (sd of y, ddof 0; max(|mean|, 1) for identical targets).
    pub fn y_scale(&self) -> f64 {
        self.y_scale
    }

    /// Noise variance r(x) = exp(G2 mean(x)) at the rows of `x`, original units, clamped to the
    /// documented floor and ceiling.
    ///
    /// # Errors
    /// [`splice_gp::GpError::DimensionMismatch`], [`splice_gp::GpError::NonFinite`].
    pub fn noise_variance(&self, x: MatRef<'_, f64>) -> splice_gp::Result<Vec<f64>> {
        let p = self.noise_gp.predict(x)?;
        let s2 = self.y_scale * self.y_scale;
        Ok(p.mean
            .iter()
            .map(|&z| s2 * self.clamp_log(z).exp())
            .collect())
    }

    pub(crate) fn clamp_log(&self, z: f64) -> f64 {
        z.clamp(self.log_noise_bounds.0, self.log_noise_bounds.1)
    }

    /// Mean, latent variance and noise variance r(x) at the rows of `x` (eq. 6); the total
    /// variance of a new observation is [`Prediction::total_var`].
    ///
    /// # Errors
    /// [`splice_gp::GpError::DimensionMismatch`], [`splice_gp::GpError::NonFinite`],
    /// [`splice_gp::GpError::ValueTooLarge`], and [`splice_gp::GpError::NonFiniteResult`] for a
    /// mean or variance that is not finite (never returned as a number).
    pub fn predict(&self, x: MatRef<'_, f64>) -> splice_gp::Result<Prediction> {
        let p = self.mean_gp.predict(x)?;
        let noise_var = self.noise_variance(x)?;
        let s2 = self.y_scale * self.y_scale;
        let p = Prediction {
            mean: p
                .mean
                .iter()
                .map(|m| self.y_mean + self.y_scale * m)
                .collect(),
            latent_var: p.latent_var.iter().map(|v| s2 * v).collect(),
            noise_var,
        };
        for (quantity, values) in [
            ("predictive mean (original units)", &p.mean),
            ("predictive latent variance (original units)", &p.latent_var),
            ("predictive noise variance (original units)", &p.noise_var),
        ] {
            if let Some(index) = values.iter().position(|v| !v.is_finite()) {
                return Err(GpError::NonFiniteResult {
                    quantity,
                    index,
                    value: values[index],
                });
            }
        }
        Ok(p)
    }

    /// Full posterior covariance of the latent function at the rows of `x`, original units.
    ///
    /// # Errors
    /// [`splice_gp::GpError::DimensionMismatch`], [`splice_gp::GpError::NonFinite`].
    pub fn predict_cov(&self, x: MatRef<'_, f64>) -> splice_gp::Result<Mat<f64>> {
        let c = self.mean_gp.predict_cov(x)?;
        let s2 = self.y_scale * self.y_scale;
        Ok(Mat::from_fn(c.nrows(), c.ncols(), |i, j| s2 * c[(i, j)]))
    }

    /// Log marginal likelihood of the data under G3 in original units (the standardised LML
    /// minus N ln sd).
    pub fn log_marginal_likelihood(&self) -> f64 {
        self.mean_gp.log_marginal_likelihood() - self.n_points as f64 * self.y_scale.ln()
    }
}

impl<B: LengthScaleKernel> Regressor for HeteroGp<B> {
    fn predict(&self, x: MatRef<'_, f64>) -> splice_gp::Result<Prediction> {
        HeteroGp::predict(self, x)
    }
    fn log_marginal_likelihood(&self) -> f64 {
        HeteroGp::log_marginal_likelihood(self)
    }
    fn n_points(&self) -> usize {
        self.n_points
    }
}
