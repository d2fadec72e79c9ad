//! What success means for a task, read from the demonstrations (issue 12: grasp time, grasp
//! pose, carry interval and tilt tolerance come from the demonstrations, not from the mode).
//!
//! The evaluation synthesises its demonstrations, so it knows each one's plan
//! ([`splice_lfd::synth::Plan`]): the via-points, when the hand arrived at and left each, and
//! whether the object was carried upright from there. From the plans of all demonstrations,
//! in normalised time s = t / duration (the skill's time axis):
//! - **grasp time**: the mean over the demonstrations of the middle of the grasp dwell;
//! - **grasp pose**: the mean over the demonstrations of where the tool was at the grasp
//!   (FK of the grasp configuration) relative to the picked object, applied to the scene's
//!   picked object;
//! - **held interval**: from the grasp time to the middle of the place dwell (pick and place),
//!   or to the end (grasp and empty, which never lets go): the cup is attached to the tool for
//!   the collision re-check then;
//! - **carry interval**: where *every* demonstration carried the object upright (the latest
//!   arrival at the first carried via-point to the earliest arrival at the first via-point
//!   after the carried ones: the pour or the place);
//! - **tilt tolerance**: the largest tilt any demonstration shows inside the carry interval
//!   (its recorded joints through FK), plus [`TILT_MARGIN`];
//! - **target pose**: the mean over the demonstrations of the tool's final position relative
//!   to the second object (trash or target).
//!
//! The "up" axis is the tool direction that pointed up at the demonstrations' nominal start
//! pose ([`splice_lfd::synth::Plan::tool_up`]).

use nalgebra::Vector3;
use serde::Serialize;
use splice_kinematics::{Kinematics, Robot};
use splice_lfd::synth::{Generated, Task, ViaPoint};

use super::defaults::{GRASP_TOLERANCE, TARGET_TOLERANCE, TILT_MARGIN};
use super::error::EvalError;

/// The independent check's targets and tolerances for one task, from its demonstrations.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Criteria {
    /// The picked object (`cup`, `object`).
    pub picked: String,
    /// Where it goes (`trash`, `target`).
    pub target: String,
    /// Grasp time (normalised, s ∈ [0, 1]).
    pub grasp_s: f64,
    /// Tool position at the grasp relative to the picked object (m, base frame axes).
    pub grasp_offset: [f64; 3],
    /// Normalised interval during which the object is in the hand (attached for collisions).
    pub held: (f64, f64),
    /// Normalised interval during which the object must stay upright.
    pub carry: (f64, f64),
    /// The free transfer (normalised): from leaving the lift to arriving before the release;
    /// where unknown obstacles are put.
    pub transfer: (f64, f64),
    /// Tool-frame axis that points up while carrying.
    pub tool_up: [f64; 3],
    /// Largest tilt (rad) allowed in the carry interval.
    pub tilt_tolerance: f64,
    /// Largest tilt (rad) a demonstration showed there.
    pub demonstrated_tilt: f64,
    /// Final tool position relative to the second object (m).
    pub target_offset: [f64; 3],
    /// Distance (m) within which the grasp counts ([`GRASP_TOLERANCE`]).
    pub grasp_tolerance: f64,
    /// Distance (m) within which the end counts ([`TARGET_TOLERANCE`]).
    pub target_tolerance: f64,
}

fn point(g: &Generated, v: ViaPoint) -> Result<&splice_lfd::synth::PlannedPoint, EvalError> {
    g.plan.point(v).ok_or_else(|| {
        EvalError::Criteria(format!(
            "demonstration `{}` has no {v} via-point",
            g.demonstration.source()
        ))
    })
}

fn mean3(v: &[Vector3<f64>]) -> [f64; 3] {
    let n = v.len().max(1) as f64;
    let s = v.iter().fold(Vector3::zeros(), |a, b| a + b) / n;
    [s.x, s.y, s.z]
}

/// Tilt (rad) of tool axis `up` (tool frame) from world up at `q`; π when FK fails.
pub fn tilt(robot: &Robot, up: &Vector3<f64>, q: &[f64]) -> f64 {
    match robot.chain.forward(q) {
        Ok(pose) => {
            let w = pose.rotation * up;
            w.cross(&Vector3::z()).norm().atan2(w.z)
        }
        Err(_) => std::f64::consts::PI,
    }
}

