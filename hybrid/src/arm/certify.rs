//! Paths that stay valid at a finer resolution than the file's motion rule.
//!
//! The discrete rule checks states `max_step` apart; an edge it accepts may still clip an
//! obstacle between two of them (on the 70 MotionBenchMaker problems, about 1 % of the paths
//! found at the file's resolution fail a re-check at 10× finer resolution). [`solve_certified`]
//! re-checks every path it returns at `max_step / factor` and, when an edge fails there, solves
//! again with edges checked at that finer step, whose paths pass by construction. The finer
//! solve costs more per edge, so it runs only for the paths that need it.

use std::time::{Duration, Instant};

use splice_rrt::{Planner, RakeMotionValidator, Solution, Termination};

use super::motion::RobotMotion;
use super::problem::RobotProblem;
use crate::error::{HybridError, Result};

/// What [`solve_certified`] returns.
#[derive(Debug, Clone)]
pub struct Certified {
    /// The solution; when exact, its path is valid at the finer resolution.
    pub solution: Solution,
    /// Whether the first path failed the finer re-check and the problem was solved again.
    pub refined: bool,
    /// Wall-clock time of the solves and re-checks together.
    pub time: Duration,
}

/// Solves `problem`, re-checks an exact path at `factor`× the problem's resolution (states
/// and edges, exact endpoints) and, if it fails there, solves again with that resolution's
/// rule. `stop` is cloned for each solve (a time limit applies to each).
///
/// # Errors
/// As [`Planner::solve`]; [`HybridError::InvalidParameter`] for a `factor` of 0.
pub fn solve_certified<P: Planner, T: Termination + Clone>(
    planner: &mut P,
    problem: &RobotProblem,
    stop: T,
    factor: u32,
) -> Result<Certified> {
    if factor == 0 {
        return Err(HybridError::InvalidParameter {
            name: "factor",
            value: 0.0,
            reason: "the re-check resolution must be a positive multiple of the problem's",
        });
    }
    let started = Instant::now();
    let fine_step = problem.motion_validator().max_step() / f64::from(factor);
    let first = planner.solve(problem, stop.clone())?;
    if !first.is_exact() || first.path.check_at_resolution(problem, fine_step).is_ok() {
        return Ok(Certified {
            solution: first,
            refined: false,
            time: started.elapsed(),
        });
    }
    let finer = problem.clone().with_motion_validator(RobotMotion::Rake(
        RakeMotionValidator::with_max_step(fine_step)?,
    ));
    let solution = planner.solve(&finer, stop)?;
    debug_assert!(
        !solution.is_exact() || solution.path.check(&finer).is_ok(),
        "a path of the finer problem is valid at its resolution"
    );
    Ok(Certified {
        solution,
        refined: true,
        time: started.elapsed(),
    })
}
