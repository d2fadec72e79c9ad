//! The crate's one error type.
//!
//! Only bad input is an error. A planner that runs out of budget returns a
//! [`Solution`](crate::Solution) whose status is
//! [`Status::Approximate`](crate::Status::Approximate), as OMPL's `PlannerStatus` keeps "no exact
//! path yet" apart from "the request was wrong".

/// Which end of a planning query a diagnostic is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Endpoint {
    /// The start state.
    Start,
    /// The goal state.
    Goal,
}

impl std::fmt::Display for Endpoint {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Endpoint::Start => "start",
            Endpoint::Goal => "goal",
        })
    }
}

/// What a validity checker can say about why a state is invalid (see
/// [`ValidityChecker::contact`](crate::ValidityChecker::contact)).
///
/// Indices rather than names keep `rrt` robot-agnostic: a robot checker reports the link index in
/// `body`, a C-space checker leaves it `None`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Contact {
    /// The moving body (for a robot: the link) that touches something, if known.
    pub body: Option<usize>,
    /// The obstacle it touches, if known (`None` with a `body`: self-collision).
    pub obstacle: Option<usize>,
}

impl std::fmt::Display for Contact {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match (self.body, self.obstacle) {
            (Some(b), Some(o)) => write!(f, "body {b} touches obstacle {o}"),
            (Some(b), None) => write!(f, "body {b} is in self-collision"),
            (None, Some(o)) => write!(f, "inside obstacle {o}"),
            (None, None) => f.write_str("in collision"),
        }
    }
}

/// Why a start or goal state was refused.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StateDefect {
    /// A coordinate lies outside the state space's bounds.
    OutOfBounds {
        /// The coordinate's index.
        index: usize,
        /// Its value.
        value: f64,
        /// The lower bound of that coordinate.
        lower: f64,
        /// The upper bound of that coordinate.
        upper: f64,
    },
    /// The validity checker rejected the state, with its explanation if it gave one.
    Invalid {
        /// What touches what, when the checker can tell.
        contact: Option<Contact>,
    },
    /// The constraint is not satisfied at the state.
    ViolatesConstraint,
}

impl std::fmt::Display for StateDefect {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            StateDefect::OutOfBounds {
                index,
                value,
                lower,
                upper,
            } => {
                write!(
                    f,
                    "coordinate {index} = {value} is outside [{lower}, {upper}]"
                )
            }
            StateDefect::Invalid { contact: Some(c) } => write!(f, "it is invalid: {c}"),
            StateDefect::Invalid { contact: None } => {
                f.write_str("the validity checker rejects it")
            }
            StateDefect::ViolatesConstraint => f.write_str("it violates the constraint"),
        }
    }
}

/// Everything that can be wrong with a planning request or a problem file.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PlanError {
    /// A vector has the wrong length.
    #[error("{what} has {got} coordinates, expected {expected}")]
    DimensionMismatch {
        /// Which vector (e.g. "start", "bounds.upper", "obstacle centre").
        what: &'static str,
        /// The space's dimension.
        expected: usize,
        /// The length found.
        got: usize,
    },
    /// A number is NaN or infinite.
    #[error("{what}[{index}] is not finite")]
    NonFinite {
        /// Which vector.
        what: &'static str,
        /// The offending coordinate (or list entry).
        index: usize,
    },
    /// A bound interval is empty or inverted (`lower >= upper`).
    #[error("bounds of coordinate {index} are empty or inverted: [{lower}, {upper}]")]
    InvalidBounds {
        /// The coordinate.
        index: usize,
        /// Its lower bound.
        lower: f64,
        /// Its upper bound.
        upper: f64,
    },
    /// The bounds are finite but so far apart that the space's extent ‖upper − lower‖
    /// overflows, and with it every distance and the motion-check step derived from it.
    #[error(
        "the bounds span too much: the extent ‖upper − lower‖ is not finite (coordinate {index} \
         spans [{lower}, {upper}]); rescale the problem so that the bounds are well below 1e150"
    )]
    ExtentNotFinite {
        /// The coordinate with the widest span.
        index: usize,
        /// Its lower bound.
        lower: f64,
        /// Its upper bound.
        upper: f64,
    },
    /// The state space has no coordinates.
    #[error("the state space has dimension 0")]
    ZeroDimension,
    /// A parameter is out of its range (a zero or negative range, resolution, weight...).
    #[error("parameter `{name}` = {value} is invalid: {reason}")]
    InvalidParameter {
        /// The parameter's name.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What it must satisfy.
        reason: &'static str,
    },
    /// The start state is unusable.
    #[error("the start state is invalid: {defect}")]
    InvalidStart {
        /// Why.
        defect: StateDefect,
    },
    /// The goal state is unusable.
    #[error("the goal state is invalid: {defect}")]
    InvalidGoal {
        /// Why.
        defect: StateDefect,
    },
    /// A problem file is not valid JSON or does not match the format.
    #[error("problem file: {message} (line {line}, column {column})")]
    Parse {
        /// 1-based line of the error (0 if unknown).
        line: usize,
        /// 1-based column of the error (0 if unknown).
        column: usize,
        /// The parser's description.
        message: String,
    },
    /// A problem file names a format or version this crate does not read.
    #[error("unsupported problem format `{format}` version {version}")]
    UnsupportedFormat {
        /// The `format` field.
        format: String,
        /// The `format_version` field.
        version: u32,
    },
    /// An obstacle's radius is negative or not finite.
    #[error("obstacle {index} has an invalid radius {radius}")]
    InvalidRadius {
        /// The obstacle's index in the file.
        index: usize,
        /// Its radius.
        radius: f64,
    },
    /// The operation needs a C-space problem but got a robot problem.
    #[error("`{name}` is a robot problem; robot problems need the hybrid crate")]
    RobotProblem {
        /// The problem's name.
        name: String,
    },
}

impl PlanError {
    /// The error for an invalid endpoint.
    pub(crate) fn endpoint(which: Endpoint, defect: StateDefect) -> Self {
        match which {
            Endpoint::Start => PlanError::InvalidStart { defect },
            Endpoint::Goal => PlanError::InvalidGoal { defect },
        }
    }
}

/// The crate's result type.
pub type Result<T, E = PlanError> = std::result::Result<T, E>;
