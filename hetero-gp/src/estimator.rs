//! The E-step: empirical noise levels at the distinct training inputs.
//!
//! Kersting et al. estimate the noise variance at x_i as (1/s) Σ_j ½ (y_i − t_j)² with
//! t_j drawn from the current model's predictive distribution N(μ_i, v_i) (v_i includes the
//! noise). Its expectation over the draws is exact, E = ½ [(y_i − μ_i)² + v_i], which is the
//! default here (no sampling noise in the loop, METHOD §1.3). With n_j observations at one input
//! the average of the per-point estimates is again exact in terms of the group statistics
//! (METHOD §6.2): ½ [S_j/n_j + (ȳ_j − μ_j)² + v_j], S_j the within-group sum of squares.
//!
//! The noise GP is fitted to the *log* of these estimates, and a log of a noisy estimate is
//! biased low even when the estimate is unbiased: at the loop's fixed point (μ the true mean, v
//! the true noise σ², latent variance small) the group estimate is ½σ²(χ²_n/n + 1), so
//! E[ln r] = ln σ² + E[ln((χ²_n/n + 1)/2)], −0.160 for a single observation. Uncorrected, the
//! loop settles about 8 % low in noise sd where the noise is large. [`closed_form_log_moments`]
//! gives that constant and the variance of ln r around it (0.268 for one observation).
//! Subtracting the first (the default, `HeteroParams::bias_correction`) makes ln σ² the fixed
//! point in expectation, and the second is then the noise GP's known noise: both as the
//! replicate estimator does for s² with ψ(ν/2) and ψ'(ν/2).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::defaults;

/// How the empirical noise level at each distinct input is estimated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Estimator {
    /// The expectation of Kersting's estimator, ½ [(y − μ)² + v], averaged over a group
    /// (deterministic; the default where inputs are not replicated).
    ClosedForm,
    /// Kersting's Monte-Carlo estimator with `samples` draws per observation, seeded.
    MonteCarlo {
        /// Draws per observation (the paper's s).
        samples: usize,
        /// Seed; iteration k uses `seed + k`.
        seed: u64,
    },
    /// [`Replicates`](Self::Replicates) when every distinct input has at least
    /// [`defaults::AUTO_MIN_REPLICATES`] observations (demonstrations on a shared grid), else
    /// [`ClosedForm`](Self::ClosedForm): the data decide, the report names the choice. The
    /// default.
    #[default]
    Auto,
    /// The direct replicate estimator of METHOD §6.2: the bias-corrected log sample variance
    /// per distinct input, with the known z-noise ψ'(ν/2), ν = n_j − 1. It does not depend on
    /// the mean GP, so the loop stops after one iteration. Needs ≥ 2 observations per input.
    Replicates,
}

impl Estimator {
    /// The Monte-Carlo estimator with the paper's s = 100 draws.
    pub fn monte_carlo(seed: u64) -> Self {
        Self::MonteCarlo {
            samples: defaults::MC_SAMPLES,
            seed,
        }
    }

    /// What [`Auto`](Self::Auto) becomes for data with these observation counts per distinct
    /// input; any other estimator stays itself.
    pub fn resolve(self, counts: &[usize]) -> Self {
        match self {
            Self::Auto if counts.iter().all(|&n| n >= defaults::AUTO_MIN_REPLICATES) => {
                Self::Replicates
            }
            Self::Auto => Self::ClosedForm,
            other => other,
        }
    }

    /// A short name for reports (`auto`, `closed-form`, `monte-carlo`, `replicates`).
    pub fn name(&self) -> &'static str {
        match self {
            Self::Auto => "auto",
            Self::ClosedForm => "closed-form",
            Self::MonteCarlo { .. } => "monte-carlo",
            Self::Replicates => "replicates",
        }
    }
}

/// Closed-form E-step of one group: ½ [S/n + (ȳ − μ)² + v].
///
/// `mean` is the group mean ȳ, `sum_sq` the within-group sum of squares S, `count` n ≥ 1, `mu`
/// and `v` the current predictive mean and variance (including noise) at the input.
pub fn closed_form(mean: f64, sum_sq: f64, count: usize, mu: f64, v: f64) -> f64 {
    0.5 * (sum_sq / count.max(1) as f64 + (mean - mu).powi(2) + v)
}

