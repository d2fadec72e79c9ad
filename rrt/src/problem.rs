//! A planning problem: space, validity checker, constraint, motion validator, start and goal
//! (OMPL's `SpaceInformation` and `ProblemDefinition` in one value).

use crate::batch::StateBatch;
use crate::constraint::{Constraint, Unconstrained};
use crate::defaults;
use crate::error::{Endpoint, PlanError, Result, StateDefect};
use crate::motion::{CheckStats, DiscreteMotionValidator, FirstPass, MotionValidator};
use crate::space::StateSpace;
use crate::termination::{Termination, Watch};
use crate::validity::ValidityChecker;

/// Everything a planner needs to know about one query. Validated on construction: the start
/// and goal have the space's dimension, are finite, within the bounds, valid, and satisfy the
/// constraint.
#[derive(Debug, Clone)]
pub struct Problem<S, V, C = Unconstrained, M = DiscreteMotionValidator> {
    space: S,
    checker: V,
    constraint: C,
    motion: M,
    start: Vec<f64>,
    goal: Vec<f64>,
    range_fraction: f64,
}

/// A validity checker that also requires the constraint: what motion checks test on the
/// interpolated states of an edge.
#[derive(Debug, Clone, Copy)]
pub struct ConstrainedChecker<'a, V: ?Sized, C: ?Sized> {
    checker: &'a V,
    constraint: &'a C,
}

impl<V: ValidityChecker + ?Sized, C: Constraint + ?Sized> ValidityChecker
    for ConstrainedChecker<'_, V, C>
{
    #[inline]
    fn is_valid(&self, q: &[f64]) -> bool {
        self.constraint.is_satisfied(q) && self.checker.is_valid(q)
    }

    /// The constraint state by state, then the checker's batch test.
    #[inline]
    fn all_valid(&self, batch: &StateBatch) -> bool {
        let mut q = [0.0; crate::batch::MAX_BATCH_DIM];
        let q = &mut q[..batch.dim()];
        (0..batch.len()).all(|l| {
            batch.state_into(l, q);
            self.constraint.is_satisfied(q)
        }) && self.checker.all_valid(batch)
    }
}

/// A checker that counts its calls on a [`Watch`] and fails every state once the watch fires.
struct Watched<'a, 'w, V, T: ?Sized> {
    inner: V,
    watch: &'a Watch<'w, T>,
}

impl<V: ValidityChecker, T: Termination + ?Sized> ValidityChecker for Watched<'_, '_, V, T> {
    #[inline]
    fn is_valid(&self, q: &[f64]) -> bool {
        !self.watch.tick() && self.inner.is_valid(q)
    }

    /// One tick per state (counted together), then the inner batch test.
    #[inline]
    fn all_valid(&self, batch: &StateBatch) -> bool {
        // A batch holds at most BATCH_LANES states.
        !self.watch.tick_n(batch.len() as u32) && self.inner.all_valid(batch)
    }
}

impl<S: StateSpace, V: ValidityChecker> Problem<S, V> {
    /// An unconstrained problem with OMPL's default motion resolution
    /// ([`defaults::SEGMENT_FRACTION`] of the extent).
    ///
    /// # Errors
    /// [`PlanError::DimensionMismatch`], [`PlanError::NonFinite`], [`PlanError::InvalidStart`],
    /// [`PlanError::InvalidGoal`] (with the coordinate out of bounds, or the checker's
    /// [`Contact`](crate::Contact) if it gives one).
    pub fn new(space: S, checker: V, start: Vec<f64>, goal: Vec<f64>) -> Result<Self> {
        let motion = DiscreteMotionValidator::with_resolution(&space, defaults::SEGMENT_FRACTION)?;
        let p = Self {
            space,
            checker,
            constraint: Unconstrained,
            motion,
            start,
            goal,
            range_fraction: defaults::RANGE_AS_EXTENT_FRACTION,
        };
        p.validate()?;
        Ok(p)
    }
}

