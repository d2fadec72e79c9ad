//! The fitted exact GP: hyperparameters, likelihood, and predictions from whichever factor the
//! fit chose (dense Cholesky or the state-space model).

use faer::{Mat, MatRef};

use crate::data::{check_result, validate_x};
use crate::error::{GpError, Result};
use crate::kernel::{Kernel, Points};
use crate::linalg::{self, Jitter};
use crate::lml::System;
use crate::model::{FitReport, Noise, Prediction, Regressor};
use crate::statespace::StateSpaceGp;

/// What predictions are computed from.
#[derive(Debug, Clone)]
pub(super) enum Factor {
    /// The Cholesky factor L of K + noise and α = (K + noise)⁻¹ (y − m).
    Dense {
        /// L.
        l: Mat<f64>,
        /// α.
        alpha: Vec<f64>,
    },
    /// The state-space model (Kalman filter and smoother); a dense factor is built on demand
    /// for the full covariance only.
    StateSpace(Box<StateSpaceGp>),
}

/// An exact GP fitted to data.
#[derive(Debug, Clone)]
pub struct ExactGp<K> {
    pub(super) kernel: K,
    pub(super) noise: Noise,
    pub(super) prior_mean: f64,
    pub(super) factor: Factor,
    pub(super) lml: f64,
    pub(super) grad: Vec<f64>,
    pub(super) report: FitReport,
    pub(super) system: System,
    pub(super) jitter: Jitter,
}

impl<K: Kernel> ExactGp<K> {
    /// The fitted kernel.
    pub fn kernel(&self) -> &K {
        &self.kernel
    }

    /// The fitted noise model.
    pub fn noise(&self) -> &Noise {
        &self.noise
    }

    /// The fitted homoscedastic noise variance, `None` for per-point noise.
    pub fn noise_variance(&self) -> Option<f64> {
        self.noise.variance()
    }

    /// The prior mean value used (the data mean for [`crate::PriorMean::DataMean`]).
    pub fn prior_mean(&self) -> f64 {
        self.prior_mean
    }

    /// The fit report.
    pub fn report(&self) -> &FitReport {
        &self.report
    }

    /// The LML at the fitted hyperparameters.
    pub fn log_marginal_likelihood(&self) -> f64 {
        self.lml
    }

    /// Its gradient with respect to theta (kernel log-hyperparameters, then log σ² if free).
    pub fn log_marginal_likelihood_gradient(&self) -> &[f64] {
        &self.grad
    }

    /// The fitted theta (kernel's free log-hyperparameters, then log σ² if free).
    pub fn theta(&self) -> Vec<f64> {
        let mut t = self.kernel.theta();
        if self.noise.is_free()
            && let Some(v) = self.noise.variance()
        {
            t.push(v.ln());
        }
        t
    }

    /// LML and gradient at another theta, on the same training data (scikit-learn's
    /// `log_marginal_likelihood(theta, eval_gradient=True)`); no jitter is added.
    ///
    /// # Errors
    /// [`GpError::ThetaLength`], [`GpError::NonFinite`], [`GpError::NotPositiveDefinite`].
    pub fn log_marginal_likelihood_at(&self, theta: &[f64]) -> Result<(f64, Vec<f64>)> {
        let nk = self.kernel.n_free();
        let free = self.noise.is_free();
        let expected = nk + usize::from(free);
        crate::hyperparameter::check_theta(theta, expected)?;
        let mut k = self.kernel.clone();
        k.set_theta(&theta[..nk])?;
        let s2 = if free {
            theta[nk].exp()
        } else {
            self.noise.variance().unwrap_or(f64::NAN)
        };
        if let Factor::StateSpace(ss) = &self.factor {
            return ss.log_marginal_likelihood_at(theta);
        }
        let e = self.system.evaluate(&k, s2, true, free, None)?;
        Ok((e.lml, e.grad))
    }

    /// Whether the fit used the exact state-space form ([`crate::Solver::Auto`]).
    pub fn is_state_space(&self) -> bool {
        matches!(self.factor, Factor::StateSpace(_))
    }

