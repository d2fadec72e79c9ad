//! The Kalman filter (LML) and the Rauch–Tung–Striebel smoother (prediction) on a sorted
//! sequence of inputs, in the scaled coordinates of [`super::model`].
//!
//! The predicted covariance is formed as P⁻ = P∞ + A (P − P∞) Aᵀ, the same as A P Aᵀ + Q with
//! Q = P∞ − A P∞ Aᵀ but without forming Q separately, and only its upper triangle is computed
//! and mirrored, so that it stays exactly symmetric.

use super::dual::Scalar;
use super::model::{Mat, StateModel};
use crate::error::{GpError, Result};

/// ½ ln 2π.
const HALF_LN_2PI: f64 = 0.918_938_533_204_672_8;

/// The stationary covariance σ_f² C.
fn stationary<S: Scalar, const P: usize, T: StateModel<P>>(sf2: S) -> Mat<S, P> {
    let c = T::stationary();
    std::array::from_fn(|i| std::array::from_fn(|j| sf2 * c[i][j]))
}

/// m⁻ = A m, P⁻ = P∞ + A (P − P∞) Aᵀ.
fn predict<S: Scalar, const P: usize>(
    a: &Mat<S, P>,
    pinf: &Mat<S, P>,
    m: &[S; P],
    p: &Mat<S, P>,
) -> ([S; P], Mat<S, P>) {
    // plain loops: `std::array::from_fn` closures stayed uninlined here (see `dual::zip`)
    let zero = S::cst(0.0);
    let mut mp = [zero; P];
    let mut d = [[zero; P]; P]; // P − P∞
    for i in 0..P {
        for k in 0..P {
            mp[i] = mp[i] + a[i][k] * m[k];
            d[i][k] = p[i][k] - pinf[i][k];
        }
    }
    // B = A (P − P∞)
    let mut b = [[zero; P]; P];
    for i in 0..P {
        for j in 0..P {
            for k in 0..P {
                b[i][j] = b[i][j] + a[i][k] * d[k][j];
            }
        }
    }
    let mut pp = *pinf;
    for i in 0..P {
        for j in i..P {
            let mut v = pinf[i][j];
            for k in 0..P {
                v = v + b[i][k] * a[j][k];
            }
            pp[i][j] = v;
            pp[j][i] = v;
        }
    }
    (mp, pp)
}

/// Measurement update with y = f + ε, ε ~ N(0, r): returns the innovation v and its variance S.
///
/// # Errors
/// [`GpError::NotPositiveDefinite`] (pivot = `step`) when S is not a positive finite number.
fn update<S: Scalar, const P: usize>(
    m: &mut [S; P],
    p: &mut Mat<S, P>,
    y: f64,
    r: S,
    step: usize,
) -> Result<(S, S)> {
    let s = p[0][0] + r;
    let sv = s.value();
    if !(sv > 0.0 && sv.is_finite()) {
        return Err(GpError::NotPositiveDefinite {
            pivot: step,
            jitter_tried: 0.0,
        });
    }
    let v = -m[0] + y;
    let inv_s = S::cst(1.0) / s;
    let mut col = [S::cst(0.0); P];
    let mut gain = [S::cst(0.0); P];
    for i in 0..P {
        col[i] = p[i][0];
        gain[i] = col[i] * inv_s;
        m[i] = m[i] + gain[i] * v;
    }
    for i in 0..P {
        for j in i..P {
            let w = p[i][j] - gain[i] * col[j];
            p[i][j] = w;
            p[j][i] = w;
        }
    }
    Ok((v, s))
}

/// Sorted distinct inputs with the (reduced) observations the filter sees.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Sequence {
    /// Increasing distinct inputs.
    pub(crate) x: Vec<f64>,
    /// Targets minus the prior mean (group means).
    pub(crate) y: Vec<f64>,
    /// Homoscedastic: the multiplier of σ_n² (1/n_j); fixed noise: the variance (1/W_j).
    pub(crate) noise: Vec<f64>,
    /// Whether `noise` multiplies a homoscedastic σ_n².
    pub(crate) homoscedastic: bool,
}

impl Sequence {
    fn noise_at<S: Scalar>(&self, k: usize, sn2: S) -> S {
        if self.homoscedastic {
            sn2 * self.noise[k]
        } else {
            S::cst(self.noise[k])
        }
    }
}

