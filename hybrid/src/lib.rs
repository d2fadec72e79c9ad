#![doc = include_str!("../README.md")]
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

pub mod arm_checker;
pub mod error;
pub mod robot_body;
pub mod robot_problem;
pub mod subspace;
pub mod upright;

pub use arm_checker::ArmChecker;
pub use error::{HybridError, Result};
pub use robot_body::{BodySource, body_source, robot_body};
pub use robot_problem::{RobotProblem, robot_problem, robot_problem_in_dir};
pub use subspace::{AffineSubspace, SubspaceChecker};
pub use upright::{TiltFunction, Upright, upright_constraint};
