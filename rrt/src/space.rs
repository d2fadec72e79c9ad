//! State spaces: where states live, how far apart they are, how to move between them.
//!
//! States are plain `&[f64]` slices of length [`StateSpace::dimension`]; trees and paths store
//! them back to back in flat buffers, so no state is ever a separate allocation.

use rand::Rng;

use crate::batch::{BATCH_LANES, StateBatch};
use crate::error::{PlanError, Result};

/// A state space after OMPL's `StateSpace`: metric, interpolation, uniform sampling and bounds.
///
/// Contract (checked by [`check::state_space`](crate::check::state_space)): `distance` is a
/// metric, `interpolate(a, b, 0) = a`, `interpolate(a, b, 1) = b`, samples satisfy the bounds,
/// and no distance exceeds [`maximum_extent`](StateSpace::maximum_extent).
pub trait StateSpace: std::fmt::Debug {
    /// The number of coordinates of a state.
    fn dimension(&self) -> usize;

    /// The squared distance: nearest-neighbour searches compare it and skip the square root.
    fn distance_squared(&self, a: &[f64], b: &[f64]) -> f64;

    /// The distance between two states.
    fn distance(&self, a: &[f64], b: &[f64]) -> f64 {
        self.distance_squared(a, b).sqrt()
    }

    /// Writes the state a fraction `t` of the way from `from` to `to` into `out`.
    fn interpolate(&self, from: &[f64], to: &[f64], t: f64, out: &mut [f64]);

    /// Appends `interpolate(from, to, t)` for each `t` of `ts` to `batch`, as far as it has
    /// room; returns how many were appended. `scratch` has at least `dimension()` entries.
    ///
    /// A motion validator fills its batches through this, so a space can write the states
    /// straight into the batch's lanes (as [`RealVectorSpace`] does, vectorised) instead of
    /// one by one; the states must be exactly those of `interpolate`, bit for bit.
    fn push_interpolated(
        &self,
        from: &[f64],
        to: &[f64],
        ts: &[f64],
        scratch: &mut [f64],
        batch: &mut StateBatch,
    ) -> usize {
        let mut pushed = 0;
        for &t in ts {
            self.interpolate(from, to, t, scratch);
            if !batch.push(scratch) {
                break;
            }
            pushed += 1;
        }
        pushed
    }

    /// Writes a state drawn uniformly from the bounds into `out`.
    fn sample_uniform<R: Rng + ?Sized>(&self, rng: &mut R, out: &mut [f64]);

    /// Whether every coordinate lies within its bounds (inclusive).
    fn satisfies_bounds(&self, s: &[f64]) -> bool;

    /// Clamps every coordinate into its bounds.
    fn enforce_bounds(&self, s: &mut [f64]);

    /// The largest distance between two states of the space (the diagonal of the box).
    fn maximum_extent(&self) -> f64;

    /// Per-coordinate weights `w` when the metric is `sqrt(Σ wᵢ (aᵢ − bᵢ)²)`; `Some` lets the
    /// planner use a kd-tree, `None` makes it scan linearly (OMPL likewise picks GNAT only for
    /// metric spaces).
    fn axis_weights(&self) -> Option<&[f64]> {
        None
    }
}

/// ℝᵈ with box bounds and a weighted Euclidean metric `d(a, b) = sqrt(Σ wᵢ (aᵢ − bᵢ)²)`.
///
/// Weights let a joint space count a base joint more than a wrist joint; with unit weights the
/// metric is OMPL's `RealVectorStateSpace` distance and the motion rule of the shared problems.
#[derive(Debug, Clone, PartialEq)]
pub struct RealVectorSpace {
    lower: Vec<f64>,
    upper: Vec<f64>,
    weights: Vec<f64>,
    extent: f64,
}

impl RealVectorSpace {
    /// A space with unit weights.
    ///
    /// # Errors
    /// [`PlanError::ZeroDimension`], [`PlanError::DimensionMismatch`] (`upper` shorter or longer
    /// than `lower`), [`PlanError::NonFinite`] (a bound is NaN or infinite),
    /// [`PlanError::InvalidBounds`] (`lower[i] >= upper[i]`), [`PlanError::ExtentNotFinite`]
    /// (bounds so far apart that the extent overflows, e.g. ±1e300).
    ///
    /// # Examples
    /// ```
    /// use splice_rrt::{RealVectorSpace, StateSpace};
    /// let s = RealVectorSpace::new(vec![-1.0, -1.0], vec![1.0, 1.0]).unwrap();
    /// assert!((s.maximum_extent() - 8f64.sqrt()).abs() < 1e-12);
    /// assert!(RealVectorSpace::new(vec![0.0], vec![0.0]).is_err());
    /// ```
    pub fn new(lower: Vec<f64>, upper: Vec<f64>) -> Result<Self> {
        let weights = vec![1.0; lower.len()];
        Self::with_weights(lower, upper, weights)
    }

