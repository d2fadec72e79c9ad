//! VAMP's "rake": motion checking in batches of evenly spread states.
//!
//! [`RakeMotionValidator`] checks exactly the states of the discrete rule
//! ([`DiscreteMotionValidator`]: `a + (b − a)·i/n`, `i = 1..n`, the end state itself for
//! `i = n`), computed by the same arithmetic, so it accepts an edge iff the state-by-state rule
//! does (a property test holds it to that). Only the order differs: the `n` states are split
//! into [`BATCH_LANES`] runs of `m = ⌈n / 8⌉`, and round `r` checks the `r`-th state of every
//! run in one [`ValidityChecker::all_valid`] call; the first round holds the end state and
//! states `m, 2m, …` spread along the whole edge, so a collision anywhere is found within a
//! few rounds. With a checker that tests 8 states in SIMD lanes, each round costs about one
//! state; with any other checker, `all_valid` asks state by state and the rake is the discrete
//! rule in another order.

use crate::batch::{BATCH_LANES, StateBatch};
use crate::error::Result;
use crate::motion::{CheckStats, DiscreteMotionValidator, FirstPass, MotionValidator};
use crate::space::StateSpace;
use crate::validity::ValidityChecker;

/// The discrete motion rule, checked in rake order (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RakeMotionValidator {
    discrete: DiscreteMotionValidator,
}

impl RakeMotionValidator {
    /// The rake of a discrete rule (same longest valid segment, same states).
    pub fn new(discrete: DiscreteMotionValidator) -> Self {
        Self { discrete }
    }

    /// A rake whose longest valid segment is `max_step`.
    ///
    /// # Errors
    /// As [`DiscreteMotionValidator::with_max_step`].
    pub fn with_max_step(max_step: f64) -> Result<Self> {
        Ok(Self::new(DiscreteMotionValidator::with_max_step(max_step)?))
    }

    /// The discrete rule it checks.
    pub fn discrete(&self) -> &DiscreteMotionValidator {
        &self.discrete
    }

    /// Checks rounds `first..last` (clipped to the motion's rounds) of `a → b`: round 0 holds
    /// the endpoint not assumed valid (`a` when `to_valid`, else `b`). Returns whether they are
    /// valid and how many rounds the motion has; `None` when the space has more than
    /// `MAX_BATCH_DIM` dimensions (no batch: the caller checks state by state).
    #[allow(clippy::too_many_arguments)]
    #[inline]
    fn check_rounds<S: StateSpace, V: ValidityChecker + ?Sized>(
        &self,
        space: &S,
        checker: &V,
        a: &[f64],
        b: &[f64],
        to_valid: bool,
        (first, last): (usize, usize),
        scratch: &mut [f64],
        stats: &mut CheckStats,
    ) -> Option<(bool, usize)> {
        let mut batch = StateBatch::new(space.dimension())?;
        let endpoint = if to_valid { a } else { b };
        let n = self.discrete.segment_count(space.distance(a, b));
        // Slot 0: the endpoint; slot i in 1..n: interior state i. `n = 0`: the endpoint only.
        let slots = n.max(1);
        let inv = 1.0 / n as f64;
        let rounds = slots.div_ceil(BATCH_LANES);
        let mut ts = [0.0; BATCH_LANES];
        for r in first..last.min(rounds) {
            batch.clear();
            let mut s = Some(r);
            if r == 0 {
                batch.push(endpoint);
                s = r.checked_add(rounds);
            }
            // `slots` may be usize::MAX (a saturated count): the step past the last run would
            // overflow, and ends the round instead.
            let mut k = 0;
            while let Some(slot) = s.filter(|&slot| slot < slots) {
                ts[k] = slot as f64 * inv;
                k += 1;
                s = slot.checked_add(rounds);
            }
            space.push_interpolated(a, b, &ts[..k], scratch, &mut batch);
            stats.state_checks += batch.len() as u64;
            if !checker.all_valid(&batch) {
                return Some((false, rounds));
            }
        }
        Some((true, rounds))
    }

