//! Covariance functions with named log-space hyperparameters and analytic Gram gradients.
//!
//! Conventions (scikit-learn's): `theta` holds `ln` of the *free* hyperparameters only, in the
//! order of [`Kernel::hyperparameters`]; vector-valued ones (ARD length scales) contribute one
//! entry per element. Gradients are with respect to these log values.

mod constant;
mod matern;
mod ops;
mod rbf;
mod stationary;
mod white;

pub use constant::Constant;
pub use matern::{Matern32, Matern52};
pub use ops::{Product, Sum};
pub use rbf::SquaredExponential;
pub use stationary::{LengthScaleKernel, LengthScales};
pub use white::White;

use faer::{Col, Mat, MatRef};

use crate::error::Result;
use crate::hyperparameter::Hyperparameter;

/// Rows of a matrix copied into one contiguous row-major buffer, so a kernel can take `&[f64]`
/// points without strided access.
#[derive(Debug, Clone)]
pub struct Points {
    data: Vec<f64>,
    n: usize,
    d: usize,
}

impl Points {
    /// Copies the rows of `x` (rows = samples).
    pub fn new(x: MatRef<'_, f64>) -> Self {
        let (n, d) = (x.nrows(), x.ncols());
        let mut data = Vec::with_capacity(n * d);
        for i in 0..n {
            for j in 0..d {
                data.push(x[(i, j)]);
            }
        }
        Self { data, n, d }
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Whether there are no points.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// Input dimension.
    pub fn dim(&self) -> usize {
        self.d
    }

    /// The `i`-th point.
    ///
    /// # Panics
    /// If `i >= len()` (internal misuse).
    pub fn row(&self, i: usize) -> &[f64] {
        &self.data[i * self.d..(i + 1) * self.d]
    }
}

/// A kernel's factors as the state-space solver needs them: a signal variance (value and
/// bounds; fixed at 1 for a bare Matérn) and, for a Matérn factor, its order and length scale.
/// A constant alone has neither order nor length scale.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StateSpaceForm {
    /// The Matérn order, `None` for a constant factor.
    pub order: Option<crate::statespace::MaternOrder>,
    /// σ_f²: value and bounds.
    pub signal: (f64, crate::hyperparameter::Bounds),
    /// ℓ: value and bounds, `None` for a constant factor.
    pub length_scale: Option<(f64, crate::hyperparameter::Bounds)>,
}

impl StateSpaceForm {
    /// Constant × Matérn: the constant's variance with the Matérn's order and length scale.
    pub(crate) fn product(a: Self, b: Self) -> Option<Self> {
        let unit = b.signal.0.to_bits() == 1f64.to_bits()
            && b.signal.1 == crate::hyperparameter::Bounds::Fixed;
        (a.order.is_none() && a.length_scale.is_none() && b.order.is_some() && unit).then_some(
            Self {
                order: b.order,
                signal: a.signal,
                length_scale: b.length_scale,
            },
        )
    }
}

/// A covariance function k(a, b) with hyperparameters living in log space.
///
/// Implementations must be cheap to clone (the optimiser clones one per restart and thread) and
/// thread-safe. Every kernel gives the analytic gradient of its Gram matrix with respect to each
/// free log-hyperparameter; [`crate::check::kernel`] verifies it against central differences.
pub trait Kernel: Send + Sync + Clone + std::fmt::Debug {
    /// All hyperparameters (free and fixed), with names, bounds and current values.
    fn hyperparameters(&self) -> Vec<Hyperparameter>;

    /// `ln` of the free hyperparameters.
    fn theta(&self) -> Vec<f64> {
        self.hyperparameters()
            .iter()
            .filter(|h| h.bounds.is_free())
            .flat_map(|h| h.values.iter().map(|v| v.ln()))
            .collect()
    }

    /// Sets the free hyperparameters from their logs.
    ///
    /// # Errors
    /// [`crate::GpError::ThetaLength`] or [`crate::GpError::NonFinite`]; the kernel is unchanged then.
    fn set_theta(&mut self, theta: &[f64]) -> Result<()>;

    /// Number of free log-hyperparameters.
    fn n_free(&self) -> usize {
        self.theta().len()
    }

    /// Log-space bounds of the free hyperparameters, in theta order.
    fn bounds_log(&self) -> Vec<(f64, f64)> {
        self.hyperparameters()
            .iter()
            .filter_map(|h| h.bounds.log().map(|b| vec![b; h.len]))
            .flatten()
            .collect()
    }

