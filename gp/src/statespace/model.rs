//! The state-space form of the Matérn kernels (METHOD §6.3), in scaled coordinates.
//!
//! With λ = √(2ν)/ℓ the Matérn-(p − ½) process is the first component of a p-dimensional linear
//! SDE whose drift has the characteristic polynomial (s + λ)^p. Rescaling the state by
//! D = diag(1, 1/λ, 1/λ², …) turns the drift into λ·M with a constant M, so that
//!
//! ```text
//! A(Δ) = expm(λ M Δ) = e^{−z} (I + N z + N² z²/2),   z = λΔ,  N = M + I nilpotent
//! P∞ = σ_f² C,  C constant
//! ```
//!
//! Nothing in the filter then scales with powers of λ (λ⁴ would reach 1e20 at the smallest
//! length scales the bounds allow), and the hyperparameters enter through z (ℓ) and σ_f² only.

use super::dual::Scalar;

/// Largest z = λΔ for which the transition is computed; beyond it e^{−z} times the polynomial
/// is exactly 0 in f64, so the two states are independent (and z² cannot overflow).
pub(crate) const Z_INDEPENDENT: f64 = 1000.0;

/// The smoothness ν of the Matérn kernel: the ones with an exact finite state-space form that
/// matter for trajectories.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum MaternOrder {
    /// ν = 3/2: once-differentiable paths, a 2-dimensional state.
    Nu32,
    /// ν = 5/2: twice-differentiable paths, a 3-dimensional state (the default).
    #[default]
    Nu52,
}

impl MaternOrder {
    /// Dimension p of the state.
    pub fn state_dim(self) -> usize {
        match self {
            Self::Nu32 => 2,
            Self::Nu52 => 3,
        }
    }

    /// √(2ν): λ = √(2ν)/ℓ.
    pub(crate) fn sqrt_2nu(self) -> f64 {
        match self {
            Self::Nu32 => 3f64.sqrt(),
            Self::Nu52 => 5f64.sqrt(),
        }
    }

    /// The kernel k(Δ)/σ_f² (the dense form, for checks and docs).
    pub fn correlation(self, dt: f64, length_scale: f64) -> f64 {
        let z = self.sqrt_2nu() * dt.abs() / length_scale;
        match self {
            Self::Nu32 => (1.0 + z) * (-z).exp(),
            Self::Nu52 => (1.0 + z + z * z / 3.0) * (-z).exp(),
        }
    }
}

/// A p × p matrix.
pub(crate) type Mat<S, const P: usize> = [[S; P]; P];

/// Matérn-3/2: C = I; N = [[1, 1], [−1, −1]].
const C32: Mat<f64, 2> = [[1.0, 0.0], [0.0, 1.0]];
const N32: [Mat<f64, 2>; 1] = [[[1.0, 1.0], [-1.0, -1.0]]];
/// Matérn-5/2: C = [[1, 0, −⅓], [0, ⅓, 0], [−⅓, 0, 1]]; N = M + I with
/// M = [[0, 1, 0], [0, 0, 1], [−1, −3, −3]]; the second entry is N²/2.
const C52: Mat<f64, 3> = [
    [1.0, 0.0, -1.0 / 3.0],
    [0.0, 1.0 / 3.0, 0.0],
    [-1.0 / 3.0, 0.0, 1.0],
];
const N52: [Mat<f64, 3>; 2] = [
    [[1.0, 1.0, 0.0], [0.0, 1.0, 1.0], [-1.0, -3.0, -2.0]],
    [[0.5, 1.0, 0.5], [-0.5, -1.0, -0.5], [0.5, 1.0, 0.5]],
];

/// One order as a state dimension: its constants and the closed-form transition.
pub(crate) trait StateModel<const P: usize> {
    /// P∞/σ_f².
    fn stationary() -> Mat<f64, P>;
    /// N^k/k! for k = 1..P−1.
    fn powers() -> &'static [Mat<f64, P>];

