//! Estimating one frame's start coupling from its training data (the equations are in the
//! module docs of [`crate::coupling`]).

use nalgebra::{DMatrix, DVector};

use super::{FrameCoupling, Shrinkage};
use crate::defaults::COUPLING_JITTER;
use crate::estimates::StepEstimate;

/// A frame's training data: d channels, each n·T samples, demonstration-major (demonstration
/// i, step k at i·T + k), and its per-step estimates (μ_k, v_k, r_k).
#[derive(Debug, Clone, Copy)]
pub(crate) struct FrameSamples<'a> {
    pub(crate) columns: &'a [Vec<f64>],
    pub(crate) steps: &'a [StepEstimate],
}

/// Centred residuals of `f` at step `k` over the demonstrations (n × d).
fn residuals(f: FrameSamples<'_>, demos: usize, k: usize) -> DMatrix<f64> {
    let t = f.steps.len();
    let mut e = DMatrix::from_fn(demos, f.columns.len(), |i, c| f.columns[c][i * t + k]);
    for c in 0..e.ncols() {
        let mean = e.column(c).mean();
        e.column_mut(c).add_scalar_mut(-mean);
    }
    e
}

/// Columns divided by their sample standard deviation; constant columns become 0.
fn standardised(e: &DMatrix<f64>) -> DMatrix<f64> {
    let n = e.nrows();
    let mut u = e.clone();
    for mut c in u.column_iter_mut() {
        let sd = (c.norm_squared() / (n as f64 - 1.0)).sqrt();
        if sd > 0.0 {
            c /= sd;
        } else {
            c.fill(0.0);
        }
    }
    u
}

/// Schäfer & Strimmer's (2005) shrinkage intensity toward a zero cross-covariance: the
/// estimated variance of the sample correlations over their squares, summed over the
/// correlations of every step with the context (and of the context with itself off the
/// diagonal).
fn auto_lambda(own: &[DMatrix<f64>], context: &DMatrix<f64>) -> f64 {
    let n = context.nrows() as f64;
    let u0 = standardised(context);
    let (mut var, mut sq) = (0.0, 0.0);
    let mut add = |a: &DMatrix<f64>, i: usize, j: usize| {
        let w: Vec<f64> = (0..a.nrows()).map(|d| a[(d, i)] * u0[(d, j)]).collect();
        let mean = w.iter().sum::<f64>() / n;
        let r = mean * n / (n - 1.0);
        var += n / (n - 1.0).powi(3) * w.iter().map(|x| (x - mean).powi(2)).sum::<f64>();
        sq += r * r;
    };
    for e in own.iter().skip(1) {
        let u = standardised(e);
        for i in 0..u.ncols() {
            for j in 0..u0.ncols() {
                add(&u, i, j);
            }
        }
    }
    for i in 0..u0.ncols() {
        for j in 0..u0.ncols() {
            if i != j {
                add(&u0, i, j);
            }
        }
    }
    if sq > 0.0 {
        (var / sq).clamp(0.0, 1.0)
    } else {
        1.0
    }
}