/// log N(y | 0, K + R) by the Kalman filter, and the value of yᵀ(K + R)⁻¹y = Σ v_k²/S_k;
/// `rate` = λ = √(2ν)/ℓ.
///
/// # Errors
/// [`GpError::NotPositiveDefinite`] when an innovation variance is not positive.
pub(crate) fn log_likelihood<S: Scalar, const P: usize, T: StateModel<P>>(
    seq: &Sequence,
    sf2: S,
    rate: S,
    sn2: S,
) -> Result<(S, f64)> {
    let pinf = stationary::<S, P, T>(sf2);
    let mut m = [S::cst(0.0); P];
    let mut p = pinf;
    let mut lml = S::cst(0.0);
    let mut quad = 0.0;
    for k in 0..seq.x.len() {
        if k > 0 {
            let a = T::transition(rate * (seq.x[k] - seq.x[k - 1]));
            (m, p) = predict(&a, &pinf, &m, &p);
        }
        let (v, s) = update(&mut m, &mut p, seq.y[k], seq.noise_at(k, sn2), k)?;
        let q = v * v / s;
        quad += q.value();
        lml = lml - (s.ln() + q) * 0.5 + (-HALF_LN_2PI);
    }
    Ok((lml, quad))
}

/// One point of a prediction sweep: an input and, for training inputs, the index into the
/// [`Sequence`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Event {
    pub(crate) x: f64,
    pub(crate) obs: Option<usize>,
}

/// Solves X (P⁻) = B for X by Gaussian elimination with partial pivoting (P⁻ symmetric, so this
/// is G = P Aᵀ (P⁻)⁻¹ with B = P Aᵀ); `None` for a zero or non-finite pivot.
fn solve_right<const P: usize>(pm: &Mat<f64, P>, b: &Mat<f64, P>) -> Option<Mat<f64, P>> {
    // Xᵀ = (P⁻)⁻¹ Bᵀ (P⁻ symmetric): eliminate on [P⁻ | Bᵀ]
    let mut a = *pm;
    let mut rhs: Mat<f64, P> = std::array::from_fn(|i| std::array::from_fn(|j| b[j][i]));
    for col in 0..P {
        let piv = (col..P).max_by(|&r, &s| a[r][col].abs().total_cmp(&a[s][col].abs()))?;
        if !(a[piv][col].abs() > 0.0 && a[piv][col].is_finite()) {
            return None;
        }
        a.swap(col, piv);
        rhs.swap(col, piv);
        let (pivot_row, pivot_rhs) = (a[col], rhs[col]);
        for r in col + 1..P {
            let f = a[r][col] / pivot_row[col];
            for (v, p) in a[r].iter_mut().zip(&pivot_row).skip(col) {
                *v -= f * p;
            }
            for (v, p) in rhs[r].iter_mut().zip(&pivot_rhs) {
                *v -= f * p;
            }
        }
    }
    for col in (0..P).rev() {
        let mut row = rhs[col];
        for k in col + 1..P {
            for (v, p) in row.iter_mut().zip(&rhs[k]) {
                *v -= a[col][k] * p;
            }
        }
        rhs[col] = row.map(|v| v / a[col][col]);
    }
    Some(std::array::from_fn(|i| std::array::from_fn(|j| rhs[j][i])))
}

