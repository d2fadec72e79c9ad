//! Exact reduction of repeated inputs (METHOD §6.1): sufficient statistics per distinct input.
//!
//! With observations y_i = f(x_{g(i)}) + ε_i, ε_i ~ N(0, σ_i²), precision weights w_i = 1/σ_i²
//! give per group j the weight W_j = Σ w_i, the weighted mean ȳ_j = Σ w_i y_i / W_j and the
//! weighted within-group sum of squares S_j = Σ w_i (y_i − ȳ_j)². Because
//! Σ w_i (y_i − f)² = S_j + W_j (ȳ_j − f)², the full likelihood factorises into
//! N(ȳ | m, K + diag(1/W)) times a term that does not depend on f:
//!
//! ```text
//! log p(y) = log N(ȳ | m, K + diag(1/W_j))
//!          + Σ_j [ −½ Σ_{i∈j} log(2π σ_i²) + ½ log(2π / W_j) − ½ S_j ]
//! ```
//!
//! Without weights (homoscedastic noise σ² as a hyperparameter) the same identity with
//! w_i = 1/σ² gives the group noise σ²/n_j and the extra term
//! −((N − T)/2) log(2πσ²) − ½ Σ_j log n_j − S/(2σ²), S the unweighted sum of squares.

use faer::{Mat, MatRef};

use crate::error::Result;

/// Distinct inputs of a data set with the per-group sufficient statistics.
#[derive(Debug, Clone, PartialEq)]
pub struct GroupedData {
    inputs: Mat<f64>,
    counts: Vec<usize>,
    group_of: Vec<usize>,
    weight: Vec<f64>,
    mean: Vec<f64>,
    sum_sq: Vec<f64>,
    log_noise_sum: Vec<f64>,
    weighted: bool,
}

impl GroupedData {
    /// Groups the rows of `x` that are exactly equal (bitwise, with -0 = +0), in order of first
    /// appearance, and computes the statistics of `y` per group, weighted by `1/noise` when a
    /// per-point noise variance is given.
    ///
    /// # Errors
    /// [`crate::GpError::EmptyData`], [`crate::GpError::DimensionMismatch`] (lengths of `y` or `noise`),
    /// [`crate::GpError::NonFinite`] (in `x`, with the row, or `y`), [`crate::GpError::InvalidNoise`].
    pub fn from_inputs(x: MatRef<'_, f64>, y: &[f64], noise: Option<&[f64]>) -> Result<Self> {
        crate::data::validate_xy(x, y)?;
        if let Some(s) = noise {
            crate::data::validate_noise(s, y.len())?;
        }
        let (n, d) = (x.nrows(), x.ncols());
        let mut order: Vec<usize> = (0..n).collect();
        let key = |i: usize, k: usize| {
            let v = x[(i, k)];
            if v == 0.0 { 0.0 } else { v }
        };
        order.sort_by(|&a, &b| {
            for k in 0..d {
                let c = key(a, k).total_cmp(&key(b, k));
                if c.is_ne() {
                    return c;
                }
            }
            a.cmp(&b)
        });
        // group id by first appearance
        let mut group_of = vec![usize::MAX; n];
        let mut first_of_group: Vec<usize> = Vec::new();
        let mut run_start = 0;
        let same = |a: usize, b: usize| (0..d).all(|k| key(a, k).to_bits() == key(b, k).to_bits());
        let mut runs: Vec<(usize, Vec<usize>)> = Vec::new();
        for idx in 1..=n {
            if idx == n || !same(order[idx], order[run_start]) {
                let members: Vec<usize> = order[run_start..idx].to_vec();
                let first = members.iter().copied().min().unwrap_or(0);
                runs.push((first, members));
                run_start = idx;
            }
        }
        runs.sort_by_key(|r| r.0);
        let t = runs.len();
        let mut counts = Vec::with_capacity(t);
        let mut weight = Vec::with_capacity(t);
        let mut mean = Vec::with_capacity(t);
        let mut sum_sq = Vec::with_capacity(t);
        let mut log_noise_sum = Vec::with_capacity(t);
        for (j, (first, members)) in runs.iter().enumerate() {
            first_of_group.push(*first);
            let w = |i: usize| noise.map_or(1.0, |s| 1.0 / s[i]);
            let wsum: f64 = members.iter().map(|&i| w(i)).sum();
            let m = members.iter().map(|&i| w(i) * y[i]).sum::<f64>() / wsum;
            let ss = members
                .iter()
                .map(|&i| w(i) * (y[i] - m).powi(2))
                .sum::<f64>();
            let lns = noise.map_or(0.0, |s| members.iter().map(|&i| s[i].ln()).sum());
            for &i in members {
                group_of[i] = j;
            }
            counts.push(members.len());
            weight.push(wsum);
            mean.push(m);
            sum_sq.push(ss);
            log_noise_sum.push(lns);
        }
        let inputs = Mat::from_fn(t, d, |j, k| x[(first_of_group[j], k)]);
        Ok(Self {
            inputs,
            counts,
            group_of,
            weight,
            mean,
            sum_sq,
            log_noise_sum,
            weighted: noise.is_some(),
        })
    }

