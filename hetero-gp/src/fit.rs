//! The EM-like loop (Kersting et al. 2007, sec. 4) on the distinct inputs.

use faer::MatRef;
use splice_gp::{
    ExactGp, FitSpec, GpParams, GroupedData, Kernel, LengthScaleKernel, Noise, PaperKernel,
    PriorMean,
};

use crate::defaults;
use crate::error::{HeteroError, Result, Stage};
use crate::estimator::{self, Estimator};
use crate::model::{EmReport, HeteroGp, IterationRecord};
use crate::params::HeteroParams;

/// Mean and scale of the standardisation; identical targets are centred only, on the scale
/// max(|mean|, 1), so that the noise floor stays relative to the data's magnitude.
fn standardisation(y: &[f64]) -> (f64, f64) {
    let n = y.len() as f64;
    let mean = y.iter().sum::<f64>() / n;
    let sd = (y.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n).sqrt();
    let magnitude = mean.abs().max(1.0);
    if sd > defaults::IDENTICAL_TARGETS_REL * magnitude {
        (mean, sd)
    } else {
        (mean, magnitude)
    }
}

/// Predictive mean and variance *including noise* at the distinct inputs.
fn predictive<K: Kernel>(
    gp: &ExactGp<K>,
    xd: MatRef<'_, f64>,
    noise: Option<&[f64]>,
) -> splice_gp::Result<(Vec<f64>, Vec<f64>)> {
    let p = gp.predict(xd)?;
    let v = match noise {
        Some(r) => p.latent_var.iter().zip(r).map(|(a, b)| a + b).collect(),
        None => p.total_var(),
    };
    Ok((p.mean, v))
}

/// Wraps an error of one of the exact GPs with where in the loop it happened.
fn stage(stage: Stage, iteration: usize) -> impl Fn(splice_gp::GpError) -> HeteroError {
    move |source| HeteroError::Stage {
        stage,
        iteration,
        source,
    }
}

/// A kept iterate: (G2, G3, G3 LML in original units, iteration).
type Iterate<B> = (ExactGp<PaperKernel<B>>, ExactGp<PaperKernel<B>>, f64, usize);

