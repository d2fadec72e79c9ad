//! The exact GP's fit: resolves data-scaled defaults, then chooses the solver — the exact
//! state-space form where it applies ([`Solver::Auto`]), dense algebra otherwise. The one place
//! that knows both solvers; neither knows the other.

use faer::MatRef;

use super::gp::{ExactGp, Factor};
use super::params::{GpParams, Solver};
use crate::data::validate_xy;
use crate::error::{GpError, Result};
use crate::fit::FitSpec;
use crate::hyperparameter::Bounds;
use crate::kernel::Kernel;
use crate::statespace::{MaternOrder, StateSpaceParams};

impl<K: Kernel> FitSpec for GpParams<K> {
    type Model = ExactGp<K>;
    type Error = GpError;

    /// Fits the GP: resolves the starts and bounds on this data ([`crate::Units`]), optimises
    /// the hyperparameters (unless switched off) by maximising the LML from the start and the
    /// seeded restarts (in parallel), then factorises once more with the jitter policy.
    ///
    /// Inside the optimiser a failed Cholesky (or a non-positive innovation variance of the
    /// state-space form) scores −LML = +inf (a bad step, not an abort).
    ///
    /// # Errors
    /// [`GpError::EmptyData`], [`GpError::DimensionMismatch`], [`GpError::NonFinite`] and
    /// [`GpError::ValueTooLarge`] (with the row of `x` or index of `y`),
    /// [`GpError::InvalidNoise`], [`GpError::InvalidHyperparameter`] (noise bounds, or a start
    /// or bound invalid once scaled to the data), [`GpError::InfiniteBoundsWithRestarts`],
    /// [`GpError::TooManyRestarts`], [`GpError::ReductionUnsupported`],
    /// [`GpError::TooManyPoints`] (dense solver only), [`GpError::OptimizerFailed`], [`GpError::NotPositiveDefinite`], and
    /// [`GpError::NonFiniteResult`] if the fitted LML or a hyperparameter is not finite.
    fn fit(&self, x: MatRef<'_, f64>, y: &[f64]) -> Result<ExactGp<K>> {
        validate_xy(x, y)?;
        self.kernel.check_input_dim(x.ncols())?;
        let p = self.resolved(x, y)?;
        if p.solver == Solver::Auto
            && x.ncols() == 1
            && let Some(form) = p.kernel.state_space_form()
            && let (Some(order), Some(length_scale)) = (form.order, form.length_scale)
        {
            return p.fit_state_space(x, y, order, form.signal, length_scale);
        }
        p.fit_dense(x, y)
    }
}

impl<K: Kernel> GpParams<K> {
    /// The fit by the exact state-space form (see [`Solver::Auto`]) of validated data with
    /// absolute parameters: same starts, bounds, restarts and seed as the dense fit, so the
    /// same optimum.
    fn fit_state_space(
        &self,
        x: MatRef<'_, f64>,
        y: &[f64],
        order: MaternOrder,
        signal: (f64, Bounds),
        length_scale: (f64, Bounds),
    ) -> Result<ExactGp<K>> {
        let xs: Vec<f64> = (0..x.nrows()).map(|i| x[(i, 0)]).collect();
        let ss = StateSpaceParams::new(order)
            .signal_variance(signal.0, signal.1)
            .length_scale(length_scale.0, length_scale.1)
            .noise(self.noise.clone())
            .prior_mean(self.prior_mean)
            .optimizer(self.optimizer)
            .restarts(self.restarts)
            .seed(self.seed)
            .optimize(self.optimize)
            .fit_validated(&xs, y)?;
        let mut kernel = self.kernel.clone();
        let theta = ss.theta();
        // the state-space θ is (σ_f², ℓ, σ_n²) restricted to the free ones: the kernel's first
        kernel.set_theta(theta.get(..kernel.n_free()).unwrap_or(&theta))?;
        let prior_mean = ss.prior_mean();
        let yc: Vec<f64> = y.iter().map(|v| v - prior_mean).collect();
        Ok(ExactGp {
            kernel,
            noise: ss.noise().clone(),
            prior_mean,
            lml: ss.log_marginal_likelihood(),
            grad: ss.log_marginal_likelihood_gradient().to_vec(),
            report: ss.report().clone(),
            // ungrouped: only the on-demand dense covariance uses it, and grouping costs a sort
            system: self.full_system(x, &yc),
            jitter: self.jitter,
            factor: Factor::StateSpace(Box::new(ss)),
        })
    }
}