    fn test_points(&self, x: MatRef<'_, f64>) -> Result<Points> {
        let d = self.system.points.dim();
        if x.ncols() != d {
            return Err(GpError::DimensionMismatch {
                expected: d,
                got: x.ncols(),
                what: "columns of test inputs",
            });
        }
        validate_x(x, "test inputs")?;
        Ok(Points::new(x))
    }

    /// L⁻¹ K(X_train, X_*).
    fn v_matrix(&self, l: MatRef<'_, f64>, xs: &Points) -> (Mat<f64>, Mat<f64>) {
        let ks = self.kernel.cross_points(&self.system.points, xs);
        let mut v = ks.clone();
        linalg::solve_lower(l, &mut v);
        (ks, v)
    }

    /// Predictive marginals; see [`Regressor::predict`].
    ///
    /// # Errors
    /// [`GpError::DimensionMismatch`], [`GpError::NonFinite`], [`GpError::ValueTooLarge`],
    /// [`GpError::NonFiniteResult`].
    pub fn predict(&self, x: MatRef<'_, f64>) -> Result<Prediction> {
        let xs = self.test_points(x)?;
        let (l, alpha) = match &self.factor {
            Factor::Dense { l, alpha } => (l, alpha),
            Factor::StateSpace(ss) => {
                let col: Vec<f64> = (0..x.nrows()).map(|i| x[(i, 0)]).collect();
                return StateSpaceGp::predict(ss, &col);
            }
        };
        let q = xs.len();
        let (ks, v) = self.v_matrix(l.as_ref(), &xs);
        let kdiag = self.kernel.diag_points(&xs);
        let m = alpha.len();
        let mut mean = Vec::with_capacity(q);
        let mut latent_var = Vec::with_capacity(q);
        for j in 0..q {
            let mu: f64 = (0..m).map(|i| ks[(i, j)] * alpha[i]).sum();
            mean.push(mu + self.prior_mean);
            let vv: f64 = (0..m).map(|i| v[(i, j)].powi(2)).sum();
            latent_var.push((kdiag[j] - vv).max(0.0));
        }
        check_result(&mean, "predictive mean")?;
        check_result(&latent_var, "predictive variance")?;
        let noise_var = vec![self.noise.variance().unwrap_or(0.0); q];
        Ok(Prediction {
            mean,
            latent_var,
            noise_var,
        })
    }

    /// Full posterior covariance of the latent function at the rows of `x`.
    ///
    /// # Errors
    /// [`GpError::DimensionMismatch`], [`GpError::NonFinite`], [`GpError::ValueTooLarge`],
    /// [`GpError::NonFiniteResult`].
    pub fn predict_cov(&self, x: MatRef<'_, f64>) -> Result<Mat<f64>> {
        let xs = self.test_points(x)?;
        let dense;
        let l = match &self.factor {
            Factor::Dense { l, .. } => l.as_ref(),
            Factor::StateSpace(_) => {
                let s2 = self.noise.variance().unwrap_or(f64::NAN);
                dense = self
                    .system
                    .evaluate(&self.kernel, s2, false, false, Some(&self.jitter))?;
                dense.llt.L()
            }
        };
        let (_, v) = self.v_matrix(l, &xs);
        let kss = self.kernel.gram_points(&xs);
        let vtv = v.transpose() * &v;
        let q = xs.len();
        let entries: Vec<f64> = (0..q * q)
            .map(|k| kss[(k % q, k / q)] - vtv[(k % q, k / q)])
            .collect();
        check_result(&entries, "predictive covariance (column-major entry)")?;
        Ok(Mat::from_fn(q, q, |i, j| entries[i + j * q]))
    }

    /// The jitter policy the model was fitted with.
    pub fn jitter_policy(&self) -> &Jitter {
        &self.jitter
    }
}

impl<K: Kernel> Regressor for ExactGp<K> {
    fn predict(&self, x: MatRef<'_, f64>) -> Result<Prediction> {
        ExactGp::predict(self, x)
    }
    fn log_marginal_likelihood(&self) -> f64 {
        self.lml
    }
    fn n_points(&self) -> usize {
        self.report.n_points
    }
}
