//! Exact GP regression: parameters, fitting, the fitted model and its predictions.

use faer::{Mat, MatRef};

use crate::data::{check_result, check_value, validate_noise, validate_x, validate_xy};
use crate::defaults;
use crate::error::{GpError, Result};
use crate::grouped::GroupedData;
use crate::hyperparameter::Bounds;
use crate::kernel::{Constant, Kernel, LengthScaleKernel, LengthScales, Points, Product};
use crate::linalg::{self, Jitter};
use crate::lml::System;
use crate::optimize::{OptimizationReport, Optimizer, optimize_with_restarts};
use crate::statespace::{MaternOrder, StateSpaceGp, StateSpaceParams};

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

    fn is_free(&self) -> bool {
        matches!(self, Self::Homoscedastic { bounds, .. } if bounds.is_free())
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

/// Whether to reduce repeated inputs to their distinct values (METHOD §6.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reduction {
    /// Reduce when some input repeats and the kernel has no white-noise term.
    Auto,
    /// Always use the reduced system (an error with a white-noise kernel term).
    On,
    /// Always use all N points.
    Off,
}

/// How the likelihood is computed during the fit, and predictions after it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Solver {
    /// The state-space (Kalman) form where it is exact — one input column and a kernel
    /// σ_f² · Matérn-3/2 or 5/2 ([`Kernel::state_space_form`]): O(N) per likelihood evaluation
    /// and per prediction instead of O(N³), the same model and optimum to rounding (1e-12 on
    /// the fixtures). Dense algebra for everything else. The state-space form needs neither the
    /// [`Reduction`] setting (it groups repeated inputs exactly by itself) nor [`Jitter`] (it
    /// factorises nothing); a dense factor for [`ExactGp::predict_cov`] uses the jitter policy.
    Auto,
    /// Dense Cholesky always.
    Dense,
}

/// Everything a fit needs besides the data; a builder with defaults.
///
/// Defaults of [`GpParams::new`]: homoscedastic noise starting at 0.1 with bounds `[1e-5, 1e5]`,
/// zero prior mean, L-BFGS, no random restarts, seed 0, automatic reduction, the automatic
/// [`Solver`], optimisation on, the default [`Jitter`] policy. [`GpParams::paper`] gives the
/// paper's data-scaled model.
#[derive(Debug, Clone, PartialEq)]
pub struct GpParams<K> {
    kernel: K,
    noise: Noise,
    prior_mean: PriorMean,
    optimizer: Optimizer,
    restarts: usize,
    seed: u64,
    reduction: Reduction,
    solver: Solver,
    optimize: bool,
    jitter: Jitter,
}

/// The paper's kernel: signal variance times a radial kernel.
pub type PaperKernel<B = crate::kernel::SquaredExponential> = Product<Constant, B>;

