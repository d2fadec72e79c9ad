//! Public conformance checkers (GPy's `checkgrad`, scikit-learn's kernel tests), for this
//! crate's kernels and for kernels written elsewhere.

use faer::{Mat, MatRef};

use crate::defaults;
use crate::error::GpError;
use crate::exact::ExactGp;
use crate::kernel::Kernel;
use crate::linalg;

/// A violated kernel or model law.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CheckFailure {
    /// K(X) is not exactly symmetric.
    #[error("Gram matrix not symmetric at ({i}, {j})")]
    Asymmetric {
        /// Row.
        i: usize,
        /// Column.
        j: usize,
    },
    /// K(X) differs from K(X, X) or from `gram_with_grad`'s Gram matrix.
    #[error("{what}: entry ({i}, {j}) differs by {err:e}")]
    Inconsistent {
        /// Which pair of methods disagrees.
        what: &'static str,
        /// Row.
        i: usize,
        /// Column.
        j: usize,
        /// Absolute difference.
        err: f64,
    },
    /// K(X) + tiny jitter is not positive definite.
    #[error("Gram matrix not positive semi-definite: {0}")]
    NotPsd(GpError),
    /// Analytic and central finite-difference gradients disagree.
    #[error("gradient {index}: analytic vs finite difference differ by {err:e} (scale {scale:e})")]
    Gradient {
        /// Index in theta.
        index: usize,
        /// Largest absolute difference.
        err: f64,
        /// Largest absolute finite-difference entry.
        scale: f64,
    },
    /// theta, bounds and the gradient list disagree in length.
    #[error("{what}: expected {expected}, got {got}")]
    Count {
        /// Which count.
        what: &'static str,
        /// Expected.
        expected: usize,
        /// Found.
        got: usize,
    },
    /// `set_theta(theta())` changed theta, or a rejected `set_theta` changed the kernel.
    #[error("theta round trip failed at index {index}")]
    RoundTrip {
        /// Index in theta.
        index: usize,
    },
    /// A stationary kernel changed under a shift of all inputs.
    #[error("stationary kernel not shift-invariant at ({i}, {j})")]
    NotStationary {
        /// Row.
        i: usize,
        /// Column.
        j: usize,
    },
    /// A model-level evaluation failed.
    #[error("evaluation failed: {0}")]
    Evaluation(GpError),
}

fn max_diff(a: &Mat<f64>, b: &Mat<f64>) -> (usize, usize, f64) {
    let mut worst = (0, 0, 0.0);
    for j in 0..a.ncols() {
        for i in 0..a.nrows() {
            let e = (a[(i, j)] - b[(i, j)]).abs();
            if e > worst.2 || e.is_nan() {
                worst = (i, j, e);
            }
        }
    }
    worst
}

fn max_abs(a: &Mat<f64>) -> f64 {
    let mut m: f64 = 0.0;
    for j in 0..a.ncols() {
        for i in 0..a.nrows() {
            m = m.max(a[(i, j)].abs());
        }
    }
    m
}