    /// Number of distinct inputs T.
    pub fn n_groups(&self) -> usize {
        self.counts.len()
    }

    /// Number of observations N.
    pub fn n_points(&self) -> usize {
        self.group_of.len()
    }

    /// Whether some input occurs more than once (T < N), i.e. the reduction saves work.
    pub fn has_repeats(&self) -> bool {
        self.n_groups() < self.n_points()
    }

    /// The distinct inputs (T × d), in order of first appearance.
    pub fn inputs(&self) -> MatRef<'_, f64> {
        self.inputs.as_ref()
    }

    /// Observations per distinct input, n_j.
    pub fn counts(&self) -> &[usize] {
        &self.counts
    }

    /// Group index of each observation.
    pub fn group_of(&self) -> &[usize] {
        &self.group_of
    }

    /// Precision-weighted group means ȳ_j (plain means without noise weights).
    pub fn means(&self) -> &[f64] {
        &self.mean
    }

    /// W_j = Σ 1/σ_i² (or n_j without noise weights).
    pub fn weights(&self) -> &[f64] {
        &self.weight
    }

    /// Within-group sums of squares S_j = Σ w_i (y_i − ȳ_j)² (w_i = 1 without noise weights).
    pub fn sums_of_squares(&self) -> &[f64] {
        &self.sum_sq
    }

    /// Unbiased per-input sample variance S_j/(n_j − 1) (unweighted statistics only make
    /// sense for it), `None` for a single observation.
    pub fn sample_variances(&self) -> Vec<Option<f64>> {
        self.sum_sq
            .iter()
            .zip(&self.counts)
            .map(|(&s, &n)| (n > 1).then(|| s / (n - 1) as f64))
            .collect()
    }

    /// Noise variance of each group mean: 1/W_j (with noise weights), or 1/n_j (to be multiplied
    /// by a homoscedastic σ²).
    pub fn group_noise(&self) -> Vec<f64> {
        self.weight.iter().map(|w| 1.0 / w).collect()
    }

    /// The likelihood terms that do not depend on the latent function, for per-point noise:
    /// Σ_j [ −½ Σ_i log(2π σ_i²) + ½ log(2π / W_j) − ½ S_j ].
    ///
    /// Returns 0 when the statistics were computed without noise weights.
    pub fn fixed_noise_log_term(&self) -> f64 {
        if !self.weighted {
            return 0.0;
        }
        let ln2pi = (2.0 * std::f64::consts::PI).ln();
        (0..self.n_groups())
            .map(|j| {
                let n = self.counts[j] as f64;
                -0.5 * (n * ln2pi + self.log_noise_sum[j]) + 0.5 * (ln2pi - self.weight[j].ln())
                    - 0.5 * self.sum_sq[j]
            })
            .sum()
    }

    /// The likelihood terms outside the reduced Gaussian for a homoscedastic σ² (unweighted
    /// statistics): value −((N − T)/2) log(2πσ²) − ½ Σ log n_j − S/(2σ²) and its derivative with
    /// respect to log σ², −(N − T)/2 + S/(2σ²).
    pub fn homoscedastic_log_term(&self, noise_variance: f64) -> (f64, f64) {
        let extra = (self.n_points() - self.n_groups()) as f64;
        let s: f64 = self.sum_sq.iter().sum();
        let log_n: f64 = self.counts.iter().map(|&n| (n as f64).ln()).sum();
        let value = -0.5 * extra * (2.0 * std::f64::consts::PI * noise_variance).ln()
            - 0.5 * log_n
            - s / (2.0 * noise_variance);
        (value, -0.5 * extra + s / (2.0 * noise_variance))
    }
}
