//! Motion validation: is the straight motion between two states valid?

use crate::error::{PlanError, Result};
use crate::space::StateSpace;
use crate::validity::ValidityChecker;

/// Counters of the work a planner or simplifier did, as OMPL reports them.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
pub struct CheckStats {
    /// State validity checks (calls of [`ValidityChecker::is_valid`]).
    pub state_checks: u64,
    /// Motion checks (calls of [`MotionValidator::check_motion`] and friends).
    pub motion_checks: u64,
}

/// Checks motions between states, after OMPL's `MotionValidator`.
///
/// Directed: `check_motion(a, b)` assumes `a` valid and does not check it, and checks the states
/// from `a` toward `b`, ending with `b` itself. The states visited, and therefore the answer, are
/// those of the motion `a → b`; `b → a` may visit other (rounded) states.
///
/// Planners interrupt a long check through the checker they pass (see
/// [`Watch`](crate::termination::Watch)): a validator must ask `checker` about each state as it
/// goes and return `false` as soon as the checker says no, and do no long work between two
/// questions.
pub trait MotionValidator<S: StateSpace> {
    /// Whether the motion `a → b` is valid; `a` is assumed valid. `scratch` has at least
    /// `space.dimension()` entries.
    fn check_motion<V: ValidityChecker + ?Sized>(
        &self,
        space: &S,
        checker: &V,
        a: &[f64],
        b: &[f64],
        scratch: &mut [f64],
        stats: &mut CheckStats,
    ) -> bool;

    /// Whether `a` and the motion `a → b` are valid, when `b` is already known valid (a tree
    /// grown backwards from the goal). The default checks `a`, then the motion.
    fn check_motion_to_valid<V: ValidityChecker + ?Sized>(
        &self,
        space: &S,
        checker: &V,
        a: &[f64],
        b: &[f64],
        scratch: &mut [f64],
        stats: &mut CheckStats,
    ) -> bool {
        stats.state_checks += 1;
        checker.is_valid(a) && self.check_motion(space, checker, a, b, scratch, stats)
    }

    /// The first part of [`check_motion`](Self::check_motion) (`to_valid == false`) or of
    /// [`check_motion_to_valid`](Self::check_motion_to_valid) (`true`), for planners that check
    /// edges lazily: the states most likely to find a collision, with the endpoint not assumed
    /// valid among them. [`FirstPass::Pending`] leaves the rest to
    /// [`finish_motion`](Self::finish_motion). The default checks the whole motion.
    #[allow(clippy::too_many_arguments)]
    fn check_motion_first_pass<V: ValidityChecker + ?Sized>(
        &self,
        space: &S,
        checker: &V,
        a: &[f64],
        b: &[f64],
        to_valid: bool,
        scratch: &mut [f64],
        stats: &mut CheckStats,
    ) -> FirstPass {
        let valid = if to_valid {
            self.check_motion_to_valid(space, checker, a, b, scratch, stats)
        } else {
            self.check_motion(space, checker, a, b, scratch, stats)
        };
        if valid {
            FirstPass::Valid
        } else {
            FirstPass::Invalid
        }
    }

    /// The states of `a → b` that a [`FirstPass::Pending`] first pass of the same `a`, `b` left:
    /// the two together check exactly the states of the full check, so they accept exactly the
    /// motions it accepts. Both ends are valid by then. The default checks the whole motion
    /// again, which is right for any validator.
    fn finish_motion<V: ValidityChecker + ?Sized>(
        &self,
        space: &S,
        checker: &V,
        a: &[f64],
        b: &[f64],
        scratch: &mut [f64],
        stats: &mut CheckStats,
    ) -> bool {
        self.check_motion(space, checker, a, b, scratch, stats)
    }
}

/// What the first pass of a lazily checked motion found
/// ([`MotionValidator::check_motion_first_pass`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FirstPass {
    /// A state of the motion is invalid.
    Invalid,
    /// The whole motion is checked, and valid.
    Valid,
    /// The states checked are valid; [`MotionValidator::finish_motion`] checks the others.
    Pending,
}

