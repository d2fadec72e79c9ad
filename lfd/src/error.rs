//! Error types: [`ProductError`] for the Gaussian product, [`DemoError`] for demonstrations.
//!
//! Every variant names what failed (the factor's index, the demonstration's source, the row,
//! column, channel or object) so a caller can report it without re-deriving it.

use std::fmt;
use std::path::PathBuf;

/// Which part of a factor an error is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Part {
    /// The mean vector μ of a moment-form factor.
    Mean,
    /// The covariance matrix Σ of a moment-form factor.
    Covariance,
    /// The precision matrix Λ of an information-form factor.
    Precision,
    /// The information vector η = Λμ of an information-form factor.
    Information,
    /// The Jacobian of a task-space projection.
    Jacobian,
}

impl fmt::Display for Part {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Part::Mean => "mean",
            Part::Covariance => "covariance",
            Part::Precision => "precision",
            Part::Information => "information vector",
            Part::Jacobian => "Jacobian",
        })
    }
}

/// Why a Gaussian product could not be formed. `factor` is the index of the offending factor in
/// the slice given to the product.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ProductError {
    /// The product of no factors is not a Gaussian (it would be the flat, improper density).
    #[error("the product needs at least one factor")]
    NoFactors,
    /// A factor has dimension 0.
    #[error("factor {factor}: dimension 0")]
    ZeroDimension {
        /// Index of the factor.
        factor: usize,
    },
    /// A vector or matrix has the wrong size. `expected` is the dimension of factor 0 (or, for
    /// factor 0, of its own mean or information vector).
    #[error("factor {factor}: {part} is {rows}×{cols}, expected dimension {expected}")]
    DimensionMismatch {
        /// Index of the factor.
        factor: usize,
        /// Which part has the wrong size.
        part: Part,
        /// The dimension it should have.
        expected: usize,
        /// Its number of rows (a vector's length).
        rows: usize,
        /// Its number of columns (1 for a vector).
        cols: usize,
    },
    /// An entry is NaN or infinite.
    #[error("factor {factor}: {part} entry ({row}, {col}) is not finite ({value})")]
    NonFinite {
        /// Index of the factor.
        factor: usize,
        /// Which part holds the entry.
        part: Part,
        /// Row of the entry (the index, for a vector).
        row: usize,
        /// Column of the entry (0 for a vector).
        col: usize,
        /// The value itself.
        value: f64,
    },
    /// A covariance or precision matrix is not symmetric (beyond
    /// [`crate::defaults::SYMMETRY_TOLERANCE`]).
    #[error(
        "factor {factor}: {part} is not symmetric: entries ({row}, {col}) and ({col}, {row}) differ by {difference}"
    )]
    NotSymmetric {
        /// Index of the factor.
        factor: usize,
        /// The covariance or the precision.
        part: Part,
        /// Row of the worst pair.
        row: usize,
        /// Column of the worst pair.
        col: usize,
        /// `|Aᵢⱼ − Aⱼᵢ|` of the worst pair.
        difference: f64,
    },
    /// A covariance is not positive definite (its Cholesky factorisation failed).
    #[error("factor {factor}: covariance is not positive definite")]
    NotPositiveDefinite {
        /// Index of the factor.
        factor: usize,
    },
    /// The precision of an information-form factor has a clearly negative eigenvalue.
    #[error(
        "factor {factor}: precision is not positive semidefinite (smallest eigenvalue {min_eigenvalue})"
    )]
    NotPositiveSemidefinite {
        /// Index of the factor.
        factor: usize,
        /// Its smallest eigenvalue.
        min_eigenvalue: f64,
    },
    /// A factor's precision or information vector is not representable: a covariance so close to
    /// singular (or entries so large) that its inverse overflows.
    #[error(
        "factor {factor}: its precision or information vector overflows (covariance too close to singular?)"
    )]
    Overflow {
        /// Index of the factor.
        factor: usize,
    },
    /// The summed information form, or the product solved from it, overflows.
    #[error("the product of the {factors} factors overflows")]
    ProductOverflow {
        /// Number of factors.
        factors: usize,
    },
    /// The summed precision Λ = ∑ᵢ Λᵢ is not positive definite: the factors together leave some
    /// direction unconstrained (e.g. only rank-deficient task-space factors).
    #[error(
        "the summed precision of the {factors} factors is not positive definite (some direction is unconstrained)"
    )]
    SumNotPositiveDefinite {
        /// Number of factors.
        factors: usize,
    },
}

