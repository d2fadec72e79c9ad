//! Why a skill cannot be learned, stored, loaded or reproduced.

use crate::error::{DemoError, ReproduceError};

/// Errors of [`crate::skill`]. Each names the demonstration, channel, frame or file concerned.
#[non_exhaustive]
#[derive(Debug, thiserror::Error)]
pub enum SkillError {
    /// The demonstrations could not be prepared (validated, aligned, resampled).
    #[error(transparent)]
    Demo(#[from] DemoError),
    /// The robot's joint count differs from the demonstrations' channel count.
    #[error("robot `{robot}` has {dof} joints, the demonstrations have {channels} channels")]
    RobotDof {
        /// The robot.
        robot: String,
        /// Its joints.
        dof: usize,
        /// The demonstrations' channels.
        channels: usize,
    },
    /// An object's position has the wrong dimension for a frame.
    #[error(
        "demonstration `{demo}`, object `{object}`: {got}-D position, frames here are {expected}-D"
    )]
    ObjectDimension {
        /// The demonstration.
        demo: String,
        /// The object.
        object: String,
        /// The frames' dimension (3 with a robot, the channel count without).
        expected: usize,
        /// The object's.
        got: usize,
    },
    /// An object's orientation is invalid (or given for a non-3-D frame).
    #[error("demonstration `{demo}`, object `{object}`: {reason}")]
    BadObject {
        /// The demonstration.
        demo: String,
        /// The object.
        object: String,
        /// Why.
        reason: String,
    },
    /// Forward kinematics of a recorded configuration failed.
    #[error("demonstration `{demo}`, step {step}: kinematics: {source}")]
    Kinematics {
        /// The demonstration.
        demo: String,
        /// The step on the resampled grid.
        step: usize,
        /// The reason.
        source: splice_kinematics::KinError,
    },
    /// A GP fit or prediction failed.
    #[error("frame `{frame}`, channel `{channel}`: GP: {source}")]
    Fit {
        /// `"joint"` or the object.
        frame: String,
        /// The channel's name.
        channel: String,
        /// The reason.
        source: Box<splice_hetero_gp::HeteroError>,
    },
    /// A fit failed before any channel was fitted (shared data checks).
    #[error("GP fit: {0}")]
    FitSetup(Box<splice_hetero_gp::HeteroError>),
    /// A configuration value makes no sense.
    #[error("skill configuration: {name} = {value}: {reason}")]
    Config {
        /// The field.
        name: &'static str,
        /// Its value.
        value: f64,
        /// Why.
        reason: &'static str,
    },
    /// The learned numbers do not form a valid step model, or reproduction failed.
    #[error(transparent)]
    Reproduce(#[from] ReproduceError),
    /// A robot skill was reproduced without a robot.
    #[error("skill learned on robot `{robot}` needs a kinematic chain to reproduce")]
    NeedsRobot {
        /// The skill's robot.
        robot: String,
    },
    /// A robot-free skill was given a robot, or a robot skill a chain of another dof.
    #[error("skill for robot `{robot}` with {expected} joints got a chain with {got} joints")]
    WrongRobot {
        /// The skill's robot (`none` for robot-free).
        robot: String,
        /// The skill's joint count (0 for robot-free).
        expected: usize,
        /// The chain's.
        got: usize,
    },
    /// A skill file could not be read or written.
    #[error("skill file `{path}`: {source}")]
    Io {
        /// The file.
        path: String,
        /// The reason.
        source: std::io::Error,
    },
    /// A skill file is not valid JSON of the skill format (truncated, wrong field types).
    #[error("skill file: {0}")]
    Json(#[from] serde_json::Error),
    /// The `format` field is not `splice-skill`.
    #[error("not a skill file: format `{found}`, expected `splice-skill`")]
    Format {
        /// The format found.
        found: String,
    },
    /// The version is not one this crate reads.
    #[error("skill file version {found}, this build reads versions 1 to {supported}")]
    Version {
        /// The version found.
        found: u64,
        /// The newest version supported.
        supported: u32,
    },
    /// The file's numbers are inconsistent (lengths of channel lists and estimates).
    #[error("skill file: {0}")]
    Inconsistent(String),
}

/// Result of the skill functions.
pub(crate) type Result<T, E = SkillError> = std::result::Result<T, E>;
