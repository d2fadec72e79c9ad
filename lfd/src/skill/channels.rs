//! The data each frame's GPs are fitted to: per frame, per channel, all T·D samples of the D
//! resampled demonstrations (demonstration-major: demonstration d, step k at d·T + k).
//!
//! - With a robot: the joint frame is the recorded joints; each object's frame is the end
//!   effector FK(θ) relative to the object's start, rotated into the object's frame when it has
//!   an orientation, A⁻¹(x − o) (TP-GMM's A, b; method notes §2.6).
//! - Robot-free: the joint frame is the recorded position itself; each object's frame is
//!   A⁻¹(x − o) in the demonstrations' own space.

use nalgebra::{UnitQuaternion, Vector3};
use splice_kinematics::{Kinematics, Robot};

use super::error::{Result, SkillError};
use crate::demo::{Resampled, SceneObject};
use crate::estimates::JOINT;

/// One frame's training data.
#[derive(Debug, Clone)]
pub(crate) struct FrameData {
    /// `"joint"` or the object's name.
    pub(crate) name: String,
    /// The channels' names (`q0`, … or `cup.x`, …).
    pub(crate) channels: Vec<String>,
    /// Per channel, T·D samples.
    pub(crate) columns: Vec<Vec<f64>>,
}

/// Axis names of the frames' coordinates.
const AXES: [&str; 3] = ["x", "y", "z"];

/// The joint frame and one frame per object (in the first demonstration's object order).
pub(crate) fn frames(demos: &[Resampled], robot: Option<&Robot>) -> Result<Vec<FrameData>> {
    let Some(first) = demos.first() else {
        return Err(SkillError::Demo(crate::error::DemoError::NoDemonstrations));
    };
    let n_ch = first.channel_names.len();
    if let Some(r) = robot
        && r.chain.dof() != n_ch
    {
        return Err(SkillError::RobotDof {
            robot: r.name.clone(),
            dof: r.chain.dof(),
            channels: n_ch,
        });
    }
    let joint = FrameData {
        name: JOINT.to_owned(),
        channels: first.channel_names.clone(),
        columns: (0..n_ch)
            .map(|c| {
                demos
                    .iter()
                    .flat_map(|d| d.channels[c].iter().copied())
                    .collect()
            })
            .collect(),
    };
    // Task-space positions per demonstration per step: FK with a robot, the channels without.
    let positions: Vec<Vec<Vec<f64>>> = demos
        .iter()
        .map(|d| positions(d, robot))
        .collect::<Result<_>>()?;
    let dim = if robot.is_some() { 3 } else { n_ch };
    let mut out = vec![joint];
    for o in &first.objects {
        let names = (0..dim)
            .map(|i| match AXES.get(i) {
                Some(a) if dim <= 3 => format!("{}.{a}", o.name),
                _ => format!("{}.{i}", o.name),
            })
            .collect();
        let mut columns = vec![Vec::with_capacity(demos.len() * first.steps()); dim];
        for (d, pos) in demos.iter().zip(&positions) {
            let obj = d.objects.iter().find(|x| x.name == o.name).ok_or_else(|| {
                SkillError::Demo(crate::error::DemoError::MissingObject {
                    demo: d.source.clone(),
                    object: o.name.clone(),
                    present_in: first.source.clone(),
                })
            })?;
            let to_frame = frame_map(d, obj, dim)?;
            for p in pos {
                for (c, v) in to_frame(p).into_iter().enumerate() {
                    columns[c].push(v);
                }
            }
        }
        out.push(FrameData {
            name: o.name.clone(),
            channels: names,
            columns,
        });
    }
    Ok(out)
}

/// The task-space position at every step of one demonstration.
fn positions(d: &Resampled, robot: Option<&Robot>) -> Result<Vec<Vec<f64>>> {
    (0..d.steps())
        .map(|k| {
            let q: Vec<f64> = d.channels.iter().map(|c| c[k]).collect();
            match robot {
                None => Ok(q),
                Some(r) => r
                    .chain
                    .forward(&q)
                    .map(|pose| pose.translation.vector.iter().copied().collect())
                    .map_err(|source| SkillError::Kinematics {
                        demo: d.source.clone(),
                        step: k,
                        source,
                    }),
            }
        })
        .collect()
}

/// x ↦ A⁻¹(x − o) for one demonstration's object (A = identity without an orientation).
fn frame_map(
    d: &Resampled,
    o: &SceneObject,
    dim: usize,
) -> Result<impl Fn(&[f64]) -> Vec<f64> + use<>> {
    let bad = |reason: String| SkillError::BadObject {
        demo: d.source.clone(),
        object: o.name.clone(),
        reason,
    };
    if o.position.len() != dim {
        return Err(SkillError::ObjectDimension {
            demo: d.source.clone(),
            object: o.name.clone(),
            expected: dim,
            got: o.position.len(),
        });
    }
    let orientation = o.orientation();
    let inverse: Option<UnitQuaternion<f64>> = if orientation.is_given() {
        if dim != 3 {
            return Err(bad(format!(
                "an orientation needs a 3-D position, got {dim}-D"
            )));
        }
        Some(orientation.rotation().map_err(bad)?.inverse())
    } else {
        None
    };
    let origin = o.position.clone();
    Ok(move |x: &[f64]| {
        let rel: Vec<f64> = x.iter().zip(&origin).map(|(a, b)| a - b).collect();
        match &inverse {
            Some(q) => {
                let v = q * Vector3::new(rel[0], rel[1], rel[2]);
                vec![v.x, v.y, v.z]
            }
            None => rel,
        }
    })
}