pub(crate) fn fit<B: LengthScaleKernel>(
    params: &HeteroParams<B>,
    x: MatRef<'_, f64>,
    y: &[f64],
) -> Result<HeteroGp<B>> {
    params.validate()?;
    // validates x and y (empty, lengths, NaN/inf) before anything is computed from them
    let raw = GroupedData::from_inputs(x, y, None)?;
    let t = raw.n_groups();
    if t < defaults::MIN_DISTINCT_INPUTS {
        return Err(HeteroError::TooFewDistinctInputs {
            distinct: t,
            required: defaults::MIN_DISTINCT_INPUTS,
        });
    }
    let (y_mean, y_scale) = standardisation(y);
    let yn: Vec<f64> = y.iter().map(|v| (v - y_mean) / y_scale).collect();
    let g = GroupedData::from_inputs(x, &yn, None)?;
    let (counts, means, ss, group_of) = (g.counts(), g.means(), g.sums_of_squares(), g.group_of());
    let xd = g.inputs();
    let estimator_kind = params.estimator.resolve(counts);
    let log_bounds = (params.noise_floor.ln(), defaults::NOISE_CEILING.ln());
    let clamp = |z: f64| z.clamp(log_bounds.0, log_bounds.1);

    let replicate_targets = if estimator_kind == Estimator::Replicates {
        let mut z = Vec::with_capacity(t);
        let mut zn = Vec::with_capacity(t);
        for j in 0..t {
            let (zj, vj) = estimator::replicate_log_noise(ss[j], counts[j], params.noise_floor)
                .ok_or(HeteroError::TooFewReplicates {
                    input: j,
                    count: counts[j],
                })?;
            z.push(clamp(zj));
            zn.push(vj);
        }
        Some((z, zn))
    } else {
        None
    };
    // the closed form's log bias and log variance per distinct input (a few distinct counts)
    let log_moments: Option<Vec<(f64, f64)>> =
        (estimator_kind == Estimator::ClosedForm && params.bias_correction).then(|| {
            let mut known: Vec<(usize, (f64, f64))> = Vec::new();
            counts
                .iter()
                .map(|&n| match known.iter().find(|(m, _)| *m == n) {
                    Some(&(_, b)) => b,
                    None => {
                        let b = estimator::closed_form_log_moments(n);
                        known.push((n, b));
                        b
                    }
                })
                .collect()
        });
    let members = if matches!(estimator_kind, Estimator::MonteCarlo { .. }) {
        let mut m = vec![Vec::new(); t];
        for (i, &j) in group_of.iter().enumerate() {
            m[j].push(yn[i]);
        }
        m
    } else {
        Vec::new()
    };

    // G1: homoscedastic GP on the standardised data (zero mean: yn has mean 0)
    let g1_params = GpParams::<PaperKernel<B>>::paper()
        .prior_mean(PriorMean::Zero)
        .restarts(params.mean_restarts)
        .seed(params.seed);
    // G1's start in absolute units: where G3 starts from without warm starts
    let g1_start = g1_params
        .resolved(x, &yn)
        .map_err(stage(Stage::Homoscedastic, 0))?
        .kernel()
        .clone();
    let g1 = g1_params
        .fit(x, &yn)
        .map_err(stage(Stage::Homoscedastic, 0))?;
    let n = y.len();
    let ln_scale = n as f64 * y_scale.ln();
    let (mut mu, mut v) = predictive(&g1, xd, None).map_err(stage(Stage::Homoscedastic, 0))?;
    let mut kernel = g1.kernel().clone();
    let mut history: Vec<IterationRecord> = Vec::new();
    let mut best: Option<Iterate<B>> = None;
    let mut z_prev: Option<Vec<f64>> = None;
    let mut converged = false;

    for it in 1..=params.max_iter {
        // E-step: empirical log-noise per distinct input
        let (z, g2_noise) = match (&estimator_kind, &replicate_targets) {
            (Estimator::Replicates, Some((z, zn))) => (z.clone(), Some(zn.clone())),
            (Estimator::MonteCarlo { samples, seed }, _) => {
                let mut rng = estimator::rng_for(*seed, it);
                let z = (0..t)
                    .map(|j| {
                        let r =
                            estimator::monte_carlo(&members[j], mu[j], v[j], *samples, &mut rng);
                        clamp(r.max(f64::MIN_POSITIVE).ln())
                    })
                    .collect();
                (z, None)
            }
            _ => {
                let bias = |j: usize| log_moments.as_ref().map_or(0.0, |m| m[j].0);
                let z = (0..t)
                    .map(|j| {
                        let r = estimator::closed_form(means[j], ss[j], counts[j], mu[j], v[j]);
                        clamp(r.max(f64::MIN_POSITIVE).ln() - bias(j))
                    })
                    .collect();
                // corrected: the z-noise is known; Kersting's: G2 fits it
                (
                    z,
                    log_moments
                        .as_ref()
                        .map(|m| m.iter().map(|b| b.1).collect()),
                )
            }
        };
        // G2: fresh fit of the z-process on the distinct inputs (data-scaled start, mean of z)
        let mut g2_params = GpParams::<PaperKernel<B>>::paper()
            .restarts(params.noise_restarts)
            .seed(params.seed.wrapping_add(it as u64));
        if let Some(zn) = g2_noise {
            g2_params = g2_params.noise(Noise::Fixed(zn));
        }
        let g2 = g2_params.fit(xd, &z).map_err(stage(Stage::Noise, it))?;
        let zhat: Vec<f64> = g2
            .predict(xd)
            .map_err(stage(Stage::Noise, it))?
            .mean
            .into_iter()
            .map(clamp)
            .collect();
        let r_group: Vec<f64> = zhat.iter().map(|z| z.exp()).collect();
        let r_point: Vec<f64> = group_of.iter().map(|&j| r_group[j]).collect();
        // G3: the mean GP with the fixed per-point noise (exact T-point reduction in gp)
        let start = if params.warm_start {
            kernel.clone()
        } else {
            g1_start.clone()
        };
        let g3 = GpParams::new(start)
            .noise(Noise::Fixed(r_point))
            .prior_mean(PriorMean::Zero)
            .seed(params.seed)
            .fit(x, &yn)
            .map_err(stage(Stage::Mean, it))?;
        let lml = g3.log_marginal_likelihood() - ln_scale;
        let dz = z_prev.as_ref().map(|p| {
            p.iter()
                .zip(&zhat)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max)
        });
        let dl = history.last().map(|h| (h.lml - lml).abs());
        history.push(IterationRecord {
            iteration: it,
            lml,
            noise_lml: g2.log_marginal_likelihood(),
            max_log_noise_change: dz,
            lml_change: dl,
        });
        (mu, v) = predictive(&g3, xd, Some(&r_group)).map_err(stage(Stage::Mean, it))?;
        kernel = g3.kernel().clone();
        if !params.keep_best || best.as_ref().is_none_or(|b| lml > b.2) {
            best = Some((g2, g3, lml, it));
        }
        if estimator_kind == Estimator::Replicates {
            // the targets do not depend on the mean GP: one pass is the fixed point
            converged = true;
            break;
        }
        if let (Some(dz), Some(dl)) = (dz, dl)
            && dz < params.tol_log_noise
            && dl < params.tol_lml
        {
            converged = true;
            break;
        }
        z_prev = Some(zhat);
    }
    let (noise_gp, mean_gp, _, best_iteration) = best.ok_or(HeteroError::InvalidParameter {
        name: "max_iter",
        value: 0.0,
        reason: "at least one iteration is needed",
    })?;
    let em = EmReport {
        estimator: estimator_kind,
        iterations: history.len(),
        history,
        best_iteration,
        converged,
        homoscedastic_lml: g1.log_marginal_likelihood() - ln_scale,
    };
    let model = HeteroGp {
        mean_gp,
        noise_gp,
        homoscedastic: g1,
        y_mean,
        y_scale,
        log_noise_bounds: log_bounds,
        n_points: n,
        em,
    };
    // the backstop: the exact GPs check their own results, the mapping to original units here
    let signal = model.mean_gp.kernel().k1.value() * y_scale * y_scale;
    for (quantity, value) in [
        ("standardisation scale (sd of y)", y_scale),
        ("signal variance (original units)", signal),
        (
            "log marginal likelihood (original units)",
            model.log_marginal_likelihood(),
        ),
        (
            "homoscedastic start log marginal likelihood (original units)",
            model.em.homoscedastic_lml,
        ),
    ] {
        finite(quantity, value)?;
    }
    Ok(model)
}

/// A result that must be finite, else [`GpError::NonFiniteResult`](splice_gp::GpError).
pub(crate) fn finite(quantity: &'static str, value: f64) -> splice_gp::Result<()> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(splice_gp::GpError::NonFiniteResult {
            quantity,
            index: 0,
            value,
        })
    }
}