impl<S: StateSpace, V: ValidityChecker, C: Constraint, M: MotionValidator<S>> Problem<S, V, C, M> {
    /// The same problem under a constraint (the start and goal must satisfy it).
    ///
    /// # Errors
    /// [`PlanError::InvalidStart`] / [`PlanError::InvalidGoal`] with
    /// [`StateDefect::ViolatesConstraint`].
    pub fn with_constraint<C2: Constraint>(self, constraint: C2) -> Result<Problem<S, V, C2, M>> {
        let p = Problem {
            space: self.space,
            checker: self.checker,
            constraint,
            motion: self.motion,
            start: self.start,
            goal: self.goal,
            range_fraction: self.range_fraction,
        };
        p.validate()?;
        Ok(p)
    }

    /// The same problem with another motion validator.
    pub fn with_motion_validator<M2: MotionValidator<S>>(self, motion: M2) -> Problem<S, V, C, M2> {
        Problem {
            space: self.space,
            checker: self.checker,
            constraint: self.constraint,
            motion,
            start: self.start,
            goal: self.goal,
            range_fraction: self.range_fraction,
        }
    }

    /// The same problem with another suggested RRT-Connect range, as a fraction of the space's
    /// maximum extent: the range a planner uses when its own settings leave it open
    /// ([`RrtConnectParams::range`](crate::RrtConnectParams::range) `None`). The default,
    /// [`defaults::RANGE_AS_EXTENT_FRACTION`], is OMPL's. Why a problem says it: the best step
    /// depends on what an edge costs beside an iteration, which the problem's checker and
    /// motion rule decide. A robot edge under a discrete rule costs about 100× a C-space one
    /// and grows with its length, so robot problems take shorter steps (see
    /// `splice_hybrid::defaults::ROBOT_RANGE_AS_EXTENT_FRACTION`).
    ///
    /// # Errors
    /// [`PlanError::InvalidParameter`] unless `fraction` is finite and in
    /// [[`defaults::MIN_RANGE_AS_EXTENT_FRACTION`], 1].
    pub fn with_range_fraction(mut self, fraction: f64) -> Result<Self> {
        if !(defaults::MIN_RANGE_AS_EXTENT_FRACTION..=1.0).contains(&fraction) {
            return Err(PlanError::InvalidParameter {
                name: "range_fraction",
                value: fraction,
                reason: "must be a fraction of the extent in [1e-6, 1]",
            });
        }
        self.range_fraction = fraction;
        Ok(self)
    }

    /// The suggested RRT-Connect range as a fraction of the maximum extent
    /// ([`with_range_fraction`](Self::with_range_fraction)).
    pub fn range_fraction(&self) -> f64 {
        self.range_fraction
    }

    fn validate(&self) -> Result<()> {
        for (which, q) in [(Endpoint::Start, &self.start), (Endpoint::Goal, &self.goal)] {
            let what = match which {
                Endpoint::Start => "start",
                Endpoint::Goal => "goal",
            };
            let d = self.space.dimension();
            if q.len() != d {
                return Err(PlanError::DimensionMismatch {
                    what,
                    expected: d,
                    got: q.len(),
                });
            }
            if let Some(index) = q.iter().position(|x| !x.is_finite()) {
                return Err(PlanError::NonFinite { what, index });
            }
            if let Some(defect) = self.state_defect(q) {
                return Err(PlanError::endpoint(which, defect));
            }
        }
        Ok(())
    }

    /// Why `q` is not a usable state, or `None` if it is (bounds, then validity, then the
    /// constraint). `q` must have the space's dimension.
    pub fn state_defect(&self, q: &[f64]) -> Option<StateDefect> {
        if !self.space.satisfies_bounds(q) {
            return Some(out_of_bounds(&self.space, q));
        }
        if !self.checker.is_valid(q) {
            return Some(StateDefect::Invalid {
                contact: self.checker.contact(q),
            });
        }
        if !self.constraint.is_satisfied(q) {
            return Some(StateDefect::ViolatesConstraint);
        }
        None
    }

