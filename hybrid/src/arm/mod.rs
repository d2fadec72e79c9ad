//! Robot planning glue: where `rrt`'s planners meet `kinematics`' robots.
//!
//! One job: turn a robot, a scene and a constraint into a planning problem. [`ArmChecker`] is
//! the validity checker (joint limits, every link against every obstacle, attached objects),
//! [`upright_constraint`] keeps the tool's pitch and roll for any chain, [`AffineSubspace`] plans
//! the Katana's upright motions exactly, and [`robot_problem`] reads the shared robot problem
//! files ([`RobotSpec`], the robot half of the format that `rrt` keeps as raw JSON) with the body
//! they name ([`robot_body`]). The splicer builds on these; `splice plan`
//! uses only this module.

pub mod body;
pub mod certify;
pub mod checker;
pub mod motion;
pub mod problem;
pub mod spec;
pub mod subspace;
pub mod upright;

pub use body::{BodySource, body_source, robot_body};
pub use certify::{Certified, finer_problem, solve_certified};
pub use checker::ArmChecker;
pub use motion::RobotMotion;
pub use problem::{
    Checking, RobotProblem, problem_obstacles, robot_problem, robot_problem_checked,
    robot_problem_in_dir,
};
pub use spec::{FkReference, RobotSpec};
pub use subspace::{AffineSubspace, SubspaceChecker};
pub use upright::{TiltFunction, Upright, upright_constraint};