    /// A = e^{−z} Σ_k (N^k/k!) z^k; zero beyond [`Z_INDEPENDENT`].
    fn transition<S: Scalar>(z: S) -> Mat<S, P> {
        let zv = z.value();
        if zv > Z_INDEPENDENT {
            return [[S::cst(0.0); P]; P];
        }
        let e = (-z).exp();
        let pw = Self::powers();
        let mut out = [[S::cst(0.0); P]; P];
        for (i, row) in out.iter_mut().enumerate() {
            for (j, a) in row.iter_mut().enumerate() {
                // Horner in z: Σ_{k=0}^{P−1} c_k z^k with c_0 = δ_ij
                let mut acc = S::cst(0.0);
                for k in (0..pw.len()).rev() {
                    acc = (acc + pw[k][i][j]) * z;
                }
                let c0 = if i == j { 1.0 } else { 0.0 };
                *a = e * (acc + c0);
            }
        }
        out
    }
}

/// Matérn-3/2 marker.
#[derive(Debug)]
pub(crate) struct M32;
/// Matérn-5/2 marker.
#[derive(Debug)]
pub(crate) struct M52;

impl StateModel<2> for M32 {
    fn stationary() -> Mat<f64, 2> {
        C32
    }
    fn powers() -> &'static [Mat<f64, 2>] {
        &N32
    }
}

impl StateModel<3> for M52 {
    fn stationary() -> Mat<f64, 3> {
        C52
    }
    fn powers() -> &'static [Mat<f64, 3>] {
        &N52
    }
}

#[cfg(test)]
// (i, j) loops read as the matrix formulas they check
#[allow(clippy::needless_range_loop)]
mod tests {
    use super::*;
    use crate::statespace::dual::Dual;

    /// The drift λM in scaled coordinates, from the companion form of (s + λ)^p.
    fn drift<const P: usize>() -> Mat<f64, P> {
        let mut m = [[0.0; P]; P];
        for (i, row) in m.iter_mut().enumerate().take(P - 1) {
            row[i + 1] = 1.0;
        }
        // companion coefficients of (s + 1)^P: binomial(P, k)
        let binom = |n: usize, k: usize| -> f64 {
            (0..k).fold(1.0, |acc, i| acc * (n - i) as f64 / (i + 1) as f64)
        };
        for (j, v) in m[P - 1].iter_mut().enumerate() {
            *v = -binom(P, j);
        }
        m
    }

    fn matmul<const P: usize>(a: &Mat<f64, P>, b: &Mat<f64, P>) -> Mat<f64, P> {
        std::array::from_fn(|i| std::array::from_fn(|j| (0..P).map(|k| a[i][k] * b[k][j]).sum()))
    }

    /// expm by scaling and squaring of a 30-term Taylor series: an independent reference.
    fn expm_series<const P: usize>(m: &Mat<f64, P>, z: f64) -> Mat<f64, P> {
        let s = (z.abs().max(1.0)).log2().ceil() as i32 + 4;
        let h = z / 2f64.powi(s);
        let a: Mat<f64, P> = std::array::from_fn(|i| std::array::from_fn(|j| m[i][j] * h));
        let mut out: Mat<f64, P> =
            std::array::from_fn(|i| std::array::from_fn(|j| f64::from(u8::from(i == j))));
        let mut term = out;
        for k in 1..30 {
            term = matmul(&term, &a);
            for i in 0..P {
                for j in 0..P {
                    term[i][j] /= k as f64;
                    out[i][j] += term[i][j];
                }
            }
        }
        for _ in 0..s {
            out = matmul(&out, &out);
        }
        out
    }