    /// The state space.
    pub fn space(&self) -> &S {
        &self.space
    }

    /// The validity checker.
    pub fn checker(&self) -> &V {
        &self.checker
    }

    /// The constraint.
    pub fn constraint(&self) -> &C {
        &self.constraint
    }

    /// The motion validator.
    pub fn motion_validator(&self) -> &M {
        &self.motion
    }

    /// The start state.
    pub fn start(&self) -> &[f64] {
        &self.start
    }

    /// The goal state.
    pub fn goal(&self) -> &[f64] {
        &self.goal
    }

    /// The state space's dimension.
    pub fn dimension(&self) -> usize {
        self.space.dimension()
    }

    /// The checker that motion checks use: validity and the constraint.
    pub fn constrained_checker(&self) -> ConstrainedChecker<'_, V, C> {
        ConstrainedChecker {
            checker: &self.checker,
            constraint: &self.constraint,
        }
    }

    /// Whether `q` is within bounds, valid and satisfies the constraint (one counted check).
    #[inline]
    pub fn is_valid(&self, q: &[f64], stats: &mut CheckStats) -> bool {
        stats.state_checks += 1;
        self.space.satisfies_bounds(q) && self.constrained_checker().is_valid(q)
    }

    /// Whether the motion `a → b` is valid, `a` assumed valid (directed).
    #[inline]
    pub fn check_motion(
        &self,
        a: &[f64],
        b: &[f64],
        scratch: &mut [f64],
        stats: &mut CheckStats,
    ) -> bool {
        self.motion.check_motion(
            &self.space,
            &self.constrained_checker(),
            a,
            b,
            scratch,
            stats,
        )
    }

    /// Whether `a` and the motion `a → b` are valid, `b` known valid.
    #[inline]
    pub fn check_motion_to_valid(
        &self,
        a: &[f64],
        b: &[f64],
        scratch: &mut [f64],
        stats: &mut CheckStats,
    ) -> bool {
        self.motion.check_motion_to_valid(
            &self.space,
            &self.constrained_checker(),
            a,
            b,
            scratch,
            stats,
        )
    }
}

impl<S: StateSpace, V: ValidityChecker, C: Constraint, M: MotionValidator<S>> Problem<S, V, C, M> {
    /// [`is_valid`](Self::is_valid) under a [`Watch`]: `false` once the watch has fired.
    #[inline]
    pub fn is_valid_watched<T: Termination + ?Sized>(
        &self,
        q: &[f64],
        stats: &mut CheckStats,
        watch: &Watch<'_, T>,
    ) -> bool {
        !watch.tick() && self.is_valid(q, stats)
    }

    /// [`check_motion`](Self::check_motion) under a [`Watch`]: every state check counts on the
    /// watch, and once it fires the check fails at once. After a `false`, [`Watch::fired`] tells
    /// an interrupted check from an invalid motion.
    #[inline]
    pub fn check_motion_watched<T: Termination + ?Sized>(
        &self,
        a: &[f64],
        b: &[f64],
        scratch: &mut [f64],
        stats: &mut CheckStats,
        watch: &Watch<'_, T>,
    ) -> bool {
        let checker = Watched {
            inner: self.constrained_checker(),
            watch,
        };
        self.motion
            .check_motion(&self.space, &checker, a, b, scratch, stats)
    }

    /// The lazy first pass of `a → b` ([`MotionValidator::check_motion_first_pass`]) under a
    /// [`Watch`]; `to_valid` as [`check_motion_to_valid`](Self::check_motion_to_valid).
    #[inline]
    pub fn first_pass_watched<T: Termination + ?Sized>(
        &self,
        a: &[f64],
        b: &[f64],
        to_valid: bool,
        scratch: &mut [f64],
        stats: &mut CheckStats,
        watch: &Watch<'_, T>,
    ) -> FirstPass {
        let checker = Watched {
            inner: self.constrained_checker(),
            watch,
        };
        self.motion
            .check_motion_first_pass(&self.space, &checker, a, b, to_valid, scratch, stats)
    }