impl<B: LengthScaleKernel> GpParams<PaperKernel<B>> {
    /// The paper's model (eq. 1-4): σ_f² · k(ℓ) + homoscedastic σ_n², prior mean = data mean,
    /// L-BFGS from a documented start with [`defaults::RESTARTS`] seeded restarts.
    ///
    /// Data-scaled like scikit-learn with `normalize_y=True`: with v = var(y) (ddof 0) and
    /// s = the largest span of the input columns, σ_f² starts at v, σ_n² at 0.1 v, ℓ at 0.1 s;
    /// the variance bounds are `[1e-5 v, 1e5 v]`, the length-scale bounds `[1e-5 s, 1e5 s]`
    /// (on t ∈ [0, 1] exactly scikit-learn's bounds and start).
    ///
    /// # Errors
    /// As [`GpParams::fit`] for bad data.
    pub fn paper(x: MatRef<'_, f64>, y: &[f64]) -> Result<Self> {
        validate_xy(x, y)?;
        let n = y.len() as f64;
        let mean = y.iter().sum::<f64>() / n;
        let var = y.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n;
        let v = if var.is_finite() && var > 0.0 {
            var
        } else {
            1.0
        };
        let mut span: f64 = 0.0;
        for j in 0..x.ncols() {
            let col = (0..x.nrows()).map(|i| x[(i, j)]);
            let (lo, hi) = col.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), c| {
                (a.min(c), b.max(c))
            });
            span = span.max(hi - lo);
        }
        let s = if span.is_finite() && span > 0.0 {
            span
        } else {
            1.0
        };
        let (lo, hi) = (defaults::BOUND_LO, defaults::BOUND_HI);
        let signal = Constant::new(defaults::SIGNAL_VARIANCE_START * v)?
            .with_bounds(Bounds::interval(lo * v, hi * v))?;
        let ls = LengthScales::isotropic(defaults::LENGTH_SCALE_START * s)?
            .with_bounds(Bounds::interval(lo * s, hi * s))?;
        let kernel = Product::new(signal, B::from_length_scales(ls));
        Ok(Self::new(kernel)
            .noise(Noise::Homoscedastic {
                variance: defaults::NOISE_VARIANCE_START * v,
                bounds: Bounds::interval(lo * v, hi * v),
            })
            .prior_mean(PriorMean::DataMean)
            .restarts(defaults::RESTARTS))
    }
}

impl<K: Kernel> GpParams<K> {
    /// Parameters around `kernel` with the defaults listed on the type.
    pub fn new(kernel: K) -> Self {
        Self {
            kernel,
            noise: Noise::homoscedastic(0.1),
            prior_mean: PriorMean::Zero,
            optimizer: Optimizer::default(),
            restarts: 0,
            seed: defaults::SEED,
            reduction: Reduction::Auto,
            solver: Solver::Auto,
            optimize: true,
            jitter: Jitter::default(),
        }
    }

    /// Sets the solver.
    pub fn solver(mut self, solver: Solver) -> Self {
        self.solver = solver;
        self
    }

    /// Sets the noise model.
    pub fn noise(mut self, noise: Noise) -> Self {
        self.noise = noise;
        self
    }

    /// Sets the prior mean.
    pub fn prior_mean(mut self, prior_mean: PriorMean) -> Self {
        self.prior_mean = prior_mean;
        self
    }

    /// Sets the optimiser.
    pub fn optimizer(mut self, optimizer: Optimizer) -> Self {
        self.optimizer = optimizer;
        self
    }

    /// Number of random restarts besides the kernel's own start.
    pub fn restarts(mut self, n: usize) -> Self {
        self.restarts = n;
        self
    }

    /// Seed of the restart sampler.
    pub fn seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// Sets the repeated-input reduction mode.
    pub fn reduction(mut self, reduction: Reduction) -> Self {
        self.reduction = reduction;
        self
    }

    /// Whether to optimise the hyperparameters (else they stay as given).
    pub fn optimize(mut self, optimize: bool) -> Self {
        self.optimize = optimize;
        self
    }

    /// Sets the jitter policy of the final factorisation.
    pub fn jitter(mut self, jitter: Jitter) -> Self {
        self.jitter = jitter;
        self
    }

    /// The kernel (start values).
    pub fn kernel(&self) -> &K {
        &self.kernel
    }

    /// The noise model (start values).
    pub fn noise_model(&self) -> &Noise {
        &self.noise
    }

