//! Error types: [`KinError`] for kinematics, URDF and collision, [`IkError`] for inverse kinematics.

/// Everything that can go wrong when building a chain or evaluating it.
///
/// Variants name the offending joint, link, element or index, so the caller can report it.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum KinError {
    /// The configuration has the wrong number of joint values.
    #[error("expected {expected} joint values, got {got}")]
    DofMismatch {
        /// Degrees of freedom of the chain.
        expected: usize,
        /// Length of the given configuration.
        got: usize,
    },
    /// A joint value (or another input number) is NaN or infinite.
    #[error("joint value {index} is not finite ({value})")]
    NonFinite {
        /// Index of the joint value.
        index: usize,
        /// The value itself.
        value: f64,
    },
    /// An entry of a matrix or vector operand is NaN or infinite.
    #[error("{what}: entry {index} is not finite ({value})")]
    NonFiniteInput {
        /// Which operand.
        what: &'static str,
        /// Index of the entry (column-major for matrices).
        index: usize,
        /// The value itself.
        value: f64,
    },
    /// A joint value lies outside the joint's limits (only reported when limits are enforced).
    #[error("joint {joint} value {value} is outside its limits [{lo}, {hi}]")]
    OutOfLimits {
        /// Index of the joint.
        joint: usize,
        /// The value itself.
        value: f64,
        /// Lower limit.
        lo: f64,
        /// Upper limit.
        hi: f64,
    },
    /// A caller-provided buffer has the wrong size.
    #[error("buffer `{what}` must have length {expected}, got {got}")]
    BufferSize {
        /// Which buffer.
        what: &'static str,
        /// Required length.
        expected: usize,
        /// Given length.
        got: usize,
    },
    /// A model parameter is invalid (non-finite, negative size, zero axis, bad limits...).
    #[error("invalid {what} at index {index}: {reason}")]
    InvalidModel {
        /// What was being built ("joint axis", "limit", "shape radius"...).
        what: &'static str,
        /// Index of the joint, link or shape.
        index: usize,
        /// Why it is invalid.
        reason: &'static str,
    },
    /// The chain has more joints than the fixed-size buffers of the fast paths allow.
    #[error("chain has {dof} joints; at most {max} are supported")]
    TooManyJoints {
        /// Requested number of joints.
        dof: usize,
        /// [`crate::defaults::MAX_DOF`].
        max: usize,
    },
    /// The robot name is not one of the built-in robots.
    #[error("unknown robot `{name}` (built-in robots: katana, panda, panda_spherized)")]
    UnknownRobot {
        /// The name that was asked for.
        name: String,
    },
    /// A matrix that must be symmetric positive definite is not.
    #[error("{what} is not symmetric positive definite")]
    NotPositiveDefinite {
        /// Which matrix.
        what: &'static str,
    },
    /// Two matrices or vectors have incompatible shapes.
    #[error("{what}: expected {expected}, got {got}")]
    ShapeMismatch {
        /// Which operand.
        what: &'static str,
        /// Required size.
        expected: usize,
        /// Given size.
        got: usize,
    },
    /// [`crate::check::jacobian_matches_fd`]: an analytic entry differs from finite differences.
    #[error("Jacobian entry ({row}, {col}) is {analytic}, finite differences give {numeric}")]
    JacobianMismatch {
        /// Row (0–2 linear, 3–5 angular).
        row: usize,
        /// Column (joint).
        col: usize,
        /// Analytic value.
        analytic: f64,
        /// Central finite-difference value.
        numeric: f64,
    },
    /// A file could not be read.
    #[error("cannot read {path}: {kind}")]
    Io {
        /// The path.
        path: String,
        /// What the operating system said.
        kind: std::io::ErrorKind,
    },
    /// The URDF text is not well-formed XML.
    #[error("URDF is not well-formed XML: {source}")]
    UrdfXml {
        /// The XML parser's error (it carries the position).
        #[source]
        source: roxmltree::Error,
    },
    /// A required element or attribute is missing.
    #[error("URDF element {element}: missing {missing}")]
    UrdfMissing {
        /// Path of the element, e.g. `joint[panda_joint3]/origin`.
        element: String,
        /// The missing child element or attribute.
        missing: &'static str,
    },
    /// An attribute has a value that cannot be used.
    #[error("URDF element {element}: attribute `{attribute}` has bad value `{value}`")]
    UrdfBadValue {
        /// Path of the element.
        element: String,
        /// The attribute.
        attribute: &'static str,
        /// The value found.
        value: String,
    },
    /// A joint type this crate does not handle (floating, planar).
    #[error("URDF joint {joint}: unsupported type `{kind}`")]
    UrdfUnsupportedJoint {
        /// Joint name.
        joint: String,
        /// The type attribute.
        kind: String,
    },
    /// A joint names a link that does not exist.
    #[error("URDF joint {joint}: unknown link `{link}`")]
    UrdfUnknownLink {
        /// Joint name.
        joint: String,
        /// The missing link.
        link: String,
    },
    /// The joint tree has no single root or contains a link with two parents.
    #[error("URDF tree is not a tree rooted at one link (problem at link `{link}`)")]
    UrdfNotATree {
        /// The link where the problem shows.
        link: String,
    },
    /// Two branches of the tree hold movable joints (two arms, two sliding fingers) and no tip
    /// link was chosen. Branches through fixed joints alone leave the chain unambiguous.
    #[error("URDF tree has movable joints on two branches; choose a tip link among {leaves:?}")]
    UrdfAmbiguousTip {
        /// The leaf links.
        leaves: Vec<String>,
    },
    /// Two links or two joints carry the same name.
    #[error("URDF has two {kind}s named `{name}`; names must be unique")]
    UrdfDuplicate {
        /// `"link"` or `"joint"`.
        kind: &'static str,
        /// The repeated name.
        name: String,
    },
    /// A value for a joint off the chain ([`crate::urdf::UrdfOptions::branch_joint_values`])
    /// cannot be used.
    #[error("URDF joint `{joint}`: cannot hold it at the given value: {reason}")]
    UrdfBranchJoint {
        /// Joint name.
        joint: String,
        /// Why.
        reason: &'static str,
    },
    /// The tip link does not hang below the base link.
    #[error(
        "URDF link `{tip}` is not below the base link `{base}`; choose a tip in the base's subtree"
    )]
    UrdfTipNotBelowBase {
        /// The tip link.
        tip: String,
        /// The base link.
        base: String,
    },
    /// The requested tip link is not in the model.
    #[error("URDF has no link `{link}`")]
    UrdfNoSuchLink {
        /// Link name.
        link: String,
    },
    /// A scene that does not validate.
    #[error("scene: {0}")]
    InvalidScene(#[from] crate::scene::SceneError),
}

/// Why inverse kinematics did not return a solution.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IkError {
    /// No attempt reached the tolerances; the best attempt is returned for inspection.
    #[error(
        "IK did not converge after {iterations} iterations (best: position error {pos_err} m, rotation error {rot_err} rad)"
    )]
    NotConverged {
        /// Iterations of all attempts together.
        iterations: usize,
        /// Position residual of the best attempt (m).
        pos_err: f64,
        /// Rotation residual of the best attempt (rad).
        rot_err: f64,
        /// Configuration of the best attempt (within limits).
        best_q: Vec<f64>,
    },
    /// The target is not finite.
    #[error("IK target is not finite")]
    NonFiniteTarget,
    /// A parameter of [`crate::ik::IkParams`] is invalid.
    #[error("IK parameter `{name}` = {value} is invalid: {reason}")]
    InvalidParameter {
        /// Field name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// Why it is invalid.
        reason: &'static str,
    },
    /// The seed or the chain was rejected by kinematics.
    #[error(transparent)]
    Kin(#[from] KinError),
}

/// Result alias of this crate.
pub type Result<T, E = KinError> = std::result::Result<T, E>;