/// One frame's coupling to its start context: the step-0 values of `context` (frames, one of
/// which, at column `own_offset`, is the frame itself: z = [z₀ of each context frame]). With
/// fewer than 2 demonstrations, data of the wrong length, or a context block that is not
/// positive definite, the coupling changes nothing ([`FrameCoupling::none`]). Returns the
/// shrinkage used too.
pub(crate) fn estimate(
    own: FrameSamples<'_>,
    context: &[FrameSamples<'_>],
    own_offset: usize,
    demos: usize,
    shrinkage: Shrinkage,
    intercept: bool,
) -> (FrameCoupling, f64) {
    let t = own.steps.len();
    let d = own.columns.len();
    let noise: Vec<Vec<f64>> = own.steps.iter().map(|e| e.noise_var.clone()).collect();
    let fits =
        |f: &FrameSamples<'_>| f.steps.len() == t && f.columns.iter().all(|c| c.len() == demos * t);
    let c: usize = context.iter().map(|f| f.columns.len()).sum();
    let model_mean0: Vec<f64> = context
        .iter()
        .flat_map(|f| f.steps.first().map(|e| e.mean.clone()).unwrap_or_default())
        .collect();
    if demos < 2 || t == 0 || !fits(&own) || !context.iter().all(fits) || own_offset + d > c {
        return (FrameCoupling::none(&noise, model_mean0), 1.0);
    }
    // Sample mean of a frame's channel at step k.
    let sample_mean = |f: &FrameSamples<'_>, ch: usize, k: usize| {
        (0..demos).map(|i| f.columns[ch][i * t + k]).sum::<f64>() / demos as f64
    };
    let (offset, context_mean): (Vec<Vec<f64>>, Vec<f64>) = if intercept {
        (
            (0..t)
                .map(|k| {
                    (0..d)
                        .map(|ch| sample_mean(&own, ch, k) - own.steps[k].mean[ch])
                        .collect()
                })
                .collect(),
            context
                .iter()
                .flat_map(|f| {
                    (0..f.columns.len())
                        .map(|ch| sample_mean(f, ch, 0))
                        .collect::<Vec<_>>()
                })
                .collect(),
        )
    } else {
        (vec![vec![0.0; d]; t], model_mean0.clone())
    };
    let scale = 1.0 / (demos - 1) as f64;
    let diag = |v: &[f64]| DMatrix::from_diagonal(&DVector::from_column_slice(v));
    // The context at step 0: residuals (n × c), its noise terms and latent variances.
    let mut e0 = DMatrix::zeros(demos, c);
    let mut col = 0;
    for f in context {
        let e = residuals(*f, demos, 0);
        e0.columns_mut(col, e.ncols()).copy_from(&e);
        col += e.ncols();
    }
    let own_residuals: Vec<DMatrix<f64>> = (0..t).map(|k| residuals(own, demos, k)).collect();
    let lambda = match shrinkage {
        Shrinkage::Fixed(l) => l.clamp(0.0, 1.0),
        // Two demonstrations give every sample correlation ±1 and no estimate of its spread.
        Shrinkage::Auto if demos < 3 => 1.0,
        Shrinkage::Auto => auto_lambda(&own_residuals, &e0),
    };
    let r0: Vec<f64> = context
        .iter()
        .flat_map(|f| f.steps[0].noise_var.clone())
        .collect();
    let v0: Vec<f64> = context
        .iter()
        .flat_map(|f| f.steps[0].latent_var.clone())
        .collect();
    let s00 = (e0.transpose() * &e0 * scale) * (1.0 - lambda) + diag(&r0) * lambda;
    // The start is known exactly; a jitter of COUPLING_JITTER·(r₀ + v₀) keeps A invertible
    // when the demonstrations all start at the same point (S(0, 0) = 0, λ = 0).
    let jitter: Vec<f64> = r0
        .iter()
        .zip(&v0)
        .map(|(r, v)| COUPLING_JITTER * (r + v))
        .collect();
    let a = &s00 + diag(&jitter);
    let a = (&a + a.transpose()) * 0.5;
    let Some(chol) = a.cholesky() else {
        return (FrameCoupling::none(&noise, model_mean0), lambda);
    };
    let mut gain = Vec::with_capacity(t);
    let mut cov = Vec::with_capacity(t);
    for (k, ek) in own_residuals.iter().enumerate() {
        if k == 0 {
            // Step 0 is the frame's own block of the context: known exactly.
            let mut g = DMatrix::zeros(d, c);
            g.view_mut((0, own_offset), (d, d)).fill_with_identity();
            gain.push(g);
            cov.push(DMatrix::zeros(d, d));
            continue;
        }
        // Ŝ(k, context) (d × c) and Ŝ(k, k) (d × d).
        let skc = (ek.transpose() * &e0 * scale) * (1.0 - lambda);
        let skk = (ek.transpose() * ek * scale) * (1.0 - lambda) + diag(&noise[k]) * lambda;
        // G = Ŝ(k, ctx) A⁻¹  ⇔  A Gᵀ = Ŝ(ctx, k) (A symmetric).
        let g = chol.solve(&skc.transpose()).transpose();
        let left = &skk - &g * skc.transpose();
        let left = (&left + left.transpose()) * 0.5;
        let rescale = DVector::from_fn(d, |i, _| {
            let s = skk[(i, i)];
            if s > 0.0 {
                (noise[k][i] / s).sqrt()
            } else {
                1.0
            }
        });
        let mut ck = DMatrix::from_fn(d, d, |i, j| rescale[i] * left[(i, j)] * rescale[j]);
        for i in 0..d {
            // Round-off may leave a fully explained coordinate at −1e-20.
            ck[(i, i)] = ck[(i, i)].max(0.0);
        }
        gain.push(g);
        cov.push(ck);
    }
    (
        FrameCoupling {
            gain,
            cov,
            offset,
            context_mean,
        },
        lambda,
    )
}
