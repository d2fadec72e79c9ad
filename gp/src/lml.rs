//! The log marginal likelihood and its gradient on a (possibly reduced) training system.
//!
//! With A = K + diag(D) (+ jitter), L = chol(A), α = A⁻¹ r (GPML Alg. 2.1):
//!
//! ```text
//! log p = −½ rᵀα − Σ log L_ii − (m/2) log 2π + extra
//! ∂/∂θ_k = ½ tr((ααᵀ − A⁻¹) ∂A/∂θ_k) + ∂extra/∂θ_k
//! ```
//!
//! where `extra` holds the within-group terms of the repeated-input reduction
//! ([`crate::grouped`]), zero without it.

use faer::Mat;

use crate::error::Result;
use crate::grouped::GroupedData;
use crate::kernel::{Kernel, Points};
use crate::linalg::{self, Jitter};

/// The linear system a GP is fitted on: the (distinct) inputs, centred targets and noise.
#[derive(Debug, Clone)]
pub(crate) struct System {
    pub(crate) points: Points,
    /// Targets minus the prior mean (group means when reduced).
    pub(crate) r: Vec<f64>,
    /// Homoscedastic: multiplier of σ² per row (1/n_j, or 1); fixed: the noise variances.
    pub(crate) noise_diag: Vec<f64>,
    pub(crate) homoscedastic: bool,
    pub(crate) grouped: Option<GroupedData>,
}

/// One evaluation: value, gradient (kernel θ then log σ² if requested), and what prediction needs.
#[derive(Debug, Clone)]
pub(crate) struct Evaluation {
    pub(crate) lml: f64,
    pub(crate) grad: Vec<f64>,
    pub(crate) llt: faer::linalg::solvers::Llt<f64>,
    pub(crate) alpha: Vec<f64>,
    pub(crate) jitter: f64,
}

impl System {
    /// Diagonal noise of the system for noise variance `sigma2` (ignored for fixed noise).
    pub(crate) fn noise(&self, sigma2: f64) -> Vec<f64> {
        if self.homoscedastic {
            self.noise_diag.iter().map(|c| c * sigma2).collect()
        } else {
            self.noise_diag.clone()
        }
    }

    /// LML (and gradient if `grad`) at `kernel` and noise variance `sigma2`. `noise_grad` adds
    /// the derivative with respect to log σ² as the last gradient entry.
    pub(crate) fn evaluate<K: Kernel>(
        &self,
        kernel: &K,
        sigma2: f64,
        grad: bool,
        noise_grad: bool,
        jitter: Option<&Jitter>,
    ) -> Result<Evaluation> {
        let (mut a, dks) = if grad {
            kernel.gram_with_grad_lower_points(&self.points)
        } else {
            (kernel.gram_points(&self.points), Vec::new())
        };
        let d = self.noise(sigma2);
        let m = d.len();
        for (i, di) in d.iter().enumerate() {
            a[(i, i)] += di;
        }
        let (llt, jit) = linalg::cholesky(&a, jitter)?;
        let l = llt.L();
        let mut alpha = Mat::from_fn(m, 1, |i, _| self.r[i]);
        linalg::solve_llt(l, &mut alpha);
        let alpha: Vec<f64> = (0..m).map(|i| alpha[(i, 0)]).collect();
        let fit: f64 = self.r.iter().zip(&alpha).map(|(r, a)| r * a).sum();
        let logdet: f64 = (0..m).map(|i| l[(i, i)].ln()).sum();
        let ln2pi = (2.0 * std::f64::consts::PI).ln();
        let (extra, dextra) = match (&self.grouped, self.homoscedastic) {
            (Some(g), true) => g.homoscedastic_log_term(sigma2),
            (Some(g), false) => (g.fixed_noise_log_term(), 0.0),
            (None, _) => (0.0, 0.0),
        };
        let lml = -0.5 * fit - logdet - 0.5 * m as f64 * ln2pi + extra;
        let mut g = Vec::new();
        if grad {
            // W = ααᵀ − A⁻¹ (symmetric); ½ tr(W dK) = Σ_{i>=j} c_ij W_ij dK_ij with c = ½ on the
            // diagonal and 1 below it, so only lower triangles are read
            let mut w = linalg::inverse(&llt);
            for j in 0..m {
                let col = &mut w.col_as_slice_mut(j)[j..];
                for (wi, ai) in col.iter_mut().zip(&alpha[j..]) {
                    *wi = ai * alpha[j] - *wi;
                }
                col[0] *= 0.5;
            }
            for dk in &dks {
                let s: f64 = (0..m)
                    .map(|j| {
                        let (wc, dc) = (&w.col_as_slice(j)[j..], &dk.col_as_slice(j)[j..]);
                        wc.iter().zip(dc).map(|(p, q)| p * q).sum::<f64>()
                    })
                    .sum();
                g.push(s);
            }
            if noise_grad && self.homoscedastic {
                let s: f64 = (0..m).map(|i| w[(i, i)] * d[i]).sum();
                g.push(s + dextra);
            }
        }
        Ok(Evaluation {
            lml,
            grad: g,
            llt,
            alpha,
            jitter: jit,
        })
    }
}
