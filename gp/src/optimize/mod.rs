//! Box-constrained minimisers in log-hyperparameter space, written here rather than taken from
//! `argmin`: the objective is tiny (3-10 variables), every evaluation yields the gradient for
//! free, bad values (+inf from a failed Cholesky) must be handled as "step too long", and bounds
//! need an active-set treatment; the two methods share one strong-Wolfe line search and fit in a
//! few hundred lines without the generic plumbing.
//!
//! Both methods use the same feasible-direction scheme: variables at a bound whose gradient
//! points outward are frozen, the search direction is truncated at the first bound it meets,
//! and a strong-Wolfe line search (Nocedal & Wright, Alg. 3.5/3.6) picks the step.

mod line_search;
mod restarts;

pub(crate) use restarts::optimize_with_restarts;
pub use restarts::{OptimizationReport, RestartResult};

use crate::defaults;

/// An objective returning the value and gradient; `f = +inf` marks a bad point.
pub type Objective<'a> = &'a (dyn Fn(&[f64]) -> (f64, Vec<f64>) + Sync);

/// Stopping rules shared by both methods.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StopParams {
    /// Iteration cap.
    pub max_iter: usize,
    /// Evaluation cap.
    pub max_eval: usize,
    /// Projected-gradient infinity-norm tolerance.
    pub gtol: f64,
    /// Relative objective-decrease tolerance.
    pub ftol: f64,
}

impl Default for StopParams {
    fn default() -> Self {
        Self {
            max_iter: defaults::MAX_ITER,
            max_eval: defaults::MAX_EVAL,
            gtol: defaults::GTOL,
            ftol: defaults::FTOL,
        }
    }
}

/// The minimiser used for hyperparameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Optimizer {
    /// Limited-memory BFGS with box bounds (the default; scikit-learn's L-BFGS-B analogue).
    Lbfgs {
        /// Number of correction pairs kept.
        memory: usize,
        /// Stopping rules.
        stop: StopParams,
    },
    /// Polak–Ribière+ nonlinear conjugate gradient (Rasmussen's `minimize`, the paper's choice).
    ConjugateGradient {
        /// Stopping rules.
        stop: StopParams,
    },
}

impl Default for Optimizer {
    fn default() -> Self {
        Self::lbfgs()
    }
}

impl Optimizer {
    /// L-BFGS with the default memory and stopping rules.
    pub fn lbfgs() -> Self {
        Self::Lbfgs {
            memory: defaults::LBFGS_MEMORY,
            stop: StopParams::default(),
        }
    }

    /// Conjugate gradient with the default stopping rules.
    pub fn conjugate_gradient() -> Self {
        Self::ConjugateGradient {
            stop: StopParams::default(),
        }
    }

    /// Minimises `f` from `x0` inside `bounds` (log space). Never fails: a start where every
    /// evaluation is bad returns `f = +inf`, `converged = false`.
    pub fn minimize(&self, f: Objective<'_>, x0: &[f64], bounds: &[(f64, f64)]) -> OptResult {
        match *self {
            Self::Lbfgs { memory, stop } => run(f, x0, bounds, Method::Lbfgs(memory.max(1)), &stop),
            Self::ConjugateGradient { stop } => run(f, x0, bounds, Method::Cg, &stop),
        }
    }
}

/// What one minimisation did.
#[derive(Debug, Clone, PartialEq)]
pub struct OptResult {
    /// The minimiser found.
    pub x: Vec<f64>,
    /// Objective there.
    pub f: f64,
    /// Infinity norm of the projected gradient there.
    pub grad_norm: f64,
    /// Iterations (line searches) made.
    pub iterations: usize,
    /// Objective evaluations made.
    pub evaluations: usize,
    /// Whether a tolerance was met (rather than a cap or a failed line search).
    pub converged: bool,
}

#[derive(Debug, Clone, Copy)]
enum Method {
    Lbfgs(usize),
    Cg,
}

fn clamp(x: &mut [f64], bounds: &[(f64, f64)]) {
    for (v, &(lo, hi)) in x.iter_mut().zip(bounds) {
        *v = v.clamp(lo, hi);
    }
}

/// Gradient with the outward-pointing components at active bounds set to zero.
fn projected(x: &[f64], g: &[f64], bounds: &[(f64, f64)]) -> Vec<f64> {
    x.iter()
        .zip(g)
        .zip(bounds)
        .map(|((&xi, &gi), &(lo, hi))| {
            if (xi <= lo && gi > 0.0) || (xi >= hi && gi < 0.0) {
                0.0
            } else {
                gi
            }
        })
        .collect()
}