/// Mean and variance of L = ln((χ²_n/n + 1)/2): the bias of the log of the closed-form estimate
/// of a group of `n` observations at the loop's fixed point, and its sampling variance (see the
/// module docs). n = 1: (−0.1597, 0.2682); both → 0 as n grows.
///
/// Computed by the trapezoidal rule in s = ln(χ²_n/n), where the integrand is smooth and decays
/// exponentially on both sides, so the rule converges geometrically (error < 1e-10 here).
pub fn closed_form_log_moments(n: usize) -> (f64, f64) {
    let k = 0.5 * n.max(1) as f64; // Y = χ²_n/n ~ Gamma(shape k, scale 1/k)
    let (lo, hi, steps) = (-60.0 / k.min(1.0), 6.0, 12_000);
    let h = (hi - lo) / steps as f64;
    // density of s = ln Y, up to a constant: exp(k s − k e^s); normalised numerically
    let log_density = |s: f64| k * s - k * s.exp();
    let peak = log_density(0.0); // the maximum, at s = 0
    let (mut mass, mut acc, mut acc2) = (0.0, 0.0, 0.0);
    for i in 0..=steps {
        let s = lo + h * i as f64;
        let w = if i == 0 || i == steps { 0.5 } else { 1.0 };
        let g = w * (log_density(s) - peak).exp();
        let l = (0.5 * (s.exp() + 1.0)).ln();
        mass += g;
        acc += g * l;
        acc2 += g * l * l;
    }
    let mean = acc / mass;
    (mean, (acc2 / mass - mean * mean).max(0.0))
}

/// Monte-Carlo E-step of one group: the mean over its observations `ys` and `samples` draws
/// t ~ N(μ, v) of ½ (y − t)².
pub fn monte_carlo(ys: &[f64], mu: f64, v: f64, samples: usize, rng: &mut ChaCha8Rng) -> f64 {
    let sd = v.max(0.0).sqrt();
    let s = samples.max(1);
    let mut acc = 0.0;
    for &y in ys {
        for _ in 0..s {
            let t = mu + sd * standard_normal(rng);
            acc += 0.5 * (y - t).powi(2);
        }
    }
    acc / (s * ys.len().max(1)) as f64
}

/// A seeded generator for iteration `iteration` of the Monte-Carlo E-step.
pub(crate) fn rng_for(seed: u64, iteration: usize) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed.wrapping_add(iteration as u64))
}

/// Box–Muller (rand 0.9 without rand_distr).
fn standard_normal(rng: &mut ChaCha8Rng) -> f64 {
    let u1: f64 = 1.0 - rng.random::<f64>(); // (0, 1]
    let u2: f64 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
}

/// The replicate estimator of one group (METHOD §6.2): returns the bias-corrected log-variance
/// z = ln(S/ν) − ψ(ν/2) + ln(ν/2) and its sampling variance ψ'(ν/2), ν = n − 1, for Gaussian
/// data. `floor` bounds the sample variance from below (zero spread would give ln 0).
///
/// Returns `None` for n < 2.
pub fn replicate_log_noise(sum_sq: f64, count: usize, floor: f64) -> Option<(f64, f64)> {
    if count < 2 {
        return None;
    }
    let nu = (count - 1) as f64;
    let s2 = (sum_sq / nu).max(floor);
    let h = 0.5 * nu;
    Some((s2.ln() - digamma(h) + h.ln(), trigamma(h)))
}

/// ψ(x) for x > 0: recurrence up to x ≥ 10, then the asymptotic series (error < 1e-12).
pub fn digamma(mut x: f64) -> f64 {
    let mut acc = 0.0;
    while x < 10.0 {
        acc -= 1.0 / x;
        x += 1.0;
    }
    let x2 = 1.0 / (x * x);
    acc + x.ln()
        - 0.5 / x
        - x2 * (1.0 / 12.0
            - x2 * (1.0 / 120.0 - x2 * (1.0 / 252.0 - x2 * (1.0 / 240.0 - x2 / 132.0))))
}

