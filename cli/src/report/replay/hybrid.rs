//! The replay of a hybrid reproduction: the GP-only motion and the spliced one, checked against
//! what the splicer checked — the scene's obstacles, the scene objects that are not frames of
//! the skill (cup-shaped, as `splice_hybrid::splice::world` models them) and the carried object
//! attached from its step on — so that a contact the page shows is one the splicer would see.

use anyhow::{Context, Result};
use splice_hybrid::Reproduction;
use splice_hybrid::splice::Source;
use splice_hybrid::splice::world::{cup_pose, cup_shape};
use splice_kinematics::collision::{Attachment, Obstacle};
use splice_kinematics::{Kinematics, Robot, Scene};
use splice_lfd::reproduce::Policy;

use super::{Carried, ModeTrajectory, ReplayInput};
use crate::report::SegmentKind;

/// The label of the GP-only motion.
pub(crate) const GP_LABEL: &str = "GP only";
/// The label of the spliced motion.
pub(crate) const HYBRID_LABEL: &str = "hybrid";

/// The replay's input: GP only, then hybrid (left out when the splice is infeasible and has no
/// trajectory), both carrying the splicer's carried object.
///
/// # Errors
/// A carried object the scene does not have, or a grasp configuration the chain refuses.
pub(crate) fn replay_input<'a>(
    robot: &'a Robot,
    scene: &'a Scene,
    policy: &Policy,
    r: &Reproduction,
    title: String,
) -> Result<ReplayInput<'a>> {
    let frames: Vec<&str> = policy
        .steps
        .first()
        .map(|s| s.frames.iter().map(|f| f.object.as_str()).collect())
        .unwrap_or_default();
    let extra_obstacles = scene
        .objects
        .iter()
        .filter(|o| !frames.contains(&o.name.as_str()))
        .map(|o| Obstacle::new(&o.name, cup_shape(), cup_pose(&o.position)))
        .collect();
    let carried = match &r.carried {
        None => None,
        Some((name, step)) => {
            let object = scene
                .object(name)
                .with_context(|| format!("the carried object `{name}` is not in the scene"))?;
            let q = policy
                .steps
                .get(*step)
                .with_context(|| format!("the carried object's step {step} is past the policy"))?;
            let tool = robot
                .chain
                .forward(&q.mean)
                .with_context(|| format!("the grasp configuration at step {step}"))?;
            Some(Carried {
                attachment: Attachment {
                    name: name.clone(),
                    shape: cup_shape(),
                    pose: tool.inverse() * cup_pose(&object.position),
                },
                from_step: *step,
            })
        }
    };
    let mut modes = vec![ModeTrajectory {
        label: GP_LABEL.to_owned(),
        times: policy.steps.iter().map(|s| s.time).collect(),
        q: policy.steps.iter().map(|s| s.mean.clone()).collect(),
        kinds: vec![SegmentKind::Gp; policy.steps.len()],
        carried: carried.clone(),
    }];
    if let Some(rows) = &r.trajectory {
        modes.push(ModeTrajectory {
            label: HYBRID_LABEL.to_owned(),
            times: rows.iter().map(|s| s.t).collect(),
            q: rows.iter().map(|s| s.q.clone()).collect(),
            kinds: rows
                .iter()
                .map(|s| match s.source {
                    Source::Kept => SegmentKind::Kept,
                    Source::Planned => SegmentKind::Planned,
                })
                .collect(),
            carried,
        });
    }
    Ok(ReplayInput {
        robot,
        scene,
        title,
        modes,
        extra_obstacles,
    })
}
