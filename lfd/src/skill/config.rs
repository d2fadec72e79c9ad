//! How a skill is learned: grid, alignment, regressor, kernel, restarts, seed.

use splice_gp::{FitSpec, GpParams, Matern52, PaperKernel, SquaredExponential};
use splice_hetero_gp::{HeteroError, HeteroParams};

use super::fitted::{Fitted, Recorded};
use crate::defaults;
use crate::demo::Alignment;

/// Which regression model each channel gets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Regression {
    /// The heteroscedastic GP (`splice_hetero_gp::HeteroParams`, automatic E-step): r(t) follows
    /// how much the demonstrations disagree at each step, which is what makes a frame dominate
    /// where it matters (grasp, release).
    #[default]
    Heteroscedastic,
    /// The paper's homoscedastic GP ([`GpParams::paper`]): one σ_n² per channel. Cheaper; the
    /// frames then differ only by their latent variance and their overall noise level.
    Homoscedastic,
}

/// The covariance function of every channel's GP.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum KernelChoice {
    /// σ_f² · squared exponential (the paper's).
    #[default]
    SquaredExponential,
    /// σ_f² · Matérn-5/2: the homoscedastic fit runs as a state-space model in O(T).
    Matern52,
}

/// Everything [`crate::skill::Skill::learn`] needs besides the demonstrations and the robot.
#[derive(Debug, Clone, PartialEq)]
pub struct LearnConfig {
    /// Steps T every demonstration is resampled to (≥ 2).
    pub steps: usize,
    /// Time alignment before resampling.
    pub alignment: Alignment,
    /// The regression model.
    pub regression: Regression,
    /// The kernel.
    pub kernel: KernelChoice,
    /// Hyperparameter restarts per fit (of the mean GP for the heteroscedastic model); `None`
    /// keeps the regressor's documented default.
    pub restarts: Option<usize>,
    /// Seed of the restarts (same seed, same skill).
    pub seed: u64,
    /// A frame is tight where its total variance is below this fraction of its maximum
    /// ([`crate::skill::FrameVariance::tight`]); in (0, 1).
    pub tight_fraction: f64,
    /// The start coupling ([`crate::coupling`]).
    pub coupling: crate::coupling::CouplingConfig,
}

impl Default for LearnConfig {
    fn default() -> Self {
        Self {
            steps: defaults::RESAMPLE_STEPS,
            alignment: Alignment::None,
            regression: Regression::default(),
            kernel: KernelChoice::default(),
            restarts: None,
            seed: defaults::SKILL_SEED,
            tight_fraction: defaults::SKILL_TIGHT_FRACTION,
            coupling: crate::coupling::CouplingConfig::default(),
        }
    }
}

/// A fit spec of any regressor, boxed: the model choice is made at run time.
pub(crate) type Spec = Box<dyn FitSpec<Model = Box<dyn Fitted>, Error = HeteroError>>;

impl LearnConfig {
    /// The homoscedastic configuration (the paper's GP), otherwise the defaults.
    pub fn homoscedastic() -> Self {
        Self {
            regression: Regression::Homoscedastic,
            ..Self::default()
        }
    }

    /// The fit spec this configuration asks for.
    pub(crate) fn spec(&self) -> Spec {
        fn homo<B: splice_gp::LengthScaleKernel + Send + Sync + 'static>(c: &LearnConfig) -> Spec {
            let mut p = GpParams::<PaperKernel<B>>::paper().seed(c.seed);
            if let Some(n) = c.restarts {
                p = p.restarts(n);
            }
            Box::new(Recorded(p))
        }
        fn hetero<B: splice_gp::LengthScaleKernel + Send + Sync + 'static>(
            c: &LearnConfig,
        ) -> Spec {
            let mut p = HeteroParams::<B>::new().seed(c.seed);
            if let Some(n) = c.restarts {
                p = p.mean_restarts(n);
            }
            Box::new(Recorded(p))
        }
        match (self.regression, self.kernel) {
            (Regression::Homoscedastic, KernelChoice::SquaredExponential) => {
                homo::<SquaredExponential>(self)
            }
            (Regression::Homoscedastic, KernelChoice::Matern52) => homo::<Matern52>(self),
            (Regression::Heteroscedastic, KernelChoice::SquaredExponential) => {
                hetero::<SquaredExponential>(self)
            }
            (Regression::Heteroscedastic, KernelChoice::Matern52) => hetero::<Matern52>(self),
        }
    }
}
