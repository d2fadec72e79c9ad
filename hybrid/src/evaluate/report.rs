//! The evaluation's results: one record per scene and mode, and per mode the rates, counts,
//! times and the tally of failure causes (issue 12's table).
//!
//! Rates are fractions of the *feasible* scenes. A mode **succeeds** in a scene when it
//! reports success and its trajectory passes the check; it **collides** when its trajectory
//! (whatever it reported) touches an obstacle in the fine re-check. A **false success** is a
//! reported success whose trajectory fails the check, in any scene. `infeasible_reported`
//! counts the impossible scenes the mode called infeasible. The cause of a failure in a
//! feasible scene is the mode's own when it did not claim success, else the first criterion
//! the check found failed.

use std::collections::BTreeMap;

use serde::Serialize;

use super::scenes::Label;

/// A class of failure.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CauseKind {
    /// A configuration where a cut (or the whole plan) must start or end is in collision.
    BoundaryInCollision,
    /// A kept segment (where the demonstrations agree) is blocked: its GP path collides.
    KeptInCollision,
    /// No path was found within the planning budget.
    NoPathInBudget,
    /// The mode found an object out of the arm's reach.
    OutOfReach,
    /// The skill could not be reproduced, or a planner refused its input.
    ReproductionError,
    /// The check: the trajectory cannot be executed (lengths, NaN, time going back).
    InvalidTrajectory,
    /// The check: the trajectory touches an obstacle (or the arm itself).
    Collision,
    /// The check: a configuration is outside the joint limits.
    OutOfLimits,
    /// The check: the hand is not at the grasp pose at the grasp time.
    LostGrasp,
    /// The check: the cup tilts past the tolerance while carried.
    Tilt,
    /// The check: the trajectory does not end at the target.
    MissedTarget,
}

impl CauseKind {
    /// The snake-case name (as in JSON and CSV).
    pub fn name(self) -> &'static str {
        match self {
            CauseKind::BoundaryInCollision => "boundary_in_collision",
            CauseKind::KeptInCollision => "kept_in_collision",
            CauseKind::NoPathInBudget => "no_path_in_budget",
            CauseKind::OutOfReach => "out_of_reach",
            CauseKind::ReproductionError => "reproduction_error",
            CauseKind::InvalidTrajectory => "invalid_trajectory",
            CauseKind::Collision => "collision",
            CauseKind::OutOfLimits => "out_of_limits",
            CauseKind::LostGrasp => "lost_grasp",
            CauseKind::Tilt => "tilt",
            CauseKind::MissedTarget => "missed_target",
        }
    }
}

/// What the mode said about itself, in short.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ReportedKind {
    /// It claimed success.
    Success,
    /// It claimed the scene impossible.
    Infeasible,
    /// It reported a failure.
    Failed,
}

/// One mode in one scene.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModeOutcome {
    /// What the mode reported.
    pub reported: ReportedKind,
    /// Whether it succeeded (reported success and passed the check).
    pub success: bool,
    /// Whether its trajectory collided in the re-check.
    pub collided: bool,
    /// Reported success, but the check failed.
    pub false_success: bool,
    /// Why it did not succeed (its own cause, else the check's); `None` on success.
    pub cause: Option<CauseKind>,
    /// The segment its own report named, if any.
    pub segment: Option<usize>,
    /// The readable account of the cause.
    pub detail: String,
    /// Distance from the grasp pose at the grasp time (m; `None` without a trajectory).
    pub grasp_error: Option<f64>,
    /// Distance of the end from the target pose (m).
    pub end_error: Option<f64>,
    /// Largest tilt while carried (rad).
    pub max_tilt: Option<f64>,
    /// Smallest clearance to the obstacles (m).
    pub min_clearance: Option<f64>,
    /// Wall-clock time of the mode's work (s). Not deterministic.
    pub time_s: f64,
    /// The trajectory the mode would execute (none when it refused), for replays of failures.
    #[serde(skip)]
    pub trajectory: Option<super::trajectory::Trajectory>,
}

/// One scene with every mode's outcome.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SceneRecord {
    /// Index in the run.
    pub index: usize,
    /// Its seed.
    pub seed: u64,
    /// Feasible or the impossibility.
    pub label: Label,
    /// Unknown obstacles put on the GP path.
    pub obstacles: usize,
    /// Largest bounding radius of those (m).
    pub largest_obstacle: f64,
    /// Per mode key.
    pub modes: BTreeMap<String, ModeOutcome>,
    /// The scene itself (written for failures with `--report`).
    #[serde(skip)]
    pub scene: splice_kinematics::Scene,
}

/// Median and 95th percentile (nearest rank).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Quantiles {
    /// Median.
    pub median: f64,
    /// 95th percentile.
    pub p95: f64,
    /// Largest.
    pub max: f64,
}

