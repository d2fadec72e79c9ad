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

/// An orthonormal basis (n × (n−1)) of the vectors orthogonal to 1: centred residuals live
/// there, so the evidence is a density on n − 1 dimensions (Helmert's contrasts).
fn helmert(n: usize) -> DMatrix<f64> {
    DMatrix::from_fn(n, n.saturating_sub(1), |i, j| {
        let norm = (((j + 1) * (j + 2)) as f64).sqrt();
        match i.cmp(&(j + 1)) {
            std::cmp::Ordering::Less => 1.0 / norm,
            std::cmp::Ordering::Equal => -((j + 1) as f64) / norm,
            std::cmp::Ordering::Greater => 0.0,
        }
    })
}

/// Per context block, λ by type-II maximum likelihood ([`Shrinkage::Evidence`]).
///
/// The shrunk gain is the posterior mean of a linear regression y = E₀w + ε of every step's
/// centred channel y (n) on the context residuals E₀ (n × c), with independent weights per
/// context block b (a frame's step-0 coordinates), w_b ~ N(0, τ²ω_b R₀⁻¹), ω_b = (1−λ_b)/λ_b,
/// and noise ε ~ N(0, τ²(n−1)I). So y has the marginal N(0, τ²Σ), Σ = ∑_b ω_b K_b + (n−1)I,
/// K_b = E₀_b R₀_b⁻¹ E₀_bᵀ: a block the route does not depend on (the start's sensor noise
/// when every demonstration starts at the same pose) gets ω_b → 0 (λ_b → 1), one it depends
/// on a large ω_b. With τ² profiled out per output (each step's channel has its own scale) the
/// log evidence on the n − 1 centred dimensions is, up to constants,
///
/// ```text
/// ℓ(λ) = −½ ∑ₒ [ m·log(yₒᵀ Σ⁻¹ yₒ / m) + log det Σ ],   m = n − 1
/// ```
///
/// maximised block by block (a grid on λ_b ∈ [0, 1], refined by golden section, a few
/// sweeps). With one block it is the ridge regression of [`Shrinkage::Fixed`] with λ chosen by
/// the evidence. Context coordinates with r₀ = 0 carry no weight.
fn evidence_lambdas(
    own: &[DMatrix<f64>],
    context: &DMatrix<f64>,
    r0: &[f64],
    blocks: &[usize],
) -> Vec<f64> {
    let n = context.nrows();
    let m = n.saturating_sub(1);
    let ones = vec![1.0; blocks.len()];
    if m < 2 || blocks.iter().sum::<usize>() != context.ncols() || r0.len() != context.ncols() {
        return ones;
    }
    let h = helmert(n);
    let ctx = h.transpose() * context; // m × c
    let mut kernels = Vec::with_capacity(blocks.len());
    let mut col = 0;
    for &width in blocks {
        let k = DMatrix::from_fn(m, m, |i, j| {
            (col..col + width)
                .filter(|&c| r0[c] > 0.0)
                .map(|c| ctx[(i, c)] * ctx[(j, c)] / r0[c])
                .sum::<f64>()
        });
        col += width;
        kernels.push(k);
    }
    if kernels.iter().any(|k| k.iter().any(|x| !x.is_finite())) {
        return ones;
    }
    // Every output (step ≥ 1, channel) with any spread, on the centred dimensions (m × O).
    let columns: Vec<DVector<f64>> = own
        .iter()
        .skip(1)
        .flat_map(|e| {
            let z = h.transpose() * e;
            z.column_iter().map(|c| c.into_owned()).collect::<Vec<_>>()
        })
        .filter(|y| y.norm_squared() > 0.0 && y.iter().all(|x| x.is_finite()))
        .collect();
    if columns.is_empty() {
        return ones;
    }
    let outputs = DMatrix::from_columns(&columns);
    let mf = m as f64;
    // yᵀΣ⁻¹y for all outputs at once: the column norms of L⁻¹Y.
    let log_evidence = |lambdas: &[f64]| -> f64 {
        let mut sigma = DMatrix::identity(m, m) * mf;
        for (k, &l) in kernels.iter().zip(lambdas) {
            if l < 1.0 {
                sigma += k * ((1.0 - l) / l.max(LAMBDA_FLOOR));
            }
        }
        let Some(chol) = sigma.cholesky() else {
            return f64::NEG_INFINITY;
        };
        let l = chol.l_dirty();
        let log_det = 2.0 * l.diagonal().iter().map(|x| x.ln()).sum::<f64>();
        let Some(white) = l.solve_lower_triangular(&outputs) else {
            return f64::NEG_INFINITY;
        };
        -0.5 * white
            .column_iter()
            .map(|w| mf * (w.norm_squared() / mf).ln() + log_det)
            .sum::<f64>()
    };
    let mut lambdas = ones;
    let step = 1.0 / EVIDENCE_GRID as f64;
    for sweep in 0..EVIDENCE_SWEEPS {
        let before = lambdas.clone();
        for b in 0..lambdas.len() {
            let mut trial = lambdas.clone();
            let mut at = |x: f64| {
                trial[b] = x;
                log_evidence(&trial)
            };
            // The first sweep searches the grid; later ones refine around the current value.
            let best = if sweep == 0 {
                (0..=EVIDENCE_GRID)
                    .map(|i| (i as f64 * step).max(LAMBDA_FLOOR))
                    .map(|x| (x, at(x)))
                    .max_by(|a, b| a.1.total_cmp(&b.1))
                    .map_or(1.0, |(x, _)| x)
            } else {
                lambdas[b]
            };
            let (mut lo, mut hi) = ((best - step).max(LAMBDA_FLOOR), (best + step).min(1.0));
            let ratio = (5f64.sqrt() - 1.0) / 2.0;
            let (mut x1, mut x2) = (hi - ratio * (hi - lo), lo + ratio * (hi - lo));
            let (mut f1, mut f2) = (at(x1), at(x2));
            for _ in 0..EVIDENCE_GOLDEN {
                if f1 >= f2 {
                    (hi, x2, f2) = (x2, x1, f1);
                    x1 = hi - ratio * (hi - lo);
                    f1 = at(x1);
                } else {
                    (lo, x1, f1) = (x1, x2, f2);
                    x2 = lo + ratio * (hi - lo);
                    f2 = at(x2);
                }
            }
            let refined = 0.5 * (lo + hi);
            lambdas[b] = if at(refined) >= at(best) {
                refined
            } else {
                best
            };
        }
        let moved = lambdas
            .iter()
            .zip(&before)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        if sweep > 0 && moved < EVIDENCE_TOLERANCE {
            break;
        }
    }
    lambdas
}

