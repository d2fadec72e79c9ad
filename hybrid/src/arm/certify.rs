//! Paths that stay valid at a finer resolution than the file's motion rule.
//!
//! The discrete rule checks states `max_step` apart; an edge it accepts may still clip an
//! obstacle between two of them (on the 70 MotionBenchMaker problems, about 1 % of the paths
//! found at the file's resolution fail a re-check at 10× finer resolution). [`solve_certified`]
//! re-checks every path it returns at `max_step / factor` and, when an edge fails there, solves
//! again with edges checked at that finer step, whose paths pass by construction. The finer
//! solve costs more per edge, so it runs only for the paths that need it.
//!
//! The re-check uses the rake at the finer step ([`finer_problem`]), 8 states at a time with a
//! vectorised checker; the rake never accepts an edge that the state-by-state rule at its step
//! rejects (`rrt`'s rake tests), so a path it passes is valid state by state at that
//! resolution. A path shortened afterwards must be shortened against the finer problem too,
//! or a shortcut may bring the clipping back (`splice plan --simplify` does so).

use std::time::{Duration, Instant};

use splice_rrt::{CheckStats, Path, RakeMotionValidator, Replanner, Solution, TimeLimit, Watch};

use super::motion::RobotMotion;
use super::problem::RobotProblem;
use crate::error::{HybridError, Result};

/// What [`solve_certified`] returns.
#[derive(Debug, Clone)]
pub struct Certified {
    /// The solution; when exact and [`certified`](Self::certified), its path is valid at the
    /// finer resolution.
    pub solution: Solution,
    /// Whether the first path failed the finer re-check and the problem was solved again.
    pub refined: bool,
    /// Whether an exact solution's path is known valid at the finer resolution: false only
    /// when the time limit ran out during the re-check (a tiny resolution makes it long).
    pub certified: bool,
    /// Wall-clock time of the solves and re-checks together.
    pub time: Duration,
}

/// `problem` with its edges checked at `factor`× its resolution (the rake at
/// `max_step / factor`): the rule that [`solve_certified`]'s paths satisfy.
///
/// # Errors
/// [`HybridError::InvalidParameter`] for a `factor` of 0, or one so large that the finer step
/// is not a positive number.
pub fn finer_problem(problem: &RobotProblem, factor: u32) -> Result<RobotProblem> {
    if factor == 0 {
        return Err(HybridError::InvalidParameter {
            name: "factor",
            value: 0.0,
            reason: "the re-check resolution must be a positive multiple of the problem's",
        });
    }
    let fine_step = problem.motion_validator().max_step() / f64::from(factor);
    let rake = RakeMotionValidator::with_max_step(fine_step)?;
    Ok(problem
        .clone()
        .with_motion_validator(RobotMotion::Rake(rake)))
}

/// Solves `problem` within `limit`, re-checks an exact path at `factor`× the problem's
/// resolution (states and edges, exact endpoints) and, if it fails there, solves again with
/// that resolution's rule in what is left of `limit`. Works with either planner
/// ([`RrtConnect`](splice_rrt::RrtConnect) or the racing
/// [`ParallelRrtConnect`](splice_rrt::ParallelRrtConnect)).
///
/// # Errors
/// As [`Replanner::replan`]; as [`finer_problem`] for a bad `factor`.
pub fn solve_certified<R: Replanner>(
    planner: &mut R,
    problem: &RobotProblem,
    limit: Duration,
    factor: u32,
) -> Result<Certified> {
    let started = Instant::now();
    let finer = finer_problem(problem, factor)?;
    let first = planner.replan(problem, &TimeLimit::new(limit))?;
    let verdict = if first.is_exact() {
        recheck(&first.path, &finer, started, limit)
    } else {
        Recheck::Passed
    };
    if verdict != Recheck::Failed {
        return Ok(Certified {
            solution: first,
            refined: false,
            certified: verdict == Recheck::Passed,
            time: started.elapsed(),
        });
    }
    let left = limit.saturating_sub(started.elapsed());
    let solution = planner.replan(&finer, &TimeLimit::new(left))?;
    debug_assert!(
        !solution.is_exact() || solution.path.check(&finer).is_ok(),
        "a path of the finer problem is valid at its resolution"
    );
    Ok(Certified {
        solution,
        refined: true,
        certified: true,
        time: started.elapsed(),
    })
}

/// How the re-check of a path at the finer resolution ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Recheck {
    Passed,
    Failed,
    /// The time limit ran out first.
    OutOfTime,
}

/// Re-checks the edges of a path found on the coarser problem with `finer`'s rule, under the
/// time limit of the whole call. Its states need no second look: the planner checked each with
/// the same checker, and the endpoints are the problem's own.
fn recheck(path: &Path, finer: &RobotProblem, started: Instant, limit: Duration) -> Recheck {
    let stop = TimeLimit::new(limit);
    let watch = Watch::new(&stop, started, 0);
    let mut scratch = vec![0.0; path.dimension()];
    let mut stats = CheckStats::default();
    for (a, b) in path.states().zip(path.states().skip(1)) {
        if !finer.check_motion_watched(a, b, &mut scratch, &mut stats, &watch) {
            return if watch.fired() {
                Recheck::OutOfTime
            } else {
                Recheck::Failed
            };
        }
    }
    Recheck::Passed
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::arm::robot_problem_in_dir;
    use splice_rrt::{ProblemFile, RrtConnect, RrtConnectParams};

    fn cage() -> RobotProblem {
        let text = include_str!("../../tests/problems/robot_panda_sphere_cage.json");
        robot_problem_in_dir(&ProblemFile::from_json_str(text).unwrap(), None).unwrap()
    }

    #[test]
    fn the_recheck_agrees_with_the_finer_rule_and_stops_at_the_time_limit() {
        let problem = cage();
        let finer = finer_problem(&problem, 10).unwrap();
        let mut rrt: RrtConnect = RrtConnect::new(RrtConnectParams::default());
        let s = rrt.replan(&problem, &TimeLimit::seconds(5.0)).unwrap();
        assert!(s.is_exact());
        let expected = if s.path.check(&finer).is_ok() {
            Recheck::Passed
        } else {
            Recheck::Failed
        };
        let long = Duration::from_secs(60);
        assert_eq!(recheck(&s.path, &finer, Instant::now(), long), expected);
        // No time at all: the watch fires after its first stride of state checks, far fewer
        // than the re-check of a whole path at 10x the resolution needs.
        let none = Duration::ZERO;
        assert_eq!(
            recheck(&s.path, &finer, Instant::now(), none),
            Recheck::OutOfTime
        );
    }

    #[test]
    fn a_zero_factor_is_refused() {
        let e = finer_problem(&cage(), 0).unwrap_err().to_string();
        assert!(e.contains("factor"), "{e}");
    }

    #[test]
    fn certified_paths_pass_the_finer_rule() {
        let problem = cage();
        let finer = finer_problem(&problem, 10).unwrap();
        for seed in 0..3 {
            let mut rrt: RrtConnect = RrtConnect::new(RrtConnectParams {
                seed,
                ..Default::default()
            });
            let c = solve_certified(&mut rrt, &problem, Duration::from_secs(5), 10).unwrap();
            assert!(c.solution.is_exact() && c.certified, "seed {seed}");
            c.solution.path.check(&finer).unwrap();
        }
    }
}
