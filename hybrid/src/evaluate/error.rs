//! What can stop an evaluation before it has numbers. A scene a mode fails in is a result, not
//! an error: only bad settings, demonstrations that cannot be made or learned, and a skill that
//! cannot be reproduced at all stop the run.

use splice_kinematics::KinError;
use splice_lfd::{SkillError, SynthError};

/// Why an evaluation could not run.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum EvalError {
    /// A setting is out of its range.
    #[error("evaluation setting `{name}` = {value}: {reason}")]
    Setting {
        /// The setting.
        name: &'static str,
        /// Its value.
        value: f64,
        /// Why it is refused.
        reason: &'static str,
    },
    /// The synthetic demonstrations could not be made.
    #[error("synthesising the demonstrations: {0}")]
    Synth(#[from] SynthError),
    /// The skill could not be learned, or not reproduced in the demonstrations' own scene.
    #[error("learning the skill: {0}")]
    Skill(#[from] SkillError),
    /// The robot model refused a configuration or a collision model.
    #[error("robot model: {0}")]
    Kinematics(#[from] KinError),
    /// The demonstrations lack what the independent check needs (a via-point, a hand shape).
    #[error("the demonstrations cannot define the success check: {0}")]
    Criteria(String),
    /// Scene `index` could not be generated (its obstacle-free reproduction failed).
    #[error("scene {index}: {reason}")]
    Scene {
        /// The scene's index.
        index: usize,
        /// Why.
        reason: String,
    },
    /// The thread pool could not be built.
    #[error("thread pool: {0}")]
    Threads(String),
}
