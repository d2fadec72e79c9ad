//! Robot planning problems: the shared `rrtc-bench-problem` files of `kind: "robot"`, solved
//! with a built-in robot's own link geometry.
//!
//! The files' validity rule is VAMP's 59-sphere Panda; ours is the `kinematics` crate's link
//! capsules against the same workspace spheres, so the scene is the same and the body slightly
//! different (the problems README says so too). The state space is the file's bounds
//! intersected with the robot's own joint limits.

use nalgebra::Isometry3;
use splice_kinematics::collision::{ArmCollision, Obstacle};
use splice_kinematics::{Kinematics, Primitive, Robot};
use splice_rrt::{
    DiscreteMotionValidator, Problem, ProblemFile, ProblemKind, RealVectorSpace, StateSpace,
};

use crate::arm_checker::ArmChecker;
use crate::error::{HybridError, Result};

/// A robot problem ready for any `rrt` planner.
pub type RobotProblem = Problem<RealVectorSpace, ArmChecker>;

/// Builds the planning problem of a robot problem file.
///
/// # Errors
/// [`HybridError::NotARobotProblem`]; [`HybridError::Kinematics`] for an unknown robot name;
/// [`HybridError::DimensionMismatch`] when the file's dimension is not the robot's dof;
/// [`HybridError::EndpointInCollision`] naming the parts that touch at the start or goal;
/// [`HybridError::Plan`] for bounds that do not overlap the joint limits.
pub fn robot_problem(file: &ProblemFile) -> Result<RobotProblem> {
    let spec = match (&file.kind, &file.robot) {
        (ProblemKind::Robot, Some(spec)) => spec,
        _ => {
            return Err(HybridError::NotARobotProblem {
                name: file.name.clone(),
            });
        }
    };
    let robot = Robot::builtin(&spec.name)?;
    let dof = robot.chain.dof();
    if file.dimension != dof {
        return Err(HybridError::DimensionMismatch {
            what: "problem dimension (robot dof)",
            expected: dof,
            got: file.dimension,
        });
    }
    let obstacles: Vec<Obstacle> = file
        .obstacles
        .iter()
        .enumerate()
        .map(|(i, o)| {
            Obstacle::new(
                &format!("sphere{i}"),
                Primitive::Sphere { radius: o.radius },
                Isometry3::translation(o.center[0], o.center[1], o.center[2]),
            )
        })
        .collect();
    let checker = ArmChecker::new(ArmCollision::new(&robot, &obstacles, &[])?, &obstacles);
    for (endpoint, q) in [("start", &file.start), ("goal", &file.goal)] {
        if let Some(contact) = checker.explain(q) {
            return Err(HybridError::EndpointInCollision { endpoint, contact });
        }
    }
    let limits = robot.chain.limits();
    let lower: Vec<f64> = file
        .bounds
        .lower
        .iter()
        .zip(limits)
        .map(|(b, l)| b.max(l.lo))
        .collect();
    let upper: Vec<f64> = file
        .bounds
        .upper
        .iter()
        .zip(limits)
        .map(|(b, l)| b.min(l.hi))
        .collect();
    let space = RealVectorSpace::new(lower, upper)?;
    // The file's motion rule: max step = resolution × the extent of *its* bounds.
    let motion =
        DiscreteMotionValidator::with_max_step(file.resolution * file.space()?.maximum_extent())?;
    Ok(
        Problem::new(space, checker, file.start.clone(), file.goal.clone())?
            .with_motion_validator(motion),
    )
}
