//! Temporal alignment by dynamic time warping (DTW) before resampling (method notes §2.1: DTW in
//! Calinon et al. 2007, then resampling to T steps).
//!
//! Demonstrations of one skill go through the same phases at different moments: one user lingers
//! at the cup, another does not. Resampling alone averages a phase with its neighbours; warping
//! each demonstration onto a reference first lines the phases up, so the per-step spread that
//! the GPs learn is the spread of the *path*, not of the timing.
//!
//! For a reference R (N samples) and a demonstration D (M samples), both z-scored per channel with
//! the pooled mean and standard deviation of the two (so that radians and metres, or millimetres,
//! weigh alike), DTW finds the monotone path (0, 0) … (N−1, M−1) of index pairs with steps
//! (1, 0), (0, 1), (1, 1) that minimises the summed squared distance (O(N·M) time, N·M bytes of
//! back-pointers; rolling cost rows). An optional Sakoe–Chiba band keeps |i/(N−1) − j/(M−1)| ≤
//! band, which bounds how far time may be warped and cuts the work to O(band·N·M); METHOD does not
//! prescribe one, so the default is no band. Sequences longer than
//! [`crate::defaults::DTW_MAX_SAMPLES`] are linearly resampled to that length first.
//!
//! The path becomes a time map: for every reference sample i, τ(i) is the mean normalised time
//! of D's samples matched to it (non-decreasing). The aligned demonstration has R's normalised
//! time grid scaled to D's own duration, and D's values at τ(i) (linear interpolation). The
//! [`Warp`] reports mean and largest |τ(i) − s_R(i)|: how far the demonstration was warped.
//!
//! # References
//! Sakoe & Chiba, IEEE TASSP 26(1), 1978; Calinon, Guenter & Billard, IEEE T-SMC-B 37(2), 2007.

use super::Demonstration;
use super::resample::interpolate;
use crate::defaults::{DTW_MAX_SAMPLES, DTW_MIN_STD};
use crate::error::{DemoError, Result};

/// Whether and how to align demonstrations in time before resampling.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Alignment {
    /// Only normalise time to [0, 1] and resample.
    #[default]
    None,
    /// Warp every demonstration onto a reference by DTW first.
    Dtw(DtwParams),
}

/// Parameters of the DTW alignment.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DtwParams {
    /// Index of the reference demonstration in the set (default 0).
    pub reference: usize,
    /// Sakoe–Chiba band as a fraction of normalised time in (0, 1]; `None` = unconstrained.
    pub band: Option<f64>,
}

/// How far one demonstration was warped onto the reference.
#[derive(Debug, Clone, PartialEq)]
pub struct Warp {
    /// The demonstration's source.
    pub demo: String,
    /// Mean over reference samples of |τ(i) − s_R(i)| (normalised time; 0 = not warped).
    pub mean_shift: f64,
    /// Largest |τ(i) − s_R(i)|.
    pub max_shift: f64,
    /// Mean squared z-scored distance along the warping path (the alignment's residual).
    pub cost: f64,
    /// Length of the warping path.
    pub path_len: usize,
}

/// Aligns every demonstration of a validated set to `params.reference` (which is returned
/// unchanged, with a zero warp).
pub(crate) fn align_set(
    demos: &[Demonstration],
    params: &DtwParams,
) -> Result<(Vec<Demonstration>, Vec<Warp>)> {
    let reference = demos.get(params.reference).ok_or(DemoError::BadReference {
        reference: params.reference,
        count: demos.len(),
    })?;
    check_band(params.band)?;
    let mut aligned = Vec::with_capacity(demos.len());
    let mut warps = Vec::with_capacity(demos.len());
    for (k, d) in demos.iter().enumerate() {
        if k == params.reference {
            aligned.push(d.clone());
            warps.push(Warp {
                demo: d.source.clone(),
                mean_shift: 0.0,
                max_shift: 0.0,
                cost: 0.0,
                path_len: d.len(),
            });
        } else {
            let (a, w) = align_checked(reference, d, params.band);
            aligned.push(a?);
            warps.push(w);
        }
    }
    Ok((aligned, warps))
}

fn check_band(band: Option<f64>) -> Result<()> {
    match band {
        Some(b) if !(b.is_finite() && b > 0.0 && b <= 1.0) => Err(DemoError::BadBand { band: b }),
        _ => Ok(()),
    }
}

