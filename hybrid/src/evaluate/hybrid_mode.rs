//! The hybrid splicer as an evaluation mode: [`crate::splice::Splicer`] with a single-threaded
//! RRT-Connect per scene (scenes already run in parallel), seeded per scene, holding the cup's
//! up axis as the demonstrations held it ([`crate::splice::TiltParams::axis`]).
//!
//! Its report is the splicer's own, with one addition made from the skill alone before
//! splicing: a tight frame the GP policy does not reach ([`unreached_frame`]) is reported
//! infeasible as [`CauseKind::OutOfReach`], since the splicer keeps such a segment as it is.
//! The splicer's answers map to the tally as:
//! - a cut whose start or end configuration collides: infeasible, `boundary_in_collision`;
//! - a kept segment whose GP path collides: infeasible, `kept_in_collision`;
//! - no path within the budget: a failure (not a claim of impossibility), `no_path_in_budget`;
//! - a problem the planner refused, or an error: a failure, `reproduction_error`.

use std::time::Instant;

use splice_rrt::{RrtConnect, RrtConnectParams};

use super::modes::{Attempt, Cause, Mode, Reported, SceneInput, unreached_frame};
use super::report::CauseKind;
use super::trajectory::Trajectory;
use crate::splice::{Infeasible, Replan, SpliceParams, Splicer, TiltParams};

/// The hybrid splicer (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct HybridMode {
    /// Which cuts are re-planned.
    pub replan: Replan,
}

impl Mode for HybridMode {
    fn key(&self) -> &'static str {
        "hybrid"
    }

    fn run(&self, input: &SceneInput<'_>) -> Attempt {
        let started = Instant::now();
        let done = |reported: Reported, trajectory: Option<Trajectory>| Attempt {
            reported,
            trajectory,
            time: input.reproduce_time + started.elapsed(),
        };
        let policy = match input.policy {
            Ok(p) => p,
            Err(e) => {
                return done(
                    Reported::Failed(Cause::new(CauseKind::ReproductionError, e.clone())),
                    None,
                );
            }
        };
        if let Some(cause) = unreached_frame(policy) {
            return done(Reported::Infeasible(cause), None);
        }
        let defaults = SpliceParams::default();
        let params = SpliceParams {
            replan: self.replan,
            seed: input.seed,
            // The cup's axis as the demonstrations held it (a property of the grasp, which a
            // user knows too), not the GP path's orientation at the cut, which averaging the
            // demonstrations' joint angles tilts.
            tilt: TiltParams {
                axis: Some(input.setup.criteria.tool_up),
                ..defaults.tilt
            },
            ..defaults
        };
        let planner: RrtConnect = RrtConnect::new(RrtConnectParams {
            seed: input.seed,
            ..Default::default()
        });
        let mut splicer = match Splicer::new(planner, params) {
            Ok(s) => s,
            Err(e) => {
                return done(
                    Reported::Failed(Cause::new(CauseKind::ReproductionError, e.to_string())),
                    None,
                );
            }
        };
        let reproduction = match splicer.splice(&input.setup.robot, input.scene, policy) {
            Ok(r) => r,
            Err(e) => {
                return done(
                    Reported::Failed(Cause::new(CauseKind::ReproductionError, e.to_string())),
                    None,
                );
            }
        };
        if let Some((segment, why)) = reproduction.infeasible() {
            let cause = |kind| Cause {
                kind,
                segment: Some(segment.index),
                detail: format!(
                    "segment {} (steps {:?}): {why}",
                    segment.index, segment.steps
                ),
            };
            let reported = match why {
                Infeasible::StartCollides { .. } | Infeasible::EndCollides { .. } => {
                    Reported::Infeasible(cause(CauseKind::BoundaryInCollision))
                }
                Infeasible::KeptCollides { .. } => {
                    Reported::Infeasible(cause(CauseKind::KeptInCollision))
                }
                Infeasible::NoPath { .. } => Reported::Failed(cause(CauseKind::NoPathInBudget)),
                Infeasible::Refused { .. } => Reported::Failed(cause(CauseKind::ReproductionError)),
            };
            return done(reported, None);
        }
        match reproduction.trajectory {
            Some(rows) => done(
                Reported::Success,
                Some(Trajectory {
                    times: rows.iter().map(|r| r.t).collect(),
                    q: rows.into_iter().map(|r| r.q).collect(),
                }),
            ),
            None => done(
                Reported::Failed(Cause::new(
                    CauseKind::ReproductionError,
                    "the splicer returned no trajectory and named no infeasible segment",
                )),
                None,
            ),
        }
    }
}
