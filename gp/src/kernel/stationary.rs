//! Shared machinery of the radial kernels (squared exponential, Matérn): length scales,
//! isotropic or one per input dimension (ARD), and a profile k(r²) with its log-ℓ derivative.

use faer::Mat;

use super::{Kernel, Points};
use crate::error::{GpError, Result};
use crate::hyperparameter::{Bounds, Hyperparameter, check_positive, check_theta};

/// Length scales of a radial kernel: one shared value (isotropic) or one per input dimension
/// (automatic relevance determination).
#[derive(Debug, Clone, PartialEq)]
pub struct LengthScales {
    values: Vec<f64>,
    bounds: Bounds,
}

impl LengthScales {
    /// One length scale for every dimension, bounds `[1e-5, 1e5]`.
    ///
    /// # Errors
    /// [`GpError::InvalidHyperparameter`] if not positive and finite.
    pub fn isotropic(value: f64) -> Result<Self> {
        Self::ard(vec![value])
    }

    /// One length scale from a value and bounds the caller knows to be valid (documented
    /// defaults).
    pub(crate) fn valid(value: f64, bounds: Bounds) -> Self {
        Self {
            values: vec![value],
            bounds,
        }
    }

    /// One length scale per input dimension (a single entry is isotropic).
    ///
    /// # Errors
    /// [`GpError::EmptyData`] for no entries, [`GpError::InvalidHyperparameter`] for a
    /// non-positive or non-finite entry.
    pub fn ard(values: Vec<f64>) -> Result<Self> {
        if values.is_empty() {
            return Err(GpError::EmptyData {
                what: "length scales",
            });
        }
        for &v in &values {
            check_positive("length_scale", v)?;
        }
        Ok(Self {
            values,
            bounds: Bounds::interval(1e-5, 1e5),
        })
    }

    /// Replaces the bounds (shared by every entry).
    ///
    /// # Errors
    /// [`GpError::InvalidHyperparameter`] for an empty or NaN interval.
    pub fn with_bounds(mut self, bounds: Bounds) -> Result<Self> {
        bounds.validate("length_scale")?;
        self.bounds = bounds;
        Ok(self)
    }

    /// Every value and the bounds multiplied by `factor` (see [`Kernel::scaled`]).
    ///
    /// # Errors
    /// [`GpError::InvalidHyperparameter`] if a scaled value is not positive and finite or the
    /// scaled interval is invalid.
    pub fn scaled(&self, factor: f64) -> Result<Self> {
        Self::ard(self.values.iter().map(|v| v * factor).collect())?
            .with_bounds(self.bounds.scaled(factor))
    }

    /// The current values.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// The bounds.
    pub fn bounds(&self) -> Bounds {
        self.bounds
    }

    /// Whether there is one length scale for all dimensions.
    pub fn is_isotropic(&self) -> bool {
        self.values.len() == 1
    }

    fn ell(&self, k: usize) -> f64 {
        if self.is_isotropic() {
            self.values[0]
        } else {
            self.values[k]
        }
    }

    /// Σ_k ((a_k - b_k)/ℓ_k)².
    pub(crate) fn r2(&self, a: &[f64], b: &[f64]) -> f64 {
        a.iter()
            .zip(b)
            .enumerate()
            .map(|(k, (x, y))| {
                let d = (x - y) / self.ell(k);
                d * d
            })
            .sum()
    }

    pub(crate) fn hyperparameter(&self) -> Hyperparameter {
        Hyperparameter {
            name: "length_scale",
            bounds: self.bounds,
            len: self.values.len(),
            values: self.values.clone(),
        }
    }

    pub(crate) fn set_theta(&mut self, theta: &[f64]) -> Result<()> {
        let n = if self.bounds.is_free() {
            self.values.len()
        } else {
            0
        };
        check_theta(theta, n)?;
        for (v, t) in self.values.iter_mut().zip(theta) {
            *v = t.exp();
        }
        Ok(())
    }

    pub(crate) fn check_input_dim(&self, d: usize) -> Result<()> {
        if !self.is_isotropic() && self.values.len() != d {
            return Err(GpError::DimensionMismatch {
                expected: self.values.len(),
                got: d,
                what: "input dimension vs ARD length scales",
            });
        }
        Ok(())
    }

