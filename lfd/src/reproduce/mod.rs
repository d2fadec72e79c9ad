//! Reproduction of a skill in a new scene, step by step (method notes §2.1–2.4, §2.6): the
//! per-step estimates of a [`StepModel`] become a [`Policy`].
//!
//! # With a robot ([`Reproducer::reproduce`])
//! Every frame m whose object the scene has is placed at the object's new position o'_m and
//! rotation A'_m (identity when the object has no orientation): its step-t estimate of the end
//! effector becomes, in world coordinates,
//!
//! ```text
//! x̂_m(t) ~ N( A'_m μ_m(t) + o'_m ,  A'_m Σ_m(t) A'_mᵀ ),   Σ_m = diag(v_m + r_m) or the full cov
//! ```
//!
//! From the start configuration θ₀, for t = 1..T−1, with x_{t−1} = FK(θ_{t−1}) and the position
//! Jacobian J = J(θ_{t−1}) recomputed at every step:
//!
//! ```text
//! Δx_m ~ N( x̂_m(t) − x_{t−1} , Σ̂_m(t) )            (task-space increment per frame)
//! Δθ̂  ~ N( θ̂(t) − θ_{t−1}   , Σ^θ(t) )             (joint-space increment)
//! Λ   = (Σ^θ)⁻¹ + ∑_m Jᵀ Σ̂_m⁻¹ J,   Δθ = Λ⁻¹[(Σ^θ)⁻¹Δθ̂ + ∑_m Jᵀ Σ̂_m⁻¹ Δx_m]   (fusion::fuse_step)
//! θ_t = clamp(θ_{t−1} + Δθ)                          (joint limits; clamps are reported)
//! ```
//!
//! The increments are taken against where the arm *is*, so errors do not accumulate: each step
//! aims at the estimate's absolute position. What remains is the linearisation error of one
//! step (J is exact only for small motions; a few millimetres in the Panda's fast segments at
//! T = 100); [`Reproducer::with_iterations`] re-linearises each step at the configuration
//! reached (Gauss–Newton on the same fused objective) to remove it. Step 0 is θ₀ itself; its covariance is the fused
//! Λ⁻¹ of the step-0 estimates at θ₀. The covariances use the **total** predictive variance
//! (latent + noise r(t), §1.7): how much the demonstrations disagree decides which estimate
//! dominates; the policy still reports r(t) separately per frame.
//!
//! The three spaces of the paper ([`Space`]): `Joint` uses the joint estimate only (Δθ = Δθ̂),
//! `Task` the frames only, `Both` all of them. In `Task` space the frames constrain only the
//! 3 task directions, so for any arm with more than 3 joints (the 5-DOF Katana, the 7-DOF Panda)
//! Λ would be singular: a very wide joint prior N(0, [`JOINT_PRIOR_VARIANCE`]·I) on the
//! increment — "no motion" — is added, which selects the minimal-motion step in the task's null
//! space and changes the task directions by a relative ~1e-4 for centimetre variances.
//!
//! Frames of the skill whose object the scene lacks are skipped (the paper's footnote) and
//! listed in [`Policy::skipped`]; `Task` space with none left is an error. Scene objects the
//! skill does not know are ignored here (the hybrid splicer treats them as obstacles).
//!
//! # Robot-free ([`Reproducer::reproduce_free`])
//! Without a chain the positions are the configuration: per step the frames' world estimates
//! (and, in `Joint`/`Both` space, the joint policy read as an absolute world-frame estimate) are
//! fused directly by the Gaussian [`product`](crate::product::product), no Jacobian, any dimension.
//!
//! # Examples
//! A 2-D robot-free skill with two frames: the tighter frame dominates the product.
//! ```
//! use nalgebra::DVector;
//! use splice_kinematics::Scene;
//! use splice_kinematics::scene::SceneObject;
//! use splice_lfd::estimates::{FramePolicy, StepEstimate, StepModel};
//! use splice_lfd::reproduce::{Dominant, Reproducer, Space};
//!
//! let frame = |object: &str, var: f64| FramePolicy {
//!     object: object.into(),
//!     steps: vec![StepEstimate::new(vec![0.1, 0.0], vec![var / 2.0; 2], vec![var / 2.0; 2]); 2],
//! };
//! let model = StepModel::new(vec![0.0, 1.0], 2.0, vec![frame("a", 1.0), frame("b", 3.0)], None)?;
//! let scene = Scene {
//!     objects: vec![SceneObject::at("a", &[0.0, 0.0]), SceneObject::at("b", &[4.0, 0.0])],
//!     ..Scene::default()
//! };
//! let policy = Reproducer::new(model).reproduce_free(&scene, Space::Task)?;
//! let last = policy.steps.last().unwrap();
//! // (3·0.1 + 1·4.1)/4 = 1.1 in x, variance 1·3/(1+3) = 0.75.
//! assert!((last.mean[0] - 1.1).abs() < 1e-12 && (last.var[0] - 0.75).abs() < 1e-12);
//! assert_eq!(last.dominant, Dominant::Frame("a".into()));
//! assert_eq!(last.time, 2.0);
//! # Ok::<(), splice_lfd::ReproduceError>(())
//! ```

mod frames;
mod free;
mod robot;

use nalgebra::DMatrix;

use crate::defaults;
pub use crate::defaults::JOINT_PRIOR_VARIANCE;
use crate::estimates::StepModel;

/// Which estimates reproduction fuses (the paper's three options).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Space {
    /// The joint policy only.
    Joint,
    /// The per-object frames only (plus the wide joint prior for a robot; see the module docs).
    Task,
    /// The joint policy and the frames.
    Both,
}

