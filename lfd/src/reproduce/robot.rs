//! Step-by-step reproduction on a robot: FK and the position Jacobian recomputed every step, the
//! joint and task increments fused by [`fuse_step`], the result clamped to the joint limits.

use nalgebra::{DMatrix, DVector};
use splice_kinematics::{Kinematics, Scene};

use super::frames::{Placed, place, start_values};
use super::{
    Clamp, Dominant, FrameStep, Policy, PolicyKind, PolicyStep, Reproducer, Space, argmax,
};
use crate::defaults::JOINT_PRIOR_VARIANCE;
use crate::error::ReproduceError;
use crate::estimates::JOINT;
use crate::fusion::{Estimate, TaskEstimate, fuse_step};
use crate::product::{Gaussian, Information};

/// The robot's task dimension: positions of the end effector.
const TASK_DIM: usize = 3;

impl Reproducer {
    /// Reproduces the skill on `robot` from `start` in `scene` (see the module docs).
    ///
    /// # Errors
    /// [`ReproduceError::Start`] for a start of the wrong length, not finite or outside the
    /// limits; [`ReproduceError::Dimension`] if the joint policy does not have one coordinate per
    /// joint or the frames are not 3-D; [`ReproduceError::NoJointPolicy`];
    /// [`ReproduceError::NoFramesLeft`]; the errors of placing the objects
    /// ([`ReproduceError::ObjectDimension`], [`ReproduceError::BadObject`]);
    /// [`ReproduceError::Kinematics`] and [`ReproduceError::Fusion`] naming the step and the
    /// estimate (also for a frame's bad covariance in `Joint` space, where frames are reported
    /// but not fused).
    ///
    /// # Examples
    /// A skill "hold the hand 25 cm above the cup" on the Katana: with the cup moved, the hand
    /// goes to 25 cm above the cup's new position.
    /// ```
    /// use splice_kinematics::{scene::SceneObject, Kinematics, Robot, Scene};
    /// use splice_lfd::estimates::{FramePolicy, StepEstimate, StepModel};
    /// use splice_lfd::reproduce::{Reproducer, Space};
    ///
    /// let katana = Robot::katana();
    /// let start = [0.0, 1.6, -1.2, 0.4, 0.0];
    /// let hold = StepEstimate::new(vec![0.0, 0.0, 0.25], vec![1e-6; 3], vec![1e-6; 3]);
    /// let cup = FramePolicy { object: "cup".into(), steps: vec![hold; 20] };
    /// let s = splice_lfd::demo::resample::grid(20)?;
    /// let model = StepModel::new(s, 2.0, vec![cup], None)?;
    /// let scene = Scene { objects: vec![SceneObject::at("cup", &[0.40, 0.05, 0.0])], ..Scene::default() };
    /// let policy = Reproducer::new(model).with_iterations(3).reproduce(&katana.chain, &scene, &start, Space::Task)?;
    /// let end = &policy.steps.last().unwrap().position;
    /// let want = [0.40, 0.05, 0.25];
    /// assert!(end.iter().zip(want).all(|(x, w)| (x - w).abs() < 1e-3), "{end:?}");
    /// katana.chain.check_limits(&policy.steps[19].mean)?;
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn reproduce<K: Kinematics + ?Sized>(
        &self,
        robot: &K,
        scene: &Scene,
        start: &[f64],
        space: Space,
    ) -> Result<Policy, ReproduceError> {
        let model = &self.model;
        robot
            .check_limits(start)
            .map_err(|source| ReproduceError::Start { source })?;
        let dof = robot.dof();
        if let Some(j) = model.joint()
            && j.steps[0].dim() != dof
        {
            return Err(ReproduceError::Dimension {
                frame: JOINT.into(),
                step: 0,
                part: "joints",
                expected: dof,
                got: j.steps[0].dim(),
            });
        }
        if let Some(f) = model.frames().first()
            && f.steps[0].dim() != TASK_DIM
        {
            return Err(ReproduceError::Dimension {
                frame: f.object.clone(),
                step: 0,
                part: "mean",
                expected: TASK_DIM,
                got: f.steps[0].dim(),
            });
        }
        let joint = match (space.uses_joint(), model.joint()) {
            (true, None) => return Err(ReproduceError::NoJointPolicy { space }),
            (true, Some(j)) => Some(j),
            (false, _) => None,
        };
        let (placed, skipped) = place(model, scene)?;
        if space == Space::Task && placed.is_empty() {
            return Err(ReproduceError::NoFramesLeft { skipped });
        }
        // The start coupling: every frame conditioned on its value at θ₀.
        let (x0, _) = kin(robot, &DVector::from_column_slice(start), 0)?;
        let conditioned = self.conditioned(Some(start), &start_values(model, &placed, &x0));
        let model = conditioned.as_ref().unwrap_or(model);
        let joint = joint.and(model.joint());
        let prior_cov = DMatrix::identity(dof, dof) * JOINT_PRIOR_VARIANCE;
        let limits = robot.limits();
        let mut theta = DVector::from_column_slice(start);
        let (mut x, mut jac) = kin(robot, &theta, 0)?;
        let mut steps = Vec::with_capacity(model.steps());
        let mut clamps: Vec<Clamp> = Vec::new();
        for k in 0..model.steps() {
            let world: Vec<Gaussian> = placed
                .iter()
                .map(|p| p.world(&model.frames()[p.frame].steps[k]))
                .collect();
            let previous = theta.clone();
            let iterations = if k == 0 { 1 } else { self.iterations };
            let mut iteration = 0;
            let (fused, frames, dominant) = loop {
                // Increments from where the arm is now; the Task-space prior stays centred on
                // the previous step's configuration ("no motion"), so iterating minimises the
                // same weighted least-squares objective (Gauss–Newton).
                let joint_factor = match (space, joint) {
                    (Space::Task, _) => Some(Gaussian::new(&previous - &theta, prior_cov.clone())),
                    (_, Some(j)) => {
                        let e = &j.steps[k];
                        Some(Gaussian::new(
                            DVector::from_column_slice(&e.mean) - &theta,
                            e.total_cov(),
                        ))
                    }
                    (_, None) => None,
                };
                let step = fuse_at(space, &placed, &world, joint_factor.as_ref(), &x, &jac, k)?;
                let frames = frame_steps(&placed, &world, model, k, &jac)?;
                let dominant = dominant(space, joint_factor.as_ref(), &frames, k)?;
                if k > 0 {
                    theta += &step.mean;
                    for (joint, l) in limits.iter().enumerate() {
                        let wanted = theta[joint];
                        if !l.contains(wanted) {
                            let limit = l.clamp(wanted);
                            theta[joint] = limit;
                            let clamp = Clamp {
                                step: k,
                                joint,
                                wanted,
                                limit,
                            };
                            // One report per step and joint: the last iteration's request.
                            match clamps.iter_mut().find(|c| c.step == k && c.joint == joint) {
                                Some(c) => *c = clamp,
                                None => clamps.push(clamp),
                            }
                        }
                    }
                    (x, jac) = kin(robot, &theta, k)?;
                }
                iteration += 1;
                if iteration >= iterations {
                    break (step, frames, dominant);
                }
            };
            steps.push(PolicyStep {
                s: model.s()[k],
                time: model.s()[k] * model.duration(),
                mean: theta.iter().copied().collect(),
                var: fused.cov.diagonal().iter().copied().collect(),
                cov: fused.cov,
                position: x.iter().copied().collect(),
                frames,
                joint_noise_var: model.joint().map(|j| j.steps[k].noise_var.clone()),
                dominant,
            });
        }
        Ok(Policy {
            kind: PolicyKind::Robot,
            space,
            duration: model.duration(),
            steps,
            skipped,
            clamps,
        })
    }
}