impl ProductError {
    /// The index of the offending factor, if one factor is at fault (not for [`Self::NoFactors`]
    /// and the errors of the summed product).
    pub fn factor(&self) -> Option<usize> {
        match *self {
            Self::ZeroDimension { factor }
            | Self::DimensionMismatch { factor, .. }
            | Self::NonFinite { factor, .. }
            | Self::NotSymmetric { factor, .. }
            | Self::NotPositiveDefinite { factor }
            | Self::NotPositiveSemidefinite { factor, .. }
            | Self::Overflow { factor } => Some(factor),
            Self::NoFactors
            | Self::ProductOverflow { .. }
            | Self::SumNotPositiveDefinite { .. } => None,
        }
    }
}

/// Where in a demonstration a value sits: a sample index (for data given in memory) or a line of
/// the CSV file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Location {
    /// 0-based sample index.
    Sample(usize),
    /// 1-based line of the CSV file (the header is line 1).
    Line(u64),
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Location::Sample(i) => write!(f, "sample {i}"),
            Location::Line(l) => write!(f, "line {l}"),
        }
    }
}

/// Why a demonstration (or a set of them) cannot be read, written or used. `demo` is the
/// demonstration's source (its file name, or the name given in memory).
#[non_exhaustive]
#[derive(Debug, thiserror::Error)]
pub enum DemoError {
    /// A file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// The CSV is malformed (bad quoting, invalid UTF-8).
    #[error("{demo}: malformed CSV: {source}")]
    Csv {
        /// The demonstration.
        demo: String,
        /// The CSV reader's reason.
        source: csv::Error,
    },
    /// The objects JSON (sidecar) is malformed or has unknown fields.
    #[error("{demo}: malformed objects JSON: {source}")]
    Json {
        /// The demonstration.
        demo: String,
        /// The JSON reader's reason.
        source: serde_json::Error,
    },
    /// The first column is not `t`.
    #[error(
        "{demo}: the first column must be `t`, found `{found}`{}",
        separator_hint(found)
    )]
    MissingTimeColumn {
        /// The demonstration.
        demo: String,
        /// The first header field found.
        found: String,
    },
    /// There are no channel columns after `t`.
    #[error("{demo}: no channel columns after `t`")]
    NoChannels {
        /// The demonstration.
        demo: String,
    },
    /// A channel name is empty, `t`, starts with `obj.` (reserved for object columns) or has
    /// surrounding whitespace; or an object name is empty or has surrounding whitespace.
    #[error(
        "{demo}: `{name}` cannot be a {what} name (empty, `t`, `obj.…`, or surrounding whitespace)"
    )]
    ReservedName {
        /// The demonstration.
        demo: String,
        /// `"channel"` or `"object"`.
        what: &'static str,
        /// The name.
        name: String,
    },
    /// Two channels have the same name.
    #[error("{demo}: channel `{name}` appears twice")]
    DuplicateChannel {
        /// The demonstration.
        demo: String,
        /// The name.
        name: String,
    },
    /// Two objects have the same name.
    #[error("{demo}: object `{name}` appears twice")]
    DuplicateObject {
        /// The demonstration.
        demo: String,
        /// The name.
        name: String,
    },
    /// Fewer than 2 samples.
    #[error("{demo}: {got} sample(s), at least 2 are needed")]
    TooFewSamples {
        /// The demonstration.
        demo: String,
        /// Number of samples.
        got: usize,
    },
    /// A row has a different number of fields than the header.
    #[error("{demo}: {at} has {got} fields, the header has {expected}")]
    RowLength {
        /// The demonstration.
        demo: String,
        /// The row.
        at: Location,
        /// Fields in the header.
        expected: usize,
        /// Fields in the row.
        got: usize,
    },
    /// A channel given in memory has a different number of samples than the time axis.
    #[error("{demo}: channel `{channel}` has {got} samples, the time axis has {expected}")]
    ChannelLength {
        /// The demonstration.
        demo: String,
        /// The channel.
        channel: String,
        /// Number of time samples.
        expected: usize,
        /// Number of channel samples.
        got: usize,
    },
    /// Channel names and channel data given in memory differ in number.
    #[error("{demo}: {names} channel names but {channels} channels of data")]
    ChannelCount {
        /// The demonstration.
        demo: String,
        /// Number of names.
        names: usize,
        /// Number of data vectors.
        channels: usize,
    },
    /// A field is not a number.
    #[error("{demo}: {at}, column `{column}`: `{text}` is not a number")]
    Parse {
        /// The demonstration.
        demo: String,
        /// The row.
        at: Location,
        /// The column's header.
        column: String,
        /// The field.
        text: String,
    },
    /// A time or channel value is NaN or infinite.
    #[error("{demo}: {at}, column `{column}`: value {value} is not finite")]
    NonFinite {
        /// The demonstration.
        demo: String,
        /// The row.
        at: Location,
        /// `t` or the channel's name.
        column: String,
        /// The value.
        value: f64,
    },
    /// Times do not strictly increase.
    #[error("{demo}: {at}: time {time} does not come after the previous time {previous}")]
    TimeNotIncreasing {
        /// The demonstration.
        demo: String,
        /// The row whose time is not larger than the one before.
        at: Location,
        /// The previous time.
        previous: f64,
        /// This time.
        time: f64,
    },
    /// An `obj.` column is not `obj.<name>.x`, `.y` or `.z`, or an object's axes have a gap
    /// (`.x` and `.z` without `.y`).
    #[error("{demo}: object column `{column}`: {reason}")]
    ObjectColumn {
        /// The demonstration.
        demo: String,
        /// The column's header.
        column: String,
        /// What is wrong.
        reason: &'static str,
    },
    /// An object's position is empty or not finite, or its orientation is not valid in the scene
    /// format (not finite, both forms given, a quaternion of norm ≠ 1, or not a 3-D position).
    #[error("{demo}: object `{object}`: {reason}")]
    BadObject {
        /// The demonstration.
        demo: String,
        /// The object.
        object: String,
        /// What is wrong.
        reason: String,
    },
    /// Objects are given both by `obj.` columns and by a sidecar file.
    #[error("{demo}: objects given both by `obj.` columns and by a sidecar `.objects.json`")]
    ObjectsTwice {
        /// The demonstration.
        demo: String,
    },
    /// Objects cannot be written as `obj.` columns (more than 3 coordinates, or an orientation).
    #[error("{demo}: object `{object}` cannot be written as columns: {reason}")]
    ObjectNotColumnar {
        /// The demonstration.
        demo: String,
        /// The object.
        object: String,
        /// Why.
        reason: &'static str,
    },
    /// A set operation got no demonstrations.
    #[error("no demonstrations")]
    NoDemonstrations,
    /// A demonstration's channels differ (in names or order) from the first demonstration's.
    #[error("{demo}: channels {got:?} differ from {reference}'s {expected:?}")]
    ChannelsDiffer {
        /// The demonstration.
        demo: String,
        /// The demonstration compared with (the first).
        reference: String,
        /// The reference's channels.
        expected: Vec<String>,
        /// This demonstration's channels.
        got: Vec<String>,
    },
    /// A demonstration lacks an object that another demonstration has.
    #[error("{demo}: lacks object `{object}` (present in {present_in})")]
    MissingObject {
        /// The demonstration that lacks it.
        demo: String,
        /// The object.
        object: String,
        /// A demonstration that has it.
        present_in: String,
    },
    /// An object's position has a different dimension than in the first demonstration having it.
    #[error("{demo}: object `{object}` has a {got}-D position, {reference} has {expected}-D")]
    ObjectDimension {
        /// The demonstration.
        demo: String,
        /// The object.
        object: String,
        /// The demonstration compared with.
        reference: String,
        /// The reference's dimension.
        expected: usize,
        /// This demonstration's dimension.
        got: usize,
    },
    /// Resampling to fewer than 2 steps.
    #[error("cannot resample to {steps} step(s), at least 2 are needed")]
    TooFewSteps {
        /// The number asked for.
        steps: usize,
    },
    /// Resampling to more than [`crate::defaults::MAX_RESAMPLE_STEPS`] steps.
    #[error("cannot resample to {steps} steps, at most {max} are allowed")]
    TooManySteps {
        /// The number asked for.
        steps: usize,
        /// The most allowed.
        max: usize,
    },
    /// The DTW reference index is not in the set.
    #[error("DTW reference {reference} is not one of the {count} demonstrations")]
    BadReference {
        /// The index asked for.
        reference: usize,
        /// Number of demonstrations.
        count: usize,
    },
    /// The DTW band is not a finite number in (0, 1].
    #[error("DTW band {band} must be a finite fraction in (0, 1]")]
    BadBand {
        /// The band asked for.
        band: f64,
    },
}

