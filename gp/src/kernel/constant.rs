//! The constant kernel k(a, b) = c, used as the signal variance in products.

use faer::Mat;

use super::{Kernel, Points};
use crate::error::Result;
use crate::hyperparameter::{Bounds, Hyperparameter, check_positive, check_theta};

/// k(a, b) = c: scales another kernel when multiplied with it (scikit-learn's `ConstantKernel`).
#[derive(Debug, Clone, PartialEq)]
pub struct Constant {
    value: f64,
    bounds: Bounds,
}

impl Constant {
    /// A constant `value` with bounds `[1e-5, 1e5]` (scikit-learn's default).
    ///
    /// # Errors
    /// [`crate::GpError::InvalidHyperparameter`] if `value` is not positive and finite.
    pub fn new(value: f64) -> Result<Self> {
        check_positive("constant_value", value)?;
        Ok(Self {
            value,
            bounds: Bounds::interval(1e-5, 1e5),
        })
    }

    /// A constant from a value and bounds the caller knows to be valid (documented defaults).
    pub(crate) const fn valid(value: f64, bounds: Bounds) -> Self {
        Self { value, bounds }
    }

    /// Replaces the bounds.
    ///
    /// # Errors
    /// [`crate::GpError::InvalidHyperparameter`] for an empty or NaN interval.
    pub fn with_bounds(mut self, bounds: Bounds) -> Result<Self> {
        bounds.validate("constant_value")?;
        self.bounds = bounds;
        Ok(self)
    }

    /// The current value c.
    pub fn value(&self) -> f64 {
        self.value
    }
}

impl Kernel for Constant {
    fn scaled(&self, variance: f64, _length: f64) -> Result<Self> {
        Self::new(self.value * variance)?.with_bounds(self.bounds.scaled(variance))
    }

    fn hyperparameters(&self) -> Vec<Hyperparameter> {
        vec![Hyperparameter {
            name: "constant_value",
            bounds: self.bounds,
            len: 1,
            values: vec![self.value],
        }]
    }

    fn set_theta(&mut self, theta: &[f64]) -> Result<()> {
        let n = usize::from(self.bounds.is_free());
        check_theta(theta, n)?;
        if n == 1 {
            self.value = theta[0].exp();
        }
        Ok(())
    }

    fn state_space_form(&self) -> Option<super::StateSpaceForm> {
        Some(super::StateSpaceForm {
            order: None,
            signal: (self.value, self.bounds),
            length_scale: None,
        })
    }

    fn eval(&self, _a: &[f64], _b: &[f64]) -> f64 {
        self.value
    }

    fn gram_with_grad_points(&self, x: &Points) -> (Mat<f64>, Vec<Mat<f64>>) {
        let n = x.len();
        let k = Mat::from_fn(n, n, |_, _| self.value);
        let grads = if self.bounds.is_free() {
            vec![k.clone()]
        } else {
            Vec::new()
        };
        (k, grads)
    }

    fn constant_value(&self) -> Option<f64> {
        Some(self.value)
    }

    fn is_stationary(&self) -> bool {
        true
    }
}
