//! The motion rule of robot problems: the file's discrete rule, checked state by state in
//! OMPL's order or in VAMP's rake order (the same states, so the same answers).

use splice_rrt::{
    CheckStats, DiscreteMotionValidator, FirstPass, MotionValidator, RakeMotionValidator,
    StateSpace, ValidityChecker,
};

/// How a robot problem checks its edges; both accept exactly the edges of the file's rule.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RobotMotion {
    /// State by state, end first, then coarse to fine (for scalar checkers).
    Discrete(DiscreteMotionValidator),
    /// In batches of 8 evenly spread states (for the vectorised sphere checker).
    Rake(RakeMotionValidator),
}

impl RobotMotion {
    /// The longest valid segment of the rule.
    pub fn max_step(&self) -> f64 {
        match self {
            Self::Discrete(m) => m.max_step(),
            Self::Rake(m) => m.discrete().max_step(),
        }
    }
}

impl<S: StateSpace> MotionValidator<S> for RobotMotion {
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
        match self {
            Self::Discrete(m) => m.check_motion(space, checker, a, b, scratch, stats),
            Self::Rake(m) => m.check_motion(space, checker, a, b, scratch, stats),
        }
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
        match self {
            Self::Discrete(m) => m.check_motion_to_valid(space, checker, a, b, scratch, stats),
            Self::Rake(m) => m.check_motion_to_valid(space, checker, a, b, scratch, stats),
        }
    }

    #[inline]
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
        match self {
            Self::Discrete(m) => {
                m.check_motion_first_pass(space, checker, a, b, to_valid, scratch, stats)
            }
            Self::Rake(m) => {
                m.check_motion_first_pass(space, checker, a, b, to_valid, scratch, stats)
            }
        }
    }

    #[inline]
    fn finish_motion<V: ValidityChecker + ?Sized>(
        &self,
        space: &S,
        checker: &V,
        a: &[f64],
        b: &[f64],
        scratch: &mut [f64],
        stats: &mut CheckStats,
    ) -> bool {
        match self {
            Self::Discrete(m) => m.finish_motion(space, checker, a, b, scratch, stats),
            Self::Rake(m) => m.finish_motion(space, checker, a, b, scratch, stats),
        }
    }
}