/// Why the synthetic demonstrator ([`crate::synth`]) could not make demonstrations.
#[non_exhaustive]
#[derive(Debug, thiserror::Error)]
pub enum SynthError {
    /// A parameter is out of its range.
    #[error("synthetic demonstrator: {name} = {value} {reason}")]
    InvalidParameter {
        /// The parameter (field path in [`crate::synth::SynthParams`], or `count`).
        name: &'static str,
        /// Its value (the first bad entry of a vector).
        value: f64,
        /// What it must be.
        reason: &'static str,
    },
    /// The embodiment's start configuration does not fit the robot (length, finiteness, limits).
    #[error("synthetic demonstrator: start configuration: {source}")]
    StartPose {
        /// The kinematics' reason.
        source: splice_kinematics::KinError,
    },
    /// No joint configuration reaches a via-point: the object is out of reach (or the pose
    /// asked for there is not achievable by this robot).
    #[error(
        "demonstration {demo}: the {via_point} via-point for object `{object}` at {target:?} is out of reach (best IK: position error {pos_err} m, tilt error {rot_err} rad)"
    )]
    Unreachable {
        /// Index of the demonstration being made (0-based).
        demo: usize,
        /// The via-point.
        via_point: crate::synth::ViaPoint,
        /// The object the via-point is defined by.
        object: &'static str,
        /// The tool position asked for (robot base frame, m).
        target: [f64; 3],
        /// Position residual of the best IK attempt (m).
        pos_err: f64,
        /// Orientation residual of the best IK attempt (rad).
        rot_err: f64,
    },
    /// While carrying, the path between two via-points could not be kept upright.
    #[error(
        "demonstration {demo}: cannot keep the object upright at t = {time} s after the {after} via-point"
    )]
    UprightLost {
        /// Index of the demonstration being made (0-based).
        demo: usize,
        /// The via-point the segment starts at.
        after: crate::synth::ViaPoint,
        /// Time in the demonstration (s).
        time: f64,
    },
    /// Building the demonstration failed (not expected for valid parameters).
    #[error(transparent)]
    Demo(#[from] DemoError),
}