    /// The kernel with every variance-like hyperparameter (a [`Constant`], a [`White`] level:
    /// value and bounds) multiplied by `variance` and every length scale (value and bounds) by
    /// `length`: how a spec in data units ([`crate::Units::Data`]) becomes absolute at fit time,
    /// with var(y) and span(x) of the data being fitted. A product of two constants scales by
    /// `variance²`, so data units suit kernels with one variance factor per term (the paper's).
    ///
    /// # Errors
    /// [`crate::GpError::InvalidHyperparameter`] if a scaled value is not positive and finite or a
    /// scaled interval is invalid.
    fn scaled(&self, variance: f64, length: f64) -> Result<Self>;

    /// Checks the kernel can take inputs of dimension `d` (ARD kernels have a fixed dimension).
    ///
    /// # Errors
    /// [`crate::GpError::DimensionMismatch`].
    fn check_input_dim(&self, _d: usize) -> Result<()> {
        Ok(())
    }

    /// The kernel as σ_f² · Matérn(ν, ℓ) with one length scale, if it is one (constant first in
    /// a product). One-dimensional fits of such a kernel use the exact O(N) Kalman-filter
    /// likelihood of [`crate::statespace`] instead of O(N³) dense algebra (see
    /// [`crate::Solver`]). `None` (the default) for every other kernel.
    fn state_space_form(&self) -> Option<StateSpaceForm> {
        None
    }

    /// k(a, b) for two points taken from *different* sets (white noise contributes nothing).
    fn eval(&self, a: &[f64], b: &[f64]) -> f64;

    /// The Gram matrix k(X, X) of one set of points (white noise on its diagonal).
    fn gram_points(&self, x: &Points) -> Mat<f64> {
        let n = x.len();
        let mut k = Mat::zeros(n, n);
        for j in 0..n {
            for i in j..n {
                let v = self.eval(x.row(i), x.row(j));
                k[(i, j)] = v;
                k[(j, i)] = v;
            }
        }
        k
    }

    /// The cross-covariance k(X, Y).
    fn cross_points(&self, x: &Points, y: &Points) -> Mat<f64> {
        Mat::from_fn(x.len(), y.len(), |i, j| self.eval(x.row(i), y.row(j)))
    }

    /// The prior variances k(x, x) of each point (including white noise).
    fn diag_points(&self, x: &Points) -> Vec<f64> {
        (0..x.len())
            .map(|i| self.eval(x.row(i), x.row(i)))
            .collect()
    }

    /// The Gram matrix and its derivatives with respect to each free log-hyperparameter.
    fn gram_with_grad_points(&self, x: &Points) -> (Mat<f64>, Vec<Mat<f64>>);

    /// As [`Kernel::gram_with_grad_points`], but only the lower triangles (i >= j) of the
    /// returned matrices need to be filled: the LML reads nothing else, and radial kernels halve
    /// their work with it.
    fn gram_with_grad_lower_points(&self, x: &Points) -> (Mat<f64>, Vec<Mat<f64>>) {
        self.gram_with_grad_points(x)
    }

    /// `Some(c)` if the kernel is the constant c everywhere: products use it to scale instead
    /// of multiplying Gram matrices elementwise.
    fn constant_value(&self) -> Option<f64> {
        None
    }

    /// Whether k(a, b) depends only on a - b.
    fn is_stationary(&self) -> bool {
        false
    }

    /// Whether the kernel contains a white-noise term (noise tied to sample identity rather than
    /// input value), which makes the repeated-input reduction inexact.
    fn has_white_noise(&self) -> bool {
        false
    }

    /// The Gram matrix k(X, X) (rows of `x` are samples).
    fn gram(&self, x: MatRef<'_, f64>) -> Mat<f64> {
        self.gram_points(&Points::new(x))
    }

    /// The cross-covariance k(X, Y).
    fn cross(&self, x: MatRef<'_, f64>, y: MatRef<'_, f64>) -> Mat<f64> {
        self.cross_points(&Points::new(x), &Points::new(y))
    }

    /// The prior variances k(x_i, x_i).
    fn diag(&self, x: MatRef<'_, f64>) -> Col<f64> {
        let d = self.diag_points(&Points::new(x));
        Col::from_fn(d.len(), |i| d[i])
    }

    /// The Gram matrix and ∂K/∂θ_k for each free log-hyperparameter θ_k.
    fn gram_with_grad(&self, x: MatRef<'_, f64>) -> (Mat<f64>, Vec<Mat<f64>>) {
        self.gram_with_grad_points(&Points::new(x))
    }
}
