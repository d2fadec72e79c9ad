//! Robot planning problems: the shared `rrtc-bench-problem` files of `kind: "robot"`, checked
//! with the body and joint limits the file names ([`robot_body`]).
//!
//! For the shared Panda files that is VAMP's 59-sphere Panda with VAMP's limits, so "solved"
//! means valid under the file's own rule. The state space is the file's bounds intersected with
//! those joint limits. The obstacles are the file's spheres and its `scene`
//! ([`problem_obstacles`]). Every body is checked by the vectorised
//! [`SphereCollision`] with the rake ([`Checking::Auto`]; a body of spheres exactly in the
//! lanes, any other through its shapes' sphere covers with the scalar checker deciding near
//! contact), unless its covers need more than `MAX_SHAPES` spheres: then by the scalar checker.
//!
//! [`SphereCollision`]: splice_kinematics::spheres::SphereCollision

use std::path::Path;

use nalgebra::Isometry3;
use splice_kinematics::collision::{ArmCollision, Obstacle};
use splice_kinematics::{KinError, Kinematics, Primitive, Scene};
use splice_rrt::{
    DiscreteMotionValidator, Problem, ProblemFile, RealVectorSpace, StateSpace, Unconstrained,
};

use super::body::robot_body;
use super::checker::ArmChecker;
use super::motion::RobotMotion;
use super::spec::RobotSpec;
use crate::defaults;
use crate::error::{HybridError, Result};

/// A robot problem ready for any `rrt` planner.
pub type RobotProblem = Problem<RealVectorSpace, ArmChecker, Unconstrained, RobotMotion>;

/// Which checker a robot problem is built with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Checking {
    /// The vectorised sphere checker and the rake ([`ArmChecker::auto`]: exact for any body,
    /// through sphere covers where a shape is not a sphere), else the scalar checker.
    #[default]
    Auto,
    /// The scalar checker state by state (the baseline the vectorised one is measured
    /// against).
    Scalar,
}

/// The obstacles of a robot problem file: its `obstacles` spheres (named `sphere0`, `sphere1`,
/// …), then the obstacles of its `scene` (boxes, cylinders, spheres and capsules with their
/// poses, under their own names; the MotionBenchMaker files have only these), then the scene's
/// table if it has one.
///
/// # Errors
/// [`HybridError::RobotSection`] naming the problem when `scene` is not a scene (a missing
/// field, an unknown shape); [`HybridError::Kinematics`] with [`KinError::InvalidScene`]
/// naming the obstacle and field for a value that does not validate.
pub fn problem_obstacles(file: &ProblemFile) -> Result<Vec<Obstacle>> {
    let mut obstacles: Vec<Obstacle> = file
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
    if let Some(raw) = &file.scene {
        let scene: Scene =
            serde_json::from_value(raw.clone()).map_err(|e| HybridError::RobotSection {
                name: file.name.clone(),
                message: format!("scene: {e}"),
            })?;
        obstacles.extend(
            scene
                .collision_obstacles()
                .map_err(|e| HybridError::Kinematics(KinError::InvalidScene(e)))?,
        );
    }
    Ok(obstacles)
}

/// Builds the planning problem of a robot problem file; a URDF the file names by a relative
/// path cannot be resolved (use [`robot_problem_in_dir`]).
///
/// # Errors
/// As [`robot_problem_in_dir`].
pub fn robot_problem(file: &ProblemFile) -> Result<RobotProblem> {
    robot_problem_in_dir(file, None)
}

/// Builds the planning problem of a robot problem file read from directory `dir` (where
/// relative URDF paths of `robot.model` are looked up).
///
/// # Errors
/// Everything [`RobotSpec::from_problem`] and [`robot_body`] report;
/// [`HybridError::DimensionMismatch`] when the file's dimension or `robot.dof` is not the
/// body's dof; [`HybridError::EndpointOutOfLimits`] naming the joint, value and limits;
/// [`HybridError::EndpointInCollision`] naming the parts that touch at the start or goal;
/// [`HybridError::Plan`] for bounds that do not overlap the joint limits.
pub fn robot_problem_in_dir(file: &ProblemFile, dir: Option<&Path>) -> Result<RobotProblem> {
    robot_problem_checked(file, dir, Checking::Auto)
}

/// [`robot_problem_in_dir`] with the checker chosen by `checking`. Both checkers accept the
/// same states and edges; only the speed differs.
///
/// # Errors
/// As [`robot_problem_in_dir`].
pub fn robot_problem_checked(
    file: &ProblemFile,
    dir: Option<&Path>,
    checking: Checking,
) -> Result<RobotProblem> {
    let spec = RobotSpec::from_problem(file)?;
    let robot = robot_body(&spec, dir)?;
    let dof = robot.chain.dof();
    for (what, got) in [
        ("problem dimension (robot dof)", file.dimension),
        ("robot.dof", spec.dof),
    ] {
        if got != dof {
            return Err(HybridError::DimensionMismatch {
                what,
                expected: dof,
                got,
            });
        }
    }
    let obstacles = problem_obstacles(file)?;
    let checker = match checking {
        Checking::Auto => ArmChecker::auto(&robot, &obstacles, &[])?,
        Checking::Scalar => ArmChecker::new(ArmCollision::new(&robot, &obstacles, &[])?),
    };
    for (endpoint, q) in [("start", &file.start), ("goal", &file.goal)] {
        match robot.chain.check_limits(q) {
            Err(KinError::OutOfLimits {
                joint,
                value,
                lo,
                hi,
            }) => {
                return Err(HybridError::EndpointOutOfLimits {
                    endpoint,
                    joint,
                    name: robot
                        .chain
                        .joint_names()
                        .get(joint)
                        .cloned()
                        .unwrap_or_default(),
                    value,
                    lo,
                    hi,
                });
            }
            Err(e) => return Err(e.into()),
            Ok(()) => {}
        }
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
    let discrete =
        DiscreteMotionValidator::with_max_step(file.resolution * file.space()?.maximum_extent())?;
    let motion = checker.motion_rule(discrete);
    Ok(
        Problem::new(space, checker, file.start.clone(), file.goal.clone())?
            .with_motion_validator(motion)
            .with_range_fraction(defaults::ROBOT_RANGE_AS_EXTENT_FRACTION)?,
    )
}
