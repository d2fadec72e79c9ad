#![doc = include_str!("../README.md")]
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

pub mod batch;
pub mod check;
pub mod constraint;
pub mod cspace;
pub mod defaults;
pub mod error;
pub mod format;
pub mod generate;
pub mod motion;
pub mod nn;
pub mod path;
pub mod planner;
pub mod problem;
pub mod rake;
mod rng;
pub mod simplify;
pub mod space;
pub mod termination;
pub mod validity;

pub use batch::{BATCH_LANES, StateBatch};
pub use constraint::{
    Constraint, EqualityFunction, NewtonProjection, ProjectionParams, Unconstrained,
};
pub use cspace::SphereWorld;
pub use error::{Contact, Endpoint, PlanError, Result, StateDefect};
pub use format::{ProblemFile, ProblemKind};
pub use motion::{CheckStats, DiscreteMotionValidator, FirstPass, MotionValidator};
pub use nn::{KdTree, LinearScan, NearestNeighbors, SoaScan};
pub use path::{Path, PathDefect, PathError};
pub use planner::{
    ParallelParams, ParallelRrtConnect, PlanStats, Planner, Race, Replanner, RrtConnect,
    RrtConnectParams, Solution, Status,
};
pub use problem::{ConstrainedChecker, Problem};
pub use rake::RakeMotionValidator;

pub use simplify::{Simplifier, SimplifyParams, SimplifyReport};
pub use space::{RealVectorSpace, StateSpace};
pub use termination::{CancelFlag, IterationLimit, Termination, TerminationExt, TimeLimit, Watch};
pub use validity::{AlwaysValid, ValidityChecker};
