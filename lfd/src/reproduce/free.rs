//! Robot-free reproduction: the positions are the configuration, so each step is one Gaussian
//! product of the frames' world estimates (and the joint policy read as an absolute estimate).

use nalgebra::DVector;
use splice_kinematics::Scene;

use super::frames::{Placed, place, start_values};
use super::{Dominant, FrameStep, Policy, PolicyKind, PolicyStep, Reproducer, Space, argmax};
use crate::error::ReproduceError;
use crate::estimates::{JOINT, JointPolicy, StepModel};
use crate::product::{Gaussian, product};

impl Reproducer {
    /// Reproduces a robot-free skill in `scene` (see the module docs): per step the product of
    /// the frames' world estimates N(A'μ + o', A'ΣA'ᵀ) (`Task`, `Both`) and of the joint policy
    /// as an absolute world-frame estimate (`Joint`, `Both`).
    ///
    /// # Errors
    /// [`ReproduceError::NoJointPolicy`], [`ReproduceError::Dimension`] if the joint policy and
    /// the frames differ in dimension, [`ReproduceError::NoFramesLeft`], the errors of placing the
    /// objects, and [`ReproduceError::Fusion`] naming the step and the estimate.
    pub fn reproduce_free(&self, scene: &Scene, space: Space) -> Result<Policy, ReproduceError> {
        let model = &self.model;
        let joint = match (space.uses_joint(), model.joint()) {
            (true, None) => return Err(ReproduceError::NoJointPolicy { space }),
            (true, Some(j)) => Some(j),
            (false, _) => None,
        };
        if let (Some(j), Some(f)) = (model.joint(), model.frames().first())
            && j.steps[0].dim() != f.steps[0].dim()
        {
            return Err(ReproduceError::Dimension {
                frame: JOINT.into(),
                step: 0,
                part: "mean",
                expected: f.steps[0].dim(),
                got: j.steps[0].dim(),
            });
        }
        let (placed, skipped) = place(model, scene)?;
        if space == Space::Task && placed.is_empty() {
            return Err(ReproduceError::NoFramesLeft { skipped });
        }
        // The start coupling: the start is where the scene puts step 0 (the fused step-0
        // estimate of the per-step model); every frame is conditioned on its value there.
        let conditioned = if self.coupled && model.coupling().is_some() {
            let x0 = DVector::from_column_slice(&free_step(model, &placed, joint, space, 0)?.mean);
            self.conditioned(Some(x0.as_slice()), &start_values(model, &placed, &x0))
        } else {
            None
        };
        let model = conditioned.as_ref().unwrap_or(model);
        let joint = joint.and(model.joint());
        let steps = (0..model.steps())
            .map(|k| free_step(model, &placed, joint, space, k))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Policy {
            kind: PolicyKind::RobotFree,
            space,
            duration: model.duration(),
            steps,
            skipped,
            clamps: Vec::new(),
        })
    }
}

/// One step of a robot-free reproduction: the product of the estimates `space` asks for.
fn free_step(
    model: &StepModel,
    placed: &[Placed],
    joint: Option<&JointPolicy>,
    space: Space,
    k: usize,
) -> Result<PolicyStep, ReproduceError> {
    let world: Vec<Gaussian> = placed
        .iter()
        .map(|p| p.world(&model.frames()[p.frame].steps[k]))
        .collect();
    let mut factors = Vec::new();
    let mut names = Vec::new();
    if let Some(j) = joint {
        let e = &j.steps[k];
        factors.push(Gaussian::new(
            DVector::from_column_slice(&e.mean),
            e.total_cov(),
        ));
        names.push(JOINT.to_owned());
    }
    if space.uses_frames() {
        factors.extend(world.iter().cloned());
        names.extend(placed.iter().map(|p| p.object.clone()));
    }
    let fused = product(&factors).map_err(|source| ReproduceError::Fusion {
        step: k,
        estimate: source
            .factor()
            .and_then(|i| names.get(i).cloned())
            .unwrap_or_else(|| "fused step".into()),
        source,
    })?;
    let mut traces = Vec::with_capacity(factors.len());
    for (g, name) in factors.iter().zip(&names) {
        let info = g
            .to_information()
            .map_err(|source| ReproduceError::Fusion {
                step: k,
                estimate: name.clone(),
                source,
            })?;
        traces.push(info.precision.trace());
    }
    let frame_trace = |object: &str| {
        names
            .iter()
            .position(|n| n == object)
            .map_or(f64::NAN, |i| traces[i])
    };
    let frames = placed
        .iter()
        .zip(&world)
        .map(|(p, g)| {
            let e = &model.frames()[p.frame].steps[k];
            let precision_trace = if space.uses_frames() {
                frame_trace(&p.object)
            } else {
                g.to_information().map_or(f64::NAN, |i| i.precision.trace())
            };
            FrameStep {
                object: p.object.clone(),
                mean: g.mean.iter().copied().collect(),
                cov: g.cov.clone(),
                latent_var: e.latent_var.clone(),
                noise_var: e.noise_var.clone(),
                precision_trace,
            }
        })
        .collect();
    let dominant = match argmax(&traces).map(|i| names[i].as_str()) {
        Some(n) if n == JOINT && joint.is_some() => Dominant::Joint,
        Some(n) => Dominant::Frame(n.to_owned()),
        None => Dominant::Joint,
    };
    let mean: Vec<f64> = fused.mean.iter().copied().collect();
    Ok(PolicyStep {
        s: model.s()[k],
        time: model.s()[k] * model.duration(),
        position: mean.clone(),
        var: fused.cov.diagonal().iter().copied().collect(),
        cov: fused.cov,
        mean,
        frames,
        joint_noise_var: model.joint().map(|j| j.steps[k].noise_var.clone()),
        dominant,
    })
}