    /// The whole motion: every round, or the discrete rule state by state without a batch.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    fn check<S: StateSpace, V: ValidityChecker + ?Sized>(
        &self,
        space: &S,
        checker: &V,
        a: &[f64],
        b: &[f64],
        to_valid: bool,
        scratch: &mut [f64],
        stats: &mut CheckStats,
    ) -> bool {
        let all = (0, usize::MAX);
        match self.check_rounds(space, checker, a, b, to_valid, all, scratch, stats) {
            Some((valid, _)) => {
                stats.motion_checks += 1;
                valid
            }
            None if to_valid => self
                .discrete
                .check_motion_to_valid(space, checker, a, b, scratch, stats),
            None => self
                .discrete
                .check_motion(space, checker, a, b, scratch, stats),
        }
    }
}

/// Rounds a lazy first pass checks ([`MotionValidator::check_motion_first_pass`]): the first,
/// 8 states spread along the whole motion with its endpoint among them.
const FIRST_PASS_ROUNDS: usize = 1;

impl<S: StateSpace> MotionValidator<S> for RakeMotionValidator {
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
        self.check(space, checker, a, b, false, scratch, stats)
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
        self.check(space, checker, a, b, true, scratch, stats)
    }

    /// The first round (the endpoint and 7 states spread along the motion).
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
        let head = (0, FIRST_PASS_ROUNDS);
        match self.check_rounds(space, checker, a, b, to_valid, head, scratch, stats) {
            Some((false, _)) => {
                stats.motion_checks += 1;
                FirstPass::Invalid
            }
            Some((true, rounds)) => {
                stats.motion_checks += 1;
                if rounds <= FIRST_PASS_ROUNDS {
                    FirstPass::Valid
                } else {
                    FirstPass::Pending
                }
            }
            None if self.check(space, checker, a, b, to_valid, scratch, stats) => FirstPass::Valid,
            None => FirstPass::Invalid,
        }
    }

    /// The rounds after the first. The round that held the endpoint is not repeated, so
    /// `to_valid` does not matter here.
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
        let tail = (FIRST_PASS_ROUNDS, usize::MAX);
        match self.check_rounds(space, checker, a, b, false, tail, scratch, stats) {
            Some((valid, _)) => valid,
            None => self
                .discrete
                .check_motion(space, checker, a, b, scratch, stats),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::space::RealVectorSpace;
    use proptest::prelude::*;
    use std::cell::RefCell;

    /// Records every state it is asked about; invalid inside any of the balls.
    struct Balls {
        balls: Vec<(Vec<f64>, f64)>,
        seen: RefCell<Vec<Vec<u64>>>,
    }

    impl ValidityChecker for Balls {
        fn is_valid(&self, q: &[f64]) -> bool {
            self.seen
                .borrow_mut()
                .push(q.iter().map(|x| x.to_bits()).collect());
            self.balls
                .iter()
                .all(|(c, r)| c.iter().zip(q).map(|(a, b)| (a - b) * (a - b)).sum::<f64>() >= r * r)
        }
    }

    /// Accepted, the states visited (sorted, as bits), the counters.
    type Outcome = (bool, Vec<Vec<u64>>, CheckStats);

    /// The discrete rule, the rake, and the rake's lazy check (its first pass, then the rest if
    /// that is pending) on one edge.
    fn check_all(
        balls: &Balls,
        dim: usize,
        a: &[f64],
        b: &[f64],
        step: f64,
        to_valid: bool,
    ) -> [Outcome; 3] {
        let space = RealVectorSpace::new(vec![-2.0; dim], vec![2.0; dim]).unwrap();
        let discrete = DiscreteMotionValidator::with_max_step(step).unwrap();
        let rake = RakeMotionValidator::new(discrete);
        let mut scratch = vec![0.0; dim];
        let mut run = |mv: &dyn Fn(&mut [f64], &mut CheckStats) -> bool| {
            balls.seen.borrow_mut().clear();
            let mut st = CheckStats::default();
            let ok = mv(&mut scratch, &mut st);
            let mut seen = balls.seen.borrow().clone();
            seen.sort();
            (ok, seen, st)
        };
        let d = run(&|s, st| {
            if to_valid {
                discrete.check_motion_to_valid(&space, balls, a, b, s, st)
            } else {
                discrete.check_motion(&space, balls, a, b, s, st)
            }
        });
        let r = run(&|s, st| {
            if to_valid {
                rake.check_motion_to_valid(&space, balls, a, b, s, st)
            } else {
                rake.check_motion(&space, balls, a, b, s, st)
            }
        });
        let lazy = run(&|s, st| match rake
            .check_motion_first_pass(&space, balls, a, b, to_valid, s, st)
        {
            FirstPass::Invalid => false,
            FirstPass::Valid => true,
            FirstPass::Pending => rake.finish_motion(&space, balls, a, b, s, st),
        });
        [d, r, lazy]
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(300))]

        /// The rake, and its lazy check (the first pass, then the rest if it is pending), accept
        /// exactly the edges the state-by-state rule accepts, and on an accepted edge they visit
        /// exactly the same states, bit for bit, each once.
        #[test]
        fn rake_agrees_with_the_discrete_rule(
            dim in 1usize..=7,
            coords in proptest::collection::vec(-1.5f64..1.5, 14),
            centres in proptest::collection::vec(-1.5f64..1.5, 21),
            radii in proptest::collection::vec(0.01f64..0.4, 3),
            step in 0.001f64..0.5,
            to_valid in any::<bool>(),
        ) {
            let a = &coords[..dim];
            let b = &coords[7..7 + dim];
            let balls = Balls {
                balls: (0..3).map(|k| (centres[7 * k..7 * k + dim].to_vec(), radii[k])).collect(),
                seen: RefCell::new(Vec::new()),
            };
            let [(d_ok, d_seen, d_st), rake, lazy] = check_all(&balls, dim, a, b, step, to_valid);
            for (ok, seen, st) in [rake, lazy] {
                prop_assert_eq!(d_ok, ok);
                if d_ok {
                    prop_assert_eq!(&d_seen, &seen);
                    prop_assert_eq!(d_st, st);
                }
            }
        }
    }

    #[test]
    fn a_first_pass_is_the_first_round_and_the_finish_the_rest() {
        let space = RealVectorSpace::new(vec![0.0], vec![100.0]).unwrap();
        let rake = RakeMotionValidator::with_max_step(1.0).unwrap();
        let seen = RefCell::new(Vec::new());
        let wall = |q: &[f64]| {
            seen.borrow_mut().push(q[0]);
            !(33.5..34.5).contains(&q[0])
        };
        let (mut st, mut scratch) = (CheckStats::default(), [0.0]);
        let first = rake.check_motion_first_pass(
            &space,
            &wall,
            &[0.0],
            &[64.0],
            false,
            &mut scratch,
            &mut st,
        );
        // The first round (the end, then 8, 16, …, 56) misses the wall at 34.
        assert_eq!(first, FirstPass::Pending);
        assert_eq!(seen.borrow().len(), 8);
        assert!(!rake.finish_motion(&space, &wall, &[0.0], &[64.0], &mut scratch, &mut st));
        assert!(
            seen.borrow()[8..].iter().all(|x| x % 8.0 != 0.0),
            "no state of the first round again"
        );
        assert_eq!(seen.borrow().last(), Some(&34.0));
        // An edge of one round is done after its first pass.
        let short = rake.check_motion_first_pass(
            &space,
            &wall,
            &[0.0],
            &[5.0],
            false,
            &mut scratch,
            &mut st,
        );
        assert_eq!(short, FirstPass::Valid);
    }

    #[test]
    fn the_first_round_spreads_along_the_edge_and_starts_with_the_end() {
        let space = RealVectorSpace::new(vec![0.0], vec![100.0]).unwrap();
        let rake = RakeMotionValidator::with_max_step(1.0).unwrap();
        let seen = RefCell::new(Vec::new());
        let wall = |q: &[f64]| {
            seen.borrow_mut().push(q[0]);
            !(30.5..33.0).contains(&q[0])
        };
        let mut st = CheckStats::default();
        assert!(!rake.check_motion(&space, &wall, &[0.0], &[64.0], &mut [0.0], &mut st));
        // 64 states in 8 runs of 8: the end, then 8, 16, …, 56; 32 is in the wall.
        assert_eq!(
            *seen.borrow(),
            vec![64.0, 8.0, 16.0, 24.0, 32.0],
            "the default all_valid stops at the first invalid state"
        );
        assert_eq!(st.state_checks, 8);
    }
}
