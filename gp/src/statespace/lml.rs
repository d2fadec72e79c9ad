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
            grouped,
        })
    }

    /// λ = √(2ν)/ℓ.
    pub(crate) fn rate<S: Scalar>(&self, ell: S) -> S {
        S::cst(self.order.sqrt_2nu()) / ell
    }

    /// The filter's log N(ȳ | 0, K + R̄) for any scalar type.
    fn reduced<S: Scalar>(&self, sf2: S, ell: S, sn2: S) -> Result<S> {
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
        let red = self.reduced(
            Dual::log_variable(sf2, SLOT_SIGNAL),
            Dual::log_variable(ell, SLOT_LENGTH),
            Dual::log_variable(sn2, SLOT_NOISE),
        )?;
        let (value, mut grad) = (red.v, red.d);
        if self.seq.homoscedastic {
            let (extra, dextra) = self.grouped.homoscedastic_log_term(sn2);
            grad[SLOT_NOISE] += dextra;
            Ok((value + extra, grad))
        } else {
            grad[SLOT_NOISE] = 0.0;
            Ok((value + self.grouped.fixed_noise_log_term(), grad))
        }
    }
}