/// Result of the demonstration functions.
pub type Result<T, E = DemoError> = std::result::Result<T, E>;

/// Why a step model ([`crate::estimates::StepModel`]) cannot be built or a skill cannot be
/// reproduced ([`crate::reproduce`]). `frame` is an object's name or `"joint"` for the joint
/// policy; `step` is the index on the time grid.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ReproduceError {
    /// The grid has fewer than 2 steps.
    #[error("the time grid has {steps} step(s), at least 2 are needed")]
    TooFewSteps {
        /// Number of steps.
        steps: usize,
    },
    /// The grid is not strictly increasing and finite from exactly 0 to exactly 1.
    #[error("time grid step {step}: s = {value} (the grid must increase strictly from 0 to 1)")]
    BadGrid {
        /// The first bad step.
        step: usize,
        /// Its value.
        value: f64,
    },
    /// The skill's duration is not finite and positive.
    #[error("skill duration {duration} s must be finite and positive")]
    BadDuration {
        /// The duration.
        duration: f64,
    },
    /// The model has neither frames nor a joint policy.
    #[error("the model has no frames and no joint policy")]
    NoEstimates,
    /// Two frames have the same object.
    #[error("two frames are relative to object `{object}`")]
    DuplicateFrame {
        /// The object.
        object: String,
    },
    /// A frame or the joint policy has a different number of steps than the grid.
    #[error("{frame}: {got} steps, the time grid has {expected}")]
    StepCount {
        /// The frame.
        frame: String,
        /// Steps of the grid.
        expected: usize,
        /// Steps of the frame.
        got: usize,
    },
    /// A vector or matrix has the wrong dimension.
    #[error("{frame}, step {step}: {part} has dimension {got}, expected {expected}")]
    Dimension {
        /// The frame (or `"joint"`, `"start"`).
        frame: String,
        /// The step.
        step: usize,
        /// `mean`, `latent_var`, `noise_var`, `cov`, `joints` (the robot's) or `object` (the
        /// scene object's position).
        part: &'static str,
        /// The dimension it must have.
        expected: usize,
        /// The dimension it has.
        got: usize,
    },
    /// A value is NaN or infinite.
    #[error("{frame}, step {step}: {part} entry {index} is not finite ({value})")]
    NonFinite {
        /// The frame.
        frame: String,
        /// The step.
        step: usize,
        /// Which vector.
        part: &'static str,
        /// Index of the entry (column-major for `cov`).
        index: usize,
        /// The value.
        value: f64,
    },
    /// A variance is negative, or latent + noise is not positive.
    #[error(
        "{frame}, step {step}: coordinate {index} has latent variance {latent} and noise {noise} (both ≥ 0, sum > 0)"
    )]
    BadVariance {
        /// The frame.
        frame: String,
        /// The step.
        step: usize,
        /// The coordinate.
        index: usize,
        /// The latent variance.
        latent: f64,
        /// The noise term.
        noise: f64,
    },
    /// The space asks for the joint policy and the model has none.
    #[error("{space:?} space needs a joint policy and the model has none")]
    NoJointPolicy {
        /// The space asked for.
        space: crate::reproduce::Space,
    },
    /// Task space, and none of the skill's objects is in the scene.
    #[error("task-space reproduction needs a frame, and the scene lacks all of {skipped:?}")]
    NoFramesLeft {
        /// The skill's objects, all missing from the scene.
        skipped: Vec<String>,
    },
    /// A scene object's position does not have the frame's dimension.
    #[error("object `{object}`: {got}-D position, the skill's frames are {expected}-D")]
    ObjectDimension {
        /// The object.
        object: String,
        /// The frames' dimension.
        expected: usize,
        /// The object's.
        got: usize,
    },
    /// A scene object's position or orientation is invalid.
    #[error("object `{object}`: {reason}")]
    BadObject {
        /// The object.
        object: String,
        /// Why.
        reason: String,
    },
    /// The start configuration does not fit the robot (length, NaN, outside the limits).
    #[error("start configuration: {source}")]
    Start {
        /// The kinematics' reason (naming the joint).
        source: splice_kinematics::KinError,
    },
    /// Forward kinematics or the Jacobian failed during reproduction.
    #[error("step {step}: kinematics: {source}")]
    Kinematics {
        /// The step.
        step: usize,
        /// The reason.
        source: splice_kinematics::KinError,
    },
    /// A step's estimates could not be fused.
    #[error("step {step}: {estimate}: {source}")]
    Fusion {
        /// The step.
        step: usize,
        /// `"joint"`, the object's name, `"joint prior"` or `"fused step"`.
        estimate: String,
        /// The product's reason.
        source: ProductError,
    },
}

/// A hint for a header that is one field holding `;` or tabs: a spreadsheet in a locale whose
/// list separator is not the comma wrote it.
fn separator_hint(found: &str) -> &'static str {
    if found.contains(';') {
        " (the fields are separated by `;`: the format separates them by `,`)"
    } else if found.contains('\t') {
        " (the fields are separated by tabs: the format separates them by `,`)"
    } else {
        ""
    }
}
