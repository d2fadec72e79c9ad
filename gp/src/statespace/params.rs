//! Fit parameters of the state-space GP: a builder with data-scaled defaults.

use faer::MatRef;

use super::gp::StateSpaceGp;
use super::lml::{Problem, SLOT_LENGTH, SLOT_NOISE, SLOT_SIGNAL};
use super::model::MaternOrder;
use crate::data::{check_result, data_scale, validate_noise, validate_xy};
use crate::defaults;
use crate::error::{GpError, Result};
use crate::fit::FitSpec;
use crate::hyperparameter::{Bounds, check_positive};
use crate::model::{FitReport, Noise, PriorMean};
use crate::optimize::{Optimizer, optimize_with_restarts};

/// Everything a state-space fit needs besides the data, fitted through [`FitSpec`].
///
/// Defaults ([`StateSpaceParams::new`], `Default`): Matérn-5/2, and the start and bounds of
/// [`crate::GpParams::paper`], resolved on the data at fit time — with v = var(y) (ddof 0) and
/// s = span(x), σ_f² starts at v, ℓ at 0.1 s, homoscedastic σ_n² at 0.1 v, variances bounded
/// by `[1e-5 v, 1e5 v]` and ℓ by `[1e-5 s, 1e5 s]`; prior mean = data mean; L-BFGS with
/// [`defaults::RESTARTS`] seeded restarts (seed [`defaults::SEED`]).
#[derive(Debug, Clone, PartialEq)]
pub struct StateSpaceParams {
    order: MaternOrder,
    signal_variance: Option<(f64, Bounds)>,
    length_scale: Option<(f64, Bounds)>,
    noise: Option<Noise>,
    prior_mean: PriorMean,
    optimizer: Optimizer,
    restarts: usize,
    seed: u64,
    optimize: bool,
}

impl Default for StateSpaceParams {
    fn default() -> Self {
        Self::new(MaternOrder::default())
    }
}

impl StateSpaceParams {
    /// The defaults listed on the type, with the given kernel order.
    pub fn new(order: MaternOrder) -> Self {
        Self {
            order,
            signal_variance: None,
            length_scale: None,
            noise: None,
            prior_mean: PriorMean::DataMean,
            optimizer: Optimizer::default(),
            restarts: defaults::RESTARTS,
            seed: defaults::SEED,
            optimize: true,
        }
    }

    /// Sets the kernel order.
    pub fn order(mut self, order: MaternOrder) -> Self {
        self.order = order;
        self
    }

    /// Start (or fixed value, with [`Bounds::Fixed`]) and bounds of σ_f², instead of the
    /// data-scaled ones.
    pub fn signal_variance(mut self, value: f64, bounds: Bounds) -> Self {
        self.signal_variance = Some((value, bounds));
        self
    }

    /// Start (or fixed value) and bounds of the length scale ℓ.
    pub fn length_scale(mut self, value: f64, bounds: Bounds) -> Self {
        self.length_scale = Some((value, bounds));
        self
    }

    /// Fixes σ_f² and ℓ (the noise keeps its own setting).
    pub fn fixed_kernel(self, signal_variance: f64, length_scale: f64) -> Self {
        self.signal_variance(signal_variance, Bounds::Fixed)
            .length_scale(length_scale, Bounds::Fixed)
    }

    /// Sets the noise model: a homoscedastic hyperparameter (start and bounds, or fixed) or a
    /// known variance per observation (heteroscedastic).
    pub fn noise(mut self, noise: Noise) -> Self {
        self.noise = Some(noise);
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

    /// Number of seeded random restarts besides the documented start.
    pub fn restarts(mut self, n: usize) -> Self {
        self.restarts = n;
        self
    }

    /// Seed of the restart sampler.
    pub fn seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// Whether to optimise the free hyperparameters (else they stay at their starts).
    pub fn optimize(mut self, optimize: bool) -> Self {
        self.optimize = optimize;
        self
    }

    /// The kernel order.
    pub fn kernel_order(&self) -> MaternOrder {
        self.order
    }

    /// The fit of validated one-dimensional data (see [`FitSpec`] for [`StateSpaceParams`]);
    /// the dense GP's dispatch ([`crate::Solver::Auto`]) calls it directly.
    pub(crate) fn fit_validated(&self, x: &[f64], y: &[f64]) -> Result<StateSpaceGp> {
        let n = y.len();
        let (v, s) = data_scale(MatRef::from_column_major_slice(x, x.len(), 1), y);
        let (lo, hi) = (defaults::BOUND_LO, defaults::BOUND_HI);
        let (sf2, sf2_bounds) = self.signal_variance.unwrap_or((
            defaults::SIGNAL_VARIANCE_START * v,
            Bounds::interval(lo * v, hi * v),
        ));
        let (ell, ell_bounds) = self.length_scale.unwrap_or((
            defaults::LENGTH_SCALE_START * s,
            Bounds::interval(lo * s, hi * s),
        ));
        check_positive("signal_variance", sf2)?;
        sf2_bounds.validate("signal_variance")?;
        check_positive("length_scale", ell)?;
        ell_bounds.validate("length_scale")?;
        let noise = self.noise.clone().unwrap_or(Noise::Homoscedastic {
            variance: defaults::NOISE_VARIANCE_START * v,
            bounds: Bounds::interval(lo * v, hi * v),
        });
        let (sn2, sn2_bounds) = match &noise {
            Noise::Homoscedastic { variance, bounds } => {
                if !variance.is_finite() || *variance <= 0.0 {
                    return Err(GpError::InvalidNoise {
                        index: 0,
                        value: *variance,
                    });
                }
                bounds.validate("noise_variance")?;
                (*variance, *bounds)
            }
            Noise::Fixed(r) => {
                validate_noise(r, n)?;
                (1.0, Bounds::Fixed)
            }
        };
        let prior_mean = self.prior_mean.resolve(y)?;
        let yc: Vec<f64> = y.iter().map(|v| v - prior_mean).collect();
        let fixed = match &noise {
            Noise::Fixed(r) => Some(r.as_slice()),
            Noise::Homoscedastic { .. } => None,
        };
        let problem = Problem::new(self.order, x, &yc, fixed)?;
        let layout = Layout::new([sf2_bounds, ell_bounds, sn2_bounds]);
        let mut values = [sf2, ell, sn2];
        let mut optimization = None;
        let theta0 = layout.theta(&values);
        if self.optimize && !theta0.is_empty() {
            let objective = |th: &[f64]| -> (f64, Vec<f64>) {
                let [a, b, c] = layout.values(&values, th);
                match problem.evaluate(a, b, c) {
                    Ok((l, g)) if l.is_finite() => {
                        (-l, layout.select(&g).iter().map(|v| -v).collect())
                    }
                    _ => (f64::INFINITY, vec![0.0; th.len()]),
                }
            };
            let report = optimize_with_restarts(
                &objective,
                &theta0,
                &layout.bounds(),
                self.restarts,
                self.seed,
                &self.optimizer,
            )?;
            values = layout.values(&values, &report.best().theta);
            optimization = Some(report);
        }
        let (lml, grad) = problem.evaluate(values[0], values[1], values[2])?;
        check_result(&[lml], "log marginal likelihood")?;
        check_result(
            &values,
            "hyperparameter (signal variance, length scale, noise variance)",
        )?;
        let noise = match noise {
            Noise::Homoscedastic { bounds, .. } => Noise::Homoscedastic {
                variance: values[2],
                bounds,
            },
            fixed @ Noise::Fixed(_) => fixed,
        };
        let report = FitReport {
            jitter: 0.0,
            reduced: problem.grouped.has_repeats(),
            n_points: n,
            n_distinct: problem.seq.x.len(),
            optimization,
        };
        Ok(StateSpaceGp {
            signal_variance: values[0],
            length_scale: values[1],
            noise,
            prior_mean,
            grad: layout.select(&grad),
            lml,
            layout,
            problem,
            report,
        })
    }
}

impl FitSpec for StateSpaceParams {
    type Model = StateSpaceGp;
    type Error = GpError;

