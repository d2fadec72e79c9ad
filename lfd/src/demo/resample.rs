//! Resampling demonstrations to T steps on a normalised time axis s ∈ [0, 1].
//!
//! Demonstrations of one skill differ in duration and sampling rate; learning needs them on one
//! shared grid (method notes §1.7, §6: one time grid for all demonstrations makes the GP exact and
//! cheap). Each demonstration's time is normalised, s = (t − t₀)/duration, every channel is
//! linearly interpolated at s_k = k/(T − 1), k = 0..T−1, and the original duration is kept so a
//! reproduction can be re-timed to the demonstrated speed.

use super::align::{Alignment, Warp, align_set};
use super::{Demonstration, SceneObject, validate_set};
use crate::defaults::RESAMPLE_STEPS;
use crate::error::{DemoError, Result};

/// A demonstration on the normalised grid s_k = k/(T − 1).
#[derive(Debug, Clone, PartialEq)]
pub struct Resampled {
    /// The demonstration's source (for messages).
    pub source: String,
    /// Time of the first sample of the original recording (seconds).
    pub start_time: f64,
    /// Duration of the original recording (seconds), to re-time a reproduction.
    pub duration: f64,
    /// The grid s_k ∈ [0, 1] (s_0 = 0, s_{T−1} = 1 exactly).
    pub s: Vec<f64>,
    /// Channel names, in the original order.
    pub channel_names: Vec<String>,
    /// Each channel at the grid points (`channels[c][k]` at `s[k]`).
    pub channels: Vec<Vec<f64>>,
    /// The object start poses, unchanged.
    pub objects: Vec<SceneObject>,
}

impl Resampled {
    /// Number of steps T.
    pub fn steps(&self) -> usize {
        self.s.len()
    }

    /// Real time of grid point k: t₀ + s_k · duration.
    pub fn time(&self, k: usize) -> f64 {
        self.start_time + self.s[k] * self.duration
    }
}

/// The grid s_k = k/(T − 1), k = 0..T−1.
///
/// # Errors
/// [`DemoError::TooFewSteps`] if `steps` < 2, [`DemoError::TooManySteps`] above
/// [`crate::defaults::MAX_RESAMPLE_STEPS`].
pub fn grid(steps: usize) -> Result<Vec<f64>> {
    if steps < 2 {
        return Err(DemoError::TooFewSteps { steps });
    }
    if steps > crate::defaults::MAX_RESAMPLE_STEPS {
        return Err(DemoError::TooManySteps {
            steps,
            max: crate::defaults::MAX_RESAMPLE_STEPS,
        });
    }
    Ok(unchecked_grid(steps))
}

/// The grid for `steps` ≥ 2.
fn unchecked_grid(steps: usize) -> Vec<f64> {
    let last = (steps - 1) as f64;
    (0..steps)
        .map(|k| if k == steps - 1 { 1.0 } else { k as f64 / last })
        .collect()
}

/// Linear interpolation of `values` (sampled at strictly increasing `knots`) at `x`, clamped to
/// the end values outside the knots. Exact at a knot.
pub(crate) fn interpolate(knots: &[f64], values: &[f64], x: f64) -> f64 {
    let n = knots.len();
    if x <= knots[0] {
        return values[0];
    }
    if x >= knots[n - 1] {
        return values[n - 1];
    }
    let j = knots.partition_point(|&k| k <= x); // knots[j−1] ≤ x < knots[j], 1 ≤ j ≤ n−1
    let w = (x - knots[j - 1]) / (knots[j] - knots[j - 1]);
    values[j - 1] + w * (values[j] - values[j - 1])
}

