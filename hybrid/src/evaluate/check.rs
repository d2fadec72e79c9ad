//! The independent success check: a trajectory is judged by what it does in the scene, not by
//! what the mode that made it reports (issue 12).
//!
//! - **Collisions** are re-checked at 10× finer resolution: between consecutive samples at
//!   least [`FINE_SUBSTEPS`] configurations (linear in joint space, as the trajectory is
//!   executed), and more where a step is longer than [`FINE_MAX_STEP`] (a tenth of the
//!   planners' own motion resolution). The collision model is built
//!   afresh from the scene ([`ArmCollision::from_scene`]), with the cup attached to the tool
//!   while it is held ([`Criteria::held`](super::Criteria::held)), rigidly where the trajectory itself held it at the
//!   grasp time; joint limits are checked at the same configurations.
//! - **Grasp**: the tool point within [`Criteria::grasp_tolerance`](super::Criteria::grasp_tolerance) of the grasp pose (the
//!   demonstrations' cup-relative grasp point on the scene's cup) at the grasp time.
//! - **Tilt**: the tool's up axis within [`Criteria::tilt_tolerance`](super::Criteria::tilt_tolerance) of world up at every
//!   re-checked configuration in the carry interval.
//! - **Target**: the last configuration's tool point within [`Criteria::target_tolerance`](super::Criteria::target_tolerance) of
//!   the target pose.
//!
//! The minimum clearance is taken at the trajectory's own samples (a parry distance query per
//! shape and obstacle costs about 100× a collision test; sub-sampling it would dominate the
//! run) and is 0 when the fine re-check found a contact.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use serde::Serialize;
use splice_kinematics::collision::{ArmCollision, Attachment, Contact, Part};
use splice_kinematics::{Kinematics, Primitive, Scene};

use super::criteria::tilt;
use super::defaults::{
    CUP_BASE_CLEARANCE, CUP_HALF_HEIGHT, CUP_RADIUS, FINE_MAX_STEP, FINE_SUBSTEPS,
};
use super::error::EvalError;
use super::report::CauseKind;
use super::setup::Setup;
use super::trajectory::{Trajectory, lerp};

/// `value ≤ bound`, false for NaN.
fn within(value: f64, bound: f64) -> bool {
    value <= bound
}

/// What the check found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Verdict {
    /// Why the trajectory cannot be executed at all (then nothing else was checked).
    pub defect: Option<String>,
    /// The first contact found (time, part, obstacle).
    pub collision: Option<String>,
    /// The first configuration outside the joint limits (time, joint).
    pub out_of_limits: Option<String>,
    /// Distance (m) of the tool point from the grasp pose at the grasp time.
    pub grasp_error: f64,
    /// Distance (m) of the last tool point from the target pose.
    pub end_error: f64,
    /// Largest tilt (rad) in the carry interval.
    pub max_tilt: f64,
    /// Smallest distance (m) between the arm (and held cup) and any obstacle.
    pub min_clearance: f64,
}

impl Verdict {
    /// The first criterion the trajectory fails, in the order: not executable, collision,
    /// joint limits, lost grasp, tilt, missed target; `None` when it passes.
    pub fn failure(&self, setup: &Setup) -> Option<CauseKind> {
        let c = &setup.criteria;
        if self.defect.is_some() {
            Some(CauseKind::InvalidTrajectory)
        } else if self.collision.is_some() {
            Some(CauseKind::Collision)
        } else if self.out_of_limits.is_some() {
            Some(CauseKind::OutOfLimits)
        } else if !within(self.grasp_error, c.grasp_tolerance) {
            Some(CauseKind::LostGrasp)
        } else if !within(self.max_tilt, c.tilt_tolerance) {
            Some(CauseKind::Tilt)
        } else if !within(self.end_error, c.target_tolerance) {
            Some(CauseKind::MissedTarget)
        } else {
            None
        }
    }

    fn defective(reason: String) -> Self {
        Self {
            defect: Some(reason),
            collision: None,
            out_of_limits: None,
            grasp_error: f64::INFINITY,
            end_error: f64::INFINITY,
            max_tilt: f64::INFINITY,
            min_clearance: 0.0,
        }
    }
}

/// The cup as an attachment, held where the tool is at `q_grasp`: a cylinder standing on the
/// picked object's position. `None` when the scene lacks the object or FK refuses `q_grasp`.
pub fn cup_attachment(setup: &Setup, scene: &Scene, q_grasp: &[f64]) -> Option<Attachment> {
    let p = &scene.object(&setup.criteria.picked)?.position;
    if p.len() != 3 {
        return None;
    }
    let cup = Isometry3::from_parts(
        Translation3::new(p[0], p[1], p[2] + CUP_BASE_CLEARANCE + CUP_HALF_HEIGHT),
        UnitQuaternion::identity(),
    );
    let tool = setup.robot.chain.forward(q_grasp).ok()?;
    Some(Attachment {
        name: setup.criteria.picked.clone(),
        shape: Primitive::Cylinder {
            radius: CUP_RADIUS,
            half_length: CUP_HALF_HEIGHT,
        },
        pose: tool.inverse() * cup,
    })
}