    /// A space with per-coordinate weights (each finite and > 0).
    ///
    /// # Errors
    /// As [`new`](Self::new), plus [`PlanError::DimensionMismatch`] for `weights` and
    /// [`PlanError::InvalidParameter`] for a weight that is not finite and positive.
    pub fn with_weights(lower: Vec<f64>, upper: Vec<f64>, weights: Vec<f64>) -> Result<Self> {
        let d = lower.len();
        if d == 0 {
            return Err(PlanError::ZeroDimension);
        }
        for (what, v) in [("bounds.upper", &upper), ("weights", &weights)] {
            if v.len() != d {
                return Err(PlanError::DimensionMismatch {
                    what,
                    expected: d,
                    got: v.len(),
                });
            }
        }
        for (what, v) in [
            ("bounds.lower", &lower),
            ("bounds.upper", &upper),
            ("weights", &weights),
        ] {
            if let Some(index) = v.iter().position(|x| !x.is_finite()) {
                return Err(PlanError::NonFinite { what, index });
            }
        }
        for (index, (&lo, &hi)) in lower.iter().zip(&upper).enumerate() {
            if lo >= hi {
                return Err(PlanError::InvalidBounds {
                    index,
                    lower: lo,
                    upper: hi,
                });
            }
        }
        if let Some(&w) = weights.iter().find(|&&w| w <= 0.0) {
            return Err(PlanError::InvalidParameter {
                name: "weight",
                value: w,
                reason: "must be > 0",
            });
        }
        let extent = lower
            .iter()
            .zip(&upper)
            .zip(&weights)
            .map(|((lo, hi), w)| w * (hi - lo) * (hi - lo))
            .sum::<f64>()
            .sqrt();
        if !extent.is_finite() {
            // The first of the widest coordinates.
            let span = |i: usize| upper[i] - lower[i];
            let index = (1..d).fold(0, |w, i| if span(i) > span(w) { i } else { w });
            return Err(PlanError::ExtentNotFinite {
                index,
                lower: lower[index],
                upper: upper[index],
            });
        }
        Ok(Self {
            lower,
            upper,
            weights,
            extent,
        })
    }

    /// The lower bounds.
    pub fn lower(&self) -> &[f64] {
        &self.lower
    }

    /// The upper bounds.
    pub fn upper(&self) -> &[f64] {
        &self.upper
    }

    /// The metric's weights.
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }

    /// The first coordinate of `s` outside the bounds, as `(index, value, lower, upper)`.
    pub fn bounds_violation(&self, s: &[f64]) -> Option<(usize, f64, f64, f64)> {
        s.iter()
            .zip(self.lower.iter().zip(&self.upper))
            .enumerate()
            .find(|(_, (x, (lo, hi)))| !(**lo <= **x && **x <= **hi))
            .map(|(i, (&x, (&lo, &hi)))| (i, x, lo, hi))
    }
}

impl StateSpace for RealVectorSpace {
    fn dimension(&self) -> usize {
        self.lower.len()
    }

    #[inline]
    fn distance_squared(&self, a: &[f64], b: &[f64]) -> f64 {
        a.iter()
            .zip(b)
            .zip(&self.weights)
            .map(|((x, y), w)| w * (x - y) * (x - y))
            .sum()
    }

    #[inline]
    fn interpolate(&self, from: &[f64], to: &[f64], t: f64, out: &mut [f64]) {
        for ((o, a), b) in out.iter_mut().zip(from).zip(to) {
            *o = a + (b - a) * t;
        }
    }

    #[inline]
    fn push_interpolated(
        &self,
        from: &[f64],
        to: &[f64],
        ts: &[f64],
        _scratch: &mut [f64],
        batch: &mut StateBatch,
    ) -> usize {
        // `interpolate`'s arithmetic, coordinate by coordinate across all lanes, with `ts` in
        // the lanes the new states take.
        let start = batch.len();
        let mut t = [0.0; BATCH_LANES];
        for (lane, &ti) in t.iter_mut().skip(start).zip(ts) {
            *lane = ti;
        }
        batch.push_lanes(ts.len(), |j| {
            let (a, b) = (from[j], to[j]);
            std::array::from_fn(|l| a + (b - a) * t[l])
        })
    }

    #[inline]
    fn sample_uniform<R: Rng + ?Sized>(&self, rng: &mut R, out: &mut [f64]) {
        for ((o, lo), hi) in out.iter_mut().zip(&self.lower).zip(&self.upper) {
            *o = lo + (hi - lo) * rng.random::<f64>();
        }
    }

    fn satisfies_bounds(&self, s: &[f64]) -> bool {
        s.iter()
            .zip(self.lower.iter().zip(&self.upper))
            .all(|(x, (lo, hi))| *lo <= *x && *x <= *hi)
    }

    fn enforce_bounds(&self, s: &mut [f64]) {
        for (x, (lo, hi)) in s.iter_mut().zip(self.lower.iter().zip(&self.upper)) {
            *x = x.clamp(*lo, *hi);
        }
    }

    fn maximum_extent(&self) -> f64 {
        self.extent
    }

    fn axis_weights(&self) -> Option<&[f64]> {
        Some(&self.weights)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn rejects_bad_bounds() {
        assert_eq!(
            RealVectorSpace::new(vec![0.0, 1.0], vec![1.0, 1.0]),
            Err(PlanError::InvalidBounds {
                index: 1,
                lower: 1.0,
                upper: 1.0
            })
        );
        assert_eq!(
            RealVectorSpace::new(vec![0.0, f64::NAN], vec![1.0, 1.0]),
            Err(PlanError::NonFinite {
                what: "bounds.lower",
                index: 1
            })
        );
        assert_eq!(
            RealVectorSpace::new(vec![], vec![]),
            Err(PlanError::ZeroDimension)
        );
        assert!(matches!(
            RealVectorSpace::with_weights(vec![0.0], vec![1.0], vec![-1.0]),
            Err(PlanError::InvalidParameter { name: "weight", .. })
        ));
    }

    #[test]
    fn passes_sanity_checks() {
        let s = RealVectorSpace::with_weights(
            vec![-1.0, 0.0, -3.0],
            vec![1.0, 2.0, 3.0],
            vec![1.0, 0.5, 2.0],
        )
        .unwrap();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        crate::check::state_space(&s, &mut rng, 200).unwrap();
    }
}
