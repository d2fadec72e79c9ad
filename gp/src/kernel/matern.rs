//! Matérn kernels with ν = 3/2 and 5/2 (once and twice differentiable sample paths).

use super::stationary::{LengthScales, radial_kernel};

/// Matérn ν = 3/2: k = (1 + √3 r) exp(-√3 r), r the scaled distance.
#[derive(Debug, Clone, PartialEq)]
pub struct Matern32 {
    ls: LengthScales,
}

/// Matérn ν = 5/2: k = (1 + √5 r + 5r²/3) exp(-√5 r), r the scaled distance.
#[derive(Debug, Clone, PartialEq)]
pub struct Matern52 {
    ls: LengthScales,
}

const SQRT3: f64 = 1.732_050_807_568_877_2;
const SQRT5: f64 = 2.236_067_977_499_79;

/// dk/dr = -3 r e^{-√3 r} and ∂r/∂ln ℓ_k = -s_k²/r give g = 3 e^{-√3 r}.
/// Where e^{−√3 r} underflows (r ≳ 430, or r² = ∞) k = g = 0, the limit: the polynomial factor
/// may overflow there, and ∞ · 0 would be NaN. k is capped at 1, its value at r = 0: near
/// r = 0 the product rounds to 1 + 2⁻⁵² at times, and σ_f² = `f64::MAX` times that overflowed.
fn profile32(r2: f64) -> (f64, f64) {
    let r = r2.sqrt();
    let e = (-SQRT3 * r).exp();
    if e == 0.0 {
        return (0.0, 0.0);
    }
    (((1.0 + SQRT3 * r) * e).min(1.0), 3.0 * e)
}

/// dk/dr = -(5/3) r (1 + √5 r) e^{-√5 r} gives g = (5/3)(1 + √5 r) e^{-√5 r}.
/// As [`profile32`] where e^{−√5 r} underflows (5 r²/3 overflows for r² > 1.08e308), and
/// capped at 1 as it is.
fn profile52(r2: f64) -> (f64, f64) {
    let r = r2.sqrt();
    let e = (-SQRT5 * r).exp();
    if e == 0.0 {
        return (0.0, 0.0);
    }
    (
        ((1.0 + SQRT5 * r + 5.0 * r2 / 3.0) * e).min(1.0),
        5.0 / 3.0 * (1.0 + SQRT5 * r) * e,
    )
}

radial_kernel!(
    Matern32,
    "matern32",
    profile32,
    Some(crate::statespace::MaternOrder::Nu32)
);
radial_kernel!(
    Matern52,
    "matern52",
    profile52,
    Some(crate::statespace::MaternOrder::Nu52)
);