/// OMPL's `DiscreteMotionValidator` and the shared problems' motion rule.
///
/// The motion `a → b` is valid iff the states `a + (b − a)·i/n`, `i = 1..n`, with
/// `n = ceil(d(a, b) / max_step)`, are all valid (`n = 0`: only `b`). `max_step` is the
/// longest valid segment, `resolution × maximum_extent`. The end state is checked first, then the
/// others coarse to fine (midpoint, quarter points, ...), so a collision anywhere on the segment
/// is found after few checks; the visiting order needs no queue, so checking allocates nothing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DiscreteMotionValidator {
    max_step: f64,
}

impl DiscreteMotionValidator {
    /// A validator whose longest valid segment is `resolution × space.maximum_extent()`, as
    /// OMPL's `setLongestValidSegmentFraction(resolution)`.
    ///
    /// # Errors
    /// [`PlanError::InvalidParameter`] unless `0 < resolution <= 1` and finite.
    pub fn with_resolution<S: StateSpace>(space: &S, resolution: f64) -> Result<Self> {
        if !(resolution.is_finite() && resolution > 0.0 && resolution <= 1.0) {
            return Err(PlanError::InvalidParameter {
                name: "resolution",
                value: resolution,
                reason: "must be a fraction of the extent in (0, 1]",
            });
        }
        Self::with_max_step(resolution * space.maximum_extent())
    }

    /// A validator with an absolute longest valid segment.
    ///
    /// # Errors
    /// [`PlanError::InvalidParameter`] unless `max_step` is finite and > 0.
    pub fn with_max_step(max_step: f64) -> Result<Self> {
        if !(max_step.is_finite() && max_step > 0.0) {
            return Err(PlanError::InvalidParameter {
                name: "max_step",
                value: max_step,
                reason: "must be finite and > 0",
            });
        }
        Ok(Self { max_step })
    }

    /// The longest valid segment.
    pub fn max_step(&self) -> f64 {
        self.max_step
    }

    /// The number of segments `n = ceil(d / max_step)` of a motion of length `d`.
    #[inline]
    pub fn segment_count(&self, d: f64) -> usize {
        ceil_count(d / self.max_step)
    }

    /// Checks the intermediate states `i = 1..n-1` of `a → b` coarse to fine.
    #[inline]
    fn check_interior<S: StateSpace, V: ValidityChecker + ?Sized>(
        space: &S,
        checker: &V,
        a: &[f64],
        b: &[f64],
        n: usize,
        scratch: &mut [f64],
        stats: &mut CheckStats,
    ) -> bool {
        if n < 2 {
            return true;
        }
        let inv = 1.0 / n as f64;
        // Largest power of two below n: visit its multiples, then the odd multiples of each
        // halved stride. Every i in 1..n is visited exactly once.
        let mut stride = 1usize << (usize::BITS - 1 - (n - 1).leading_zeros());
        let mut first = true;
        while stride >= 1 {
            let (start, step) = if first {
                (stride, stride)
            } else {
                (stride, 2 * stride)
            };
            let mut i = start;
            while i < n {
                space.interpolate(a, b, i as f64 * inv, scratch);
                stats.state_checks += 1;
                if !checker.is_valid(scratch) {
                    return false;
                }
                // n may be usize::MAX (a saturated count): the last i + step overflows.
                match i.checked_add(step) {
                    Some(next) => i = next,
                    None => break,
                }
            }
            first = false;
            stride /= 2;
        }
        true
    }
}

/// `x.ceil() as usize` (saturating; NaN and negatives give 0) without `ceil`, which is a libm
/// call at the x86-64 baseline (no SSE4.1) and cost 4 % of a robot solve, once per motion.
#[inline]
fn ceil_count(x: f64) -> usize {
    // `as` truncates toward zero and saturates: exact for every x >= 0 that it does not clip.
    let t = x as usize;
    if (t as f64) < x {
        t.saturating_add(1)
    } else {
        t
    }
}