    fn check_order<const P: usize, T: StateModel<P>>(order: MaternOrder) {
        let m = drift::<P>();
        let c = T::stationary();
        // Lyapunov: M C + C Mᵀ + L q Lᵀ = 0, i.e. zero except a negative last diagonal entry
        let mc = matmul(&m, &c);
        for i in 0..P {
            for j in 0..P {
                let v = mc[i][j] + mc[j][i];
                if i == P - 1 && j == P - 1 {
                    assert!(v < 0.0);
                } else {
                    assert!(v.abs() < 1e-15, "Lyapunov ({i}, {j}) = {v}");
                }
            }
        }
        for &z in &[0.0, 1e-9, 0.013, 0.4, 1.0, 2.7, 9.0, 40.0] {
            let a = T::transition(z);
            let r = expm_series(&m, z);
            for i in 0..P {
                for j in 0..P {
                    assert!(
                        (a[i][j] - r[i][j]).abs() < 1e-13,
                        "z = {z} ({i}, {j}): {} vs {}",
                        a[i][j],
                        r[i][j]
                    );
                }
            }
            // lagged covariance: H A P∞ Hᵀ = k(Δ)/σ_f² with z = √(2ν) Δ/ℓ (ℓ = 1)
            let lag: f64 = (0..P).map(|k| a[0][k] * c[k][0]).sum();
            let dt = z / order.sqrt_2nu();
            assert!((lag - order.correlation(dt, 1.0)).abs() < 1e-15, "z = {z}");
            // the rest of the lagged covariance A P∞: cov(x̃_i(t + Δ), x̃_j(t)) with x̃_j = f^(j)/λ^j,
            // i.e. (−1)^j k^(i+j)(z) (derivatives in z of k/σ_f²), first row and column
            let apinf: Mat<f64, P> = matmul(&a, &c);
            let e = (-z).exp();
            let derivs: Vec<f64> = match order {
                MaternOrder::Nu32 => vec![(1.0 + z) * e, -z * e, (z - 1.0) * e],
                MaternOrder::Nu52 => vec![
                    (1.0 + z + z * z / 3.0) * e,
                    -(z + z * z) / 3.0 * e,
                    (z * z - z - 1.0) / 3.0 * e,
                ],
            };
            for j in 0..P {
                let sign = if j % 2 == 0 { 1.0 } else { -1.0 };
                assert!(
                    (apinf[0][j] - sign * derivs[j]).abs() < 1e-15,
                    "z = {z} row 0 col {j}"
                );
                assert!(
                    (apinf[j][0] - derivs[j]).abs() < 1e-15,
                    "z = {z} col 0 row {j}"
                );
            }
            // the derivative carried by the dual part equals a central difference in z
            let ad = T::transition(Dual::new(z, [1.0, 0.0]));
            let h = 1e-6 * z.max(1.0);
            let (ap, am) = (
                T::transition((z + h).max(0.0)),
                T::transition((z - h).max(0.0)),
            );
            if z > h {
                for i in 0..P {
                    for j in 0..P {
                        let fd = (ap[i][j] - am[i][j]) / (2.0 * h);
                        assert!(
                            (ad[i][j].d[0] - fd).abs() < 1e-7,
                            "dA/dz z = {z} ({i}, {j})"
                        );
                        assert!(
                            (ad[i][j].v - a[i][j]).abs() < 1e-300
                                || ad[i][j].v.to_bits() == a[i][j].to_bits()
                        );
                    }
                }
            }
        }
        // far apart: independent, and no NaN from inf·0
        let far = T::transition(1e300);
        assert!(far.iter().flatten().all(|v| v.to_bits() == 0));
        let far = T::transition(900.0);
        assert!(
            far.iter()
                .flatten()
                .all(|v| v.is_finite() && v.abs() < 1e-300)
        );
    }

    #[test]
    fn closed_forms_match_series_expm_kernel_and_lyapunov() {
        check_order::<2, M32>(MaternOrder::Nu32);
        check_order::<3, M52>(MaternOrder::Nu52);
    }

    #[test]
    fn state_dims_and_kernel_shapes() {
        assert_eq!(MaternOrder::Nu32.state_dim(), 2);
        assert_eq!(MaternOrder::default().state_dim(), 3);
        assert!((MaternOrder::Nu52.correlation(0.0, 0.3) - 1.0).abs() < 1e-300);
        assert!(MaternOrder::Nu32.correlation(-0.5, 0.3) < 1.0);
    }
}