    /// Fits the GP: optimises the hyperparameters (unless switched off) by maximising the LML
    /// from the given start and the seeded restarts (in parallel), then factorises once more
    /// with the jitter policy.
    ///
    /// Inside the optimiser a failed Cholesky scores −LML = +inf (a bad step, not an abort).
    ///
    /// # Errors
    /// [`GpError::EmptyData`], [`GpError::DimensionMismatch`], [`GpError::NonFinite`] and
    /// [`GpError::ValueTooLarge`] (with the row of `x` or index of `y`),
    /// [`GpError::InvalidNoise`], [`GpError::InvalidHyperparameter`] (noise bounds),
    /// [`GpError::InfiniteBoundsWithRestarts`], [`GpError::TooManyRestarts`],
    /// [`GpError::ReductionUnsupported`], [`GpError::OptimizerFailed`],
    /// [`GpError::NotPositiveDefinite`], and [`GpError::NonFiniteResult`] if the fitted LML or a
    /// hyperparameter is not finite.
    ///
    /// # References
    /// Rasmussen & Williams, GPML Alg. 2.1 and eq. 5.9.
    pub fn fit(&self, x: MatRef<'_, f64>, y: &[f64]) -> Result<ExactGp<K>> {
        validate_xy(x, y)?;
        self.kernel.check_input_dim(x.ncols())?;
        if self.solver == Solver::Auto
            && x.ncols() == 1
            && let Some(form) = self.kernel.state_space_form()
            && let (Some(order), Some(length_scale)) = (form.order, form.length_scale)
        {
            return self.fit_state_space(x, y, order, form.signal, length_scale);
        }
        let n = y.len();
        let mut sigma2 = match &self.noise {
            Noise::Homoscedastic { variance, bounds } => {
                if !variance.is_finite() || *variance <= 0.0 {
                    return Err(GpError::InvalidNoise {
                        index: 0,
                        value: *variance,
                    });
                }
                bounds.validate("noise_variance")?;
                *variance
            }
            Noise::Fixed(v) => {
                validate_noise(v, n)?;
                f64::NAN
            }
        };
        let prior_mean = match self.prior_mean {
            PriorMean::Zero => 0.0,
            PriorMean::Constant(c) => {
                check_value(c, "prior mean", 0)?;
                c
            }
            PriorMean::DataMean => y.iter().sum::<f64>() / n as f64,
        };
        let yc: Vec<f64> = y.iter().map(|v| v - prior_mean).collect();
        let system = self.build_system(x, &yc)?;
        let mut kernel = self.kernel.clone();
        let nk = kernel.n_free();
        let noise_free = self.noise.is_free();
        let mut theta = kernel.theta();
        let mut bounds = kernel.bounds_log();
        if let Noise::Homoscedastic { bounds: b, .. } = &self.noise
            && let Some(bl) = b.log()
        {
            theta.push(sigma2.ln());
            bounds.push(bl);
        }
        let mut optimization = None;
        if self.optimize && !theta.is_empty() {
            let objective = |th: &[f64]| -> (f64, Vec<f64>) {
                let bad = (f64::INFINITY, vec![0.0; th.len()]);
                let mut k = kernel.clone();
                if k.set_theta(&th[..nk]).is_err() {
                    return bad;
                }
                let s2 = if noise_free { th[nk].exp() } else { sigma2 };
                match system.evaluate(&k, s2, true, noise_free, None) {
                    Ok(e) if e.lml.is_finite() => (-e.lml, e.grad.iter().map(|g| -g).collect()),
                    _ => bad,
                }
            };
            let report = optimize_with_restarts(
                &objective,
                &theta,
                &bounds,
                self.restarts,
                self.seed,
                &self.optimizer,
            )?;
            theta.clone_from(&report.best().theta);
            optimization = Some(report);
        }
        kernel.set_theta(&theta[..nk])?;
        if noise_free {
            sigma2 = theta[nk].exp();
        }
        let eval = system.evaluate(&kernel, sigma2, true, noise_free, Some(&self.jitter))?;
        check_result(&[eval.lml], "log marginal likelihood")?;
        let natural: Vec<f64> = theta.iter().map(|t| t.exp()).collect();
        check_result(&natural, "hyperparameter (theta order)")?;
        let noise = match &self.noise {
            Noise::Homoscedastic { bounds, .. } => Noise::Homoscedastic {
                variance: sigma2,
                bounds: *bounds,
            },
            Noise::Fixed(v) => Noise::Fixed(v.clone()),
        };
        let report = FitReport {
            jitter: eval.jitter,
            reduced: system.grouped.is_some(),
            n_points: n,
            n_distinct: system.points.len(),
            optimization,
        };
        Ok(ExactGp {
            kernel,
            noise,
            prior_mean,
            factor: Factor::Dense {
                l: eval.llt.L().to_owned(),
                alpha: eval.alpha,
            },
            lml: eval.lml,
            grad: eval.grad,
            report,
            system,
            jitter: self.jitter,
        })
    }

