//! The demo's one call into the hybrid splicer ([`splice_hybrid::Splicer`]: keep the steps where
//! the demonstrations agree, re-plan the rest with RRT-Connect against the scene, splice), and
//! the classifier's view the new scene is built with. Everything the demo reads comes through
//! [`Spliced`], in the report's terms.

use std::ops::Range;
use std::time::Duration;

use anyhow::{Context, Result};
use splice_hybrid::classify::{SegmentClassifier, SegmentKind as Class};
use splice_hybrid::splice::Outcome;
use splice_hybrid::{Reproduction, SpliceParams, Splicer, TiltParams};
use splice_kinematics::{Robot, Scene};
use splice_lfd::reproduce::Policy;
use splice_rrt::{RrtConnect, RrtConnectParams};

use crate::report::SegmentKind;

/// One run of steps and what became of it.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Segment {
    /// Its steps (the segments partition the trajectory's steps).
    pub(crate) steps: Range<usize>,
    /// Kept, planned or infeasible.
    pub(crate) kind: SegmentKind,
    /// Why it is infeasible (which configuration, which part touches which obstacle).
    pub(crate) why: Option<String>,
}

/// Wall-clock time of the splicer's phases.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct Timings {
    /// Classifying the steps.
    pub(crate) classify: Duration,
    /// RRT-Connect and simplification, all cuts (with the checks of kept segments).
    pub(crate) planning: Duration,
    /// Re-timing the plans onto the cuts' steps (and re-checking them).
    pub(crate) retime: Duration,
}

/// A hybrid reproduction.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Spliced {
    /// One configuration per step of the policy; `None` when a segment is infeasible (no
    /// trajectory that collides is ever returned).
    pub(crate) trajectory: Option<Vec<Vec<f64>>>,
    /// Per step: kept or planned (the trajectory CSV's `source`; a cut's anchors are kept).
    pub(crate) rows: Vec<SegmentKind>,
    /// The partition of the steps.
    pub(crate) segments: Vec<Segment>,
    /// Per channel, per step: low-variance. The classifier reads the end effector's fused
    /// position variance (`hybrid::classify`'s default), one mask for all channels.
    pub(crate) low_variance: Vec<Vec<bool>>,
    /// Phase times.
    pub(crate) timings: Timings,
    /// The splicer's own result, for the replay (which checks what the splicer checked).
    pub(crate) reproduction: Reproduction,
}

impl Spliced {
    /// The first infeasible segment, if any.
    pub(crate) fn infeasible(&self) -> Option<&Segment> {
        self.segments
            .iter()
            .find(|s| s.kind == SegmentKind::Infeasible)
    }
}

/// Per step interval `t → t + 1`: whether the splicer re-plans it (with the default
/// classifier and every cut re-planned: an interval touching a cut step).
///
/// # Errors
/// The classifier refusing the policy.
pub(crate) fn replanned_intervals(robot: &Robot, policy: &Policy) -> Result<Vec<bool>> {
    let c = SegmentClassifier::default()
        .classify(policy, Some(&robot.chain))
        .context("classifying the GP policy")?;
    let mut kept = vec![true; policy.steps.len()];
    for seg in c.segments.iter().filter(|s| s.kind == Class::Cut) {
        for k in &mut kept[seg.steps.clone()] {
            *k = false;
        }
    }
    Ok(kept.windows(2).map(|w| !(w[0] && w[1])).collect())
}

/// The hybrid reproduction of `policy` in `scene`, seeded, holding the cup's axis `tool_up`
/// (tool frame, as the demonstrations held it) from world up (the library's defaults
/// otherwise: every cut re-planned, RRT-Connect).
///
/// # Errors
/// Bad input only; a cut that cannot be planned is an infeasible segment of the result.
pub(crate) fn splice(
    robot: &Robot,
    scene: &Scene,
    policy: &Policy,
    seed: u64,
    tool_up: [f64; 3],
) -> Result<Spliced> {
    let mut splicer = Splicer::new(
        RrtConnect::new(RrtConnectParams::default()),
        SpliceParams {
            seed,
            tilt: TiltParams {
                axis: Some(tool_up),
                ..TiltParams::default()
            },
            ..SpliceParams::default()
        },
    )?;
    let r = splicer
        .splice(robot, scene, policy)
        .context("the hybrid reproduction")?;
    let segments = r
        .segments
        .iter()
        .map(|s| {
            let (kind, why) = match &s.outcome {
                Outcome::Kept => (SegmentKind::Kept, None),
                Outcome::Planned(_) => (SegmentKind::Planned, None),
                Outcome::Infeasible(w) => (SegmentKind::Infeasible, Some(w.to_string())),
            };
            Segment {
                steps: s.steps.clone(),
                kind,
                why,
            }
        })
        .collect();
    let rows = match &r.trajectory {
        Some(t) => t
            .iter()
            .map(|row| match row.source {
                splice_hybrid::splice::Source::Kept => SegmentKind::Kept,
                splice_hybrid::splice::Source::Planned => SegmentKind::Planned,
            })
            .collect(),
        None => vec![SegmentKind::Gp; policy.steps.len()],
    };
    let channels = policy.steps.first().map_or(0, |s| s.mean.len());
    Ok(Spliced {
        trajectory: r
            .trajectory
            .as_ref()
            .map(|t| t.iter().map(|row| row.q.clone()).collect()),
        rows,
        segments,
        low_variance: vec![r.classification.low.clone(); channels],
        timings: Timings {
            classify: r.timings.classify,
            planning: r.timings.plan,
            retime: r.timings.retime,
        },
        reproduction: r,
    })
}
