//! The learned model's output, step by step: what reproduction needs from a skill.
//!
//! Learning (one GP per channel per frame) predicts, at every step s_k of the normalised time
//! grid, a mean and two variances per channel. They are kept apart because they mean different
//! things (method notes §1.7): the **latent variance** v(t) is the GP's uncertainty about the
//! mean (it shrinks like r(t)/n as demonstrations are added), the **noise term** r(t) is how much
//! the demonstrations disagree. Fusion weighs each estimate by its **total predictive variance**
//! v(t) + r(t) (§2.4 step 4: "predictive variances incl. r(t)"): a frame the demonstrations agree
//! on dominates, however many demonstrations there were. [`StepEstimate::cov`] may replace the
//! diagonal by a full total covariance (e.g. from a multi-output model).
//!
//! - [`FramePolicy`]: the end effector's position relative to one object, in the object's frame
//!   (3-D for a robot; any dimension for robot-free skills).
//! - [`JointPolicy`]: the joint angles (for a robot-free skill: the absolute position).
//! - [`StepModel`]: the time grid, the skill's duration, the frames and the joint policy.
//!   [`StepModel::new`] checks every number once, so reproduction can rely on them.

use nalgebra::{DMatrix, DVector};

use crate::coupling::ModelCoupling;
use crate::error::ReproduceError;

/// The name [`ReproduceError`] and [`crate::reproduce::Dominant`] use for the joint policy.
pub const JOINT: &str = "joint";

/// One step's estimate of a vector quantity: mean, latent variance, noise variance (per
/// coordinate), optionally a full total covariance.
#[derive(Debug, Clone, PartialEq)]
pub struct StepEstimate {
    /// Predictive mean μ(t).
    pub mean: Vec<f64>,
    /// Latent (posterior) variance v(t) per coordinate, ≥ 0.
    pub latent_var: Vec<f64>,
    /// Noise term r(t) per coordinate, ≥ 0 (latent + noise must be > 0).
    pub noise_var: Vec<f64>,
    /// A full total covariance (latent + noise) that replaces the diagonal in fusion, if given.
    pub cov: Option<DMatrix<f64>>,
}

impl StepEstimate {
    /// An estimate with diagonal variances.
    pub fn new(mean: Vec<f64>, latent_var: Vec<f64>, noise_var: Vec<f64>) -> Self {
        Self {
            mean,
            latent_var,
            noise_var,
            cov: None,
        }
    }

    /// The same estimate with a full total covariance.
    pub fn with_cov(mut self, cov: DMatrix<f64>) -> Self {
        self.cov = Some(cov);
        self
    }

    /// Its dimension.
    pub fn dim(&self) -> usize {
        self.mean.len()
    }

    /// Total predictive variance v(t) + r(t) per coordinate (the diagonal of
    /// [`StepEstimate::total_cov`]).
    pub fn total_var(&self) -> Vec<f64> {
        match &self.cov {
            Some(c) => c.diagonal().iter().copied().collect(),
            None => self
                .latent_var
                .iter()
                .zip(&self.noise_var)
                .map(|(v, r)| v + r)
                .collect(),
        }
    }

    /// The covariance fusion uses: [`StepEstimate::cov`], else diag(v + r).
    pub fn total_cov(&self) -> DMatrix<f64> {
        match &self.cov {
            Some(c) => c.clone(),
            None => DMatrix::from_diagonal(&DVector::from_vec(self.total_var())),
        }
    }

    fn validate(&self, frame: &str, step: usize, dim: usize) -> Result<(), ReproduceError> {
        let err = |part: &'static str, got: usize| ReproduceError::Dimension {
            frame: frame.to_owned(),
            step,
            part,
            expected: dim,
            got,
        };
        for (part, v) in [
            ("mean", &self.mean),
            ("latent_var", &self.latent_var),
            ("noise_var", &self.noise_var),
        ] {
            if v.len() != dim {
                return Err(err(part, v.len()));
            }
            if let Some(index) = v.iter().position(|x| !x.is_finite()) {
                return Err(ReproduceError::NonFinite {
                    frame: frame.to_owned(),
                    step,
                    part,
                    index,
                    value: v[index],
                });
            }
        }
        for index in 0..dim {
            let (v, r) = (self.latent_var[index], self.noise_var[index]);
            if v < 0.0 || r < 0.0 || (self.cov.is_none() && v + r <= 0.0) {
                return Err(ReproduceError::BadVariance {
                    frame: frame.to_owned(),
                    step,
                    index,
                    latent: v,
                    noise: r,
                });
            }
        }
        if let Some(c) = &self.cov {
            if c.nrows() != dim || c.ncols() != dim {
                return Err(err("cov", c.nrows().max(c.ncols())));
            }
            if let Some(index) = c.iter().position(|x| !x.is_finite()) {
                return Err(ReproduceError::NonFinite {
                    frame: frame.to_owned(),
                    step,
                    part: "cov",
                    index,
                    value: c[index],
                });
            }
        }
        Ok(())
    }
}

