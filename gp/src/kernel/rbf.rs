//! The squared-exponential (RBF) kernel of the paper, eq. 2.

use super::stationary::{LengthScales, radial_kernel};

/// k(a, b) = exp(-½ Σ_k ((a_k - b_k)/ℓ_k)²), without a variance (multiply by [`super::Constant`]),
/// as scikit-learn's `RBF`.
#[derive(Debug, Clone, PartialEq)]
pub struct SquaredExponential {
    ls: LengthScales,
}

/// (k, g) with ∂k/∂ln ℓ_k = g·s_k², s = scaled difference.
fn profile(r2: f64) -> (f64, f64) {
    let k = (-0.5 * r2).exp();
    (k, k)
}

radial_kernel!(SquaredExponential, "se", profile, None);