impl Demonstration {
    /// This demonstration on `steps` grid points of normalised time (see the module docs).
    ///
    /// # Errors
    /// [`DemoError::TooFewSteps`] if `steps` < 2.
    ///
    /// # Examples
    /// ```
    /// use splice_lfd::demo::Demonstration;
    ///
    /// let demo = Demonstration::new("d", vec![1.0, 2.0, 5.0], vec!["x".into()], vec![vec![0.0, 1.0, 4.0]], vec![])?;
    /// let r = demo.resample(5)?;
    /// assert_eq!(r.s, vec![0.0, 0.25, 0.5, 0.75, 1.0]);
    /// assert_eq!(r.channels[0], vec![0.0, 1.0, 2.0, 3.0, 4.0]);
    /// assert_eq!((r.start_time, r.duration), (1.0, 4.0));
    /// # Ok::<(), splice_lfd::DemoError>(())
    /// ```
    pub fn resample(&self, steps: usize) -> Result<Resampled> {
        Ok(self.resample_on(grid(steps)?))
    }

    /// [`Demonstration::resample`] to [`RESAMPLE_STEPS`] (100) steps, which cannot fail.
    pub fn resample_default(&self) -> Resampled {
        const _: () = assert!(RESAMPLE_STEPS >= 2);
        self.resample_on(unchecked_grid(RESAMPLE_STEPS))
    }

    fn resample_on(&self, s: Vec<f64>) -> Resampled {
        let knots = self.normalised_times();
        let channels = self
            .channels
            .iter()
            .map(|c| s.iter().map(|&x| interpolate(&knots, c, x)).collect())
            .collect();
        Resampled {
            source: self.source.clone(),
            start_time: self.times[0],
            duration: self.duration(),
            s,
            channel_names: self.channel_names.clone(),
            channels,
            objects: self.objects.clone(),
        }
    }
}

/// A set of demonstrations ready for learning: on one grid, optionally time-aligned first.
#[derive(Debug, Clone, PartialEq)]
pub struct Prepared {
    /// The resampled demonstrations, in input order.
    pub demos: Vec<Resampled>,
    /// How far each demonstration was warped ([`Alignment::Dtw`]); empty for [`Alignment::None`].
    pub warps: Vec<Warp>,
}

/// Validates a set ([`validate_set`]), optionally aligns every demonstration to a reference by
/// dynamic time warping ([`super::align`]), then resamples each to `steps` steps.
///
/// # Errors
/// [`DemoError::TooFewSteps`], the errors of [`validate_set`], and for DTW
/// [`DemoError::BadReference`] and [`DemoError::BadBand`].
///
/// # Examples
/// ```
/// use splice_lfd::demo::{prepare, Alignment, Demonstration};
///
/// let a = Demonstration::new("a", vec![0.0, 1.0, 2.0], vec!["x".into()], vec![vec![0.0, 1.0, 0.0]], vec![])?;
/// let b = Demonstration::new("b", vec![0.0, 3.0], vec!["x".into()], vec![vec![1.0, 2.0]], vec![])?;
/// let set = prepare(&[a, b], 10, &Alignment::None)?;
/// assert!(set.demos.iter().all(|d| d.steps() == 10));
/// assert_eq!(set.demos[1].duration, 3.0);
/// # Ok::<(), splice_lfd::DemoError>(())
/// ```
pub fn prepare(demos: &[Demonstration], steps: usize, alignment: &Alignment) -> Result<Prepared> {
    grid(steps)?;
    validate_set(demos)?;
    match alignment {
        Alignment::None => Ok(Prepared {
            demos: demos
                .iter()
                .map(|d| d.resample(steps))
                .collect::<Result<_>>()?,
            warps: Vec::new(),
        }),
        Alignment::Dtw(params) => {
            let (aligned, warps) = align_set(demos, params)?;
            Ok(Prepared {
                demos: aligned
                    .iter()
                    .map(|d| d.resample(steps))
                    .collect::<Result<_>>()?,
                warps,
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolation_is_exact_at_knots_and_clamped_outside() {
        let k = [0.0, 0.3, 1.0];
        let v = [1.0, 2.0, -1.0];
        for i in 0..3 {
            assert_eq!(interpolate(&k, &v, k[i]).to_bits(), v[i].to_bits());
        }
        assert_eq!(interpolate(&k, &v, -1.0).to_bits(), 1f64.to_bits());
        assert_eq!(interpolate(&k, &v, 2.0).to_bits(), (-1f64).to_bits());
        assert!((interpolate(&k, &v, 0.15) - 1.5).abs() < 1e-15);
    }
}