/// Warps `demo` onto `reference` (see the module docs) and reports how far it moved.
///
/// # Errors
/// [`DemoError::ChannelsDiffer`] if the two have different channels; [`DemoError::BadBand`].
///
/// # Examples
/// A demonstration that dwells at the start is pulled back onto the reference's timing.
/// ```
/// use splice_lfd::demo::{align::align_to, Demonstration};
///
/// let t: Vec<f64> = (0..50).map(|k| k as f64 / 49.0).collect();
/// let make = |name: &str, f: &dyn Fn(f64) -> f64| {
///     Demonstration::new(name, t.clone(), vec!["x".into()], vec![t.iter().map(|&s| f(s)).collect()], vec![])
/// };
/// let reference = make("ref", &|s| (3.0 * s).sin())?;
/// let slow_start = make("slow", &|s| (3.0 * s * s).sin())?;
/// let (aligned, warp) = align_to(&reference, &slow_start, None)?;
/// assert!(warp.mean_shift > 0.05);
/// let err = aligned.channel(0).iter().zip(reference.channel(0)).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
/// assert!(err < 0.1, "{err}");
/// # Ok::<(), splice_lfd::DemoError>(())
/// ```
pub fn align_to(
    reference: &Demonstration,
    demo: &Demonstration,
    band: Option<f64>,
) -> Result<(Demonstration, Warp)> {
    check_band(band)?;
    if reference.channel_names != demo.channel_names {
        return Err(DemoError::ChannelsDiffer {
            demo: demo.source.clone(),
            reference: reference.source.clone(),
            expected: reference.channel_names.clone(),
            got: demo.channel_names.clone(),
        });
    }
    let (aligned, warp) = align_checked(reference, demo, band);
    Ok((aligned?, warp))
}

/// A demonstration's samples as rows on its normalised time axis, at most `DTW_MAX_SAMPLES` long.
struct Sequence {
    s: Vec<f64>,
    /// Row-major: sample k, channel c at `values[k * channels + c]`.
    values: Vec<f64>,
}

fn sequence(d: &Demonstration) -> Sequence {
    let knots = d.normalised_times();
    let c = d.channels.len();
    if d.len() <= DTW_MAX_SAMPLES {
        let mut values = Vec::with_capacity(d.len() * c);
        for k in 0..d.len() {
            values.extend(d.channels.iter().map(|ch| ch[k]));
        }
        return Sequence { s: knots, values };
    }
    let n = DTW_MAX_SAMPLES;
    let s: Vec<f64> = (0..n).map(|k| k as f64 / (n - 1) as f64).collect();
    let mut values = Vec::with_capacity(n * c);
    for &x in &s {
        values.extend(d.channels.iter().map(|ch| interpolate(&knots, ch, x)));
    }
    Sequence { s, values }
}

/// Z-scores both sequences in place with the pooled per-channel mean and standard deviation.
fn z_score(a: &mut Sequence, b: &mut Sequence, channels: usize) {
    for c in 0..channels {
        let column = |q: &Sequence| {
            q.values
                .iter()
                .skip(c)
                .step_by(channels)
                .copied()
                .collect::<Vec<_>>()
        };
        let (ca, cb) = (column(a), column(b));
        let n = (ca.len() + cb.len()) as f64;
        let mean = ca.iter().chain(&cb).sum::<f64>() / n;
        let var = ca
            .iter()
            .chain(&cb)
            .map(|v| (v - mean).powi(2))
            .sum::<f64>()
            / n;
        let std = if var.sqrt() > DTW_MIN_STD {
            var.sqrt()
        } else {
            1.0
        };
        for q in [&mut *a, &mut *b] {
            for v in q.values.iter_mut().skip(c).step_by(channels) {
                *v = (*v - mean) / std;
            }
        }
    }
}

/// Back-pointer of a DTW cell.
const NONE: u8 = 0;
const DIAG: u8 = 1;
const UP: u8 = 2; // from (i − 1, j)
const LEFT: u8 = 3; // from (i, j − 1)

