//! The fitted state-space GP: hyperparameters, LML, and prediction by the RTS smoother.

use faer::MatRef;

use super::filter::{self, Event};
use super::lml::Problem;
use super::model::{M32, M52, MaternOrder};
use super::params::Layout;
use crate::data::{check_result, check_value, validate_x};
use crate::error::{GpError, Result};
use crate::hyperparameter::check_theta;
use crate::model::{FitReport, Noise, Prediction, Regressor};

/// An exact GP σ_f² · Matérn(ν, ℓ) on one-dimensional inputs, fitted in O(T) per likelihood
/// evaluation (T distinct inputs) by the Kalman filter.
#[derive(Debug, Clone, PartialEq)]
pub struct StateSpaceGp {
    pub(crate) signal_variance: f64,
    pub(crate) length_scale: f64,
    pub(crate) noise: Noise,
    pub(crate) prior_mean: f64,
    pub(crate) lml: f64,
    pub(crate) grad: Vec<f64>,
    pub(crate) layout: Layout,
    pub(crate) problem: Problem,
    pub(crate) report: FitReport,
}

impl StateSpaceGp {
    /// The kernel order.
    pub fn order(&self) -> MaternOrder {
        self.problem.order
    }

    /// The fitted signal variance σ_f².
    pub fn signal_variance(&self) -> f64 {
        self.signal_variance
    }

    /// The fitted length scale ℓ.
    pub fn length_scale(&self) -> f64 {
        self.length_scale
    }

    /// The fitted noise model (the fitted σ_n² for homoscedastic noise).
    pub fn noise(&self) -> &Noise {
        &self.noise
    }

    /// The fitted homoscedastic noise variance, `None` for per-point noise.
    pub fn noise_variance(&self) -> Option<f64> {
        self.noise.variance()
    }

    /// The prior mean value used (the data mean for [`crate::PriorMean::DataMean`]).
    pub fn prior_mean(&self) -> f64 {
        self.prior_mean
    }

    /// The LML of all N observations at the fitted hyperparameters.
    pub fn log_marginal_likelihood(&self) -> f64 {
        self.lml
    }

    /// Its gradient with respect to theta.
    pub fn log_marginal_likelihood_gradient(&self) -> &[f64] {
        &self.grad
    }

    /// The fitted theta: ln of the free ones of (σ_f², ℓ, σ_n²), in that order — the order of
    /// the dense GP with kernel `Constant * Matern` and homoscedastic noise.
    pub fn theta(&self) -> Vec<f64> {
        self.layout.theta(&self.values())
    }

    fn values(&self) -> [f64; 3] {
        [
            self.signal_variance,
            self.length_scale,
            self.noise.variance().unwrap_or(1.0),
        ]
    }

    /// LML and gradient at another theta, on the same training data.
    ///
    /// # Errors
    /// [`GpError::ThetaLength`], [`GpError::NonFinite`], [`GpError::NotPositiveDefinite`].
    pub fn log_marginal_likelihood_at(&self, theta: &[f64]) -> Result<(f64, Vec<f64>)> {
        check_theta(theta, self.layout.len())?;
        let [a, b, c] = self.layout.values(&self.values(), theta);
        let (l, g) = self.problem.evaluate(a, b, c)?;
        Ok((l, self.layout.select(&g)))
    }

    /// The fit report (`jitter` is always 0: the filter needs none; `reduced` says whether
    /// inputs repeated; `n_distinct` is the length of the filtered sequence).
    pub fn report(&self) -> &FitReport {
        &self.report
    }

    /// Optimiser iterations of the best start (0 without optimisation).
    pub fn iterations(&self) -> usize {
        self.report
            .optimization
            .as_ref()
            .map_or(0, |o| o.iterations())
    }

    /// LML evaluations over all starts (0 without optimisation).
    pub fn evaluations(&self) -> usize {
        self.report
            .optimization
            .as_ref()
            .map_or(0, |o| o.total_evaluations())
    }