/// The end effector's position relative to one object, in the object's frame, per step.
#[derive(Debug, Clone, PartialEq)]
pub struct FramePolicy {
    /// The object's name, as the scene calls it.
    pub object: String,
    /// One estimate per grid step.
    pub steps: Vec<StepEstimate>,
}

/// The joint angles per step (for a robot-free skill: the absolute position in the world frame).
#[derive(Debug, Clone, PartialEq)]
pub struct JointPolicy {
    /// One estimate per grid step.
    pub steps: Vec<StepEstimate>,
}

/// Everything reproduction needs: time grid, duration, per-frame and joint estimates.
#[derive(Debug, Clone, PartialEq)]
pub struct StepModel {
    s: Vec<f64>,
    duration: f64,
    frames: Vec<FramePolicy>,
    joint: Option<JointPolicy>,
    coupling: Option<ModelCoupling>,
}

impl StepModel {
    /// A model on the grid `s` (T ≥ 2 strictly increasing steps from 0 to 1, as
    /// [`crate::demo::resample::grid`] makes) for a skill lasting `duration` seconds.
    ///
    /// # Errors
    /// [`ReproduceError::TooFewSteps`], [`ReproduceError::BadGrid`],
    /// [`ReproduceError::BadDuration`], [`ReproduceError::NoEstimates`] (no frame and no joint
    /// policy), [`ReproduceError::DuplicateFrame`], [`ReproduceError::StepCount`], and for any
    /// step [`ReproduceError::Dimension`] (all frames of one dimension as their step 0, the joint
    /// policy as its step 0), [`ReproduceError::NonFinite`], [`ReproduceError::BadVariance`].
    pub fn new(
        s: Vec<f64>,
        duration: f64,
        frames: Vec<FramePolicy>,
        joint: Option<JointPolicy>,
    ) -> Result<Self, ReproduceError> {
        let t = s.len();
        if t < 2 {
            return Err(ReproduceError::TooFewSteps { steps: t });
        }
        let ends_ok = s[0].abs() <= 0.0 && (s[t - 1] - 1.0).abs() <= 0.0;
        if let Some(step) = (0..t)
            .find(|&k| !s[k].is_finite() || (k > 0 && s[k] <= s[k - 1]))
            .or((!ends_ok).then_some(if s[0].abs() <= 0.0 { t - 1 } else { 0 }))
        {
            return Err(ReproduceError::BadGrid {
                step,
                value: s[step],
            });
        }
        if !(duration.is_finite() && duration > 0.0) {
            return Err(ReproduceError::BadDuration { duration });
        }
        if frames.is_empty() && joint.is_none() {
            return Err(ReproduceError::NoEstimates);
        }
        let frame_dim = frames
            .first()
            .and_then(|f| f.steps.first())
            .map(|e| e.dim());
        for (i, f) in frames.iter().enumerate() {
            if frames[..i].iter().any(|g| g.object == f.object) {
                return Err(ReproduceError::DuplicateFrame {
                    object: f.object.clone(),
                });
            }
            check_steps(&f.object, &f.steps, t, frame_dim.unwrap_or(0))?;
        }
        if let Some(j) = &joint {
            let dim = j.steps.first().map_or(0, |e| e.dim());
            check_steps(JOINT, &j.steps, t, dim)?;
        }
        Ok(Self {
            s,
            duration,
            frames,
            joint,
            coupling: None,
        })
    }

    /// The same model with a start coupling ([`crate::coupling`]): reproduction then conditions
    /// every frame on its value at the start.
    ///
    /// # Errors
    /// [`ReproduceError::NoEstimates`] if the coupling has a joint part and the model no joint
    /// policy (or the other way round), [`ReproduceError::StepCount`] (also for a frame count
    /// that differs, reported for the `coupling` part), [`ReproduceError::Dimension`],
    /// [`ReproduceError::NonFinite`], [`ReproduceError::BadVariance`] (a negative variance).
    pub fn with_coupling(mut self, coupling: ModelCoupling) -> Result<Self, ReproduceError> {
        let t = self.steps();
        match (&self.joint, &coupling.joint) {
            (Some(j), Some(cj)) => {
                let columns = context_dim(&self, &coupling, None);
                cj.validate(JOINT, t, j.steps[0].dim(), columns)?
            }
            (None, None) => {}
            _ => return Err(ReproduceError::NoEstimates),
        }
        if coupling.frames.len() != self.frames.len() {
            return Err(ReproduceError::StepCount {
                frame: "coupling (frames)".into(),
                expected: self.frames.len(),
                got: coupling.frames.len(),
            });
        }
        for (i, (f, c)) in self.frames.iter().zip(&coupling.frames).enumerate() {
            let columns = context_dim(&self, &coupling, Some(i));
            c.validate(&f.object, t, f.steps[0].dim(), columns)?;
        }
        self.coupling = Some(coupling);
        Ok(self)
    }