fn describe(cc: &ArmCollision, contact: Contact) -> String {
    match contact {
        Contact::Obstacle { part, obstacle } => {
            let what = match part {
                Part::Link(_) => "link",
                Part::Attached(_) => "held",
            };
            format!(
                "{what} `{}` touches `{}`",
                cc.part_name(part),
                cc.obstacle_name(obstacle)
            )
        }
        Contact::SelfCollision { a, b } => format!(
            "link `{}` touches link `{}`",
            cc.part_name(Part::Link(a)),
            cc.part_name(Part::Link(b))
        ),
    }
}

/// Checks `trajectory` in `scene` (see the module docs).
///
/// # Errors
/// [`EvalError::Kinematics`] when the scene's collision model cannot be built (an invalid
/// scene).
pub fn check(setup: &Setup, scene: &Scene, trajectory: &Trajectory) -> Result<Verdict, EvalError> {
    let robot = &setup.robot;
    let chain = &robot.chain;
    let c = &setup.criteria;
    if let Some(defect) = trajectory.defect(chain.dof()) {
        return Ok(Verdict::defective(defect));
    }
    let (Some(grasp_point), Some(target_point)) =
        (setup.grasp_point(scene), setup.target_point(scene))
    else {
        return Ok(Verdict::defective(
            "the scene lacks the task's objects".into(),
        ));
    };
    let t0 = trajectory.times[0];
    let duration = setup.skill.duration();
    let time = |s: f64| t0 + s * duration;
    let tool = |q: &[f64]| chain.forward(q).map(|p| p.translation.vector);
    let q_grasp = trajectory.at(time(c.grasp_s));
    let grasp_error = (tool(&q_grasp)? - grasp_point).norm();
    let last = trajectory.q.last().map_or(&q_grasp, |q| q);
    let end_error = (tool(last)? - target_point).norm();

    let free = ArmCollision::from_scene(robot, scene, &[])?;
    let cup = (grasp_error <= c.grasp_tolerance)
        .then(|| cup_attachment(setup, scene, &q_grasp))
        .flatten();
    let holding = match &cup {
        Some(a) => Some(ArmCollision::from_scene(
            robot,
            scene,
            std::slice::from_ref(a),
        )?),
        None => None,
    };
    let checker_at = |t: f64| match &holding {
        Some(h) if t >= time(c.held.0) && t <= time(c.held.1) => h,
        _ => &free,
    };
    let up = Vector3::from(c.tool_up);
    let mut collision = None;
    let mut out_of_limits = None;
    let mut max_tilt: f64 = 0.0;
    let mut visit = |t: f64, q: &[f64]| {
        if collision.is_none() {
            let cc = checker_at(t);
            if let Ok(Some(contact)) = cc.first_collision(q) {
                collision = Some(format!("t = {t:.3} s: {}", describe(cc, contact)));
            }
        }
        if out_of_limits.is_none()
            && let Err(e) = chain.check_limits(q)
        {
            out_of_limits = Some(format!("t = {t:.3} s: {e}"));
        }
        if t >= time(c.carry.0) && t <= time(c.carry.1) {
            max_tilt = max_tilt.max(tilt(robot, &up, q));
        }
    };
    let n = trajectory.q.len();
    for k in 0..n {
        visit(trajectory.times[k], &trajectory.q[k]);
        if k + 1 == n {
            break;
        }
        let (a, b) = (&trajectory.q[k], &trajectory.q[k + 1]);
        let (ta, tb) = (trajectory.times[k], trajectory.times[k + 1]);
        let length = a
            .iter()
            .zip(b)
            .map(|(x, y)| (y - x).powi(2))
            .sum::<f64>()
            .sqrt();
        let sub = FINE_SUBSTEPS.max((length / FINE_MAX_STEP).ceil() as usize);
        for j in 1..sub {
            let f = j as f64 / sub as f64;
            visit(ta + (tb - ta) * f, &lerp(a, b, f));
        }
    }
    let min_clearance = if collision.is_some() {
        0.0
    } else {
        let mut best = f64::INFINITY;
        for (t, q) in trajectory.times.iter().zip(&trajectory.q) {
            best = best.min(checker_at(*t).clearance(q)?);
        }
        best
    };
    Ok(Verdict {
        defect: None,
        collision,
        out_of_limits,
        grasp_error,
        end_error,
        max_tilt,
        min_clearance,
    })
}