impl Criteria {
    /// The criteria of `task` from its synthetic demonstrations (see the module docs).
    ///
    /// # Errors
    /// [`EvalError::Criteria`] for no demonstrations, a plan without the task's via-points, a
    /// zero-length demonstration or an empty carry interval; [`EvalError::Kinematics`] for a
    /// configuration FK refuses.
    pub fn from_demonstrations(
        robot: &Robot,
        task: Task,
        demos: &[Generated],
    ) -> Result<Self, EvalError> {
        let Some(first) = demos.first() else {
            return Err(EvalError::Criteria("no demonstrations".into()));
        };
        let [picked, target] = task.object_names();
        let release = match task {
            Task::GraspAndEmpty => ViaPoint::Pour,
            Task::PickAndPlace => ViaPoint::Place,
        };
        let before_release = match task {
            Task::GraspAndEmpty => ViaPoint::PrePour,
            Task::PickAndPlace => ViaPoint::PrePlace,
        };
        let (mut grasp_s, mut held_end) = (0.0, 0.0);
        let mut carry = (0.0_f64, 1.0_f64);
        let mut transfer = (0.0_f64, 1.0_f64);
        let (mut grasp_offsets, mut target_offsets) = (Vec::new(), Vec::new());
        for g in demos {
            let d = g.plan.duration();
            if !(d.is_finite() && d > 0.0) {
                return Err(EvalError::Criteria(format!(
                    "demonstration `{}` has no duration",
                    g.demonstration.source()
                )));
            }
            let grasp = point(g, ViaPoint::Grasp)?;
            grasp_s += 0.5 * (grasp.arrive + grasp.leave) / d;
            let at_grasp = robot.chain.forward(&grasp.q)?.translation.vector;
            grasp_offsets.push(at_grasp - Vector3::from(g.plan.objects[0]));
            let last = g
                .plan
                .points
                .last()
                .ok_or_else(|| EvalError::Criteria("an empty plan".into()))?;
            let at_end = robot.chain.forward(&last.q)?.translation.vector;
            target_offsets.push(at_end - Vector3::from(g.plan.objects[1]));
            held_end += match task {
                Task::GraspAndEmpty => 1.0,
                Task::PickAndPlace => {
                    let p = point(g, release)?;
                    0.5 * (p.arrive + p.leave) / d
                }
            };
            // Carried from the first carried via-point to the next one that is not.
            let points = &g.plan.points;
            let from = points.iter().position(|p| p.carried_upright);
            let to = from.and_then(|f| (f..points.len()).find(|&i| !points[i].carried_upright));
            let (Some(from), Some(to)) = (from, to) else {
                return Err(EvalError::Criteria(format!(
                    "demonstration `{}` carries nothing upright",
                    g.demonstration.source()
                )));
            };
            carry.0 = carry.0.max(points[from].arrive / d);
            carry.1 = carry.1.min(points[to].arrive / d);
            transfer.0 = transfer.0.max(point(g, ViaPoint::Lift)?.leave / d);
            transfer.1 = transfer.1.min(point(g, before_release)?.arrive / d);
        }
        let n = demos.len() as f64;
        grasp_s /= n;
        held_end /= n;
        if carry.0 >= carry.1 || transfer.0 >= transfer.1 {
            return Err(EvalError::Criteria(format!(
                "the demonstrations share no carry interval ({carry:?}) or transfer ({transfer:?})"
            )));
        }
        let up = Vector3::from(first.plan.tool_up).normalize();
        let mut demonstrated_tilt: f64 = 0.0;
        for g in demos {
            let demo = &g.demonstration;
            let d = demo.duration();
            let t0 = demo.times().first().copied().unwrap_or(0.0);
            let mut q = vec![0.0; demo.channels().len()];
            for (k, &t) in demo.times().iter().enumerate() {
                let s = if d > 0.0 { (t - t0) / d } else { 0.0 };
                if s < carry.0 || s > carry.1 {
                    continue;
                }
                for (qj, c) in q.iter_mut().zip(demo.channels()) {
                    *qj = c[k];
                }
                demonstrated_tilt = demonstrated_tilt.max(tilt(robot, &up, &q));
            }
        }
        Ok(Self {
            picked: picked.into(),
            target: target.into(),
            grasp_s,
            grasp_offset: mean3(&grasp_offsets),
            held: (grasp_s, held_end),
            carry,
            transfer,
            tool_up: [up.x, up.y, up.z],
            tilt_tolerance: demonstrated_tilt + TILT_MARGIN,
            demonstrated_tilt,
            target_offset: mean3(&target_offsets),
            grasp_tolerance: GRASP_TOLERANCE,
            target_tolerance: TARGET_TOLERANCE,
        })
    }
}
