//! Learning: prepare the demonstrations, fit one GP per channel per frame over s ∈ [0, 1] (all
//! T·D points; the exact T-point reduction happens inside the GP crate), predict mean, latent
//! variance and noise r(t) at the grid, and build the [`StepModel`].

use std::time::Instant;

use faer::{Mat, MatRef};
use splice_gp::{GpError, fit_channels};
use splice_hetero_gp::HeteroError;
use splice_kinematics::Robot;

use super::Skill;
use super::channels::{FrameData, frames};
use super::config::LearnConfig;
use super::error::{Result, SkillError};
use super::report::{ChannelFit, FrameVariance, LearnReport};
use crate::coupling::{self, FrameSamples, ModelCoupling, Shrinkage};
use crate::defaults::SKILL_NO_ROBOT;
use crate::demo::{Demonstration, prepare};
use crate::estimates::{FramePolicy, JointPolicy, StepEstimate, StepModel};

pub(crate) fn learn(
    demos: &[Demonstration],
    robot: Option<&Robot>,
    config: &LearnConfig,
) -> Result<(Skill, LearnReport)> {
    if !(config.tight_fraction > 0.0 && config.tight_fraction < 1.0) {
        return Err(SkillError::Config {
            name: "tight_fraction",
            value: config.tight_fraction,
            reason: "must lie in (0, 1)",
        });
    }
    if let Shrinkage::Fixed(lambda) = config.coupling.shrinkage
        && !(0.0..=1.0).contains(&lambda)
    {
        return Err(SkillError::Config {
            name: "coupling.shrinkage",
            value: lambda,
            reason: "must lie in [0, 1]",
        });
    }
    let prepared = prepare(demos, config.steps, &config.alignment)?;
    let set = &prepared.demos;
    let data = frames(set, robot)?;
    let first = &set[0];
    let s = first.s.clone();
    let t = s.len();
    let n = t * set.len();
    let duration = set.iter().map(|d| d.duration).sum::<f64>() / set.len() as f64;

    // All channels of all frames in one parallel fit.
    let index: Vec<(usize, usize)> = data
        .iter()
        .enumerate()
        .flat_map(|(f, fd)| (0..fd.columns.len()).map(move |c| (f, c)))
        .collect();
    let x: Vec<f64> = (0..set.len()).flat_map(|_| s.iter().copied()).collect();
    let ys = Mat::from_fn(n, index.len(), |i, j| {
        let (f, c) = index[j];
        data[f].columns[c][i]
    });
    let started = Instant::now();
    let spec = config.spec();
    let name = |j: usize| {
        let (f, c) = index[j];
        (data[f].name.clone(), data[f].channels[c].clone())
    };
    let models = fit_channels(
        &*spec,
        MatRef::from_column_major_slice(&x, n, 1),
        ys.as_ref(),
    )
    .map_err(|e| match e {
        HeteroError::Channel { channel, source } => {
            let (frame, channel) = name(channel);
            SkillError::Fit {
                frame,
                channel,
                source,
            }
        }
        other => SkillError::FitSetup(Box::new(other)),
    })?;
    let grid = MatRef::from_column_major_slice(&s, t, 1);
    let predictions = models
        .iter()
        .enumerate()
        .map(|(j, m)| {
            m.predict(grid).map_err(|e: GpError| {
                let (frame, channel) = name(j);
                SkillError::Fit {
                    frame,
                    channel,
                    source: Box::new(e.into()),
                }
            })
        })
        .collect::<Result<Vec<_>>>()?;
    let fit_time = started.elapsed();

    // Regroup the predictions per frame into step estimates.
    let mut policies: Vec<Vec<StepEstimate>> = Vec::with_capacity(data.len());
    let mut j0 = 0;
    for fd in &data {
        let dim = fd.columns.len();
        let p = &predictions[j0..j0 + dim];
        policies.push(
            (0..t)
                .map(|k| {
                    StepEstimate::new(
                        p.iter().map(|q| q.mean[k]).collect(),
                        p.iter().map(|q| q.latent_var[k]).collect(),
                        p.iter().map(|q| q.noise_var[k]).collect(),
                    )
                })
                .collect(),
        );
        j0 += dim;
    }
    let mut policies = policies.into_iter();
    let joint = policies.next().map(|steps| JointPolicy { steps });
    let frame_policies: Vec<FramePolicy> = data[1..]
        .iter()
        .zip(policies)
        .map(|(fd, steps)| FramePolicy {
            object: fd.name.clone(),
            steps,
        })
        .collect();
    let mut model = StepModel::new(s, duration, frame_policies, joint)?;
    if config.coupling.enabled {
        let shape = ModelCoupling {
            context: config.coupling.context,
            shrinkage: Vec::new(),
            joint: None,
            frames: Vec::new(),
        };
        let all: Vec<FrameSamples<'_>> = std::iter::once(model.joint().map(|j| &j.steps))
            .flatten()
            .chain(model.frames().iter().map(|f| &f.steps))
            .zip(&data)
            .map(|(steps, fd)| samples(fd, steps))
            .collect();
        let has_joint = model.joint().is_some();
        let index = |f: Option<usize>| match f {
            None => 0,
            Some(i) => i + usize::from(has_joint),
        };
        let mut shrinkage = Vec::new();
        let mut of = |f: Option<usize>| {
            let members = shape.context_of(f, model.frames().len(), has_joint);
            let context: Vec<FrameSamples<'_>> = members.iter().map(|&m| all[index(m)]).collect();
            let offset: usize = members
                .iter()
                .take_while(|&&m| m != f)
                .map(|&m| all[index(m)].columns.len())
                .sum();
            let (c, lambda) = coupling::estimate(
                all[index(f)],
                &context,
                offset,
                set.len(),
                config.coupling.shrinkage,
                config.coupling.intercept,
            );
            shrinkage.push(lambda);
            c
        };
        let joint = has_joint.then(|| of(None));
        let frames = (0..model.frames().len()).map(|i| of(Some(i))).collect();
        let c = ModelCoupling {
            shrinkage,
            joint,
            frames,
            ..shape
        };
        model = model.with_coupling(c)?;
    }

    let fits: Vec<ChannelFit> = models
        .iter()
        .enumerate()
        .map(|(j, m)| {
            let (frame, channel) = name(j);
            ChannelFit {
                frame,
                channel,
                lml: m.log_marginal_likelihood(),
                n_points: m.n_points(),
                hyperparameters: m.hyperparameters(),
            }
        })
        .collect();
    let report = LearnReport {
        channels: fits
            .iter()
            .map(|f| format!("{}/{}", f.frame, f.channel))
            .collect(),
        frames: data.iter().map(|f: &FrameData| f.name.clone()).collect(),
        fit_time,
        fits: fits.clone(),
        warps: prepared.warps.clone(),
        variance: model
            .frames()
            .iter()
            .map(|f| FrameVariance::of(f, config.tight_fraction))
            .collect(),
    };
    let skill = Skill {
        robot: robot.map_or_else(|| SKILL_NO_ROBOT.to_owned(), |r| r.name.clone()),
        channel_names: first.channel_names.clone(),
        model,
        fits,
    };
    Ok((skill, report))
}

/// A frame's training data and per-step estimates, for the start coupling.
fn samples<'a>(fd: &'a FrameData, steps: &'a [StepEstimate]) -> FrameSamples<'a> {
    FrameSamples {
        columns: &fd.columns,
        steps,
    }
}
