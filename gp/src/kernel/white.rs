//! The white-noise kernel: independent noise on each sample (scikit-learn's `WhiteKernel`).

use faer::Mat;

use super::{Kernel, Points};
use crate::error::Result;
use crate::hyperparameter::{Bounds, Hyperparameter, check_positive, check_theta};

/// k(x_i, x_j) = σ² δ_ij on one set of points, and 0 between different sets.
///
/// Prefer [`crate::Noise`] for observation noise: it keeps the latent and noise variances apart
/// and allows the repeated-input reduction, which a white kernel term rules out.
#[derive(Debug, Clone, PartialEq)]
pub struct White {
    noise_level: f64,
    bounds: Bounds,
}

impl White {
    /// White noise of variance `noise_level`, bounds `[1e-5, 1e5]`.
    ///
    /// # Errors
    /// [`crate::GpError::InvalidHyperparameter`] if not positive and finite.
    pub fn new(noise_level: f64) -> Result<Self> {
        check_positive("noise_level", noise_level)?;
        Ok(Self {
            noise_level,
            bounds: Bounds::interval(1e-5, 1e5),
        })
    }

    /// Replaces the bounds.
    ///
    /// # Errors
    /// [`crate::GpError::InvalidHyperparameter`] for an empty or NaN interval.
    pub fn with_bounds(mut self, bounds: Bounds) -> Result<Self> {
        bounds.validate("noise_level")?;
        self.bounds = bounds;
        Ok(self)
    }

    /// The noise variance.
    pub fn noise_level(&self) -> f64 {
        self.noise_level
    }
}

impl Kernel for White {
    fn scaled(&self, variance: f64, _length: f64) -> Result<Self> {
        Self::new(self.noise_level * variance)?.with_bounds(self.bounds.scaled(variance))
    }

    fn hyperparameters(&self) -> Vec<Hyperparameter> {
        vec![Hyperparameter {
            name: "noise_level",
            bounds: self.bounds,
            len: 1,
            values: vec![self.noise_level],
        }]
    }

    fn set_theta(&mut self, theta: &[f64]) -> Result<()> {
        let n = usize::from(self.bounds.is_free());
        check_theta(theta, n)?;
        if n == 1 {
            self.noise_level = theta[0].exp();
        }
        Ok(())
    }

    fn eval(&self, _a: &[f64], _b: &[f64]) -> f64 {
        0.0
    }

    fn gram_points(&self, x: &Points) -> Mat<f64> {
        let n = x.len();
        Mat::from_fn(n, n, |i, j| if i == j { self.noise_level } else { 0.0 })
    }

    fn diag_points(&self, x: &Points) -> Vec<f64> {
        vec![self.noise_level; x.len()]
    }

    fn gram_with_grad_points(&self, x: &Points) -> (Mat<f64>, Vec<Mat<f64>>) {
        let k = self.gram_points(x);
        let grads = if self.bounds.is_free() {
            vec![k.clone()]
        } else {
            Vec::new()
        };
        (k, grads)
    }

    fn is_stationary(&self) -> bool {
        true
    }

    fn has_white_noise(&self) -> bool {
        true
    }
}
