//! The demo's one call into the hybrid splicer: keep the steps where the demonstrations agree,
//! re-plan the rest with RRT-Connect against the scene, splice.
//!
//! **Stand-in.** `hybrid::splice` (issue 11 items 1–4) is being written beside this; until it is
//! on main, [`splice`] does the method's minimum here with what main has (`rrt`'s RRT-Connect
//! and simplifier, `hybrid::arm`'s checker and upright constraint): keep where an object frame
//! is tight, re-plan every cut between its kept neighbours (holding the cup's pitch and roll
//! where the demonstrations carried it upright), re-time along the simplified path.
//! Everything the demo reads comes through [`Spliced`], so switching to the library is a change
//! of this module only.

use std::ops::Range;
use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use splice_hybrid::arm::{ArmChecker, upright_constraint};
use splice_kinematics::{Kinematics, Robot};
use splice_lfd::reproduce::Policy;
use splice_rrt::{
    DiscreteMotionValidator, MotionValidator, Planner, Problem, RealVectorSpace, RrtConnect,
    RrtConnectParams, Simplifier, SimplifyParams, StateSpace, TimeLimit,
};

use super::measure::FINE;
use super::task::TaskFacts;
use super::world::Judge;
use crate::report::SegmentKind;

/// A step is low-variance in a channel when its fused variance is below this fraction of that
/// channel's largest variance over the reproduction.
const LOW_VARIANCE_FRACTION: f64 = 0.1;
/// Kept runs shorter than this (steps) are re-planned with their neighbours.
const MIN_KEPT_RUN: usize = 3;
/// Time budget of one cut's plan (s).
const PLAN_SECONDS: f64 = 2.0;
/// Motion resolution of the planner, as a fraction of the joint space's extent: ten times
/// finer than `rrt`'s default, so that planned motions also pass the comparison's re-check at
/// ten times the steps' resolution (the Panda's extent is about 10 rad: 0.01 rad per check).
const PLAN_RESOLUTION: f64 = 0.001;
/// Tilt (rad) the upright constraint allows the cup in a planned segment (about 3°).
const UPRIGHT_TOLERANCE: f64 = 0.05;

/// One run of steps and what became of it.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Segment {
    /// Its steps (the segments partition the trajectory's steps).
    pub(crate) steps: Range<usize>,
    /// Kept, planned or infeasible.
    pub(crate) kind: SegmentKind,
    /// Why it is infeasible (which configuration, which link touches which obstacle).
    pub(crate) why: Option<String>,
}

/// Wall-clock time of the splicer's phases.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct Timings {
    /// Classifying the steps.
    pub(crate) classify: Duration,
    /// RRT-Connect and simplification, all cuts.
    pub(crate) planning: Duration,
    /// Re-timing the plans onto the cuts' steps.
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
    /// Per channel, per step: low-variance.
    pub(crate) low_variance: Vec<Vec<bool>>,
    /// Phase times.
    pub(crate) timings: Timings,
}

impl Spliced {
    /// The first infeasible segment, if any.
    pub(crate) fn infeasible(&self) -> Option<&Segment> {
        self.segments
            .iter()
            .find(|s| s.kind == SegmentKind::Infeasible)
    }
}

/// Per channel and step, low-variance (the fused joint variance below
/// [`LOW_VARIANCE_FRACTION`] of the channel's largest); and the kept mask: steps where some object
/// frame is tight (its total variance below [`LOW_VARIANCE_FRACTION`] of its largest, the skill
/// report's rule), the first and last steps always kept, short kept runs dropped.
///
/// The stand-in keeps on the frames rather than on every joint: on the Katana the wrist roll's
/// fused variance peaks while the cup is emptied (the demonstrations turn the wrist differently
/// there), which would cut the pour out of the demonstrated motion.
fn classify(policy: &Policy) -> (Vec<Vec<bool>>, Vec<bool>) {
    let n = policy.steps.len();
    let below = |values: Vec<f64>| -> Vec<bool> {
        let max = values.iter().copied().fold(0.0_f64, f64::max);
        values
            .iter()
            .map(|&v| v <= LOW_VARIANCE_FRACTION * max)
            .collect()
    };
    let channels = policy.steps.first().map_or(0, |s| s.var.len());
    let low: Vec<Vec<bool>> = (0..channels)
        .map(|j| below(policy.steps.iter().map(|s| s.var[j]).collect()))
        .collect();
    let frames = policy.steps.first().map_or(0, |s| s.frames.len());
    let tight: Vec<Vec<bool>> = (0..frames)
        .map(|m| {
            below(
                policy
                    .steps
                    .iter()
                    .map(|s| s.frames[m].cov.trace())
                    .collect(),
            )
        })
        .collect();
    let mut kept: Vec<bool> = (0..n).map(|t| tight.iter().any(|c| c[t])).collect();
    let mut t = 0;
    while t < n {
        if kept[t] {
            let start = t;
            while t < n && kept[t] {
                t += 1;
            }
            if t - start < MIN_KEPT_RUN {
                kept[start..t].fill(false);
            }
        } else {
            t += 1;
        }
    }
    if let Some(k) = kept.first_mut() {
        *k = true;
    }
    if let Some(k) = kept.last_mut() {
        *k = true;
    }
    (low, kept)
}

