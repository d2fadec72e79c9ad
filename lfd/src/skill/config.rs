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
///
/// The default is Matérn-5/2, not the paper's squared exponential: on one time column it is
/// fitted in exact state-space form (O(T) per likelihood evaluation instead of a dense O(T³)
/// Cholesky and inverse, for the mean GP, the noise GP and the homoscedastic start alike), which
/// is what brings learning under the 50 ms goal of issue 10, and the learned skills are as good.
/// Measured by `cargo run --profile bench -p splice-lfd --example defaults_quality -- --lasa
/// ../shared/fixtures/lasa` (heteroscedastic; with 3 restarts or none the figures are the same):
///
/// | | squared exponential | Matérn-5/2 |
/// |---|---|---|
/// | Katana, 4 demos: Σ LML of the 11 channels | 12501.6 | 12441.3 |
/// | Katana: cup variance grasp/transfer, trash pour/transfer | 3.8e-5, 5.5e-5 | 3.7e-5, 5.9e-5 |
/// | Katana, 50 moved scenes: grasp error median / p90 / max (mm) | 0.36 / 0.59 / 0.82 | 0.39 / 0.61 / 0.85 |
/// | Katana: end error median / p90 / max (mm) | 0.37 / 0.57 / 0.93 | 0.37 / 0.58 / 0.95 |
/// | Panda, 4 demos: Σ LML of the 14 channels | 11466.4 | 11472.5 |
/// | Panda: cup, trash variance ratios | 4.9e-5, 1.0e-4 | 5.3e-5, 9.9e-5 |
/// | Panda: grasp error median / p90 / max (mm) | 0.34 / 0.51 / 0.60 | 0.32 / 0.56 / 0.62 |
/// | Panda: end error median / p90 / max (mm) | 0.47 / 0.67 / 0.78 | 0.47 / 0.66 / 0.78 |
/// | LASA leave-one-out RMSE median / p90 (mm): Angle | 4.04 / 6.37 | 4.04 / 6.38 |
/// | Multi_Models_1 | 3.80 / 6.21 | 3.84 / 6.19 |
/// | Sshape | 3.10 / 5.01 | 3.09 / 5.00 |
///
/// The minimum-jerk synthetic paths are smoother than Matérn-5/2 assumes, so the Katana's
/// likelihood is 0.5 % lower; every error moves by at most 0.05 mm, the Fig. 2 contrast
/// (variance at the grasp and the pour ~1e-4 of the transfer's) is the same. Speed: see the
/// `lfd/learn` bench (`benches/benches/lfd.rs`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum KernelChoice {
    /// σ_f² · squared exponential (the paper's): dense Cholesky per likelihood evaluation.
    SquaredExponential,
    /// σ_f² · Matérn-5/2, fitted as a state-space model in O(T) (the default).
    #[default]
    Matern52,
}

/// Everything [`crate::skill::Skill::learn`] needs besides the demonstrations and the robot.
#[derive(Debug, Clone, PartialEq)]
pub struct LearnConfig {
    /// Steps T every demonstration is resampled to (≥ 2).
    pub steps: usize,
    /// Time alignment before resampling. The default is none: DTW to the first demonstration
    /// (`Alignment::Dtw`) was measured (issue 10, `defaults_quality` example, default config
    /// otherwise) and does not pay its cost. On the synthetic grasp-and-empty sets it warps the
    /// demonstrations by up to 1.8 % of the duration on average, leaves the grasp and end errors
    /// over the 50 moved scenes unchanged (within 0.05 mm) and weakens the Fig. 2 contrast
    /// (Katana cup variance grasp/transfer 3.7e-5 → 1.0e-4, Panda trash pour/transfer 9.9e-5 →
    /// 1.6e-4). On LASA leave-one-out it lowers the DTW metric a little (median 1.64 → 1.56,
    /// 1.48 → 1.49, 1.28 → 1.12 mm on Angle, Multi_Models_1, Sshape) but the protocol's RMSE
    /// against the held-out demonstration rises on two of three shapes (median 4.04 → 4.66,
    /// 3.84 → 2.87, 3.09 → 4.65 mm; p90 6.38 → 8.41, 6.19 → 5.65, 5.00 → 7.34), since the
    /// reproduction then follows the reference's timing, not the mean timing. It roughly
    /// doubles the default's Katana learn (`lfd/learn/katana_4x100/default_dtw` against
    /// `default`: 28.8 against 15.3 ms, 65 against 33 ms under heavier load).
    pub alignment: Alignment,
    /// The regression model.
    pub regression: Regression,
    /// The kernel.
    pub kernel: KernelChoice,
    /// Hyperparameter restarts per fit (of the homoscedastic start for the heteroscedastic
    /// model); `None` keeps the regressor's documented default (3 for both). The default is
    /// `Some(`[`defaults::SKILL_RESTARTS`]`)`, none: see there why.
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
            restarts: Some(defaults::SKILL_RESTARTS),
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