    /// The rest of a motion whose first pass was pending ([`MotionValidator::finish_motion`]),
    /// under a [`Watch`].
    #[inline]
    pub fn finish_motion_watched<T: Termination + ?Sized>(
        &self,
        a: &[f64],
        b: &[f64],
        scratch: &mut [f64],
        stats: &mut CheckStats,
        watch: &Watch<'_, T>,
    ) -> bool {
        let checker = Watched {
            inner: self.constrained_checker(),
            watch,
        };
        self.motion
            .finish_motion(&self.space, &checker, a, b, scratch, stats)
    }

    /// [`check_motion_to_valid`](Self::check_motion_to_valid) under a [`Watch`].
    #[inline]
    pub fn check_motion_to_valid_watched<T: Termination + ?Sized>(
        &self,
        a: &[f64],
        b: &[f64],
        scratch: &mut [f64],
        stats: &mut CheckStats,
        watch: &Watch<'_, T>,
    ) -> bool {
        let checker = Watched {
            inner: self.constrained_checker(),
            watch,
        };
        self.motion
            .check_motion_to_valid(&self.space, &checker, a, b, scratch, stats)
    }
}

fn out_of_bounds<S: StateSpace>(space: &S, q: &[f64]) -> StateDefect {
    // Locate the coordinate by probing: clamp one coordinate at a time.
    let mut probe = q.to_vec();
    space.enforce_bounds(&mut probe);
    let index = q
        .iter()
        .zip(&probe)
        .position(|(a, b)| a.to_bits() != b.to_bits())
        .unwrap_or(0);
    let (mut lo, mut hi) = (q.to_vec(), q.to_vec());
    lo.iter_mut().for_each(|x| *x = f64::NEG_INFINITY);
    hi.iter_mut().for_each(|x| *x = f64::INFINITY);
    space.enforce_bounds(&mut lo);
    space.enforce_bounds(&mut hi);
    StateDefect::OutOfBounds {
        index,
        value: q[index],
        lower: lo[index],
        upper: hi[index],
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::space::RealVectorSpace;

    fn space() -> RealVectorSpace {
        RealVectorSpace::new(vec![-1.0, -1.0], vec![1.0, 1.0]).unwrap()
    }

    #[test]
    fn reports_which_endpoint_is_bad() {
        let free = |_: &[f64]| true;
        assert!(Problem::new(space(), free, vec![0.0, 0.0], vec![0.5, 0.5]).is_ok());
        assert_eq!(
            Problem::new(space(), free, vec![0.0, 0.0], vec![0.5, 1.5]).err(),
            Some(PlanError::InvalidGoal {
                defect: StateDefect::OutOfBounds {
                    index: 1,
                    value: 1.5,
                    lower: -1.0,
                    upper: 1.0
                }
            })
        );
        assert_eq!(
            Problem::new(space(), free, vec![0.0], vec![0.5, 0.5]).err(),
            Some(PlanError::DimensionMismatch {
                what: "start",
                expected: 2,
                got: 1
            })
        );
        assert_eq!(
            Problem::new(space(), free, vec![0.0, f64::INFINITY], vec![0.5, 0.5]).err(),
            Some(PlanError::NonFinite {
                what: "start",
                index: 1
            })
        );
        let left = |q: &[f64]| q[0] < 0.2;
        assert_eq!(
            Problem::new(space(), left, vec![0.0, 0.0], vec![0.5, 0.5]).err(),
            Some(PlanError::InvalidGoal {
                defect: StateDefect::Invalid { contact: None }
            })
        );
    }
}
