//! The exact GP's spec: a builder with defaults, and the paper's data-scaled model.

use std::borrow::Cow;

use faer::MatRef;

use crate::data::data_scale;
use crate::defaults;
use crate::error::Result;
use crate::hyperparameter::Bounds;
use crate::kernel::{Constant, Kernel, LengthScaleKernel, LengthScales, Product};
use crate::linalg::Jitter;
use crate::model::{Noise, PriorMean};
use crate::optimize::Optimizer;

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
    /// factorises nothing); a dense factor for [`crate::ExactGp::predict_cov`] uses the jitter
    /// policy.
    Auto,
    /// Dense Cholesky always.
    Dense,
}

/// The units of the kernel's and the homoscedastic noise's start values and bounds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Units {
    /// As given.
    Absolute,
    /// Variances (signal, white and homoscedastic noise) in units of var(y) (ddof 0), length
    /// scales in units of the largest span of the input columns, both of the data passed to
    /// the fit (1 where degenerate): scikit-learn's `normalize_y=True` without rescaling the
    /// data, so that one spec serves channels of any scale ([`Kernel::scaled`]). A known
    /// per-point noise vector ([`Noise::Fixed`]) is data and stays absolute.
    Data,
}

/// Everything an exact fit needs besides the data; a builder with defaults, fitted through
/// [`crate::FitSpec`].
///
/// Defaults of [`GpParams::new`]: homoscedastic noise starting at 0.1 with bounds `[1e-5, 1e5]`,
/// zero prior mean, L-BFGS, no random restarts, seed 0, automatic reduction, the automatic
/// [`Solver`], optimisation on, the default [`Jitter`] policy, absolute [`Units`].
/// [`GpParams::paper`] gives the paper's data-scaled model.
#[derive(Debug, Clone, PartialEq)]
pub struct GpParams<K> {
    pub(crate) kernel: K,
    pub(crate) noise: Noise,
    pub(crate) prior_mean: PriorMean,
    pub(crate) optimizer: Optimizer,
    pub(crate) restarts: usize,
    pub(crate) seed: u64,
    pub(crate) reduction: Reduction,
    pub(crate) solver: Solver,
    pub(crate) optimize: bool,
    pub(crate) jitter: Jitter,
    pub(crate) units: Units,
}

/// The paper's kernel: signal variance times a radial kernel.
pub type PaperKernel<B = crate::kernel::SquaredExponential> = Product<Constant, B>;

impl<B: LengthScaleKernel> GpParams<PaperKernel<B>> {
    /// The paper's model (eq. 1-4): σ_f² · k(ℓ) + homoscedastic σ_n², prior mean = data mean,
    /// L-BFGS from a documented start with [`defaults::RESTARTS`] seeded restarts.
    ///
    /// In data units ([`Units::Data`]), resolved on the data of each fit: with v = var(y)
    /// (ddof 0) and s = the largest span of the input columns, σ_f² starts at v, σ_n² at 0.1 v,
    /// ℓ at 0.1 s; the variance bounds are `[1e-5 v, 1e5 v]`, the length-scale bounds
    /// `[1e-5 s, 1e5 s]` (on t ∈ [0, 1] exactly scikit-learn's bounds and start).
    pub fn paper() -> Self {
        let unit = Bounds::interval(defaults::BOUND_LO, defaults::BOUND_HI);
        // documented constants, valid by construction (the unit test below checks them)
        let signal = Constant::valid(defaults::SIGNAL_VARIANCE_START, unit);
        let ls = LengthScales::valid(defaults::LENGTH_SCALE_START, unit);
        Self::new(Product::new(signal, B::from_length_scales(ls)))
            .noise(Noise::Homoscedastic {
                variance: defaults::NOISE_VARIANCE_START,
                bounds: unit,
            })
            .prior_mean(PriorMean::DataMean)
            .restarts(defaults::RESTARTS)
            .units(Units::Data)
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
            units: Units::Absolute,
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

    /// Sets the units of the kernel's and the noise's starts and bounds.
    pub fn units(mut self, units: Units) -> Self {
        self.units = units;
        self
    }

    /// The kernel (start values, in [`GpParams::units_kind`]).
    pub fn kernel(&self) -> &K {
        &self.kernel
    }

    /// The noise model (start values, in [`GpParams::units_kind`]).
    pub fn noise_model(&self) -> &Noise {
        &self.noise
    }

    /// The units of the starts and bounds.
    pub fn units_kind(&self) -> Units {
        self.units
    }

    /// These parameters in absolute units for the data `x`, `y`, as a fit to that data resolves
    /// them ([`Units::Data`]): the starts and bounds the optimiser would use. Themselves when
    /// already absolute. Degenerate or invalid data gives scale 1 here; the fit reports it.
    ///
    /// # Errors
    /// [`crate::GpError::InvalidHyperparameter`] if a scaled start or bound is invalid.
    pub fn resolved(&self, x: MatRef<'_, f64>, y: &[f64]) -> Result<Cow<'_, Self>> {
        if self.units == Units::Absolute {
            return Ok(Cow::Borrowed(self));
        }
        let (v, s) = data_scale(x, y);
        let mut p = self.clone();
        p.kernel = self.kernel.scaled(v, s)?;
        p.noise = self.noise.scaled(v);
        p.units = Units::Absolute;
        Ok(Cow::Owned(p))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The documented defaults pass the checks `paper` skips: the checked constructors give
    /// the same kernel.
    #[test]
    fn paper_defaults_are_valid() {
        let unit = Bounds::interval(defaults::BOUND_LO, defaults::BOUND_HI);
        let signal = Constant::new(defaults::SIGNAL_VARIANCE_START)
            .and_then(|c| c.with_bounds(unit))
            .unwrap();
        let ls = LengthScales::isotropic(defaults::LENGTH_SCALE_START)
            .and_then(|l| l.with_bounds(unit))
            .unwrap();
        let p = GpParams::<PaperKernel>::paper();
        assert_eq!(p.kernel().k1, signal);
        assert_eq!(p.kernel().k2.length_scales(), &ls);
        assert!(matches!(p.noise_model(), Noise::Homoscedastic { bounds, .. } if *bounds == unit));
    }
}
