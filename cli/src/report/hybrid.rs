//! The report of a hybrid reproduction (`splice reproduce --mode hybrid --report DIR`): the
//! GP-only figures of [`super::gp_report`] with the splice drawn in — `policy.svg` shaded by
//! kept / planned segments with the spliced trajectory overlaid, `scene.svg` with both
//! end-effector paths — and `replay.html` with both motions.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use splice_hybrid::Reproduction;
use splice_kinematics::{Kinematics, Robot, Scene};
use splice_lfd::reproduce::Policy;
use splice_lfd::skill::Skill;

use super::policy::{Overlay, SegmentMark};
use super::replay::hybrid::{HYBRID_LABEL, replay_input};
use super::scene::EePath;

/// Writes the three figures and the replay into `dir`; returns the files written.
///
/// # Errors
/// As [`super::write`] and [`super::replay::write`].
pub(crate) fn write(
    dir: &Path,
    skill: &Skill,
    policy: &Policy,
    robot: &Robot,
    scene: &Scene,
    r: &Reproduction,
    title: String,
) -> Result<Vec<PathBuf>> {
    let (policies, mut fused, mut scene_plot) =
        super::gp_report(skill, scene, policy, Some(robot.name.as_str()));
    let input = replay_input(robot, scene, policy, r, title)?;
    if let Some(hybrid) = input.modes.iter().find(|m| m.label == HYBRID_LABEL) {
        let mut segments: Vec<SegmentMark> = Vec::new();
        for (step, &kind) in hybrid.kinds.iter().enumerate() {
            match segments.last_mut() {
                Some(s) if s.kind == kind => s.steps.end = step + 1,
                _ => segments.push(SegmentMark {
                    steps: step..step + 1,
                    kind,
                }),
            }
        }
        fused.segments = segments;
        fused.subtitle = format!(
            "The GP policy on {} (mean ±2σ), shaded by what the splice kept and re-planned; \
             dashed: the spliced trajectory.",
            robot.name
        );
        let dof = robot.chain.dof();
        fused.overlay = Some(Overlay {
            label: "hybrid".into(),
            channels: (0..dof)
                .map(|j| {
                    hybrid
                        .q
                        .iter()
                        .map(|q| q.get(j).copied().unwrap_or(f64::NAN))
                        .collect()
                })
                .collect(),
        });
        let points = hybrid
            .q
            .iter()
            .map(|q| {
                let t = robot.chain.forward(q).context("the spliced trajectory")?;
                Ok(t.translation.vector.into())
            })
            .collect::<Result<Vec<[f64; 3]>>>()?;
        scene_plot.paths.push(EePath {
            label: "hybrid".into(),
            points,
            kinds: hybrid.kinds.clone(),
        });
        scene_plot.subtitle = format!(
            "GP-only and hybrid reproduction on {}: the end effector's path (open circle: start, \
             dot: end).",
            robot.name
        );
    }
    let mut written = super::write(dir, &policies, &fused, &scene_plot)
        .with_context(|| format!("the report in {}", dir.display()))?;
    written.push(
        super::replay::write(dir, &input)
            .with_context(|| format!("the replay in {}", dir.display()))?,
    );
    Ok(written)
}