    /// The start coupling, if the model has one.
    pub fn coupling(&self) -> Option<&ModelCoupling> {
        self.coupling.as_ref()
    }

    /// The same model without its start coupling.
    pub fn without_coupling(mut self) -> Self {
        self.coupling = None;
        self
    }

    /// The grid s_k ∈ [0, 1].
    pub fn s(&self) -> &[f64] {
        &self.s
    }

    /// Number of steps T.
    pub fn steps(&self) -> usize {
        self.s.len()
    }

    /// The skill's duration (s): step k is at s_k · duration.
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// The per-object frames.
    pub fn frames(&self) -> &[FramePolicy] {
        &self.frames
    }

    /// The joint policy, if any.
    pub fn joint(&self) -> Option<&JointPolicy> {
        self.joint.as_ref()
    }

    /// The frames' dimension (None without frames).
    pub fn frame_dim(&self) -> Option<usize> {
        self.frames.first().map(|f| f.steps[0].dim())
    }

    /// The model conditioned on the start ([`crate::coupling`]): the joint frame's step-0
    /// value is `joint_z0`, frame i's `frame_z0[i]` (each in the frame's own coordinates;
    /// `None` for a frame the scene lacks). A frame whose context lacks a value is left as it
    /// is. The result has no coupling of its own. Without a coupling, a clone.
    pub(crate) fn conditioned(
        &self,
        joint_z0: Option<&[f64]>,
        frame_z0: &[Option<Vec<f64>>],
    ) -> Self {
        let Some(c) = &self.coupling else {
            return self.clone();
        };
        let has_joint = self.joint.is_some();
        // The value and model mean at step 0 of a frame (None: the joint frame).
        let value = |f: Option<usize>| -> Option<Vec<f64>> {
            match f {
                None => {
                    let j = self.joint.as_ref()?;
                    let z = joint_z0?;
                    (z.len() == j.steps[0].dim()).then(|| z.to_vec())
                }
                Some(i) => {
                    let z = frame_z0.get(i)?.as_ref()?;
                    let e = &self.frames.get(i)?.steps[0];
                    (z.len() == e.dim()).then(|| z.clone())
                }
            }
        };
        let conditioned =
            |f: Option<usize>, steps: &[StepEstimate], fc: &crate::coupling::FrameCoupling| {
                let members = c.context_of(f, self.frames.len(), has_joint);
                let mut z = Vec::new();
                for m in members {
                    let Some(zm) = value(m) else {
                        return steps.to_vec();
                    };
                    z.extend(zm);
                }
                if fc.gain.first().is_some_and(|g| g.ncols() != z.len())
                    || fc.context_mean.len() != z.len()
                {
                    return steps.to_vec();
                }
                crate::coupling::condition(steps, fc, &z)
            };
        let joint = match (&self.joint, &c.joint) {
            (Some(j), Some(cj)) => Some(JointPolicy {
                steps: conditioned(None, &j.steps, cj),
            }),
            (j, _) => j.clone(),
        };
        let frames = self
            .frames
            .iter()
            .zip(&c.frames)
            .enumerate()
            .map(|(i, (f, cf))| FramePolicy {
                object: f.object.clone(),
                steps: conditioned(Some(i), &f.steps, cf),
            })
            .collect();
        Self {
            s: self.s.clone(),
            duration: self.duration,
            frames,
            joint,
            coupling: None,
        }
    }
}

/// The length of frame `f`'s context (None: the joint frame).
fn context_dim(model: &StepModel, coupling: &ModelCoupling, f: Option<usize>) -> usize {
    coupling
        .context_of(f, model.frames.len(), model.joint.is_some())
        .into_iter()
        .map(|m| match m {
            None => model.joint.as_ref().map_or(0, |j| j.steps[0].dim()),
            Some(i) => model.frames[i].steps[0].dim(),
        })
        .sum()
}

fn check_steps(
    frame: &str,
    steps: &[StepEstimate],
    t: usize,
    dim: usize,
) -> Result<(), ReproduceError> {
    if steps.len() != t {
        return Err(ReproduceError::StepCount {
            frame: frame.to_owned(),
            expected: t,
            got: steps.len(),
        });
    }
    if dim == 0 {
        return Err(ReproduceError::Dimension {
            frame: frame.to_owned(),
            step: 0,
            part: "mean",
            expected: 1,
            got: 0,
        });
    }
    for (step, e) in steps.iter().enumerate() {
        e.validate(frame, step, dim)?;
    }
    Ok(())
}