/// Checks a kernel at the rows of `x`: symmetry, K(X) = K(X, X) (except white-noise terms,
/// which are tied to sample identity), `diag`, `gram_with_grad`'s Gram matrix, PSD (Cholesky with
/// relative jitter 1e-8), counts of theta / bounds / gradients, the theta round trip and
/// all-or-nothing `set_theta`, shift invariance if stationary, and the analytic gradient against
/// central finite differences with step 1e-5 in log space, to `tol` relative to the gradient's
/// scale, plus the differences' own rounding error (8 ε · max |K| / step: a gradient entry far
/// below the Gram matrix's scale cannot be resolved more finely than that).
///
/// # Errors
/// The first [`CheckFailure`] found.
pub fn kernel<K: Kernel>(k: &K, x: MatRef<'_, f64>, tol: f64) -> Result<(), CheckFailure> {
    let g = k.gram(x);
    let n = g.nrows();
    for j in 0..n {
        for i in 0..n {
            if g[(i, j)].to_bits() != g[(j, i)].to_bits() {
                return Err(CheckFailure::Asymmetric { i, j });
            }
        }
    }
    let scale = max_abs(&g).max(f64::MIN_POSITIVE);
    if !k.has_white_noise() {
        let c = k.cross(x, x);
        let (i, j, err) = max_diff(&g, &c);
        if err > 1e-12 * scale {
            return Err(CheckFailure::Inconsistent {
                what: "gram vs cross(x, x)",
                i,
                j,
                err,
            });
        }
    }
    let d = k.diag(x);
    for i in 0..n {
        let err = (d[i] - g[(i, i)]).abs();
        if err > 1e-12 * scale {
            return Err(CheckFailure::Inconsistent {
                what: "diag vs gram diagonal",
                i,
                j: i,
                err,
            });
        }
    }
    let (g2, grads) = k.gram_with_grad(x);
    let (i, j, err) = max_diff(&g, &g2);
    if err > 1e-12 * scale {
        return Err(CheckFailure::Inconsistent {
            what: "gram vs gram_with_grad",
            i,
            j,
            err,
        });
    }
    let (gl, grads_lower) = k.gram_with_grad_lower_points(&crate::kernel::Points::new(x));
    if grads_lower.len() != grads.len() {
        return Err(CheckFailure::Count {
            what: "lower-triangle gradient count",
            expected: grads.len(),
            got: grads_lower.len(),
        });
    }
    for (full, lower) in std::iter::once((&g2, &gl)).chain(grads.iter().zip(&grads_lower)) {
        for j in 0..n {
            for i in j..n {
                let err = (full[(i, j)] - lower[(i, j)]).abs();
                if err > 1e-12 * scale {
                    return Err(CheckFailure::Inconsistent {
                        what: "gram_with_grad vs its lower-triangle variant",
                        i,
                        j,
                        err,
                    });
                }
            }
        }
    }
    linalg::cholesky(
        &g,
        Some(&linalg::Jitter {
            initial: 1e-8,
            max: 1e-8,
            factor: 10.0,
        }),
    )
    .map_err(CheckFailure::NotPsd)?;
    let theta = k.theta();
    let nf = k.n_free();
    for (what, got) in [
        ("theta length", theta.len()),
        ("bounds_log length", k.bounds_log().len()),
        ("gradient count", grads.len()),
    ] {
        if got != nf {
            return Err(CheckFailure::Count {
                what,
                expected: nf,
                got,
            });
        }
    }
    let mut k2 = k.clone();
    k2.set_theta(&theta).map_err(CheckFailure::Evaluation)?;
    for (index, (a, b)) in k2.theta().iter().zip(&theta).enumerate() {
        if (a - b).abs() > 1e-12 * (1.0 + b.abs()) {
            return Err(CheckFailure::RoundTrip { index });
        }
    }
    let mut wrong = theta.clone();
    wrong.push(0.0);
    if k2.set_theta(&wrong).is_ok() || k2.theta() != theta {
        return Err(CheckFailure::RoundTrip { index: theta.len() });
    }
    if let Some(index) = theta.iter().position(|_| true) {
        let mut nan = theta.clone();
        nan[index] = f64::NAN;
        if k2.set_theta(&nan).is_ok() || k2.theta() != theta {
            return Err(CheckFailure::RoundTrip { index });
        }
    }
    if k.is_stationary() {
        let shifted = Mat::from_fn(x.nrows(), x.ncols(), |i, j| x[(i, j)] + 0.37);
        let gs = k.gram(shifted.as_ref());
        let (i, j, err) = max_diff(&g, &gs);
        if err > 1e-9 * scale {
            return Err(CheckFailure::NotStationary { i, j });
        }
    }
    let h = defaults::FD_STEP;
    for (index, analytic) in grads.iter().enumerate() {
        let mut kp = k.clone();
        let mut km = k.clone();
        let mut tp = theta.clone();
        let mut tm = theta.clone();
        tp[index] += h;
        tm[index] -= h;
        kp.set_theta(&tp).map_err(CheckFailure::Evaluation)?;
        km.set_theta(&tm).map_err(CheckFailure::Evaluation)?;
        let (gp, gm) = (kp.gram(x), km.gram(x));
        let fd = Mat::from_fn(n, n, |i, j| (gp[(i, j)] - gm[(i, j)]) / (2.0 * h));
        let (_, _, err) = max_diff(analytic, &fd);
        let s = max_abs(&fd).max(scale * 1e-6);
        let rounding = 8.0 * f64::EPSILON * scale / h;
        if err > tol * s + rounding {
            return Err(CheckFailure::Gradient {
                index,
                err,
                scale: s,
            });
        }
    }
    Ok(())
}

/// Checks the LML gradient of a fitted model at `theta` against central differences of
/// [`ExactGp::log_marginal_likelihood_at`] (step 1e-5), to `tol` relative
/// (`|a − fd| <= tol (1 + |fd|)`).
///
/// # Errors
/// [`CheckFailure::Gradient`] or [`CheckFailure::Evaluation`].
pub fn lml_gradient<K: Kernel>(
    gp: &ExactGp<K>,
    theta: &[f64],
    tol: f64,
) -> Result<(), CheckFailure> {
    let (_, grad) = gp
        .log_marginal_likelihood_at(theta)
        .map_err(CheckFailure::Evaluation)?;
    let h = defaults::FD_STEP;
    for (index, a) in grad.iter().enumerate() {
        let mut tp = theta.to_vec();
        let mut tm = theta.to_vec();
        tp[index] += h;
        tm[index] -= h;
        let (fp, _) = gp
            .log_marginal_likelihood_at(&tp)
            .map_err(CheckFailure::Evaluation)?;
        let (fm, _) = gp
            .log_marginal_likelihood_at(&tm)
            .map_err(CheckFailure::Evaluation)?;
        let fd = (fp - fm) / (2.0 * h);
        let err = (a - fd).abs();
        if err.is_nan() || err > tol * (1.0 + fd.abs()) {
            return Err(CheckFailure::Gradient {
                index,
                err,
                scale: fd.abs(),
            });
        }
    }
    Ok(())
}