impl Space {
    fn uses_joint(self) -> bool {
        matches!(self, Space::Joint | Space::Both)
    }

    fn uses_frames(self) -> bool {
        matches!(self, Space::Task | Space::Both)
    }
}

/// Which estimate had the largest precision (trace, in joint space for a robot) at a step.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Dominant {
    /// The joint policy.
    Joint,
    /// The frame of this object.
    Frame(String),
    /// The wide joint prior of `Task` space (only if every frame is wider still).
    Prior,
}

/// Whether the policy's configuration is joint angles or a robot-free task-space position.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PolicyKind {
    /// `mean` is θ (rad), `position` the end effector FK(θ).
    Robot,
    /// `mean` and `position` are the fused position itself.
    RobotFree,
}

/// One frame's estimate used at a step.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameStep {
    /// The object.
    pub object: String,
    /// Mean A'μ + o' (world coordinates).
    pub mean: Vec<f64>,
    /// Total covariance A'ΣA'ᵀ (world coordinates).
    pub cov: DMatrix<f64>,
    /// Latent variance v(t) per coordinate, as the model gives it (object frame).
    pub latent_var: Vec<f64>,
    /// Noise term r(t) per coordinate, as the model gives it (object frame).
    pub noise_var: Vec<f64>,
    /// Trace of its precision: JᵀΣ⁻¹J (joint space) for a robot, Σ⁻¹ for a robot-free skill.
    pub precision_trace: f64,
}

/// One step of a reproduction.
#[derive(Debug, Clone, PartialEq)]
pub struct PolicyStep {
    /// Normalised time s ∈ [0, 1].
    pub s: f64,
    /// Time (s): s · duration.
    pub time: f64,
    /// The configuration: θ_t for a robot, the fused position for a robot-free skill.
    pub mean: Vec<f64>,
    /// The fused step's variance per coordinate (diagonal of `cov`).
    pub var: Vec<f64>,
    /// The fused step's full covariance Λ⁻¹.
    pub cov: DMatrix<f64>,
    /// The end effector's position FK(θ_t) (robot), or `mean` (robot-free).
    pub position: Vec<f64>,
    /// Every placed frame's estimate at this step (also in `Joint` space, where they are not
    /// fused), in the model's order.
    pub frames: Vec<FrameStep>,
    /// The joint policy's noise term r(t) per joint, if the model has a joint policy.
    pub joint_noise_var: Option<Vec<f64>>,
    /// The fused estimate with the largest precision trace.
    pub dominant: Dominant,
}

/// A joint pushed back into its limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clamp {
    /// The step.
    pub step: usize,
    /// The joint.
    pub joint: usize,
    /// The value the fusion asked for.
    pub wanted: f64,
    /// The limit it was clamped to.
    pub limit: f64,
}

/// A reproduction: one [`PolicyStep`] per grid step, plus what was skipped and clamped.
#[derive(Debug, Clone, PartialEq)]
pub struct Policy {
    /// Joint angles or robot-free positions.
    pub kind: PolicyKind,
    /// The space the estimates were fused in.
    pub space: Space,
    /// The skill's duration (s).
    pub duration: f64,
    /// One per grid step.
    pub steps: Vec<PolicyStep>,
    /// The skill's objects the scene lacks (their frames were skipped).
    pub skipped: Vec<String>,
    /// Every joint clamped to its limits, in step order.
    pub clamps: Vec<Clamp>,
}

/// Holds a validated per-step model and reproduces it in scenes.
#[derive(Debug, Clone, PartialEq)]
pub struct Reproducer {
    model: StepModel,
    iterations: usize,
    coupled: bool,
}

impl Reproducer {
    /// A reproducer of this model ([`StepModel::new`] has checked it).
    pub fn new(model: StepModel) -> Self {
        Self {
            model,
            iterations: 1,
            coupled: true,
        }
    }

    /// The same reproducer with the model's start coupling ([`crate::coupling`]) used (`true`,
    /// the default: every frame is conditioned on its value at the start) or ignored (`false`:
    /// the independent per-step product). A model without a coupling ignores this.
    pub fn with_coupling(mut self, coupled: bool) -> Self {
        self.coupled = coupled;
        self
    }

    /// The model conditioned on the start, if the model has a coupling and it is used.
    fn conditioned(
        &self,
        joint_z0: Option<&[f64]>,
        frame_z0: &[Option<Vec<f64>>],
    ) -> Option<StepModel> {
        (self.coupled && self.model.coupling().is_some())
            .then(|| self.model.conditioned(joint_z0, frame_z0))
    }

    /// The same reproducer re-linearising each robot step `iterations` times (at least 1; 1,
    /// the default, is the method's single linearised step). Each further iteration recomputes
    /// FK and J at the configuration reached and fuses the increments from there to the same
    /// step-t estimates (a Gauss–Newton step on the fused objective), which removes the
    /// linearisation error of fast segments (millimetres on the Panda at T = 100).
    pub fn with_iterations(mut self, iterations: usize) -> Self {
        self.iterations = iterations.max(1);
        self
    }

    /// The model.
    pub fn model(&self) -> &StepModel {
        &self.model
    }
}

/// The index of the largest trace, or `None` for no entries; ties go to the first.
fn argmax(traces: &[f64]) -> Option<usize> {
    let mut best: Option<usize> = None;
    for (i, &t) in traces.iter().enumerate() {
        if best.is_none_or(|b| t > traces[b]) {
            best = Some(i);
        }
    }
    best
}

const _: () = assert!(defaults::JOINT_PRIOR_VARIANCE > 0.0);
