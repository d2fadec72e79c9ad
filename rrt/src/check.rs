//! Public conformance checkers (OMPL's `sanityChecks` / `PlannerTest`).

use rand::Rng;

use crate::constraint::Constraint;
use crate::error::PlanError;
use crate::motion::MotionValidator;
use crate::path::PathDefect;
use crate::planner::{Planner, Solution};
use crate::problem::Problem;
use crate::space::{RealVectorSpace, StateSpace};
use crate::termination::IterationLimit;
use crate::validity::ValidityChecker;

/// What a [`state_space`] check found wrong.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SpaceDefect {
    /// `d(a, a) != 0`.
    SelfDistance,
    /// `d(a, b) != d(b, a)`.
    Asymmetric,
    /// `d(a, c) > d(a, b) + d(b, c)`.
    Triangle,
    /// `interpolate(a, b, 0) != a` or `interpolate(a, b, 1) != b`.
    InterpolationEnds,
    /// The midpoint is not halfway (`d(a, m) != d(a, b) / 2`).
    InterpolationMidpoint,
    /// A sample is outside the bounds.
    SampleOutOfBounds,
    /// `enforce_bounds` changed a state within bounds.
    EnforceBoundsMoved,
    /// A distance exceeds the maximum extent.
    ExceedsExtent,
    /// A distance is negative or not finite.
    BadDistance,
}

/// Checks the [`StateSpace`] contract on `n` random triples of states.
///
/// # Errors
/// The first [`SpaceDefect`] found.
pub fn state_space<S: StateSpace, R: Rng + ?Sized>(
    space: &S,
    rng: &mut R,
    n: usize,
) -> Result<(), SpaceDefect> {
    let d = space.dimension();
    let (mut a, mut b, mut c, mut m) = (vec![0.0; d], vec![0.0; d], vec![0.0; d], vec![0.0; d]);
    let ext = space.maximum_extent();
    let tol = 1e-9 * ext.max(1.0);
    for _ in 0..n {
        space.sample_uniform(rng, &mut a);
        space.sample_uniform(rng, &mut b);
        space.sample_uniform(rng, &mut c);
        for s in [&a, &b, &c] {
            if !space.satisfies_bounds(s) {
                return Err(SpaceDefect::SampleOutOfBounds);
            }
            let mut e = s.clone();
            space.enforce_bounds(&mut e);
            if e != *s {
                return Err(SpaceDefect::EnforceBoundsMoved);
            }
        }
        if space.distance(&a, &a).abs() > tol {
            return Err(SpaceDefect::SelfDistance);
        }
        let (ab, ba, bc, ac) = (
            space.distance(&a, &b),
            space.distance(&b, &a),
            space.distance(&b, &c),
            space.distance(&a, &c),
        );
        if [ab, bc, ac].iter().any(|x| !x.is_finite() || *x < 0.0) {
            return Err(SpaceDefect::BadDistance);
        }
        if (ab - ba).abs() > tol {
            return Err(SpaceDefect::Asymmetric);
        }
        if ac > ab + bc + tol {
            return Err(SpaceDefect::Triangle);
        }
        if ab > ext + tol {
            return Err(SpaceDefect::ExceedsExtent);
        }
        space.interpolate(&a, &b, 0.0, &mut m);
        if space.distance(&m, &a) > tol {
            return Err(SpaceDefect::InterpolationEnds);
        }
        space.interpolate(&a, &b, 1.0, &mut m);
        if space.distance(&m, &b) > tol {
            return Err(SpaceDefect::InterpolationEnds);
        }
        space.interpolate(&a, &b, 0.5, &mut m);
        if (space.distance(&a, &m) - ab / 2.0).abs() > tol {
            return Err(SpaceDefect::InterpolationMidpoint);
        }
    }
    Ok(())
}

/// What a [`planner`] or [`planner_terminates`] check found wrong.
#[derive(Debug, Clone, PartialEq)]
pub enum PlannerDefect {
    /// The planner returned an error on a valid problem.
    Error(PlanError),
    /// An exact solution failed [`Path::check`](crate::Path::check).
    InvalidPath {
        /// Which solve of the sequence (0-based).
        solve: usize,
        /// What was wrong.
        defect: PathDefect,
    },
    /// An approximate path does not start at the start, or has an invalid edge.
    InvalidApproximatePath {
        /// Which solve of the sequence.
        solve: usize,
    },
    /// Solve, clear, solve gave different paths.
    NotReproducible,
    /// The planner ran more iterations than its budget.
    OverBudget {
        /// The budget.
        budget: u64,
        /// The iterations reported.
        iterations: u64,
    },
    /// A solve that cannot succeed reported an exact solution.
    ImpossibleSolved,
}

