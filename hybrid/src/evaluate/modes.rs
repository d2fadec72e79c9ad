//! The ways of reproducing a scene that the evaluation compares, behind one trait: each
//! [`Mode`] gets the scene and the GP policy among its objects and returns a trajectory with
//! its own report of how it went. The check ([`super::check()`]) then judges the trajectory
//! without looking at the report.
//!
//! - [`GpMode`]: the learned policy alone. It knows nothing of obstacles, so it always reports
//!   success when reproduction works (a robot would execute it); every failure of the check is
//!   then one of its false successes.
//! - [`PlanOnlyMode`]: RRT-Connect from the start straight to the GP policy's final
//!   configuration against every obstacle, no demonstration: what a planner alone does. It
//!   reports infeasible when the start or goal is in collision, and failure when no path is
//!   found within [`PLAN_ONLY_ITERATIONS`].
//! - [`HybridMode`](super::HybridMode): the hybrid splicer (its own module).

use std::time::{Duration, Instant};

use splice_kinematics::{Kinematics, Scene};
use splice_lfd::reproduce::Policy;
use splice_rrt::{
    IterationLimit, Planner, Problem, RealVectorSpace, RrtConnect, RrtConnectParams, Simplifier,
    SimplifyParams,
};

use super::defaults::{PLAN_ONLY_ITERATIONS, REACH_TOLERANCE, TIGHT_FRAME_SD};
use super::report::CauseKind;
use super::setup::Setup;
use super::trajectory::{Trajectory, lerp};
use crate::arm::ArmChecker;

/// Why a mode did not succeed, in its own words.
#[derive(Debug, Clone, PartialEq)]
pub struct Cause {
    /// The class of failure (tallied).
    pub kind: CauseKind,
    /// The segment concerned, if the mode works in segments.
    pub segment: Option<usize>,
    /// A readable account (which link touches which obstacle, …).
    pub detail: String,
}

impl Cause {
    /// A cause without a segment.
    pub fn new(kind: CauseKind, detail: impl Into<String>) -> Self {
        Self {
            kind,
            segment: None,
            detail: detail.into(),
        }
    }
}

/// What a mode says about its own result.
#[derive(Debug, Clone, PartialEq)]
pub enum Reported {
    /// It claims the task is done.
    Success,
    /// It claims the task is impossible in this scene.
    Infeasible(Cause),
    /// It tried and failed (no path in the budget, a reproduction error).
    Failed(Cause),
}

/// One mode's attempt at one scene.
#[derive(Debug, Clone, PartialEq)]
pub struct Attempt {
    /// Its own report.
    pub reported: Reported,
    /// The trajectory it would execute (none when it refused).
    pub trajectory: Option<Trajectory>,
    /// Wall-clock time of its work on the scene.
    pub time: Duration,
}

/// What a mode is given for one scene.
#[derive(Debug)]
pub struct SceneInput<'a> {
    /// The evaluation's shared state.
    pub setup: &'a Setup,
    /// The scene (objects and obstacles).
    pub scene: &'a Scene,
    /// The GP policy among the scene's objects (reproduction ignores obstacles), or why it
    /// could not be reproduced.
    pub policy: &'a Result<Policy, String>,
    /// The time that reproduction took (modes that use the policy count it as their own).
    pub reproduce_time: Duration,
    /// This mode's seed for this scene (derived from the run seed, the scene and the mode).
    pub seed: u64,
}

/// A way of reproducing a scene. `Sync`: scenes run in parallel.
pub trait Mode: Sync {
    /// The key in reports (`gp`, `hybrid`, `plan_only`).
    fn key(&self) -> &'static str;

    /// Reproduces the scene.
    fn run(&self, input: &SceneInput<'_>) -> Attempt;
}

fn refused(reported: Reported, time: Duration) -> Attempt {
    Attempt {
        reported,
        trajectory: None,
        time,
    }
}

/// The learned policy alone (see the module docs).
#[derive(Debug, Clone, Copy, Default)]
pub struct GpMode;

impl Mode for GpMode {
    fn key(&self) -> &'static str {
        "gp"
    }

    fn run(&self, input: &SceneInput<'_>) -> Attempt {
        match input.policy {
            Ok(policy) => Attempt {
                reported: Reported::Success,
                trajectory: Some(Trajectory::from_policy(policy)),
                time: input.reproduce_time,
            },
            Err(e) => refused(
                Reported::Failed(Cause::new(CauseKind::ReproductionError, e.clone())),
                input.reproduce_time,
            ),
        }
    }
}

/// RRT-Connect from the start to the GP policy's final configuration (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PlanOnlyMode {
    /// The planner's iteration budget per scene.
    pub iterations: u64,
}