    /// Posterior marginals of f at any inputs (training inputs, between them, outside their
    /// range, in any order, repeated), by one filter and RTS-smoother sweep over the training
    /// and test inputs merged (test inputs are pure predict steps): O(T + Q log Q).
    ///
    /// `noise_var` is σ_n² for homoscedastic noise and 0 for per-point noise (unknown off the
    /// training inputs).
    ///
    /// # Errors
    /// [`GpError::NonFinite`] and [`GpError::ValueTooLarge`] (index of the test input),
    /// [`GpError::NotPositiveDefinite`] (a numerically singular predicted covariance),
    /// [`GpError::NonFiniteResult`] (a mean or variance that is not finite).
    pub fn predict(&self, xs: &[f64]) -> Result<Prediction> {
        for (index, &v) in xs.iter().enumerate() {
            check_value(v, "test inputs", index)?;
        }
        let (events, slot) = merge(&self.problem.seq.x, xs);
        let seq = &self.problem.seq;
        let (sf2, sn2) = (self.signal_variance, self.noise.variance().unwrap_or(1.0));
        let rate = self.problem.rate(self.length_scale);
        let moments = match self.problem.order {
            MaternOrder::Nu32 => filter::smooth::<2, M32>(seq, &events, sf2, rate, sn2)?,
            MaternOrder::Nu52 => filter::smooth::<3, M52>(seq, &events, sf2, rate, sn2)?,
        };
        let mean: Vec<f64> = slot
            .iter()
            .map(|&e| moments[e].0 + self.prior_mean)
            .collect();
        let latent_var: Vec<f64> = slot.iter().map(|&e| moments[e].1.max(0.0)).collect();
        check_result(&mean, "predictive mean")?;
        check_result(&latent_var, "predictive variance")?;
        Ok(Prediction {
            mean,
            latent_var,
            noise_var: vec![self.noise.variance().unwrap_or(0.0); xs.len()],
        })
    }
}

/// The training inputs `train` (increasing) merged with the test inputs `xs`: one event per
/// distinct value, and for each test input the index of its event.
fn merge(train: &[f64], xs: &[f64]) -> (Vec<Event>, Vec<usize>) {
    let mut order: Vec<usize> = (0..xs.len()).collect();
    let key = |i: usize| xs[i] + 0.0;
    order.sort_by(|&a, &b| key(a).total_cmp(&key(b)));
    let mut events: Vec<Event> = Vec::with_capacity(train.len() + xs.len());
    let mut slot = vec![0; xs.len()];
    let mut j = 0;
    for &i in &order {
        let x = key(i);
        while j < train.len() && train[j].total_cmp(&x).is_lt() {
            events.push(Event {
                x: train[j],
                obs: Some(j),
            });
            j += 1;
        }
        if j < train.len() && train[j].total_cmp(&x).is_eq() {
            events.push(Event { x, obs: Some(j) });
            j += 1;
        } else if !events.last().is_some_and(|e| e.x.total_cmp(&x).is_eq()) {
            events.push(Event { x, obs: None });
        }
        slot[i] = events.len() - 1;
    }
    events.extend((j..train.len()).map(|k| Event {
        x: train[k],
        obs: Some(k),
    }));
    (events, slot)
}

impl Regressor for StateSpaceGp {
    /// Predicts at the rows of a one-column `x`.
    fn predict(&self, x: MatRef<'_, f64>) -> Result<Prediction> {
        if x.ncols() != 1 {
            return Err(GpError::DimensionMismatch {
                expected: 1,
                got: x.ncols(),
                what: "columns of test inputs (state-space GPs take 1-D inputs)",
            });
        }
        validate_x(x, "test inputs")?;
        let xs: Vec<f64> = (0..x.nrows()).map(|i| x[(i, 0)]).collect();
        StateSpaceGp::predict(self, &xs)
    }
    fn log_marginal_likelihood(&self) -> f64 {
        self.lml
    }
    fn n_points(&self) -> usize {
        self.report.n_points
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn merge_dedupes_and_keeps_training_order() {
        let train = [0.0, 1.0, 2.0];
        let xs = [2.0, -1.0, 0.5, -0.0, 0.5, 3.0];
        let (ev, slot) = merge(&train, &xs);
        let got: Vec<(f64, Option<usize>)> = ev.iter().map(|e| (e.x, e.obs)).collect();
        assert_eq!(
            got,
            vec![
                (-1.0, None),
                (0.0, Some(0)),
                (0.5, None),
                (1.0, Some(1)),
                (2.0, Some(2)),
                (3.0, None)
            ]
        );
        assert_eq!(slot, vec![4, 0, 2, 1, 2, 5]);
    }
}