impl DiscreteMotionValidator {
    /// Checks `endpoint` (one of `a`, `b`: the state not assumed valid), then the interior.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    fn check_with_endpoint<S: StateSpace, V: ValidityChecker + ?Sized>(
        &self,
        space: &S,
        checker: &V,
        a: &[f64],
        b: &[f64],
        endpoint: &[f64],
        scratch: &mut [f64],
        stats: &mut CheckStats,
    ) -> bool {
        stats.motion_checks += 1;
        stats.state_checks += 1;
        if !checker.is_valid(endpoint) {
            return false;
        }
        let n = self.segment_count(space.distance(a, b));
        Self::check_interior(space, checker, a, b, n, scratch, stats)
    }
}

impl<S: StateSpace> MotionValidator<S> for DiscreteMotionValidator {
    #[inline]
    fn check_motion<V: ValidityChecker + ?Sized>(
        &self,
        space: &S,
        checker: &V,
        a: &[f64],
        b: &[f64],
        scratch: &mut [f64],
        stats: &mut CheckStats,
    ) -> bool {
        self.check_with_endpoint(space, checker, a, b, b, scratch, stats)
    }

    #[inline]
    fn check_motion_to_valid<V: ValidityChecker + ?Sized>(
        &self,
        space: &S,
        checker: &V,
        a: &[f64],
        b: &[f64],
        scratch: &mut [f64],
        stats: &mut CheckStats,
    ) -> bool {
        self.check_with_endpoint(space, checker, a, b, a, scratch, stats)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::space::RealVectorSpace;
    use std::cell::RefCell;

    #[test]
    fn ceil_count_is_the_saturating_ceiling() {
        let mut xs = vec![
            0.0,
            -0.0,
            -3.5,
            1e-300,
            0.5,
            1.0,
            1.0 + f64::EPSILON,
            2.0 - f64::EPSILON,
            85.99999999999999,
            86.0,
            86.00000000000001,
            4503599627370495.5,
            9007199254740993.0,
            1.8446744073709552e19,
            1e300,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
        ];
        xs.extend((0..2000).map(|i| f64::from(i) * 0.37 / 3.0));
        for x in xs {
            assert_eq!(ceil_count(x), x.ceil() as usize, "x = {x:e}");
        }
    }

    #[test]
    fn visits_every_interior_state_once() {
        let space = RealVectorSpace::new(vec![0.0], vec![100.0]).unwrap();
        for n in 0..70usize {
            let seen = RefCell::new(Vec::new());
            let rec = |q: &[f64]| {
                seen.borrow_mut().push(q[0]);
                true
            };
            let mut scratch = [0.0];
            let mut st = CheckStats::default();
            assert!(DiscreteMotionValidator::check_interior(
                &space,
                &rec,
                &[0.0],
                &[n as f64],
                n,
                &mut scratch,
                &mut st
            ));
            let mut v: Vec<i64> = seen.borrow().iter().map(|x| x.round() as i64).collect();
            v.sort_unstable();
            let want: Vec<i64> = (1..n.max(1) as i64).collect();
            assert_eq!(v, want, "n = {n}");
            assert_eq!(st.state_checks as usize, n.saturating_sub(1));
        }
    }

    #[test]
    fn checks_end_first_and_counts_segments() {
        let space = RealVectorSpace::new(vec![0.0, 0.0], vec![1.0, 1.0]).unwrap();
        let mv = DiscreteMotionValidator::with_max_step(0.1).unwrap();
        let mut st = CheckStats::default();
        let mut scratch = [0.0; 2];
        // 0.35 long: n = 4, states at 1/4, 2/4, 3/4 and the end.
        assert!(mv.check_motion(
            &space,
            &|_: &[f64]| true,
            &[0.0, 0.0],
            &[0.35, 0.0],
            &mut scratch,
            &mut st
        ));
        assert_eq!(
            st,
            CheckStats {
                state_checks: 4,
                motion_checks: 1
            }
        );
        let mut st = CheckStats::default();
        let wall = |q: &[f64]| q[0] < 0.3;
        assert!(!mv.check_motion(
            &space,
            &wall,
            &[0.0, 0.0],
            &[0.35, 0.0],
            &mut scratch,
            &mut st
        ));
        assert_eq!(st.state_checks, 1, "the invalid end state is found first");
        assert!(DiscreteMotionValidator::with_resolution(&space, 0.0).is_err());
        assert!(DiscreteMotionValidator::with_max_step(f64::NAN).is_err());
    }
}
