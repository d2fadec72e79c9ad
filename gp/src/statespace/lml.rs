//! The training problem: data reduced to distinct sorted inputs, and the exact LML with its
//! gradient (filter on dual numbers plus the within-group terms of METHOD §6.1).

use faer::Mat;

use super::dual::{Dual, Scalar};
use super::filter::{self, Sequence};
use super::model::{M32, M52, MaternOrder};
use crate::error::Result;
use crate::grouped::GroupedData;

/// Slots of the dual partials.
pub(crate) const SLOT_SIGNAL: usize = 0;
pub(crate) const SLOT_LENGTH: usize = 1;
pub(crate) const SLOT_NOISE: usize = 2;

/// Everything the LML needs that does not change with the hyperparameters.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Problem {
    pub(crate) order: MaternOrder,
    pub(crate) seq: Sequence,
    pub(crate) grouped: GroupedData,
    /// The within-group terms for fixed noise: constant, so computed once (a logarithm per
    /// group, which every evaluation would otherwise repeat).
    fixed_log_term: f64,
}

impl Problem {
    /// Groups the centred targets `yc` by input (exact, METHOD §6.1) and sorts the groups.
    ///
    /// # Errors
    /// As [`GroupedData::from_inputs`].
    pub(crate) fn new(
        order: MaternOrder,
        x: &[f64],
        yc: &[f64],
        fixed_noise: Option<&[f64]>,
    ) -> Result<Self> {
        let xm = Mat::from_fn(x.len(), 1, |i, _| x[i]);
        let grouped = GroupedData::from_inputs(xm.as_ref(), yc, fixed_noise)?;
        let t = grouped.n_groups();
        let inputs = grouped.inputs();
        // x + 0.0 maps −0 to +0, the grouping's convention
        let key = |j: usize| inputs[(j, 0)] + 0.0;
        let mut idx: Vec<usize> = (0..t).collect();
        idx.sort_by(|&a, &b| key(a).total_cmp(&key(b)));
        let homoscedastic = fixed_noise.is_none();
        let noise = grouped.group_noise();
        let seq = Sequence {
            x: idx.iter().map(|&j| key(j)).collect(),
            y: idx.iter().map(|&j| grouped.means()[j]).collect(),
            noise: idx.iter().map(|&j| noise[j]).collect(),
            homoscedastic,
        };
        Ok(Self {
            order,
            seq,
            fixed_log_term: grouped.fixed_noise_log_term(),
            grouped,
        })
    }

    /// λ = √(2ν)/ℓ.
    pub(crate) fn rate<S: Scalar>(&self, ell: S) -> S {
        S::cst(self.order.sqrt_2nu()) / ell
    }

    /// The filter's log N(ȳ | 0, K + R̄) for any scalar type, and ȳᵀ(K + R̄)⁻¹ȳ.
    fn reduced<S: Scalar>(&self, sf2: S, ell: S, sn2: S) -> Result<(S, f64)> {
        let rate = self.rate(ell);
        match self.order {
            MaternOrder::Nu32 => filter::log_likelihood::<S, 2, M32>(&self.seq, sf2, rate, sn2),
            MaternOrder::Nu52 => filter::log_likelihood::<S, 3, M52>(&self.seq, sf2, rate, sn2),
        }
    }

    /// The LML on all N points and its partials with respect to (ln σ_f², ln ℓ, ln σ_n²);
    /// the last partial is 0 for fixed per-point noise.
    ///
    /// # Errors
    /// [`crate::GpError::NotPositiveDefinite`] when an innovation variance is not positive.
    pub(crate) fn evaluate(&self, sf2: f64, ell: f64, sn2: f64) -> Result<(f64, [f64; 3])> {
        // Two partials carry the whole gradient. Fixed noise: σ_n² is no parameter. Homoscedastic:
        // scaling σ_f² and σ_n² together by c scales every innovation variance S_k by c and leaves
        // the innovations v_k alone, so ∂/∂ln σ_f² + ∂/∂ln σ_n² = −T/2 + ½ Σ v_k²/S_k, and the
        // σ_f² partial follows from the σ_n² one (a third less dual arithmetic in the filter).
        let mut grad = [0.0; 3];
        if self.seq.homoscedastic {
            let (red, quad) = self.reduced(
                Dual::cst(sf2),
                Dual::log_variable(ell, 0),
                Dual::log_variable(sn2, 1),
            )?;
            let t = self.seq.x.len() as f64;
            let (extra, dextra) = self.grouped.homoscedastic_log_term(sn2);
            grad[SLOT_LENGTH] = red.d[0];
            grad[SLOT_SIGNAL] = -0.5 * t + 0.5 * quad - red.d[1];
            grad[SLOT_NOISE] = red.d[1] + dextra;
            Ok((red.v + extra, grad))
        } else {
            let (red, _) = self.reduced(
                Dual::log_variable(sf2, 0),
                Dual::log_variable(ell, 1),
                Dual::cst(sn2),
            )?;
            grad[SLOT_SIGNAL] = red.d[0];
            grad[SLOT_LENGTH] = red.d[1];
            Ok((red.v + self.fixed_log_term, grad))
        }
    }
}
