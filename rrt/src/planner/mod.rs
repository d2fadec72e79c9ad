//! Planners and what they return.

mod busy;
mod parallel;
mod placement;
mod pool;
mod rrt_connect;

use std::time::Duration;

pub use parallel::{ParallelParams, ParallelRrtConnect, Race};
pub use rrt_connect::{RrtConnect, RrtConnectParams};

use crate::constraint::Constraint;
use crate::error::Result;
use crate::motion::{CheckStats, MotionValidator};
use crate::path::Path;
use crate::problem::Problem;
use crate::space::StateSpace;
use crate::termination::Termination;
use crate::validity::ValidityChecker;

/// Whether a solve reached the goal.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// The path runs from the start to the goal exactly.
    Exact,
    /// The budget ran out; the path runs from the start to the explored state closest to the
    /// goal (OMPL's approximate solution). Not an error: a result.
    Approximate,
}

/// The work a solve did.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct PlanStats {
    /// Planner iterations (samples drawn).
    pub iterations: u64,
    /// States in the tree rooted at the start.
    pub start_tree_size: usize,
    /// States in the tree rooted at the goal.
    pub goal_tree_size: usize,
    /// Validity and motion checks.
    #[serde(flatten)]
    pub checks: CheckStats,
    /// Distance from the returned path's last state to the goal (0 for an exact solution).
    pub goal_distance: f64,
    /// Wall-clock time of the solve.
    #[serde(serialize_with = "secs")]
    pub time: Duration,
}

fn secs<S: serde::Serializer>(d: &Duration, s: S) -> std::result::Result<S::Ok, S::Error> {
    s.serialize_f64(d.as_secs_f64())
}

/// What a planner returns.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// Exact or approximate.
    pub status: Status,
    /// The path (see [`Status`] for where it ends).
    pub path: Path,
    /// The work done.
    pub stats: PlanStats,
}

impl Solution {
    /// Whether the path reaches the goal.
    pub fn is_exact(&self) -> bool {
        self.status == Status::Exact
    }
}

/// A motion planner (OMPL's `Planner`): solves problems within a budget.
///
/// Contract (checked by [`check::planner`](crate::check::planner)): every solve starts new trees
/// from the problem and continues the planner's random stream; [`clear`](Planner::clear) resets
/// the stream to the seed, so solve–clear–solve repeats the first path exactly.
pub trait Planner {
    /// Plans from the problem's start to its goal until a path is found or `stop` says so.
    ///
    /// # Errors
    /// [`PlanError::InvalidParameter`](crate::PlanError::InvalidParameter) for planner settings
    /// that do not fit the problem (e.g. a non-positive range). Running out of budget is not an
    /// error: it returns [`Status::Approximate`].
    fn solve<S, V, C, M, T>(&mut self, problem: &Problem<S, V, C, M>, stop: T) -> Result<Solution>
    where
        S: StateSpace,
        V: ValidityChecker,
        C: Constraint,
        M: MotionValidator<S>,
        T: Termination;

    /// Forgets all trees and rewinds the random stream to the seed.
    fn clear(&mut self);
}

/// One call for either planner, for callers that are handed "a planner" (the splicer re-plans
/// each cut segment with whichever it is given).
///
/// [`Planner`] cannot be that call: [`ParallelRrtConnect`] shares the problem between threads
/// and clones the termination rule into each, so it needs `Sync` problems and `Clone + Send`
/// rules, and adding those bounds to [`Planner`] would shut out every single-threaded caller
/// with a checker that is not `Sync` (one counting calls in a `Cell`). This trait has the
/// parallel planner's bounds, [`RrtConnect`] implements it by its plain solve, and [`Planner`]
/// keeps its looser ones. Its methods are generic (one monomorphised solve per problem type, as
/// in [`Planner`]), so callers are generic over `P: Replanner` rather than holding a
/// `dyn Replanner`.
///
/// Same contract as [`Planner`]: each call starts new trees and continues the random stream,
/// and [`set_seed`](Replanner::set_seed) rewinds it, so a sequence of calls after the same seed
/// repeats its paths exactly.
pub trait Replanner {
    /// Plans from the problem's start to its goal until a path is found or `stop` says so.
    /// `stop` is borrowed, so one rule (a [`CancelFlag`](crate::CancelFlag), say) can serve many
    /// calls.
    ///
    /// # Errors
    /// As [`Planner::solve`]; running out of budget returns [`Status::Approximate`].
    fn replan<S, V, C, M, T>(
        &mut self,
        problem: &Problem<S, V, C, M>,
        stop: &T,
    ) -> Result<Solution>
    where
        S: StateSpace + Sync,
        V: ValidityChecker + Sync,
        C: Constraint + Sync,
        M: MotionValidator<S> + Sync,
        T: Termination + Clone + Send;

    /// Sets the seed and rewinds the random stream (every worker's, for the parallel planner);
    /// the trees are rebuilt by the next call anyway.
    fn set_seed(&mut self, seed: u64);
}
