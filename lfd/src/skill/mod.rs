//! Skills: learned from demonstrations, stored as versioned JSON, reproduced in new scenes
//! (issue 10; method notes §1.7, §2.1–2.4, §2.6).
//!
//! [`Skill::learn`] prepares the demonstrations (resampling to T steps, optional DTW), builds
//! the channels of every frame (the joint angles, and per object the end effector relative to
//! the object's start, `A⁻¹(x − o)`; robot-free: the positions themselves and `x − o`), fits one
//! GP per channel per frame over normalised time in parallel, and predicts mean, latent variance
//! and noise r(t) at the grid: a [`StepModel`]. [`Skill::reproduce`] hands it to the
//! [`Reproducer`]. [`Skill::save`] / [`Skill::load`] store it in the format of [`json`]; a loaded
//! skill reproduces bit for bit what the saved one did.

mod channels;
mod config;
mod error;
mod fitted;
pub mod json;
mod learn;
mod report;

use splice_kinematics::{Kinematics, Robot, Scene};

pub use config::{KernelChoice, LearnConfig, Regression};
pub use error::SkillError;
pub use fitted::NamedValue;
pub use report::{ChannelFit, FrameVariance, LearnReport, StepRange};

use crate::defaults::SKILL_NO_ROBOT;
use crate::demo::Demonstration;
use crate::estimates::StepModel;
use crate::reproduce::{Policy, Reproducer, Space};

/// A learned skill: what reproduction needs, and the fits for the record.
#[derive(Debug, Clone, PartialEq)]
pub struct Skill {
    pub(crate) robot: String,
    pub(crate) channel_names: Vec<String>,
    pub(crate) model: StepModel,
    pub(crate) fits: Vec<ChannelFit>,
}

impl Skill {
    /// Learns a skill from `demos` (all with the same channels and objects). With `robot` the
    /// channels are its joint angles (their count must equal its dof) and the frames are the
    /// end effector relative to each object; without, the channels are positions and the frames
    /// `x − o` in that space.
    ///
    /// # Errors
    /// [`SkillError::Demo`] (the set's own errors: no demonstrations, channels or objects that
    /// differ, too few steps), [`SkillError::RobotDof`], [`SkillError::ObjectDimension`],
    /// [`SkillError::BadObject`], [`SkillError::Kinematics`], [`SkillError::Fit`] naming the
    /// frame and channel, [`SkillError::Config`], [`SkillError::Reproduce`] (predictions that
    /// do not form a valid model).
    pub fn learn(
        demos: &[Demonstration],
        robot: Option<&Robot>,
        config: &LearnConfig,
    ) -> Result<(Self, LearnReport), SkillError> {
        learn::learn(demos, robot, config)
    }

    /// The robot's name, or `none` for a robot-free skill.
    pub fn robot(&self) -> &str {
        &self.robot
    }

    /// Whether the skill was learned without a robot.
    pub fn is_robot_free(&self) -> bool {
        self.robot == SKILL_NO_ROBOT
    }

    /// The demonstrations' channel names (joints, or the robot-free coordinates).
    pub fn channel_names(&self) -> &[String] {
        &self.channel_names
    }

    /// The frames' object names.
    pub fn frame_names(&self) -> Vec<&str> {
        self.model
            .frames()
            .iter()
            .map(|f| f.object.as_str())
            .collect()
    }

    /// The grid s_k ∈ [0, 1].
    pub fn s(&self) -> &[f64] {
        self.model.s()
    }

    /// Number of steps T.
    pub fn steps(&self) -> usize {
        self.model.steps()
    }

    /// Duration (s): the mean of the demonstrations' durations.
    pub fn duration(&self) -> f64 {
        self.model.duration()
    }

    /// The per-step model reproduction consumes.
    pub fn model(&self) -> &StepModel {
        &self.model
    }

    /// The per-channel fits, for the record.
    pub fn fits(&self) -> &[ChannelFit] {
        &self.fits
    }

    /// A reproducer of the skill's model (e.g. to set [`Reproducer::with_iterations`]).
    pub fn reproducer(&self) -> Reproducer {
        Reproducer::new(self.model.clone())
    }

    /// Reproduces the skill in `scene` with [`Reproducer`]'s defaults. A robot skill needs `robot` (a chain with the skill's
    /// joint count) and starts at `start`; a robot-free skill takes `None` and ignores `start`
    /// (its start is wherever the scene puts its frames, e.g. an object `start`).
    ///
    /// # Errors
    /// [`SkillError::NeedsRobot`], [`SkillError::WrongRobot`], and reproduction's own
    /// ([`SkillError::Reproduce`]).
    pub fn reproduce<K: Kinematics + ?Sized>(
        &self,
        robot: Option<&K>,
        scene: &Scene,
        start: &[f64],
        space: Space,
    ) -> Result<Policy, SkillError> {
        let reproducer = self.reproducer();
        match (robot, self.is_robot_free()) {
            (None, true) => Ok(reproducer.reproduce_free(scene, space)?),
            (Some(r), false) if r.dof() == self.channel_names.len() => {
                Ok(reproducer.reproduce(r, scene, start, space)?)
            }
            (Some(r), free) => Err(SkillError::WrongRobot {
                robot: self.robot.clone(),
                expected: if free { 0 } else { self.channel_names.len() },
                got: r.dof(),
            }),
            (None, false) => Err(SkillError::NeedsRobot {
                robot: self.robot.clone(),
            }),
        }
    }
}