/// ψ'(x) for x > 0: recurrence up to x ≥ 10, then the asymptotic series (error < 1e-12).
pub fn trigamma(mut x: f64) -> f64 {
    let mut acc = 0.0;
    while x < 10.0 {
        acc += 1.0 / (x * x);
        x += 1.0;
    }
    let x2 = 1.0 / (x * x);
    acc + 1.0 / x
        + 0.5 * x2
        + (1.0 / x) * x2 * (1.0 / 6.0 - x2 * (1.0 / 30.0 - x2 * (1.0 / 42.0 - x2 / 30.0)))
}

#[cfg(test)]
mod tests {
    use super::*;

    const EULER: f64 = 0.577_215_664_901_532_9;

    #[test]
    fn special_functions_match_known_values() {
        let pi2 = std::f64::consts::PI.powi(2);
        assert!((digamma(1.0) + EULER).abs() < 1e-12);
        assert!((digamma(0.5) + EULER + 2.0 * 2f64.ln()).abs() < 1e-12);
        assert!((digamma(10.0) - 2.251_752_589_066_721).abs() < 1e-12);
        assert!((trigamma(1.0) - pi2 / 6.0).abs() < 1e-12);
        assert!((trigamma(0.5) - pi2 / 2.0).abs() < 1e-12);
        // METHOD §6.2 table: n = 3 → bias −0.577, var 1.645; n = 5 → −0.270, 0.645
        assert!((digamma(1.0) - 1f64.ln() + 0.577).abs() < 1e-3);
        assert!((digamma(2.0) - 2f64.ln() + 0.270).abs() < 1e-3);
        assert!((trigamma(2.0) - 0.645).abs() < 1e-3);
    }