    /// Fits the GP to one-column inputs `x` (any order, repeats allowed; a slice `t` is
    /// `MatRef::from_column_major_slice(t, t.len(), 1)`, no copy) and targets `y`: maximises
    /// the exact LML (O(T) per evaluation for T distinct inputs) from the start and the seeded
    /// restarts (in parallel). The data-scaled defaults are resolved on this `x` and `y`.
    ///
    /// Inside the optimiser a non-positive innovation variance scores −LML = +inf.
    ///
    /// # Errors
    /// [`GpError::EmptyData`], [`GpError::DimensionMismatch`] (more than one column, `y` or
    /// per-point noise length), [`GpError::NonFinite`] (with the index in `x` or `y`),
    /// [`GpError::ValueTooLarge`], [`GpError::InvalidNoise`], [`GpError::InvalidHyperparameter`]
    /// (a start or bound), [`GpError::InfiniteBoundsWithRestarts`],
    /// [`GpError::TooManyRestarts`], [`GpError::OptimizerFailed`],
    /// [`GpError::NotPositiveDefinite`], and [`GpError::NonFiniteResult`] if the fitted LML or
    /// a hyperparameter is not finite.
    fn fit(&self, x: MatRef<'_, f64>, y: &[f64]) -> Result<StateSpaceGp> {
        validate_xy(x, y)?;
        if x.ncols() != 1 {
            return Err(GpError::DimensionMismatch {
                expected: 1,
                got: x.ncols(),
                what: "columns of x (state-space GPs take 1-D inputs)",
            });
        }
        let xs: Vec<f64> = (0..x.nrows()).map(|i| x[(i, 0)]).collect();
        self.fit_validated(&xs, y)
    }
}

/// Which of (σ_f², ℓ, σ_n²) are free, and their place in theta (that order, like the dense
/// GP's `Constant * Matern` kernel followed by the noise).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Layout {
    bounds: [Bounds; 3],
}

impl Layout {
    pub(crate) fn new(bounds: [Bounds; 3]) -> Self {
        Self { bounds }
    }

    fn free(&self) -> impl Iterator<Item = usize> + '_ {
        [SLOT_SIGNAL, SLOT_LENGTH, SLOT_NOISE]
            .into_iter()
            .filter(|&k| self.bounds[k].is_free())
    }

    /// Number of free log-hyperparameters.
    pub(crate) fn len(&self) -> usize {
        self.free().count()
    }

    /// ln of the free values.
    pub(crate) fn theta(&self, values: &[f64; 3]) -> Vec<f64> {
        self.free().map(|k| values[k].ln()).collect()
    }

    /// Log bounds of the free values.
    pub(crate) fn bounds(&self) -> Vec<(f64, f64)> {
        self.free().filter_map(|k| self.bounds[k].log()).collect()
    }

    /// `values` with the free entries replaced by e^theta (theta of length [`Layout::len`]).
    pub(crate) fn values(&self, values: &[f64; 3], theta: &[f64]) -> [f64; 3] {
        let mut out = *values;
        for (k, t) in self.free().zip(theta) {
            out[k] = t.exp();
        }
        out
    }

    /// The free partials of a full gradient.
    pub(crate) fn select(&self, g: &[f64; 3]) -> Vec<f64> {
        self.free().map(|k| g[k]).collect()
    }
}