/// Per step interval `t → t + 1`: whether [`splice`] re-plans it (a step of it is not kept).
pub(crate) fn replanned_intervals(policy: &Policy) -> Vec<bool> {
    let (_, kept) = classify(policy);
    kept.windows(2).map(|w| !(w[0] && w[1])).collect()
}

/// Runs of equal `kept` values.
fn runs(kept: &[bool]) -> Vec<(Range<usize>, bool)> {
    let mut out: Vec<(Range<usize>, bool)> = Vec::new();
    for (t, &k) in kept.iter().enumerate() {
        match out.last_mut() {
            Some((r, v)) if *v == k => r.end = t + 1,
            _ => out.push((t..t + 1, k)),
        }
    }
    out
}

/// `n` intervals laid along the polyline `path` (rows of `dim`), every vertex on a step: each
/// edge gets intervals in proportion to its length (at least one). Returns the `n − 1` interior
/// states, or `None` when the path has more edges than `n`.
fn retime<S: StateSpace>(space: &S, path: &[Vec<f64>], n: usize) -> Option<Vec<Vec<f64>>> {
    let edges = path.len().saturating_sub(1);
    if edges == 0 || edges > n {
        return None;
    }
    let lengths: Vec<f64> = path
        .windows(2)
        .map(|w| space.distance(&w[0], &w[1]))
        .collect();
    let total: f64 = lengths.iter().sum();
    let mut counts = vec![1usize; edges];
    let spare = n - edges;
    if spare > 0 && total > 0.0 {
        let shares: Vec<f64> = lengths.iter().map(|l| l / total * spare as f64).collect();
        let mut given = 0;
        for (c, s) in counts.iter_mut().zip(&shares) {
            *c += s.floor() as usize;
            given += s.floor() as usize;
        }
        let mut order: Vec<usize> = (0..edges).collect();
        order.sort_by(|&a, &b| {
            (shares[b] - shares[b].floor()).total_cmp(&(shares[a] - shares[a].floor()))
        });
        for &e in order.iter().take(spare - given) {
            counts[e] += 1;
        }
    } else {
        counts[edges - 1] += spare;
    }
    let dim = path[0].len();
    let mut out = Vec::with_capacity(n.saturating_sub(1));
    for (e, &c) in counts.iter().enumerate() {
        for k in 0..c {
            if e == 0 && k == 0 {
                continue;
            }
            let mut q = vec![0.0; dim];
            space.interpolate(&path[e], &path[e + 1], k as f64 / c as f64, &mut q);
            out.push(q);
        }
    }
    Some(out)
}

/// The first step interval of `steps` with an invalid sample at [`FINE`] samples per interval,
/// and why.
fn grazes(checker: &ArmChecker, steps: &[Vec<f64>]) -> Option<(usize, String)> {
    steps.windows(2).enumerate().find_map(|(t, w)| {
        (0..=FINE).find_map(|k| {
            let f = k as f64 / FINE as f64;
            let q: Vec<f64> = w[0]
                .iter()
                .zip(&w[1])
                .map(|(a, b)| a + f * (b - a))
                .collect();
            checker.explain(&q).map(|why| (t, why))
        })
    })
}

/// RRT-Connect then simplification on one cut; `None` when no exact path was found in time.
fn plan_cut<V, C, M>(
    problem: &Problem<RealVectorSpace, V, C, M>,
    seed: u64,
) -> Result<Option<Vec<Vec<f64>>>>
where
    V: splice_rrt::ValidityChecker,
    C: splice_rrt::Constraint,
    M: MotionValidator<RealVectorSpace>,
{
    let mut planner = RrtConnect::new(RrtConnectParams {
        seed,
        ..Default::default()
    });
    let solution = planner
        .solve(problem, TimeLimit::seconds(PLAN_SECONDS))
        .context("planning a cut")?;
    if !solution.is_exact() {
        return Ok(None);
    }
    let mut path = solution.path;
    Simplifier::new(SimplifyParams {
        seed,
        ..Default::default()
    })
    .simplify(problem, &mut path);
    Ok(Some(path.states().map(<[f64]>::to_vec).collect()))
}