/// Posterior mean and variance of f at every event by the filter and the RTS smoother;
/// events without an observation are pure predict steps.
///
/// # Errors
/// [`GpError::NotPositiveDefinite`] for a non-positive innovation variance or a singular
/// predicted covariance (pivot = the event index).
pub(crate) fn smooth<const P: usize, T: StateModel<P>>(
    seq: &Sequence,
    events: &[Event],
    sf2: f64,
    rate: f64,
    sn2: f64,
) -> Result<Vec<(f64, f64)>> {
    let n = events.len();
    let pinf = stationary::<f64, P, T>(sf2);
    let zero_m = [[0.0; P]; P];
    let mut trans = vec![zero_m; n];
    let mut mf = vec![[0.0; P]; n];
    let mut pf = vec![pinf; n];
    let mut mpred = vec![[0.0; P]; n];
    let mut ppred = vec![pinf; n];
    let (mut m, mut p) = ([0.0; P], pinf);
    for (k, ev) in events.iter().enumerate() {
        if k > 0 {
            trans[k] = T::transition(rate * (ev.x - events[k - 1].x));
            (m, p) = predict(&trans[k], &pinf, &m, &p);
        }
        mpred[k] = m;
        ppred[k] = p;
        if let Some(j) = ev.obs {
            update(&mut m, &mut p, seq.y[j], seq.noise_at(j, sn2), k)?;
        }
        mf[k] = m;
        pf[k] = p;
    }
    let mut out = vec![(0.0, 0.0); n];
    let (mut ms, mut ps) = (m, p);
    if let Some(last) = out.last_mut() {
        *last = (ms[0], ps[0][0]);
    }
    for k in (0..n.saturating_sub(1)).rev() {
        let a = &trans[k + 1];
        let (mk, pk) = (&mf[k], &pf[k]);
        if a.iter().flatten().all(|v| v.to_bits() == 0) {
            // independent of everything after: the filtered moments are the smoothed ones
            (ms, ps) = (*mk, *pk);
        } else {
            // G = P_k Aᵀ (P⁻_{k+1})⁻¹
            let pat: Mat<f64, P> = std::array::from_fn(|i| {
                std::array::from_fn(|j| (0..P).map(|l| pk[i][l] * a[j][l]).sum())
            });
            let g = solve_right(&ppred[k + 1], &pat).ok_or(GpError::NotPositiveDefinite {
                pivot: k + 1,
                jitter_tried: 0.0,
            })?;
            let dm: [f64; P] = std::array::from_fn(|i| ms[i] - mpred[k + 1][i]);
            let dp: Mat<f64, P> =
                std::array::from_fn(|i| std::array::from_fn(|j| ps[i][j] - ppred[k + 1][i][j]));
            let gdp: Mat<f64, P> = std::array::from_fn(|i| {
                std::array::from_fn(|j| (0..P).map(|l| g[i][l] * dp[l][j]).sum())
            });
            let mut pn = *pk;
            for i in 0..P {
                for j in i..P {
                    let v = pk[i][j] + (0..P).map(|l| gdp[i][l] * g[j][l]).sum::<f64>();
                    pn[i][j] = v;
                    pn[j][i] = v;
                }
            }
            ms = std::array::from_fn(|i| mk[i] + (0..P).map(|l| g[i][l] * dm[l]).sum::<f64>());
            ps = pn;
        }
        out[k] = (ms[0], ps[0][0]);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::statespace::model::M52;

    #[test]
    fn right_solve_inverts_a_symmetric_matrix() {
        let pm = [[4.0, 1.0, 0.5], [1.0, 3.0, 0.2], [0.5, 0.2, 2.0]];
        let b = [[1.0, 2.0, 3.0], [0.0, -1.0, 0.5], [2.0, 0.0, 1.0]];
        let x = solve_right(&pm, &b).unwrap();
        for i in 0..3 {
            for j in 0..3 {
                let v: f64 = (0..3).map(|k| x[i][k] * pm[k][j]).sum();
                assert!((v - b[i][j]).abs() < 1e-14);
            }
        }
        assert!(solve_right(&[[0.0; 3]; 3], &b).is_none());
    }

    /// One point: log N(y | 0, σ_f² + r) and the posterior of f in closed form.
    #[test]
    fn single_point_is_a_scalar_gaussian() {
        let seq = Sequence {
            x: vec![0.3],
            y: vec![0.7],
            noise: vec![0.5],
            homoscedastic: true,
        };
        let (sf2, sn2) = (1.3, 0.2);
        let lml = log_likelihood::<f64, 3, M52>(&seq, sf2, 2.0, sn2)
            .unwrap()
            .0;
        let s = sf2 + 0.5 * sn2;
        let want = -0.5 * ((2.0 * std::f64::consts::PI * s).ln() + 0.49 / s);
        assert!((lml - want).abs() < 1e-14);
        let ev = [Event {
            x: 0.3,
            obs: Some(0),
        }];
        let out = smooth::<3, M52>(&seq, &ev, sf2, 2.0, sn2).unwrap();
        assert!((out[0].0 - sf2 / s * 0.7).abs() < 1e-14);
        assert!((out[0].1 - (sf2 - sf2 * sf2 / s)).abs() < 1e-14);
        let bad = Sequence {
            noise: vec![-1e3],
            ..seq
        };
        assert!(matches!(
            log_likelihood::<f64, 3, M52>(&bad, sf2, 2.0, sn2),
            Err(GpError::NotPositiveDefinite { pivot: 0, .. })
        ));
    }
}