    /// The fit by the exact state-space form (see [`Solver::Auto`]): same starts, bounds,
    /// restarts and seed as the dense fit, so the same optimum.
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
            .fit(&xs, y)?;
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

    fn build_system(&self, x: MatRef<'_, f64>, yc: &[f64]) -> Result<System> {
        let white = self.kernel.has_white_noise();
        if self.reduction == Reduction::On && white {
            return Err(GpError::ReductionUnsupported {
                reason: "the kernel has a white-noise term; use Noise instead",
            });
        }
        let homoscedastic = matches!(self.noise, Noise::Homoscedastic { .. });
        let weights = match &self.noise {
            Noise::Fixed(v) => Some(v.as_slice()),
            Noise::Homoscedastic { .. } => None,
        };
        if self.reduction != Reduction::Off && !white {
            let g = GroupedData::from_inputs(x, yc, weights)?;
            if self.reduction == Reduction::On || g.has_repeats() {
                let noise_diag = g.group_noise();
                return Ok(System {
                    points: Points::new(g.inputs()),
                    r: g.means().to_vec(),
                    noise_diag,
                    homoscedastic,
                    grouped: Some(g),
                });
            }
        }
        Ok(self.full_system(x, yc))
    }

    /// The system on all N points, ungrouped.
    fn full_system(&self, x: MatRef<'_, f64>, yc: &[f64]) -> System {
        let noise_diag = match &self.noise {
            Noise::Fixed(v) => v.clone(),
            Noise::Homoscedastic { .. } => vec![1.0; yc.len()],
        };
        System {
            points: Points::new(x),
            r: yc.to_vec(),
            noise_diag,
            homoscedastic: matches!(self.noise, Noise::Homoscedastic { .. }),
            grouped: None,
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

/// A fitted regression model; implemented by [`ExactGp`] and by the heteroscedastic GP of
/// `splice-hetero-gp`.
pub trait Regressor {
    /// Predictive marginals at the rows of `x`.
    ///
    /// # Errors
    /// [`GpError::DimensionMismatch`] (columns of `x`), [`GpError::NonFinite`] and
    /// [`GpError::ValueTooLarge`] (a test input), [`GpError::NonFiniteResult`] (a mean or
    /// variance that is not finite: never returned as a number).
    fn predict(&self, x: MatRef<'_, f64>) -> Result<Prediction>;
    /// The log marginal likelihood of the training data at the fitted hyperparameters.
    fn log_marginal_likelihood(&self) -> f64;
    /// Number of training observations.
    fn n_points(&self) -> usize;
}

/// What predictions are computed from.
#[derive(Debug, Clone)]
enum Factor {
    /// The Cholesky factor L of K + noise and α = (K + noise)⁻¹ (y − m).
    Dense { l: Mat<f64>, alpha: Vec<f64> },
    /// The state-space model (Kalman filter and smoother); a dense factor is built on demand
    /// for the full covariance only.
    StateSpace(Box<StateSpaceGp>),
}

/// An exact GP fitted to data.
#[derive(Debug, Clone)]
pub struct ExactGp<K> {
    kernel: K,
    noise: Noise,
    prior_mean: f64,
    factor: Factor,
    lml: f64,
    grad: Vec<f64>,
    report: FitReport,
    system: System,
    jitter: Jitter,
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

    /// The prior mean value used (the data mean for [`PriorMean::DataMean`]).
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

    /// Whether the fit used the exact state-space form ([`Solver::Auto`]).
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
                return ss.predict(&col);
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