/// The optimal warping path as (reference index, demo index) pairs from (0, 0) to (n−1, m−1),
/// and its summed cost.
fn dtw_path(
    a: &[f64],
    b: &[f64],
    channels: usize,
    band: Option<f64>,
) -> (Vec<(usize, usize)>, f64) {
    let n = a.len() / channels;
    let m = b.len() / channels;
    let dist = |i: usize, j: usize| {
        let (x, y) = (
            &a[i * channels..(i + 1) * channels],
            &b[j * channels..(j + 1) * channels],
        );
        x.iter().zip(y).map(|(p, q)| (p - q) * (p - q)).sum::<f64>()
    };
    // Band: for row i, columns within w of the scaled diagonal c = i·(m−1)/(n−1). w is at least
    // one diagonal step wide so consecutive rows' ranges always connect.
    let slope = if n > 1 {
        (m - 1) as f64 / (n - 1) as f64
    } else {
        0.0
    };
    let range = |i: usize| -> (usize, usize) {
        match band {
            None => (0, m - 1),
            Some(r) => {
                let w = (r * (m - 1) as f64).max(slope).max(1.0);
                let c = i as f64 * slope;
                let lo = (c - w).floor().max(0.0) as usize;
                let hi = ((c + w).ceil() as usize).min(m - 1);
                (lo, hi)
            }
        }
    };
    let mut back = vec![NONE; n * m];
    let mut prev = vec![f64::INFINITY; m];
    let mut cur = vec![f64::INFINITY; m];
    for i in 0..n {
        let (lo, hi) = range(i);
        cur.fill(f64::INFINITY);
        for j in lo..=hi {
            let d = dist(i, j);
            if i == 0 && j == 0 {
                cur[0] = d;
                continue;
            }
            // Prefer the diagonal on ties, so identical sequences give the identity path.
            let mut best = f64::INFINITY;
            let mut from = NONE;
            if i > 0 && j > 0 && prev[j - 1] < best {
                best = prev[j - 1];
                from = DIAG;
            }
            if i > 0 && prev[j] < best {
                best = prev[j];
                from = UP;
            }
            if j > 0 && cur[j - 1] < best {
                best = cur[j - 1];
                from = LEFT;
            }
            if from != NONE {
                cur[j] = best + d;
                back[i * m + j] = from;
            }
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    let total = prev[m - 1];
    let mut path = Vec::with_capacity(n + m);
    let (mut i, mut j) = (n - 1, m - 1);
    path.push((i, j));
    while i > 0 || j > 0 {
        match back[i * m + j] {
            DIAG => {
                i -= 1;
                j -= 1;
            }
            UP => i -= 1,
            LEFT => j -= 1,
            // Unreachable: every in-band cell but (0, 0) has a predecessor. Walk the edge.
            _ => {
                if i > 0 {
                    i -= 1;
                } else {
                    j -= 1;
                }
            }
        }
        path.push((i, j));
    }
    path.reverse();
    (path, total)
}

/// The alignment proper, for two demonstrations with the same channels. The warp is returned
/// even if rebuilding the aligned demonstration fails (only possible through round-off that makes
/// two grid times equal).
fn align_checked(
    reference: &Demonstration,
    demo: &Demonstration,
    band: Option<f64>,
) -> (Result<Demonstration>, Warp) {
    let channels = demo.channels.len();
    let mut a = sequence(reference);
    let mut b = sequence(demo);
    z_score(&mut a, &mut b, channels);
    let (path, total) = dtw_path(&a.values, &b.values, channels, band);

    // τ(i): mean normalised demo time matched to reference sample i.
    let n = a.s.len();
    let mut sum = vec![0.0; n];
    let mut count = vec![0usize; n];
    for &(i, j) in &path {
        sum[i] += b.s[j];
        count[i] += 1;
    }
    let tau: Vec<f64> = sum.iter().zip(&count).map(|(s, c)| s / *c as f64).collect();
    let shifts: Vec<f64> = tau.iter().zip(&a.s).map(|(t, s)| (t - s).abs()).collect();
    let warp = Warp {
        demo: demo.source.clone(),
        mean_shift: shifts.iter().sum::<f64>() / n as f64,
        max_shift: shifts.iter().copied().fold(0.0, f64::max),
        cost: total / path.len() as f64,
        path_len: path.len(),
    };

    let knots = demo.normalised_times();
    let t0 = demo.times[0];
    let duration = demo.duration();
    let times = a.s.iter().map(|s| t0 + s * duration).collect();
    let values = demo
        .channels
        .iter()
        .map(|ch| tau.iter().map(|&x| interpolate(&knots, ch, x)).collect())
        .collect();
    let aligned = Demonstration::new(
        demo.source.clone(),
        times,
        demo.channel_names.clone(),
        values,
        demo.objects.clone(),
    );
    (aligned, warp)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn path_of_identical_sequences_is_the_diagonal() {
        let a = [0.0, 1.0, 3.0, 2.0];
        let (path, cost) = dtw_path(&a, &a, 1, None);
        assert_eq!(path, vec![(0, 0), (1, 1), (2, 2), (3, 3)]);
        assert_eq!(cost.to_bits(), 0);
    }

    #[test]
    fn banded_path_connects_for_unequal_lengths() {
        let a: Vec<f64> = (0..7).map(|k| k as f64).collect();
        let b: Vec<f64> = (0..40).map(|k| k as f64 * 6.0 / 39.0).collect();
        let (path, _) = dtw_path(&a, &b, 1, Some(0.01));
        assert_eq!(path.first(), Some(&(0, 0)));
        assert_eq!(path.last(), Some(&(6, 39)));
        for w in path.windows(2) {
            let (di, dj) = (w[1].0 - w[0].0, w[1].1 - w[0].1);
            assert!(di <= 1 && dj <= 1 && di + dj >= 1);
        }
    }
}
