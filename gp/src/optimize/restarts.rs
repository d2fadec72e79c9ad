//! Seeded random restarts, run in parallel.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use super::{Objective, OptResult, Optimizer};
use crate::defaults;
use crate::error::{GpError, Result};

/// One start of the optimiser, reported in terms of the log marginal likelihood.
#[derive(Debug, Clone, PartialEq)]
pub struct RestartResult {
    /// Where it started (log space).
    pub start: Vec<f64>,
    /// Where it ended (log space).
    pub theta: Vec<f64>,
    /// The LML there (`-inf` if every evaluation failed).
    pub lml: f64,
    /// Iterations.
    pub iterations: usize,
    /// Evaluations of LML and gradient.
    pub evaluations: usize,
    /// Infinity norm of the projected LML gradient at the end.
    pub grad_norm: f64,
    /// Whether a tolerance was met.
    pub converged: bool,
}

/// What the hyperparameter optimisation did, over all starts.
#[derive(Debug, Clone, PartialEq)]
pub struct OptimizationReport {
    /// Index of the best start in `restarts` (0 = the given start).
    pub best: usize,
    /// Every start, the given one first, then the random ones in draw order.
    pub restarts: Vec<RestartResult>,
}

impl OptimizationReport {
    /// The best start.
    pub fn best(&self) -> &RestartResult {
        &self.restarts[self.best]
    }

    /// Best LML.
    pub fn best_lml(&self) -> f64 {
        self.best().lml
    }

    /// Iterations of the best start.
    pub fn iterations(&self) -> usize {
        self.best().iterations
    }

    /// Evaluations summed over all starts.
    pub fn total_evaluations(&self) -> usize {
        self.restarts.iter().map(|r| r.evaluations).sum()
    }

    /// Whether the best start converged.
    pub fn converged(&self) -> bool {
        self.best().converged
    }
}

/// Draws `n` starts uniformly in the log-space box (seeded), after the given `x0`; at most
/// [`defaults::MAX_RESTARTS`] (checked before anything is allocated).
pub(crate) fn draw_starts(
    x0: &[f64],
    bounds: &[(f64, f64)],
    n: usize,
    seed: u64,
) -> Result<Vec<Vec<f64>>> {
    if n > defaults::MAX_RESTARTS {
        return Err(GpError::TooManyRestarts {
            requested: n,
            max: defaults::MAX_RESTARTS,
        });
    }
    let mut starts = vec![x0.to_vec()];
    if n == 0 {
        return Ok(starts);
    }
    if let Some((index, &(lo, hi))) = bounds
        .iter()
        .enumerate()
        .find(|(_, b)| !(b.0.is_finite() && b.1.is_finite()))
    {
        return Err(GpError::InfiniteBoundsWithRestarts { index, lo, hi });
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    for _ in 0..n {
        starts.push(
            bounds
                .iter()
                .map(|&(lo, hi)| lo + (hi - lo) * rng.random::<f64>())
                .collect(),
        );
    }
    Ok(starts)
}

/// Maximises an LML (the objective is −LML) from `x0` and `n_restarts` random starts.
///
/// The random starts for `n` are a prefix of those for `n + 1` and each run is deterministic,
/// so more restarts never lower the best LML.
pub(crate) fn optimize_with_restarts(
    neg_lml: Objective<'_>,
    x0: &[f64],
    bounds: &[(f64, f64)],
    n_restarts: usize,
    seed: u64,
    optimizer: &Optimizer,
) -> Result<OptimizationReport> {
    let starts = draw_starts(x0, bounds, n_restarts, seed)?;
    let runs: Vec<(Vec<f64>, OptResult)> = starts
        .into_par_iter()
        .map(|s| {
            let r = optimizer.minimize(neg_lml, &s, bounds);
            (s, r)
        })
        .collect();
    let restarts: Vec<RestartResult> = runs
        .into_iter()
        .map(|(start, r)| RestartResult {
            start,
            lml: if r.f.is_finite() {
                -r.f
            } else {
                f64::NEG_INFINITY
            },
            theta: r.x,
            iterations: r.iterations,
            evaluations: r.evaluations,
            grad_norm: r.grad_norm,
            converged: r.converged,
        })
        .collect();
    let mut best = 0;
    for (i, r) in restarts.iter().enumerate() {
        if r.lml > restarts[best].lml {
            best = i;
        }
    }
    if !restarts[best].lml.is_finite() {
        return Err(GpError::OptimizerFailed {
            iterations: restarts[best].iterations,
            last_value: restarts[best].lml,
        });
    }
    Ok(OptimizationReport { best, restarts })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The documented maximum is accepted, one more is not, and the seeded draws are a prefix
    /// of each other (what keeps results bit-identical for normal counts).
    #[test]
    fn restart_count_limit_and_prefix_draws() {
        let bounds = [(-1.0, 1.0), (0.0, 2.0)];
        let all = draw_starts(&[0.0, 1.0], &bounds, defaults::MAX_RESTARTS, 3).unwrap();
        assert_eq!(all.len(), defaults::MAX_RESTARTS + 1);
        let few = draw_starts(&[0.0, 1.0], &bounds, 4, 3).unwrap();
        assert_eq!(few[..], all[..5]);
        for n in [defaults::MAX_RESTARTS + 1, usize::MAX] {
            assert_eq!(
                draw_starts(&[0.0, 1.0], &bounds, n, 3),
                Err(GpError::TooManyRestarts {
                    requested: n,
                    max: defaults::MAX_RESTARTS
                })
            );
        }
    }
}