impl Default for PlanOnlyMode {
    /// [`PLAN_ONLY_ITERATIONS`].
    fn default() -> Self {
        Self {
            iterations: PLAN_ONLY_ITERATIONS,
        }
    }
}

impl Mode for PlanOnlyMode {
    fn key(&self) -> &'static str {
        "plan_only"
    }

    fn run(&self, input: &SceneInput<'_>) -> Attempt {
        let started = Instant::now();
        let reported = |r: Reported| refused(r, started.elapsed());
        let policy = match input.policy {
            Ok(p) => p,
            Err(e) => {
                return reported(Reported::Failed(Cause::new(
                    CauseKind::ReproductionError,
                    format!("no GP policy to take the goal from: {e}"),
                )));
            }
        };
        let (Some(first), Some(last)) = (policy.steps.first(), policy.steps.last()) else {
            return reported(Reported::Failed(Cause::new(
                CauseKind::ReproductionError,
                "the GP policy has no steps",
            )));
        };
        let robot = &input.setup.robot;
        let checker = match input
            .scene
            .collision_obstacles()
            .map_err(splice_kinematics::KinError::from)
            .and_then(|obstacles| ArmChecker::auto(robot, &obstacles, &[]))
        {
            Ok(c) => c,
            Err(e) => {
                return reported(Reported::Failed(Cause::new(
                    CauseKind::ReproductionError,
                    e.to_string(),
                )));
            }
        };
        for (which, q) in [("start", &first.mean), ("goal", &last.mean)] {
            if let Some(why) = checker.explain(q) {
                return reported(Reported::Infeasible(Cause::new(
                    CauseKind::BoundaryInCollision,
                    format!("the {which} configuration is invalid: {why}"),
                )));
            }
        }
        let limits = robot.chain.limits();
        let space = match RealVectorSpace::new(
            limits.iter().map(|l| l.lo).collect(),
            limits.iter().map(|l| l.hi).collect(),
        ) {
            Ok(s) => s,
            Err(e) => {
                return reported(Reported::Failed(Cause::new(
                    CauseKind::ReproductionError,
                    e.to_string(),
                )));
            }
        };
        let problem = match Problem::new(space, checker, first.mean.clone(), last.mean.clone()) {
            // The same motion rule, in batches when the checker is vectorised.
            Ok(p) => {
                let rule = p.checker().motion_rule(*p.motion_validator());
                let p = p.with_motion_validator(rule);
                match p.with_range_fraction(crate::defaults::ROBOT_RANGE_AS_EXTENT_FRACTION) {
                    Ok(p) => p,
                    Err(e) => {
                        return reported(Reported::Failed(Cause::new(
                            CauseKind::ReproductionError,
                            e.to_string(),
                        )));
                    }
                }
            }
            Err(e) => {
                return reported(Reported::Infeasible(Cause::new(
                    CauseKind::BoundaryInCollision,
                    e.to_string(),
                )));
            }
        };
        let mut planner: RrtConnect = RrtConnect::new(RrtConnectParams {
            seed: input.seed,
            ..Default::default()
        });
        let solution = match planner.solve(&problem, IterationLimit(self.iterations)) {
            Ok(s) => s,
            Err(e) => {
                return reported(Reported::Failed(Cause::new(
                    CauseKind::ReproductionError,
                    e.to_string(),
                )));
            }
        };
        if !solution.is_exact() {
            return reported(Reported::Failed(Cause::new(
                CauseKind::NoPathInBudget,
                format!(
                    "no path within {} iterations (closest {:.3} rad)",
                    self.iterations, solution.stats.goal_distance
                ),
            )));
        }
        let mut path = solution.path;
        Simplifier::new(SimplifyParams {
            seed: input.seed,
            ..Default::default()
        })
        .simplify(&problem, &mut path);
        let vertices = path.to_vecs();
        let times: Vec<f64> = policy.steps.iter().map(|s| s.time).collect();
        let trajectory = retime(&vertices, &times);
        Attempt {
            reported: Reported::Success,
            trajectory: Some(trajectory),
            time: started.elapsed(),
        }
    }
}

/// Minimum-jerk time scaling σ(τ) = 10τ³ − 15τ⁴ + 6τ⁵: at rest at both ends, smooth between.
fn min_jerk(tau: f64) -> f64 {
    let t = tau.clamp(0.0, 1.0);
    t * t * t * (10.0 + t * (-15.0 + 6.0 * t))
}