/// The smallest λ the evidence search tries (λ = 0 is an unbounded weight).
const LAMBDA_FLOOR: f64 = 1e-4;
/// Grid points on λ ∈ [0, 1] per block and sweep.
const EVIDENCE_GRID: usize = 10;
/// Golden-section steps refining the best grid cell.
const EVIDENCE_GOLDEN: usize = 14;
/// At most this many block-by-block sweeps...
const EVIDENCE_SWEEPS: usize = 4;
/// ...until no λ moves by more than this.
const EVIDENCE_TOLERANCE: f64 = 1e-3;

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
    let r0: Vec<f64> = context
        .iter()
        .flat_map(|f| f.steps[0].noise_var.clone())
        .collect();
    // λ per context coordinate (one per block of the evidence, else one for all), and the
    // λ of the frame's own deviation covariance: the most trusted block's.
    let widths: Vec<usize> = context.iter().map(|f| f.columns.len()).collect();
    let per_block = match shrinkage {
        Shrinkage::Fixed(l) => vec![l.clamp(0.0, 1.0); widths.len()],
        // Two demonstrations give every sample correlation ±1 and no estimate of its spread.
        Shrinkage::Auto | Shrinkage::Evidence if demos < 3 => vec![1.0; widths.len()],
        Shrinkage::Auto => vec![auto_lambda(&own_residuals, &e0); widths.len()],
        Shrinkage::Evidence => evidence_lambdas(&own_residuals, &e0, &r0, &widths),
    };
    let lambda_c: Vec<f64> = widths
        .iter()
        .zip(&per_block)
        .flat_map(|(&w, &l)| std::iter::repeat_n(l, w))
        .collect();
    let lambda = per_block.iter().copied().fold(1.0, f64::min);
    let v0: Vec<f64> = context
        .iter()
        .flat_map(|f| f.steps[0].latent_var.clone())
        .collect();
    // Ŝ(0,0) = U S(0,0) U + Λ R₀ with U = diag(√(1−λ_c)), Λ = diag(λ_c): a coordinate with
    // λ_c = 1 is not regressed on, and Ŝ(0,0) stays invertible. With one λ this is
    // (1−λ)S + λT.
    let u = DVector::from_iterator(c, lambda_c.iter().map(|l| (1.0 - l).sqrt()));
    let s00 = DMatrix::from_fn(c, c, |i, j| {
        let s = u[i] * (e0.column(i).dot(&e0.column(j)) * scale) * u[j];
        if i == j { s + lambda_c[i] * r0[i] } else { s }
    });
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
        // Ŝ(k, context) = √(1−λ) S(k, 0) U (d × c) and Ŝ(k, k) (d × d).
        let mut skc = (ek.transpose() * &e0 * scale) * (1.0 - lambda).sqrt();
        for (j, mut col) in skc.column_iter_mut().enumerate() {
            col *= u[j];
        }
        let skk = (ek.transpose() * ek * scale) * (1.0 - lambda) + diag(&noise[k]) * lambda;
        // The gain on the context: Ŝ(k, ctx) A⁻¹ U/√(1−λ) (= Ŝ(k, ctx) A⁻¹ with one λ);
        // A Hᵀ = Ŝ(ctx, k) (A symmetric).
        let h = chol.solve(&skc.transpose()).transpose();
        let left = &skk - &h * skc.transpose();
        let back = if lambda < 1.0 {
            1.0 / (1.0 - lambda).sqrt()
        } else {
            0.0
        };
        let mut g = h;
        for (j, mut col) in g.column_iter_mut().enumerate() {
            col *= u[j] * back;
        }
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

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Centred n × c context, and T steps of d outputs that are a fixed linear function of
    /// block A's coordinates (the first `a` columns) plus noise of std `noise`.
    fn data(
        n: usize,
        a: usize,
        b: usize,
        noise: f64,
        seed: u64,
    ) -> (Vec<DMatrix<f64>>, DMatrix<f64>) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut ctx = DMatrix::from_fn(n, a + b, |_, _| rng.random_range(-1.0..1.0));
        let centre = |m: &mut DMatrix<f64>| {
            for mut c in m.column_iter_mut() {
                let mean = c.mean();
                c.add_scalar_mut(-mean);
            }
        };
        centre(&mut ctx);
        let own = (0..30)
            .map(|k| {
                let w = DMatrix::from_fn(a, 2, |i, j| ((k + 1) * (i + 2 * j + 1)) as f64 * 0.1);
                let mut y = ctx.columns(0, a) * w;
                y += DMatrix::from_fn(n, 2, |_, _| noise * rng.random_range(-1.0..1.0));
                centre(&mut y);
                y
            })
            .collect();
        (own, ctx)
    }

    #[test]
    fn the_evidence_trusts_the_block_the_route_depends_on_and_not_the_other() {
        let (own, ctx) = data(6, 2, 2, 1e-3, 1);
        let l = evidence_lambdas(&own, &ctx, &[1.0; 4], &[2, 2]);
        assert!(l[0] < 0.05, "{l:?}");
        assert!(l[1] > 0.9, "{l:?}");
    }

    #[test]
    fn outputs_of_pure_noise_are_not_regressed_on_the_context() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let (_, ctx) = data(6, 2, 2, 0.0, 2);
        let own: Vec<DMatrix<f64>> = (0..30)
            .map(|_| {
                let mut y = DMatrix::from_fn(6, 2, |_, _| rng.random_range(-1.0..1.0));
                for mut c in y.column_iter_mut() {
                    let mean = c.mean();
                    c.add_scalar_mut(-mean);
                }
                y
            })
            .collect();
        let l = evidence_lambdas(&own, &ctx, &[1.0; 4], &[2, 2]);
        assert!(l.iter().all(|&x| x > 0.5), "{l:?}");
    }

    #[test]
    fn the_chosen_lambdas_are_a_local_maximum_of_the_evidence() {
        // Re-evaluates ℓ around the answer with the same formula, written out directly.
        let (own, ctx) = data(5, 2, 1, 0.3, 4);
        let r0 = [0.5, 2.0, 1.0];
        let l = evidence_lambdas(&own, &ctx, &r0, &[2, 1]);
        let n = ctx.nrows();
        let m = (n - 1) as f64;
        let h = helmert(n);
        let evidence = |lam: &[f64]| {
            let w: Vec<f64> = (0..3)
                .map(|c| {
                    let x = lam[usize::from(c >= 2)];
                    (1.0 - x) / x / r0[c]
                })
                .collect();
            let e = h.transpose() * &ctx;
            let sigma = &e * DMatrix::from_diagonal(&DVector::from_vec(w)) * e.transpose()
                + DMatrix::identity(n - 1, n - 1) * m;
            let inv = sigma.clone().try_inverse().unwrap();
            let det = sigma.determinant().ln();
            own.iter()
                .skip(1)
                .flat_map(|y| {
                    let z = h.transpose() * y;
                    (0..z.ncols())
                        .map(|j| {
                            let c = z.column(j);
                            -0.5 * (m * ((c.transpose() * &inv * c)[0] / m).ln() + det)
                        })
                        .collect::<Vec<_>>()
                })
                .sum::<f64>()
        };
        let best = evidence(&l);
        for b in 0..2 {
            for delta in [-0.02, 0.02] {
                let mut t = l.clone();
                t[b] = (t[b] + delta).clamp(LAMBDA_FLOOR, 1.0);
                if (t[b] - l[b]).abs() > 1e-12 {
                    assert!(evidence(&t) <= best + 1e-9, "{l:?} vs {t:?}");
                }
            }
        }
    }

    #[test]
    fn helmert_columns_are_orthonormal_and_centred() {
        let h = helmert(5);
        let gram = h.transpose() * &h;
        assert!((gram - DMatrix::identity(4, 4)).norm() < 1e-12);
        assert!((DMatrix::from_element(1, 5, 1.0) * h).norm() < 1e-12);
    }
}