/// The hybrid reproduction of `policy` in the scene `judge` checks, seeded.
///
/// # Errors
/// Bad input only (a policy without steps, joint limits the planner refuses); a cut that cannot
/// be planned is an infeasible segment of the result.
pub(crate) fn splice(
    robot: &Robot,
    judge: &Judge,
    facts: &TaskFacts,
    policy: &Policy,
    seed: u64,
) -> Result<Spliced> {
    let t0 = Instant::now();
    let (low_variance, kept) = classify(policy);
    let mut timings = Timings {
        classify: t0.elapsed(),
        ..Timings::default()
    };
    let lower: Vec<f64> = robot.chain.limits().iter().map(|l| l.lo).collect();
    let upper: Vec<f64> = robot.chain.limits().iter().map(|l| l.hi).collect();
    let space = RealVectorSpace::new(lower, upper).context("the robot's joint space")?;
    let mut trajectory: Vec<Vec<f64>> = policy.steps.iter().map(|s| s.mean.clone()).collect();
    let mut segments = Vec::new();
    let mut feasible = true;
    for (cut, (steps, is_kept)) in runs(&kept).into_iter().enumerate() {
        if is_kept {
            segments.push(Segment {
                steps,
                kind: SegmentKind::Kept,
                why: None,
            });
            continue;
        }
        // From the last kept step before the cut to the first kept step after it.
        let (a, b) = (steps.start - 1, steps.end);
        let held = (a..=b).any(|t| facts.is_held(policy.steps[t].s));
        let model = if held { &judge.held } else { &judge.free };
        let checker = ArmChecker::new(model.clone());
        let why = |end: &str, q: &[f64]| {
            checker.explain(q).map(|w| {
                format!(
                    "the cut's {end} configuration (step {}) is invalid: {w}",
                    if end == "start" { a } else { b }
                )
            })
        };
        if let Some(w) = why("start", &trajectory[a]).or_else(|| why("end", &trajectory[b])) {
            segments.push(Segment {
                steps,
                kind: SegmentKind::Infeasible,
                why: Some(w),
            });
            feasible = false;
            continue;
        }
        let t_plan = Instant::now();
        let problem = Problem::new(
            space.clone(),
            checker.clone(),
            trajectory[a].clone(),
            trajectory[b].clone(),
        )
        .context("a cut's planning problem")?
        .with_motion_validator(
            DiscreteMotionValidator::with_resolution(&space, PLAN_RESOLUTION)
                .context("the motion resolution")?,
        );
        let seed = seed.wrapping_add(cut as u64);
        // Hold the cup's pitch and roll where the demonstrations carried it upright.
        let upright = (a..=b)
            .all(|t| facts.is_upright(policy.steps[t].s) || !facts.is_held(policy.steps[t].s))
            && (a..=b).any(|t| facts.is_upright(policy.steps[t].s));
        let constraint = if upright {
            upright_constraint(
                &robot.chain,
                &trajectory[a],
                [0.0, 0.0, 1.0],
                UPRIGHT_TOLERANCE,
            )
            .ok()
        } else {
            None
        };
        let planned = match constraint {
            Some(c) => match problem.clone().with_constraint(c) {
                Ok(constrained) => plan_cut(&constrained, seed)?,
                Err(_) => plan_cut(&problem, seed)?,
            },
            None => plan_cut(&problem, seed)?,
        };
        timings.planning += t_plan.elapsed();
        let Some(states) = planned else {
            segments.push(Segment {
                steps: steps.clone(),
                kind: SegmentKind::Infeasible,
                why: Some(format!(
                    "no collision-free motion from step {a} to step {b} within {PLAN_SECONDS} s"
                )),
            });
            feasible = false;
            continue;
        };
        let t_retime = Instant::now();
        match retime(&space, &states, b - a) {
            Some(inner) => {
                for (t, q) in (a + 1..b).zip(inner) {
                    trajectory[t] = q;
                }
                match grazes(&checker, &trajectory[a..=b]) {
                    None => segments.push(Segment {
                        steps,
                        kind: SegmentKind::Planned,
                        why: None,
                    }),
                    Some((t, w)) => {
                        segments.push(Segment {
                            steps,
                            kind: SegmentKind::Infeasible,
                            why: Some(format!(
                                "the planned motion collides between steps {} and {} at the re-check's resolution: {w}",
                                a + t,
                                a + t + 1
                            )),
                        });
                        feasible = false;
                    }
                }
            }
            None => {
                segments.push(Segment {
                    steps,
                    kind: SegmentKind::Infeasible,
                    why: Some(format!(
                        "the plan from step {a} to step {b} has {} edges, more than the cut's {} steps",
                        states.len().saturating_sub(1),
                        b - a
                    )),
                });
                feasible = false;
            }
        }
        timings.retime += t_retime.elapsed();
    }
    let mut rows = vec![SegmentKind::Kept; policy.steps.len()];
    for seg in &segments {
        for r in &mut rows[seg.steps.clone()] {
            *r = seg.kind;
        }
    }
    Ok(Spliced {
        trajectory: feasible.then_some(trajectory),
        rows,
        segments,
        low_variance,
        timings,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runs_partition_the_steps() {
        let r = runs(&[true, true, false, true]);
        assert_eq!(r, vec![(0..2, true), (2..3, false), (3..4, true)]);
    }

    #[test]
    fn retime_puts_every_vertex_on_a_step() {
        let space = RealVectorSpace::new(vec![-10.0; 2], vec![10.0; 2]).unwrap();
        let path = vec![vec![0.0, 0.0], vec![3.0, 0.0], vec![3.0, 1.0]];
        let inner = retime(&space, &path, 8).unwrap();
        assert_eq!(inner.len(), 7);
        // 3 : 1 lengths over 6 spare intervals → 1 + 4.5 and 1 + 1.5; largest remainders → 6 and 2.
        assert_eq!(inner[5], vec![3.0, 0.0]);
        assert!(retime(&space, &path, 1).is_none());
    }
}