impl Quantiles {
    /// Of `values` (NaN-free); zeros for none.
    pub fn of(mut values: Vec<f64>) -> Self {
        values.sort_by(f64::total_cmp);
        let n = values.len();
        if n == 0 {
            return Self {
                median: 0.0,
                p95: 0.0,
                max: 0.0,
            };
        }
        let rank = |p: f64| values[(((p * n as f64).ceil() as usize).max(1) - 1).min(n - 1)];
        Self {
            median: rank(0.5),
            p95: rank(0.95),
            max: values[n - 1],
        }
    }
}

/// One mode over all scenes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModeSummary {
    /// Successes / feasible scenes.
    pub success_rate: f64,
    /// Collisions / feasible scenes.
    pub collision_rate: f64,
    /// Feasible scenes succeeded in.
    pub successes: usize,
    /// Feasible scenes collided in.
    pub collisions: usize,
    /// Impossible scenes reported infeasible.
    pub infeasible_reported: usize,
    /// Impossible scenes in the run (the most `infeasible_reported` can be).
    pub impossible: usize,
    /// Feasible scenes reported infeasible.
    pub infeasible_reported_feasible: usize,
    /// Reported successes that failed the check (any scene).
    pub false_success: usize,
    /// Time per scene (s): median, p95, max. Not deterministic.
    pub planning_time_s: Quantiles,
    /// Smallest clearance over the feasible scenes' trajectories (m), and its median per scene.
    pub min_clearance_m: Clearance,
    /// Failures in feasible scenes by cause.
    pub causes: BTreeMap<String, usize>,
    /// Failures in feasible scenes by the segment the mode's report named.
    pub segments: BTreeMap<String, usize>,
}

/// Clearance figures.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Clearance {
    /// Smallest over all scenes.
    pub min: f64,
    /// Median of each scene's smallest.
    pub median: f64,
}

impl ModeSummary {
    /// The summary of mode `key` over `records`.
    pub fn of(key: &str, records: &[SceneRecord]) -> Self {
        let mut s = Self {
            success_rate: 0.0,
            collision_rate: 0.0,
            successes: 0,
            collisions: 0,
            infeasible_reported: 0,
            impossible: 0,
            infeasible_reported_feasible: 0,
            false_success: 0,
            planning_time_s: Quantiles::of(Vec::new()),
            min_clearance_m: Clearance {
                min: 0.0,
                median: 0.0,
            },
            causes: BTreeMap::new(),
            segments: BTreeMap::new(),
        };
        let (mut feasible, mut times, mut clearances) = (0usize, Vec::new(), Vec::new());
        for r in records {
            let Some(o) = r.modes.get(key) else {
                continue;
            };
            times.push(o.time_s);
            s.false_success += usize::from(o.false_success);
            let infeasible = o.reported == ReportedKind::Infeasible;
            if !r.label.is_feasible() {
                s.impossible += 1;
                s.infeasible_reported += usize::from(infeasible);
                continue;
            }
            feasible += 1;
            s.successes += usize::from(o.success);
            s.collisions += usize::from(o.collided);
            s.infeasible_reported_feasible += usize::from(infeasible);
            if let Some(c) = o.min_clearance.filter(|c| c.is_finite()) {
                clearances.push(c);
            }
            if let Some(cause) = o.cause {
                *s.causes.entry(cause.name().to_owned()).or_default() += 1;
            }
            if let (Some(seg), false) = (o.segment, o.success) {
                *s.segments.entry(format!("segment {seg}")).or_default() += 1;
            }
        }
        if feasible > 0 {
            s.success_rate = s.successes as f64 / feasible as f64;
            s.collision_rate = s.collisions as f64 / feasible as f64;
        }
        s.planning_time_s = Quantiles::of(times);
        let min = clearances.iter().copied().reduce(f64::min).unwrap_or(0.0);
        s.min_clearance_m = Clearance {
            min,
            median: Quantiles::of(clearances).median,
        };
        s
    }
}

/// The whole evaluation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Evaluation {
    /// `grasp-and-empty` or `pick-and-place`.
    pub task: String,
    /// The robot's name.
    pub robot: String,
    /// Scenes run.
    pub scenes: usize,
    /// Of which feasible by construction.
    pub feasible: usize,
    /// Unknown obstacles asked for per scene.
    pub obstacles: usize,
    /// The run's seed.
    pub seed: u64,
    /// Learning time (s). Not deterministic.
    pub learn_time_s: f64,
    /// Wall-clock time of the whole run (s). Not deterministic.
    pub total_time_s: f64,
    /// The success criteria used.
    pub criteria: super::criteria::Criteria,
    /// The start configuration of every scene (rad): `splice reproduce --start` replays a
    /// scene from it.
    pub start: Vec<f64>,
    /// Per mode key.
    pub modes: BTreeMap<String, ModeSummary>,
    /// Every scene (left out of the JSON summary).
    #[serde(skip)]
    pub records: Vec<SceneRecord>,
    /// The skill every scene was reproduced with (to save and replay scenes).
    #[serde(skip)]
    pub skill: splice_lfd::skill::Skill,
}