/// The τ with σ(τ) = `x` (σ is increasing on [0, 1]), by bisection.
fn min_jerk_inverse(x: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if min_jerk(mid) < x {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// A path re-timed onto `times` (the skill's grid) with a minimum-jerk profile along its arc
/// length; the path's vertices are added as samples at the times the profile reaches them,
/// so the trajectory runs exactly along the planned (checked) edges.
pub fn retime(vertices: &[Vec<f64>], times: &[f64]) -> Trajectory {
    let (Some(&t0), Some(&t1)) = (times.first(), times.last()) else {
        return Trajectory {
            times: Vec::new(),
            q: Vec::new(),
        };
    };
    let Some(first) = vertices.first() else {
        return Trajectory {
            times: Vec::new(),
            q: Vec::new(),
        };
    };
    let mut arc = vec![0.0];
    for w in vertices.windows(2) {
        let d = w[0]
            .iter()
            .zip(&w[1])
            .map(|(a, b)| (b - a).powi(2))
            .sum::<f64>()
            .sqrt();
        arc.push(arc.last().copied().unwrap_or(0.0) + d);
    }
    let total = arc.last().copied().unwrap_or(0.0);
    let duration = t1 - t0;
    if !(total > 0.0 && duration > 0.0) {
        return Trajectory {
            times: times.to_vec(),
            q: vec![first.clone(); times.len()],
        };
    }
    let mut all: Vec<f64> = times.to_vec();
    all.extend(
        arc[1..arc.len() - 1]
            .iter()
            .map(|&l| t0 + duration * min_jerk_inverse(l / total)),
    );
    all.sort_by(f64::total_cmp);
    all.dedup();
    let q = all
        .iter()
        .map(|&t| {
            let l = total * min_jerk((t - t0) / duration);
            let k = arc.partition_point(|&a| a <= l).clamp(1, arc.len() - 1);
            let span = arc[k] - arc[k - 1];
            let f = if span > 0.0 {
                ((l - arc[k - 1]) / span).clamp(0.0, 1.0)
            } else {
                1.0
            };
            lerp(&vertices[k - 1], &vertices[k], f)
        })
        .collect();
    Trajectory { times: all, q }
}

/// The mode-side reach check of a GP policy, from the skill alone: a frame that is tight at a
/// step (its estimate's largest standard deviation below [`TIGHT_FRAME_SD`]) says where the
/// hand must be then; when the reproduction's end effector is farther than
/// [`REACH_TOLERANCE`] from it, the arm could not get there and the object is out of reach.
/// Returns the first such step as an [`CauseKind::OutOfReach`] cause.
pub fn unreached_frame(policy: &Policy) -> Option<Cause> {
    for (k, step) in policy.steps.iter().enumerate() {
        for f in &step.frames {
            let sd = (0..f.cov.nrows())
                .map(|i| f.cov[(i, i)])
                .fold(0.0, f64::max)
                .sqrt();
            let tight = sd < TIGHT_FRAME_SD;
            if !tight || f.mean.len() != step.position.len() {
                continue;
            }
            let miss = f
                .mean
                .iter()
                .zip(&step.position)
                .map(|(a, b)| (a - b).powi(2))
                .sum::<f64>()
                .sqrt();
            if miss > REACH_TOLERANCE {
                return Some(Cause::new(
                    CauseKind::OutOfReach,
                    format!(
                        "step {k}: the `{}` frame needs the hand at {:.3?}, the arm gets {miss:.3} m short",
                        f.object, f.mean
                    ),
                ));
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn retimed_path_keeps_its_vertices_and_ends() {
        let vertices = vec![vec![0.0, 0.0], vec![1.0, 0.0], vec![1.0, 2.0]];
        let times: Vec<f64> = (0..11).map(|k| k as f64 * 0.5).collect();
        let t = retime(&vertices, &times);
        assert_eq!(t.defect(2), None);
        assert_eq!(t.q.first(), Some(&vec![0.0, 0.0]));
        assert_eq!(t.q.last(), Some(&vec![1.0, 2.0]));
        assert_eq!(t.times.len(), times.len() + 1);
        // The corner is a sample: every interval lies on one edge.
        assert!(
            t.q.iter()
                .any(|q| (q[0] - 1.0).abs() < 1e-9 && q[1].abs() < 1e-9)
        );
        for w in t.q.windows(2) {
            assert!(w[1][0] >= w[0][0] - 1e-12 && w[1][1] >= w[0][1] - 1e-12);
        }
    }

    #[test]
    fn min_jerk_inverse_inverts() {
        for x in [0.0, 0.1, 0.5, 0.9, 1.0] {
            assert!((min_jerk(min_jerk_inverse(x)) - x).abs() < 1e-12);
        }
    }
}