    /// Gram matrix and log-ℓ gradients for a profile returning (k(r²), g(r²)) with
    /// ∂k/∂ln ℓ_k = g(r²)·((a_k - b_k)/ℓ_k)²; only the lower triangles unless `full`.
    pub(crate) fn gram_with_grad(
        &self,
        x: &Points,
        profile: impl Fn(f64) -> (f64, f64),
        full: bool,
    ) -> (Mat<f64>, Vec<Mat<f64>>) {
        let n = x.len();
        let mut k = Mat::zeros(n, n);
        let n_grad = if !self.bounds.is_free() {
            0
        } else if self.is_isotropic() {
            1
        } else {
            self.values.len()
        };
        let mut grads = vec![Mat::zeros(n, n); n_grad];
        let d = x.dim();
        // s_k = (a_k − b_k)·(1/ℓ_k): the difference first, as `eval` does (pre-scaled inputs
        // a_k/ℓ_k − b_k/ℓ_k lose digits to cancellation when the points are far from the
        // origin and close to each other: 2e-10 relative at r² = 2.6, found by `fuzz/gram`).
        // A reciprocal that overflows (a subnormal ℓ) would make a zero difference 0 · ∞:
        // then every pair divides.
        let inv: Vec<f64> = (0..d).map(|kk| 1.0 / self.ell(kk)).collect();
        let multiply = inv.iter().all(|w| w.is_finite());
        let mut scaled = vec![0.0; d];
        for j in 0..n {
            let kcol = &mut k.col_as_slice_mut(j)[j..];
            let mut gcols: Vec<&mut [f64]> = grads
                .iter_mut()
                .map(|g| &mut g.col_as_slice_mut(j)[j..])
                .collect();
            for (off, kv) in kcol.iter_mut().enumerate() {
                let i = j + off;
                let mut r2 = 0.0;
                for (kk, ((s, p), q)) in scaled.iter_mut().zip(x.row(i)).zip(x.row(j)).enumerate() {
                    let t = if multiply {
                        (p - q) * inv[kk]
                    } else {
                        (p - q) / self.ell(kk)
                    };
                    *s = t * t;
                    r2 += *s;
                }
                let (value, g) = profile(r2);
                *kv = value;
                // Points infinitely far apart (in units of ℓ) have k = 0 and g = 0: the
                // derivative is 0 too, not 0 · ∞.
                let grad = |s: f64| if g == 0.0 { 0.0 } else { g * s };
                match gcols.as_mut_slice() {
                    [] => {}
                    [only] if n_grad == 1 => only[off] = grad(r2),
                    cols => {
                        for (col, s) in cols.iter_mut().zip(&scaled) {
                            col[off] = grad(*s);
                        }
                    }
                }
            }
        }
        if full {
            mirror(&mut k);
            grads.iter_mut().for_each(mirror);
        }
        (k, grads)
    }
}

/// Copies the lower triangle into the upper one.
fn mirror(m: &mut Mat<f64>) {
    for j in 0..m.ncols() {
        for i in j + 1..m.nrows() {
            m[(j, i)] = m[(i, j)];
        }
    }
}

/// A radial kernel parametrised by [`LengthScales`]; lets generic code (the default model, the
/// CLI) build any of them.
pub trait LengthScaleKernel: Kernel {
    /// Builds the kernel from its length scales.
    fn from_length_scales(length_scales: LengthScales) -> Self;
    /// The length scales.
    fn length_scales(&self) -> &LengthScales;
    /// A short name (`se`, `matern32`, `matern52`).
    fn short_name() -> &'static str;
}

macro_rules! radial_kernel {
    ($ty:ident, $short:literal, $profile:expr, $order:expr) => {
        impl $ty {
            /// Isotropic kernel with length scale `ell`, bounds `[1e-5, 1e5]`.
            ///
            /// # Errors
            /// [`crate::GpError::InvalidHyperparameter`] if `ell` is not positive and finite.
            pub fn new(ell: f64) -> $crate::error::Result<Self> {
                Ok(Self {
                    ls: $crate::kernel::LengthScales::isotropic(ell)?,
                })
            }

            /// One length scale per input dimension.
            ///
            /// # Errors
            /// As [`crate::kernel::LengthScales::ard`].
            pub fn ard(ells: Vec<f64>) -> $crate::error::Result<Self> {
                Ok(Self {
                    ls: $crate::kernel::LengthScales::ard(ells)?,
                })
            }

            /// Replaces the length-scale bounds.
            ///
            /// # Errors
            /// [`crate::GpError::InvalidHyperparameter`] for an empty or NaN interval.
            pub fn with_bounds(
                mut self,
                bounds: $crate::hyperparameter::Bounds,
            ) -> $crate::error::Result<Self> {
                self.ls = self.ls.with_bounds(bounds)?;
                Ok(self)
            }
        }

        impl $crate::kernel::LengthScaleKernel for $ty {
            fn from_length_scales(ls: $crate::kernel::LengthScales) -> Self {
                Self { ls }
            }
            fn length_scales(&self) -> &$crate::kernel::LengthScales {
                &self.ls
            }
            fn short_name() -> &'static str {
                $short
            }
        }

        impl $crate::kernel::Kernel for $ty {
            fn hyperparameters(&self) -> Vec<$crate::hyperparameter::Hyperparameter> {
                vec![self.ls.hyperparameter()]
            }
            fn set_theta(&mut self, theta: &[f64]) -> $crate::error::Result<()> {
                self.ls.set_theta(theta)
            }
            fn scaled(&self, _variance: f64, length: f64) -> $crate::error::Result<Self> {
                Ok(Self {
                    ls: self.ls.scaled(length)?,
                })
            }
            fn check_input_dim(&self, d: usize) -> $crate::error::Result<()> {
                self.ls.check_input_dim(d)
            }
            fn state_space_form(&self) -> Option<$crate::kernel::StateSpaceForm> {
                let order: Option<$crate::statespace::MaternOrder> = $order;
                (self.ls.is_isotropic() && order.is_some()).then(|| {
                    $crate::kernel::StateSpaceForm {
                        order,
                        signal: (1.0, $crate::hyperparameter::Bounds::Fixed),
                        length_scale: Some((self.ls.values()[0], self.ls.bounds())),
                    }
                })
            }
            fn eval(&self, a: &[f64], b: &[f64]) -> f64 {
                ($profile)(self.ls.r2(a, b)).0
            }
            fn gram_with_grad_points(
                &self,
                x: &$crate::kernel::Points,
            ) -> (faer::Mat<f64>, Vec<faer::Mat<f64>>) {
                self.ls.gram_with_grad(x, $profile, true)
            }
            fn gram_with_grad_lower_points(
                &self,
                x: &$crate::kernel::Points,
            ) -> (faer::Mat<f64>, Vec<faer::Mat<f64>>) {
                self.ls.gram_with_grad(x, $profile, false)
            }
            fn is_stationary(&self) -> bool {
                true
            }
        }
    };
}
pub(crate) use radial_kernel;
