//! Forward-mode dual numbers with two partials (ln ℓ and one variance; see `lml`), so that the
//! Kalman filter yields the LML and its exact gradient in one pass without storing a tape.

use std::ops::{Add, Div, Mul, Neg, Sub};

/// The scalar the filter runs on: `f64` for values only, [`Dual`] for value and gradient.
pub(crate) trait Scalar:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Mul<f64, Output = Self>
    + Add<f64, Output = Self>
{
    /// A constant (zero partials).
    fn cst(v: f64) -> Self;
    /// The value part.
    fn value(self) -> f64;
    /// e^self.
    fn exp(self) -> Self;
    /// ln self.
    fn ln(self) -> Self;
}

impl Scalar for f64 {
    fn cst(v: f64) -> Self {
        v
    }
    fn value(self) -> f64 {
        self
    }
    fn exp(self) -> Self {
        f64::exp(self)
    }
    fn ln(self) -> Self {
        f64::ln(self)
    }
}

/// Number of partials carried.
pub(crate) const N_PARTIALS: usize = 2;

/// v + Σ d_k ε_k with ε_k ε_l = 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Dual {
    pub(crate) v: f64,
    pub(crate) d: [f64; N_PARTIALS],
}

impl Dual {
    /// A value with the given partials.
    #[cfg(test)]
    pub(crate) const fn new(v: f64, d: [f64; N_PARTIALS]) -> Self {
        Self { v, d }
    }

    /// e^θ as a function of θ = slot `k`: value x, partial x (d x / d ln x = x).
    pub(crate) fn log_variable(x: f64, k: usize) -> Self {
        let mut d = [0.0; N_PARTIALS];
        d[k] = x;
        Self { v: x, d }
    }

    fn map(self, v: f64, dv: f64) -> Self {
        Self {
            v,
            d: self.d.map(|x| x * dv),
        }
    }
}

/// The partials combined element-wise. A plain loop: `std::array::from_fn` left its closure
/// uninlined in the filter's hot loop (a third of the LML's time in a profile).
#[inline(always)]
fn zip(
    a: [f64; N_PARTIALS],
    b: [f64; N_PARTIALS],
    f: impl Fn(f64, f64) -> f64,
) -> [f64; N_PARTIALS] {
    let mut out = [0.0; N_PARTIALS];
    for k in 0..N_PARTIALS {
        out[k] = f(a[k], b[k]);
    }
    out
}

impl Add for Dual {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Self {
            v: self.v + o.v,
            d: zip(self.d, o.d, |a, b| a + b),
        }
    }
}

impl Sub for Dual {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        Self {
            v: self.v - o.v,
            d: zip(self.d, o.d, |a, b| a - b),
        }
    }
}

// the product rule adds partials inside a product
#[allow(clippy::suspicious_arithmetic_impl)]
impl Mul for Dual {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        Self {
            v: self.v * o.v,
            d: zip(self.d, o.d, |a, b| a * o.v + self.v * b),
        }
    }
}

impl Div for Dual {
    type Output = Self;
    fn div(self, o: Self) -> Self {
        let inv = 1.0 / o.v;
        let q = self.v * inv;
        Self {
            v: q,
            d: zip(self.d, o.d, |a, b| (a - q * b) * inv),
        }
    }
}

impl Neg for Dual {
    type Output = Self;
    fn neg(self) -> Self {
        Self {
            v: -self.v,
            d: self.d.map(|x| -x),
        }
    }
}

impl Mul<f64> for Dual {
    type Output = Self;
    fn mul(self, c: f64) -> Self {
        Self {
            v: self.v * c,
            d: self.d.map(|x| x * c),
        }
    }
}

impl Add<f64> for Dual {
    type Output = Self;
    fn add(self, c: f64) -> Self {
        Self {
            v: self.v + c,
            d: self.d,
        }
    }
}

impl Scalar for Dual {
    fn cst(v: f64) -> Self {
        Self {
            v,
            d: [0.0; N_PARTIALS],
        }
    }
    fn value(self) -> f64 {
        self.v
    }
    fn exp(self) -> Self {
        let e = self.v.exp();
        self.map(e, e)
    }
    fn ln(self) -> Self {
        self.map(self.v.ln(), 1.0 / self.v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// f(x, y) = ln(x y) + e^{x/y} − x·3 + 2: partials against the hand-derived ones.
    #[test]
    fn chain_rule_matches_hand_derivatives() {
        let (x0, y0) = (0.7, 1.9);
        let x = Dual::new(x0, [1.0, 0.0]);
        let y = Dual::new(y0, [0.0, 1.0]);
        let f = (x * y).ln() + (x / y).exp() - x * 3.0 + 2.0;
        let e = (x0 / y0).exp();
        assert!((f.v - ((x0 * y0).ln() + e - 3.0 * x0 + 2.0)).abs() < 1e-15);
        assert!((f.d[0] - (1.0 / x0 + e / y0 - 3.0)).abs() < 1e-14);
        assert!((f.d[1] - (1.0 / y0 - e * x0 / (y0 * y0))).abs() < 1e-14);
        let n = -Dual::log_variable(2.0, 1);
        assert!((n.v + 2.0).abs() < 1e-300 && (n.d[1] + 2.0).abs() < 1e-300);
        assert!(n.d[0].abs() < 1e-300);
    }
}