/// One linearised fusion at the current configuration: the frames' increments N(x̂_m − x, Σ̂_m)
/// through J, with the joint factor (joint increment or Task-space prior).
fn fuse_at(
    space: Space,
    placed: &[Placed],
    world: &[Gaussian],
    joint_factor: Option<&Gaussian>,
    x: &DVector<f64>,
    jac: &DMatrix<f64>,
    k: usize,
) -> Result<Gaussian, ReproduceError> {
    let increments: Vec<Gaussian> = if space.uses_frames() {
        world
            .iter()
            .map(|g| Gaussian::new(&g.mean - x, g.cov.clone()))
            .collect()
    } else {
        Vec::new()
    };
    let tasks: Vec<TaskEstimate<'_>> = increments
        .iter()
        .map(|increment| TaskEstimate {
            jacobian: jac,
            increment,
        })
        .collect();
    let name = |e: Estimate| match e {
        Estimate::Joint if space == Space::Task => "joint prior".to_owned(),
        Estimate::Joint => JOINT.to_owned(),
        Estimate::Task(i) => placed[i].object.clone(),
        Estimate::Fused => "fused step".to_owned(),
    };
    fuse_step(joint_factor, &tasks).map_err(|e| ReproduceError::Fusion {
        step: k,
        estimate: name(e.estimate),
        source: e.source,
    })
}

