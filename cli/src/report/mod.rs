//! The report's pictures (`--report DIR`): `policies.svg` (the paper's Fig. 2), `policy.svg`
//! (Fig. 3) and `scene.svg` (the scene from above and from the side with the end-effector
//! paths), drawn with plotters' SVG backend (text as SVG `<text>`, no font library needed).
//!
//! Each figure is a module with a plain input struct ([`policies::PoliciesPlot`],
//! [`policy::PolicyPlot`], [`scene::ScenePlot`]) and a `render` that returns the SVG text, so
//! any command can feed them: [`gp_report`] builds all three from a GP-only reproduction; the
//! hybrid splicer passes its own segments and low-variance marks.

pub(crate) mod evaluation;
pub(crate) mod geometry;
pub(crate) mod hybrid;
pub(crate) mod policies;
pub(crate) mod policy;
pub(crate) mod replay;
pub(crate) mod scene;
pub(crate) mod style;

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use plotters::style::RGBColor;
use splice_kinematics::Scene;
use splice_lfd::reproduce::{Policy, PolicyKind};
use splice_lfd::skill::Skill;

use crate::io::write_atomic;
use geometry::View;
use policies::PoliciesPlot;
use policy::{Channel, PolicyPlot, SegmentMark};
use scene::{EePath, ScenePlot};

/// What became of a run of steps: the colour it gets in `policy.svg` and `scene.svg`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub(crate) enum SegmentKind {
    /// Kept from the GP policy (the demonstrations agree there).
    Kept,
    /// Re-planned around the obstacles.
    Planned,
    /// No collision-free motion was found.
    Infeasible,
    /// The GP policy alone, not spliced.
    Gp,
}

impl SegmentKind {
    /// Every kind, in legend order.
    pub(crate) const ALL: [SegmentKind; 4] = [
        SegmentKind::Kept,
        SegmentKind::Planned,
        SegmentKind::Infeasible,
        SegmentKind::Gp,
    ];

    /// Its colour.
    pub(crate) fn colour(self) -> RGBColor {
        match self {
            SegmentKind::Kept => style::KEPT,
            SegmentKind::Planned => style::PLANNED,
            SegmentKind::Infeasible => style::INFEASIBLE,
            SegmentKind::Gp => style::GP_ONLY,
        }
    }

    /// Its name in legends.
    pub(crate) fn label(self) -> &'static str {
        match self {
            SegmentKind::Kept => "kept",
            SegmentKind::Planned => "planned",
            SegmentKind::Infeasible => "infeasible",
            SegmentKind::Gp => "GP only",
        }
    }
}

/// The file names of the report's pictures in DIR.
pub(crate) const POLICIES_SVG: &str = "policies.svg";
/// See [`POLICIES_SVG`].
pub(crate) const POLICY_SVG: &str = "policy.svg";
/// See [`POLICIES_SVG`].
pub(crate) const SCENE_SVG: &str = "scene.svg";

/// The three figures of a GP-only reproduction: the skill's frames, the fused policy as one
/// GP segment without low-variance marks (those come from the splicer's classifier), and the
/// scene with the end effector's path (the policy's `position`).
pub(crate) fn gp_report(
    skill: &Skill,
    scene: &Scene,
    policy: &Policy,
    robot: Option<&str>,
) -> (PoliciesPlot, PolicyPlot, ScenePlot) {
    let robot_free = policy.kind == PolicyKind::RobotFree;
    let (coords, unit): (Vec<String>, &str) = if robot_free {
        (skill.channel_names().to_vec(), "")
    } else {
        (["x", "y", "z"].map(str::to_owned).to_vec(), "m")
    };
    let mut policies = PoliciesPlot::from_model(skill.model(), &coords, unit);
    policies.subtitle = if robot_free {
        "The position relative to each frame's object. Where the bands are narrow, the \
         demonstrations agree."
    } else {
        "The end effector relative to each object, in the object's frame. Where the bands are \
         narrow, the demonstrations agree."
    }
    .to_owned();
    let times: Vec<f64> = policy.steps.iter().map(|s| s.time).collect();
    let channels = skill
        .channel_names()
        .iter()
        .enumerate()
        .map(|(i, name)| Channel {
            name: name.clone(),
            unit: if robot_free {
                String::new()
            } else {
                "rad".into()
            },
            mean: policy.steps.iter().map(|s| value(&s.mean, i)).collect(),
            var: policy.steps.iter().map(|s| value(&s.var, i)).collect(),
        })
        .collect();
    let what = match robot {
        Some(r) => format!("on {r}"),
        None => "robot-free".to_owned(),
    };
    let moving = if robot_free {
        "the path"
    } else {
        "the end effector's path"
    };
    let fused = PolicyPlot {
        subtitle: format!(
            "GP only, {what}, {} space: each channel's fused mean with its ±2σ band.",
            format!("{:?}", policy.space).to_lowercase()
        ),
        times,
        channels,
        low_variance: Vec::new(),
        segments: vec![SegmentMark {
            steps: 0..policy.steps.len(),
            kind: SegmentKind::Gp,
        }],
        overlay: None,
    };
    let points: Vec<[f64; 3]> = policy
        .steps
        .iter()
        .map(|s| {
            [
                value(&s.position, 0),
                value(&s.position, 1),
                s.position.get(2).copied().unwrap_or(0.0),
            ]
        })
        .collect();
    let dim = policy.steps.first().map_or(0, |s| s.position.len());
    let scene_plot = ScenePlot {
        subtitle: format!("GP-only reproduction {what}: {moving} (open circle: start, dot: end)."),
        scene: scene.clone(),
        paths: vec![EePath {
            label: "GP only".into(),
            kinds: vec![SegmentKind::Gp; points.len()],
            points,
        }],
        unit: unit.to_owned(),
        views: if dim >= 3 {
            vec![View::Top, View::Side]
        } else {
            vec![View::Top]
        },
        robot_base: !robot_free,
    };
    (policies, fused, scene_plot)
}

fn value(v: &[f64], i: usize) -> f64 {
    v.get(i).copied().unwrap_or(f64::NAN)
}

/// Renders the three figures and writes them into `dir` (created if needed), each atomically;
/// returns the files written.
///
/// # Errors
/// A figure that cannot be drawn (its error names the figure), or a file that cannot be
/// written.
pub(crate) fn write(
    dir: &Path,
    policies: &PoliciesPlot,
    fused: &PolicyPlot,
    scene: &ScenePlot,
) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir)
        .with_context(|| format!("creating the report folder {}", dir.display()))?;
    let figures = [
        (POLICIES_SVG, policies.render()?),
        (POLICY_SVG, fused.render()?),
        (SCENE_SVG, scene.render()?),
    ];
    let mut written = Vec::new();
    for (name, svg) in figures {
        let path = dir.join(name);
        write_atomic(&path, |tmp| Ok(std::fs::write(tmp, svg.as_bytes())?))?;
        written.push(path);
    }
    Ok(written)
}
