//! Strong-Wolfe line search with bracketing and safeguarded cubic interpolation (Nocedal &
//! Wright, Alg. 3.5 and 3.6), capped at the step where the box is left. A non-finite value
//! counts as a failed sufficient-decrease test, so the step shrinks away from bad regions.

use super::Objective;
use crate::defaults;

pub(super) struct Step {
    pub(super) alpha: f64,
    pub(super) x: Vec<f64>,
    pub(super) f: f64,
    pub(super) g: Vec<f64>,
}

pub(super) struct Outcome {
    pub(super) accepted: Option<Step>,
    pub(super) evaluations: usize,
}

struct Probe {
    alpha: f64,
    f: f64,
    slope: f64,
    x: Vec<f64>,
    g: Vec<f64>,
}

fn point(x: &[f64], d: &[f64], a: f64, bounds: &[(f64, f64)]) -> Vec<f64> {
    x.iter()
        .zip(d)
        .zip(bounds)
        .map(|((xi, di), &(lo, hi))| (xi + a * di).clamp(lo, hi))
        .collect()
}

/// Minimiser of the cubic through (a, fa, da) and (b, fb, db), if it exists.
fn cubic_min(a: f64, fa: f64, da: f64, b: f64, fb: f64, db: f64) -> Option<f64> {
    let d1 = da + db - 3.0 * (fa - fb) / (a - b);
    let disc = d1 * d1 - da * db;
    if disc.is_nan() || disc < 0.0 {
        return None;
    }
    let d2 = (b - a).signum() * disc.sqrt();
    let t = b - (b - a) * (db + d2 - d1) / (db - da + 2.0 * d2);
    t.is_finite().then_some(t)
}

#[allow(clippy::too_many_arguments)]
pub(super) fn strong_wolfe(
    f: Objective<'_>,
    x: &[f64],
    d: &[f64],
    bounds: &[(f64, f64)],
    f0: f64,
    slope0: f64,
    a0: f64,
    amax: f64,
    c2: f64,
    budget: usize,
) -> Outcome {
    let c1 = defaults::WOLFE_C1;
    let mut evals = 0;
    let eval = |a: f64, evals: &mut usize| {
        *evals += 1;
        let xp = point(x, d, a, bounds);
        let (fv, gv) = f(&xp);
        let ok = fv.is_finite() && gv.iter().all(|v| v.is_finite());
        let slope = if ok {
            gv.iter().zip(d).map(|(p, q)| p * q).sum()
        } else {
            f64::NAN
        };
        Probe {
            alpha: a,
            f: if ok { fv } else { f64::INFINITY },
            slope,
            x: xp,
            g: gv,
        }
    };
    let armijo = |p: &Probe| p.f.is_finite() && p.f <= f0 + c1 * p.alpha * slope0;
    let curvature = |p: &Probe| p.slope.abs() <= -c2 * slope0;
    let done = |p: Probe, evals: usize| Outcome {
        accepted: Some(Step {
            alpha: p.alpha,
            x: p.x,
            f: p.f,
            g: p.g,
        }),
        evaluations: evals,
    };
    let mut best: Option<Probe> = None;
    let keep = |best: &mut Option<Probe>, p: &Probe| {
        if armijo(p) && best.as_ref().is_none_or(|b| p.f < b.f) {
            *best = Some(Probe {
                alpha: p.alpha,
                f: p.f,
                slope: p.slope,
                x: p.x.clone(),
                g: p.g.clone(),
            });
        }
    };
    let mut lo = Probe {
        alpha: 0.0,
        f: f0,
        slope: slope0,
        x: x.to_vec(),
        g: Vec::new(),
    };
    let mut a = a0.min(amax);
    let mut hi: Option<Probe> = None;
    // bracketing phase
    while evals < budget {
        let p = eval(a, &mut evals);
        keep(&mut best, &p);
        if !armijo(&p) || (lo.alpha > 0.0 && p.f >= lo.f) {
            hi = Some(p);
            break;
        }
        if curvature(&p) {
            return done(p, evals);
        }
        if p.slope >= 0.0 {
            hi = Some(std::mem::replace(&mut lo, p));
            break;
        }
        if a >= amax {
            return done(p, evals);
        }
        lo = p;
        a = (4.0 * a).min(amax);
    }
    // zoom phase
    if let Some(mut hi) = hi {
        while evals < budget {
            let (l, h) = (lo.alpha.min(hi.alpha), lo.alpha.max(hi.alpha));
            let w = h - l;
            let mut t = if hi.f.is_finite() && hi.slope.is_finite() {
                cubic_min(lo.alpha, lo.f, lo.slope, hi.alpha, hi.f, hi.slope)
                    .unwrap_or(0.5 * (l + h))
            } else {
                // bad value at hi: quadratic from lo's value and slope would overshoot; shrink
                lo.alpha + 0.25 * (hi.alpha - lo.alpha)
            };
            if !(t > l + 0.1 * w && t < h - 0.1 * w) {
                t = 0.5 * (l + h);
            }
            if w <= 1e-14 * h.max(1e-300) {
                break;
            }
            let p = eval(t, &mut evals);
            keep(&mut best, &p);
            if !armijo(&p) || p.f >= lo.f {
                hi = p;
            } else {
                if curvature(&p) {
                    return done(p, evals);
                }
                if p.slope * (hi.alpha - lo.alpha) >= 0.0 {
                    hi = std::mem::replace(&mut lo, p);
                } else {
                    lo = p;
                }
            }
        }
    }
    Outcome {
        accepted: best.map(|p| Step {
            alpha: p.alpha,
            x: p.x,
            f: p.f,
            g: p.g,
        }),
        evaluations: evals,
    }
}