fn inf_norm(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Largest step along `d` that stays inside the box.
fn max_step(x: &[f64], d: &[f64], bounds: &[(f64, f64)]) -> f64 {
    let mut a = f64::INFINITY;
    for ((&xi, &di), &(lo, hi)) in x.iter().zip(d).zip(bounds) {
        if di > 0.0 {
            a = a.min((hi - xi) / di);
        } else if di < 0.0 {
            a = a.min((lo - xi) / di);
        }
    }
    a.max(0.0)
}

/// L-BFGS two-loop recursion on the free variables.
fn lbfgs_direction(pg: &[f64], mem: &[(Vec<f64>, Vec<f64>, f64)]) -> Vec<f64> {
    let mut q = pg.to_vec();
    let mut alphas = Vec::with_capacity(mem.len());
    for (s, y, rho) in mem.iter().rev() {
        let a = rho * dot(s, &q);
        for (qi, yi) in q.iter_mut().zip(y) {
            *qi -= a * yi;
        }
        alphas.push(a);
    }
    if let Some((s, y, _)) = mem.last() {
        let gamma = dot(s, y) / dot(y, y);
        if gamma.is_finite() && gamma > 0.0 {
            q.iter_mut().for_each(|v| *v *= gamma);
        }
    }
    for ((s, y, rho), a) in mem.iter().zip(alphas.iter().rev()) {
        let b = rho * dot(y, &q);
        for (qi, si) in q.iter_mut().zip(s) {
            *qi += (a - b) * si;
        }
    }
    q.iter().map(|v| -v).collect()
}

fn run(
    f: Objective<'_>,
    x0: &[f64],
    bounds: &[(f64, f64)],
    method: Method,
    stop: &StopParams,
) -> OptResult {
    let mut x = x0.to_vec();
    clamp(&mut x, bounds);
    let (mut fx, mut g) = f(&x);
    let mut evals = 1;
    let res = |x: Vec<f64>, fx: f64, g: &[f64], it: usize, ev: usize, conv: bool| {
        let pg = projected(&x, g, bounds);
        OptResult {
            grad_norm: inf_norm(&pg),
            x,
            f: fx,
            iterations: it,
            evaluations: ev,
            converged: conv,
        }
    };
    if !fx.is_finite() || g.iter().any(|v| !v.is_finite()) {
        return res(x, f64::INFINITY, &vec![0.0; x0.len()], 0, evals, false);
    }
    let mut mem: Vec<(Vec<f64>, Vec<f64>, f64)> = Vec::new();
    let mut prev_pg: Option<Vec<f64>> = None;
    let mut prev_d: Vec<f64> = Vec::new();
    let mut prev_slope = 0.0;
    let mut prev_step = 0.0;
    for it in 0..stop.max_iter {
        let pg = projected(&x, &g, bounds);
        if inf_norm(&pg) <= stop.gtol {
            return res(x, fx, &g, it, evals, true);
        }
        if evals >= stop.max_eval {
            return res(x, fx, &g, it, evals, false);
        }
        let frozen: Vec<bool> = pg
            .iter()
            .zip(&g)
            .map(|(p, q)| p.to_bits() != q.to_bits())
            .collect();
        let mut d = match method {
            Method::Lbfgs(_) => lbfgs_direction(&pg, &mem),
            Method::Cg => match &prev_pg {
                Some(pp) if prev_d.len() == pg.len() => {
                    let num = dot(&pg, &pg) - dot(&pg, pp);
                    let den = dot(pp, pp);
                    let beta = if den > 0.0 { (num / den).max(0.0) } else { 0.0 };
                    pg.iter()
                        .zip(&prev_d)
                        .map(|(p, dd)| -p + beta * dd)
                        .collect()
                }
                _ => pg.iter().map(|p| -p).collect(),
            },
        };
        for (di, &fz) in d.iter_mut().zip(&frozen) {
            if fz {
                *di = 0.0;
            }
        }
        let mut slope = dot(&g, &d);
        if slope.is_nan() || slope >= 0.0 {
            mem.clear();
            d = pg.iter().map(|p| -p).collect();
            slope = dot(&g, &d);
        }
        let amax = max_step(&x, &d, bounds);
        if amax <= 0.0 {
            return res(x, fx, &g, it, evals, false);
        }
        let first = mem.is_empty() && prev_pg.is_none();
        let a0 = match method {
            Method::Lbfgs(_) if !mem.is_empty() => 1.0,
            Method::Cg if !first && prev_slope < 0.0 => (prev_step * prev_slope / slope).min(1e3),
            _ => 1.0 / inf_norm(&d).max(1.0),
        }
        .min(amax);
        let c2 = match method {
            Method::Lbfgs(_) => defaults::WOLFE_C2_LBFGS,
            Method::Cg => defaults::WOLFE_C2_CG,
        };
        let budget = (stop.max_eval - evals).min(defaults::LINE_SEARCH_MAX_EVAL);
        let ls = line_search::strong_wolfe(f, &x, &d, bounds, fx, slope, a0, amax, c2, budget);
        evals += ls.evaluations;
        let Some(step) = ls.accepted else {
            if !mem.is_empty() || prev_pg.is_some() {
                // restart from steepest descent before giving up
                mem.clear();
                prev_pg = None;
                prev_d.clear();
                continue;
            }
            return res(x, fx, &g, it + 1, evals, false);
        };
        let (xn, fnew, gn) = (step.x, step.f, step.g);
        let s: Vec<f64> = xn.iter().zip(&x).map(|(a, b)| a - b).collect();
        let yv: Vec<f64> = gn.iter().zip(&g).map(|(a, b)| a - b).collect();
        let sy = dot(&s, &yv);
        if let Method::Lbfgs(m) = method
            && sy > 1e-10 * dot(&s, &s).sqrt() * dot(&yv, &yv).sqrt()
        {
            if mem.len() == m {
                mem.remove(0);
            }
            mem.push((s, yv, 1.0 / sy));
        }
        let rel = (fx - fnew) / fx.abs().max(fnew.abs()).max(1.0);
        prev_pg = Some(pg);
        prev_d = d;
        prev_slope = slope;
        prev_step = step.alpha;
        x = xn;
        fx = fnew;
        g = gn;
        if rel <= stop.ftol {
            return res(x, fx, &g, it + 1, evals, true);
        }
    }
    res(x, fx, &g, stop.max_iter, evals, false)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rosen(x: &[f64]) -> (f64, Vec<f64>) {
        let (a, b) = (x[0], x[1]);
        let f = (1.0 - a).powi(2) + 100.0 * (b - a * a).powi(2);
        (
            f,
            vec![
                -2.0 * (1.0 - a) - 400.0 * a * (b - a * a),
                200.0 * (b - a * a),
            ],
        )
    }

    #[test]
    fn both_methods_solve_rosenbrock() {
        let bounds = [(-5.0, 5.0), (-5.0, 5.0)];
        for opt in [
            Optimizer::lbfgs(),
            Optimizer::ConjugateGradient {
                stop: StopParams {
                    max_iter: 2000,
                    max_eval: 5000,
                    ..StopParams::default()
                },
            },
        ] {
            let r = opt.minimize(&rosen, &[-1.2, 1.0], &bounds);
            assert!(
                (r.x[0] - 1.0).abs() < 1e-3 && (r.x[1] - 1.0).abs() < 2e-3,
                "{opt:?} {r:?}"
            );
        }
    }

    #[test]
    fn bounds_are_respected_and_active() {
        // minimum of (x-3)^2 + (y+3)^2 lies outside the box [-1,1]^2
        let f = |x: &[f64]| {
            (
                (x[0] - 3.0).powi(2) + (x[1] + 3.0).powi(2),
                vec![2.0 * (x[0] - 3.0), 2.0 * (x[1] + 3.0)],
            )
        };
        for opt in [Optimizer::lbfgs(), Optimizer::conjugate_gradient()] {
            let r = opt.minimize(&f, &[0.0, 0.0], &[(-1.0, 1.0), (-1.0, 1.0)]);
            assert!(r.converged, "{r:?}");
            assert!(
                (r.x[0] - 1.0).abs() < 1e-12 && (r.x[1] + 1.0).abs() < 1e-12,
                "{r:?}"
            );
        }
    }

    #[test]
    fn bad_values_shrink_the_step() {
        // +inf beyond x > 0.5: the minimiser at 0.4 must still be found
        let f = |x: &[f64]| {
            if x[0] > 0.5 {
                (f64::INFINITY, vec![0.0])
            } else {
                ((x[0] - 0.4).powi(2), vec![2.0 * (x[0] - 0.4)])
            }
        };
        for opt in [Optimizer::lbfgs(), Optimizer::conjugate_gradient()] {
            let r = opt.minimize(&f, &[-3.0], &[(-10.0, 10.0)]);
            assert!((r.x[0] - 0.4).abs() < 1e-5, "{opt:?} {r:?}");
        }
    }
}