    /// Kersting's estimator is unbiased for the noise variance when y is a draw of the same
    /// predictive distribution N(μ, v): E_y[½((y − μ)² + v)] = v. Checked by simulation.
    #[test]
    fn closed_form_is_unbiased_for_the_predictive_variance() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let (mu, v) = (0.3_f64, 0.49_f64);
        let n = 200_000;
        let mean: f64 = (0..n)
            .map(|_| closed_form(mu + v.sqrt() * standard_normal(&mut rng), 0.0, 1, mu, v))
            .sum::<f64>()
            / n as f64;
        // sd of one term is v/√2; 5 standard errors
        assert!(
            (mean - v).abs() < 5.0 * v / (2.0 * n as f64).sqrt(),
            "{mean}"
        );
    }

    /// The log moments of the closed form equal a simulation of ln((χ²_n/n + 1)/2).
    #[test]
    fn closed_form_log_moments_match_simulation() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        for n in [1usize, 2, 4, 10] {
            let reps = 200_000;
            let mut acc = 0.0;
            let mut acc2 = 0.0;
            for _ in 0..reps {
                let chi2: f64 = (0..n).map(|_| standard_normal(&mut rng).powi(2)).sum();
                let l = (0.5 * (chi2 / n as f64 + 1.0)).ln();
                acc += l;
                acc2 += l * l;
            }
            let mean = acc / reps as f64;
            let var = acc2 / reps as f64 - mean * mean;
            let se = (var / reps as f64).sqrt();
            let (b, v) = closed_form_log_moments(n);
            assert!((b - mean).abs() < 5.0 * se, "n {n}: {b} vs {mean} ± {se}");
            assert!((v / var - 1.0).abs() < 0.02, "n {n}: {v} vs {var}");
        }
        let (b1, v1) = closed_form_log_moments(1);
        assert!((b1 + 0.1597).abs() < 5e-4 && (v1 - 0.2682).abs() < 5e-4);
        let (b, v) = closed_form_log_moments(1000);
        assert!(b.abs() < 1e-3 && v < 1e-2);
    }

    #[test]
    fn auto_is_replicates_on_replicated_grids_only() {
        assert_eq!(Estimator::Auto.resolve(&[3, 4, 3]), Estimator::Replicates);
        assert_eq!(Estimator::Auto.resolve(&[3, 1, 3]), Estimator::ClosedForm);
        assert_eq!(Estimator::Auto.resolve(&[1; 5]), Estimator::ClosedForm);
        assert_eq!(
            Estimator::ClosedForm.resolve(&[4, 4]),
            Estimator::ClosedForm
        );
    }

    /// The Monte-Carlo estimator converges to the closed form (its expectation over the draws).
    #[test]
    fn monte_carlo_converges_to_closed_form() {
        let ys = [0.9, 1.4, 0.2];
        let (mu, v) = (0.5, 0.3);
        let mean = ys.iter().sum::<f64>() / 3.0;
        let ss: f64 = ys.iter().map(|y| (y - mean).powi(2)).sum();
        let exact = closed_form(mean, ss, 3, mu, v);
        let mc = monte_carlo(&ys, mu, v, 100_000, &mut rng_for(1, 0));
        assert!((mc - exact).abs() < 0.01 * exact, "{mc} vs {exact}");
        let again = monte_carlo(&ys, mu, v, 100_000, &mut rng_for(1, 0));
        assert_eq!(mc.to_bits(), again.to_bits());
    }

    /// The group formula equals the average of the per-point closed forms (METHOD §6.2).
    #[test]
    fn grouped_closed_form_is_the_average_of_per_point_estimates() {
        let ys = [0.1, -0.4, 0.75, 0.3];
        let (mu, v) = (0.2, 0.05);
        let mean = ys.iter().sum::<f64>() / 4.0;
        let ss: f64 = ys.iter().map(|y| (y - mean).powi(2)).sum();
        let avg = ys
            .iter()
            .map(|&y| closed_form(y, 0.0, 1, mu, v))
            .sum::<f64>()
            / 4.0;
        assert!((closed_form(mean, ss, 4, mu, v) - avg).abs() < 1e-15);
    }

    /// The replicate estimator is unbiased for ln σ² with the stated variance (simulation).
    #[test]
    fn replicate_estimator_is_unbiased_in_log_space() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let (sigma2, n, reps) = (0.04_f64, 4usize, 40_000);
        let mut zs = Vec::with_capacity(reps);
        for _ in 0..reps {
            let ys: Vec<f64> = (0..n)
                .map(|_| sigma2.sqrt() * standard_normal(&mut rng))
                .collect();
            let m = ys.iter().sum::<f64>() / n as f64;
            let ss: f64 = ys.iter().map(|y| (y - m).powi(2)).sum();
            zs.push(replicate_log_noise(ss, n, 1e-300).unwrap());
        }
        let mean = zs.iter().map(|z| z.0).sum::<f64>() / reps as f64;
        let var = zs.iter().map(|z| (z.0 - mean).powi(2)).sum::<f64>() / reps as f64;
        let known = zs[0].1;
        assert!((mean - sigma2.ln()).abs() < 5.0 * (known / reps as f64).sqrt());
        assert!((var / known - 1.0).abs() < 0.05, "{var} vs {known}");
        assert!(replicate_log_noise(1.0, 1, 1e-12).is_none());
        assert!(replicate_log_noise(0.0, 3, 1e-12).unwrap().0.is_finite());
    }
}

#[cfg(test)]
mod laws {
    use super::closed_form;
    use proptest::prelude::*;

    proptest! {
        /// For any group, the grouped closed form equals the mean of the per-point ones.
        #[test]
        fn grouped_equals_mean_of_points(
            ys in proptest::collection::vec(-10.0f64..10.0, 1..12),
            mu in -5.0f64..5.0,
            v in 1e-6f64..4.0,
        ) {
            let n = ys.len();
            let mean = ys.iter().sum::<f64>() / n as f64;
            let ss: f64 = ys.iter().map(|y| (y - mean).powi(2)).sum();
            let avg = ys.iter().map(|&y| closed_form(y, 0.0, 1, mu, v)).sum::<f64>() / n as f64;
            let g = closed_form(mean, ss, n, mu, v);
            prop_assert!((g - avg).abs() <= 1e-10 * avg.max(1.0));
            prop_assert!(g >= 0.5 * v);
        }
    }
}
