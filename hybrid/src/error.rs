//! The crate's one error type.

use splice_kinematics::KinError;
use splice_rrt::PlanError;

/// What went wrong in the hybrid layer. Bad input only: a planner that finds no path within its
/// budget is a result, not an error.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum HybridError {
    /// The robot model or a configuration was refused by `kinematics`.
    #[error(transparent)]
    Kinematics(#[from] KinError),
    /// The planning layer refused the request.
    #[error(transparent)]
    Plan(#[from] PlanError),
    /// A vector has the wrong length.
    #[error("{what}: expected {expected} values, got {got}")]
    DimensionMismatch {
        /// Which vector.
        what: &'static str,
        /// The length it must have.
        expected: usize,
        /// The length it had.
        got: usize,
    },
    /// A parameter is out of its range.
    #[error("parameter `{name}` = {value} is invalid: {reason}")]
    InvalidParameter {
        /// Which parameter.
        name: &'static str,
        /// Its value.
        value: f64,
        /// Why.
        reason: &'static str,
    },
    /// The policy cannot be classified (no steps, mismatched channels, a bad variance).
    #[error("classifying step {step}, channel {channel}: {reason}")]
    Classify {
        /// The step.
        step: usize,
        /// The channel.
        channel: usize,
        /// What is wrong.
        reason: String,
    },
    /// A scenario cannot be built as asked.
    #[error("scenario: {reason}")]
    Scenario {
        /// Why.
        reason: String,
    },
    /// A planning problem file is not a robot problem, or names no robot.
    #[error("problem `{name}` is not a robot problem with a `robot` section")]
    NotARobotProblem {
        /// The problem's name.
        name: String,
    },
    /// A robot problem's `robot` or `fk_reference` section lacks a field of the format or has
    /// one of the wrong type.
    #[error("problem `{name}`: the robot section cannot be read: {message}")]
    RobotSection {
        /// The problem's name.
        name: String,
        /// What serde found wrong.
        message: String,
    },
    /// The reference configuration of an orientation constraint cannot be used.
    #[error("upright constraint: {reason}")]
    Upright {
        /// Why.
        reason: &'static str,
    },
    /// A start or goal configuration is outside the joint limits of the problem's robot.
    #[error(
        "the {endpoint} configuration is outside the joint limits: joint {joint} (`{name}`) = {value}, limits [{lo}, {hi}]"
    )]
    EndpointOutOfLimits {
        /// `"start"` or `"goal"`.
        endpoint: &'static str,
        /// Index of the joint.
        joint: usize,
        /// Its name.
        name: String,
        /// The value.
        value: f64,
        /// Lower limit.
        lo: f64,
        /// Upper limit.
        hi: f64,
    },
    /// The robot body a problem names cannot be found or loaded (never replaced by another).
    #[error("the robot body `{model}` the problem names cannot be loaded: {reason}")]
    BodyUnavailable {
        /// The URDF path or model.
        model: String,
        /// Why.
        reason: String,
    },
    /// The body found does not have the number of collision spheres the problem states.
    #[error(
        "the problem's robot has {expected} collision spheres (`robot.n_spheres`), but the body `{robot}` it resolves to has {got} shapes; name its URDF in `robot.model`"
    )]
    BodyMismatch {
        /// The body's name.
        robot: String,
        /// `robot.n_spheres`.
        expected: usize,
        /// Shapes of the body.
        got: usize,
    },
    /// A start or goal configuration is in collision; names the parts that touch.
    #[error("the {endpoint} configuration is in collision: {contact}")]
    EndpointInCollision {
        /// `"start"` or `"goal"`.
        endpoint: &'static str,
        /// What touches what, with names.
        contact: String,
    },
}

impl HybridError {
    /// Whether the problem's start or goal is invalid under its body (out of the joint limits
    /// or in collision): then no path exists, which is the problem's answer rather than a
    /// failure to read it, and a benchmark counts it apart.
    pub fn is_invalid_endpoint(&self) -> bool {
        matches!(
            self,
            Self::EndpointInCollision { .. } | Self::EndpointOutOfLimits { .. }
        )
    }
}

/// `Result` with [`HybridError`].
pub type Result<T, E = HybridError> = std::result::Result<T, E>;
