//! Named, documented constants: every default of the crate lives here.

/// Maximum number of EM-like iterations (the reference runs 10; the estimate roughly halves per
/// iteration where the true noise is far below the homoscedastic level, so a few more help).
pub const MAX_ITER: usize = 20;
/// Convergence: largest change of the G3 log marginal likelihood (nats) between iterations.
pub const TOL_LML: f64 = 0.1;
/// Convergence: largest change of the log-noise estimates ln r(x_j) at the distinct training
/// inputs between iterations (the reference's 0.05).
pub const TOL_LOG_NOISE: f64 = 0.05;
/// Monte-Carlo samples per point of the sampling E-step (the paper's s = 100).
pub const MC_SAMPLES: usize = 100;
/// Seed of the Monte-Carlo E-step.
pub const SEED: u64 = 0;
/// Random restarts of the homoscedastic start G1 (the LML has several optima).
pub const MEAN_RESTARTS: usize = 3;
/// Random restarts of the noise GP G2, fitted fresh every iteration from the data-scaled start
/// (the reference uses none; on hetero_1d and the LfD workload one restart changed nothing but
/// doubled the cost of G2).
pub const NOISE_RESTARTS: usize = 0;
/// Floor of every noise variance, relative to the variance of the targets (ddof 0): keeps
/// log r finite when the demonstrations agree exactly (zero spread) and bounds the condition
/// number of K + R.
pub const NOISE_FLOOR: f64 = 1e-8;
/// Ceiling of every noise variance, relative to the variance of the targets: keeps exp(G2 mean)
/// finite far from the data.
pub const NOISE_CEILING: f64 = 1e4;
/// Fewest distinct inputs a noise GP is fitted on.
pub const MIN_DISTINCT_INPUTS: usize = 3;
/// Relative spread below which the targets count as all identical (then y is only centred,
/// not scaled, and the data scale is max(|mean|, 1)).
pub const IDENTICAL_TARGETS_REL: f64 = 1e-12;
/// The automatic estimator uses the replicate estimator when every distinct input has at
/// least this many observations (ν = n − 1 ≥ 2 keeps Var[ln s²] = ψ'(ν/2) ≤ 1.65, METHOD §6.2).
pub const AUTO_MIN_REPLICATES: usize = 3;
/// Whether the closed-form E-step subtracts the bias of its logarithm (see `estimator`).
pub const BIAS_CORRECTION: bool = true;