impl From<PlanError> for PlannerDefect {
    fn from(e: PlanError) -> Self {
        PlannerDefect::Error(e)
    }
}

fn check_solution<S, V, C, M>(
    problem: &Problem<S, V, C, M>,
    sol: &Solution,
    solve: usize,
    budget: u64,
) -> Result<(), PlannerDefect>
where
    S: StateSpace,
    V: ValidityChecker,
    C: Constraint,
    M: MotionValidator<S>,
{
    if sol.stats.iterations > budget {
        return Err(PlannerDefect::OverBudget {
            budget,
            iterations: sol.stats.iterations,
        });
    }
    if sol.is_exact() {
        sol.path
            .check(problem)
            .map_err(|defect| PlannerDefect::InvalidPath { solve, defect })
    } else {
        let starts = !sol.path.is_empty() && sol.path.state(0) == problem.start();
        if !starts
            || sol
                .path
                .check_states_and_edges(problem, problem.motion_validator())
                .is_err()
        {
            return Err(PlannerDefect::InvalidApproximatePath { solve });
        }
        Ok(())
    }
}

/// OMPL's `PlannerTest` sequence on a solvable problem: solve, clear, solve (the same path
/// again), solve without clearing, a zero-iteration solve, clear twice, solve. Every path must
/// pass [`Path::check`](crate::Path::check) (approximate ones: start at the start, valid edges) and no solve may
/// exceed its iteration budget.
///
/// # Errors
/// The first [`PlannerDefect`] found.
pub fn planner<P, S, V, C, M>(
    planner: &mut P,
    problem: &Problem<S, V, C, M>,
    budget: u64,
) -> Result<(), PlannerDefect>
where
    P: Planner,
    S: StateSpace,
    V: ValidityChecker,
    C: Constraint,
    M: MotionValidator<S>,
{
    planner.clear();
    let first = planner.solve(problem, IterationLimit(budget))?;
    check_solution(problem, &first, 0, budget)?;
    planner.clear();
    let again = planner.solve(problem, IterationLimit(budget))?;
    check_solution(problem, &again, 1, budget)?;
    if again.path != first.path || again.status != first.status {
        return Err(PlannerDefect::NotReproducible);
    }
    let more = planner.solve(problem, IterationLimit(budget))?;
    check_solution(problem, &more, 2, budget)?;
    let none = planner.solve(problem, IterationLimit(0))?;
    check_solution(problem, &none, 3, 0)?;
    planner.clear();
    planner.clear();
    let last = planner.solve(problem, IterationLimit(budget))?;
    check_solution(problem, &last, 4, budget)?;
    if last.path != first.path {
        return Err(PlannerDefect::NotReproducible);
    }
    Ok(())
}

/// The termination test: in the box `[-1, 1]^dim` only the start `(-0.5, …)` and the goal
/// `(0.5, …)` are valid, so no motion is; the planner must return within `budget` iterations
/// with an approximate solution.
///
/// # Errors
/// [`PlannerDefect::ImpossibleSolved`], [`PlannerDefect::OverBudget`], or an error.
pub fn planner_terminates<P: Planner>(
    planner: &mut P,
    dim: usize,
    budget: u64,
) -> Result<(), PlannerDefect> {
    let space = RealVectorSpace::new(vec![-1.0; dim], vec![1.0; dim])?;
    let start = vec![-0.5; dim];
    let goal = vec![0.5; dim];
    let (s2, g2) = (start.clone(), goal.clone());
    let only_ends = move |q: &[f64]| q == s2.as_slice() || q == g2.as_slice();
    let problem = Problem::new(space, only_ends, start, goal)?;
    let sol = planner.solve(&problem, IterationLimit(budget))?;
    if sol.is_exact() {
        return Err(PlannerDefect::ImpossibleSolved);
    }
    check_solution(&problem, &sol, 0, budget)
}