/// FK position and position Jacobian (3 × n) at θ.
fn kin<K: Kinematics + ?Sized>(
    robot: &K,
    theta: &DVector<f64>,
    step: usize,
) -> Result<(DVector<f64>, DMatrix<f64>), ReproduceError> {
    let err = |source| ReproduceError::Kinematics { step, source };
    let mut j = nalgebra::Matrix3xX::zeros(robot.dof());
    let pose = robot
        .position_jacobian_into(theta.as_slice(), &mut j)
        .map_err(err)?;
    let x = DVector::from_column_slice(pose.translation.vector.as_slice());
    Ok((x, DMatrix::from_iterator(3, j.ncols(), j.iter().copied())))
}

fn frame_steps(
    placed: &[Placed],
    world: &[Gaussian],
    model: &crate::estimates::StepModel,
    k: usize,
    jac: &DMatrix<f64>,
) -> Result<Vec<FrameStep>, ReproduceError> {
    placed
        .iter()
        .zip(world)
        .map(|(p, g)| {
            let e = &model.frames()[p.frame].steps[k];
            let info =
                Information::through_jacobian(jac, g).map_err(|source| ReproduceError::Fusion {
                    step: k,
                    estimate: p.object.clone(),
                    source,
                })?;
            Ok(FrameStep {
                object: p.object.clone(),
                mean: g.mean.iter().copied().collect(),
                cov: g.cov.clone(),
                latent_var: e.latent_var.clone(),
                noise_var: e.noise_var.clone(),
                precision_trace: info.precision.trace(),
            })
        })
        .collect()
}

/// The fused estimate with the largest joint-space precision trace.
fn dominant(
    space: Space,
    joint: Option<&Gaussian>,
    frames: &[FrameStep],
    k: usize,
) -> Result<Dominant, ReproduceError> {
    let joint_trace = match joint {
        Some(g) => g
            .to_information()
            .map_err(|source| ReproduceError::Fusion {
                step: k,
                estimate: JOINT.into(),
                source,
            })?
            .precision
            .trace(),
        None => f64::NEG_INFINITY,
    };
    if !space.uses_frames() {
        return Ok(Dominant::Joint);
    }
    let traces: Vec<f64> = frames.iter().map(|f| f.precision_trace).collect();
    Ok(match argmax(&traces) {
        Some(i) if traces[i] >= joint_trace => Dominant::Frame(frames[i].object.clone()),
        _ if space == Space::Task => Dominant::Prior,
        _ => Dominant::Joint,
    })
}
