//! One demonstration's plan: the via-points of the task for given object positions, each
//! jittered, timed and solved by inverse kinematics.
//!
//! Orientation: every via-point is an upright target (the tool direction that points up at the
//! start pose points up; yaw about the vertical is left to the IK), except the pour, whose
//! upright direction is turned by the pouring tilt. Each IK is seeded at the previous via-point's
//! solution (the first at the start pose), so a redundant arm stays near its start posture and
//! consecutive via-points are close in joint space.

use std::fmt;

use nalgebra::{Unit, Vector3};
use splice_kinematics::Robot;
use splice_kinematics::ik::{DlsIk, IkError, IkSolver, IkTarget};

use super::noise::Noise;
use super::params::{Approach, SynthParams, Task};
use crate::defaults as d;
use crate::error::SynthError;

/// The via-points of the two tasks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ViaPoint {
    /// The (jittered) start configuration.
    Start,
    /// Before the grasp, `approach_distance` back along the approach.
    PreGrasp,
    /// At the grasp pose (the hand rests here for `grasp_dwell`).
    Grasp,
    /// Straight above the grasp by `lift_height`.
    Lift,
    /// The free transfer: above the midpoint of lift and pre-pour / pre-place.
    Carry,
    /// Beside the trash, still upright.
    PrePour,
    /// Beside the trash, tilted by `pour_tilt` (the hand rests here for `release_dwell`).
    Pour,
    /// Moved back: above the trash upright again, or back from the placed object.
    Retreat,
    /// Before the place point, `approach_distance` back along the approach.
    PrePlace,
    /// At the target (the hand rests here for `release_dwell`, releasing).
    Place,
}

impl fmt::Display for ViaPoint {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            ViaPoint::Start => "start",
            ViaPoint::PreGrasp => "pre-grasp",
            ViaPoint::Grasp => "grasp",
            ViaPoint::Lift => "lift",
            ViaPoint::Carry => "carry",
            ViaPoint::PrePour => "pre-pour",
            ViaPoint::Pour => "pour",
            ViaPoint::Retreat => "retreat",
            ViaPoint::PrePlace => "pre-place",
            ViaPoint::Place => "place",
        })
    }
}

/// How precisely a human hits a via-point: which jitter of [`super::Variation`] applies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Precision {
    /// Not jittered (the position is another via-point's).
    Inherited,
    Precise,
    Near,
    Transfer,
}

/// A solved via-point of one demonstration.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannedPoint {
    /// Which via-point.
    pub via_point: ViaPoint,
    /// Tool-frame origin asked for, jitter included (robot base frame, m); the start's FK.
    pub target: [f64; 3],
    /// The upright direction in tool coordinates asked for (the tilted one at the pour).
    pub tool_up: [f64; 3],
    /// The IK solution (rad), inside the joint limits.
    pub q: Vec<f64>,
    /// When the hand arrives (s from the demonstration's start).
    pub arrive: f64,
    /// When it leaves (s); later than `arrive` at a dwell.
    pub leave: f64,
    /// Whether the object is carried upright from here to the next via-point.
    pub carried_upright: bool,
}

/// One demonstration's plan.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// The two objects' positions in this demonstration ([`Task::object_names`] order).
    pub objects: [[f64; 3]; 2],
    /// The upright direction in tool coordinates (world up seen from the tool at the start pose).
    pub tool_up: [f64; 3],
    /// The via-points in order.
    pub points: Vec<PlannedPoint>,
}

impl Plan {
    /// The scene of this demonstration's objects (named as `task` names them), e.g. to
    /// reproduce a skill where this demonstration's objects stood.
    pub fn scene(&self, task: Task) -> splice_kinematics::Scene {
        let names = task.object_names();
        splice_kinematics::Scene {
            objects: names
                .iter()
                .zip(&self.objects)
                .map(|(name, p)| splice_kinematics::scene::SceneObject::at(name, p))
                .collect(),
            ..splice_kinematics::Scene::default()
        }
    }

    /// Total duration (s): the last via-point's departure.
    pub fn duration(&self) -> f64 {
        self.points.last().map_or(0.0, |p| p.leave)
    }

    /// The first planned point of this kind.
    pub fn point(&self, via_point: ViaPoint) -> Option<&PlannedPoint> {
        self.points.iter().find(|p| p.via_point == via_point)
    }
}

/// One step of a task's recipe.
struct Step {
    via_point: ViaPoint,
    /// Which object the via-point is defined by (0 or 1).
    object: usize,
    precision: Precision,
    /// Nominal duration of the segment arriving here (s).
    duration: f64,
    /// Rest here (s).
    dwell: f64,
    tilted: bool,
    carried_upright: bool,
}

/// Unit horizontal direction from the robot base to `p` (x for a point above the base).
fn radial(p: &Vector3<f64>) -> Vector3<f64> {
    let h = Vector3::new(p.x, p.y, 0.0);
    let n = h.norm();
    if n > 1e-9 { h / n } else { Vector3::x() }
}

fn add(a: [f64; 3], b: [f64; 3]) -> Vector3<f64> {
    Vector3::new(a[0] + b[0], a[1] + b[1], a[2] + b[2])
}

/// The nominal tool positions of the task's via-points (no jitter) for these objects.
struct Targets {
    grasp: Vector3<f64>,
    pre_grasp: Vector3<f64>,
    lift: Vector3<f64>,
    release: Vector3<f64>,
    pre_release: Vector3<f64>,
    carry: Vector3<f64>,
    retreat: Vector3<f64>,
}

fn targets(params: &SynthParams, objects: &[[f64; 3]; 2]) -> Targets {
    let g = &params.geometry;
    let up = Vector3::z();
    let before = |p: &Vector3<f64>| match params.embodiment.approach {
        Approach::Radial => p - radial(p) * g.approach_distance,
        Approach::Down => p + up * g.approach_distance,
    };
    let grasp = add(objects[0], g.grasp_offset);
    let release = add(objects[1], g.release_offset);
    let lift = grasp + up * g.lift_height;
    let pre_release = match params.task {
        Task::GraspAndEmpty => release,
        Task::PickAndPlace => before(&release),
    };
    let carry = (lift + pre_release) / 2.0 + up * g.carry_raise;
    let retreat = match params.task {
        Task::GraspAndEmpty => release + up * g.retreat,
        Task::PickAndPlace => before(&release),
    };
    Targets {
        pre_grasp: before(&grasp),
        grasp,
        lift,
        release,
        pre_release,
        carry,
        retreat,
    }
}

fn recipe(params: &SynthParams) -> Vec<Step> {
    let g = &params.geometry;
    let step = |via_point, object, precision, duration, dwell| Step {
        via_point,
        object,
        precision,
        duration,
        dwell,
        tilted: false,
        carried_upright: false,
    };
    let (long, short) = (d::SYNTH_SEGMENT, d::SYNTH_SHORT_SEGMENT);
    let mut steps = vec![
        step(ViaPoint::PreGrasp, 0, Precision::Near, long, 0.0),
        step(ViaPoint::Grasp, 0, Precision::Precise, short, g.grasp_dwell),
        step(ViaPoint::Lift, 0, Precision::Near, short, 0.0),
        step(ViaPoint::Carry, 1, Precision::Transfer, long, 0.0),
    ];
    match params.task {
        Task::GraspAndEmpty => {
            steps.push(step(ViaPoint::PrePour, 1, Precision::Precise, long, 0.0));
            steps.push(Step {
                tilted: true,
                ..step(
                    ViaPoint::Pour,
                    1,
                    Precision::Inherited,
                    short,
                    g.release_dwell,
                )
            });
            if g.retreat > 0.0 {
                steps.push(step(ViaPoint::Retreat, 1, Precision::Near, short, 0.0));
            }
        }
        Task::PickAndPlace => {
            steps.push(step(ViaPoint::PrePlace, 1, Precision::Near, long, 0.0));
            steps.push(step(
                ViaPoint::Place,
                1,
                Precision::Precise,
                short,
                g.release_dwell,
            ));
            steps.push(step(ViaPoint::Retreat, 1, Precision::Near, short, 0.0));
        }
    }
    // The object is held upright from the grasp until the pour, or until it is placed.
    let last_carried = match params.task {
        Task::GraspAndEmpty => ViaPoint::PrePour,
        Task::PickAndPlace => ViaPoint::Place,
    };
    let mut carrying = false;
    for s in &mut steps {
        if s.via_point == ViaPoint::Grasp {
            carrying = true;
        }
        if s.via_point == last_carried {
            carrying = false;
        }
        s.carried_upright = carrying;
    }
    steps
}

/// The tool direction that must point up when the cup is tilted by `angle` about `axis`
/// (tool coordinates; `axis` is made perpendicular to `up` first).
pub(crate) fn tilted_up(
    up: &Unit<Vector3<f64>>,
    axis: [f64; 3],
    angle: f64,
) -> Option<Unit<Vector3<f64>>> {
    let a = Vector3::from(axis);
    let a = a - up.into_inner() * a.dot(up);
    let a = Unit::try_new(a, 1e-9)?;
    let u = up.into_inner();
    Some(Unit::new_normalize(
        u * angle.cos() + a.cross(&u) * angle.sin(),
    ))
}

/// Random factor of a duration: 1 + N(0, std²), at least [`d::SYNTH_MIN_TIME_FACTOR`].
fn time_factor(noise: &mut Noise, std: f64) -> f64 {
    (1.0 + noise.gauss(std)).max(d::SYNTH_MIN_TIME_FACTOR)
}

/// Plans demonstration `demo` for the given objects and jittered start configuration; the
/// random draws (timing, via-point jitter) come from `noise` in a fixed order.
pub(crate) fn plan(
    robot: &Robot,
    params: &SynthParams,
    demo: usize,
    objects: [[f64; 3]; 2],
    start: Vec<f64>,
    tool_up: Unit<Vector3<f64>>,
    noise: &mut Noise,
) -> Result<Plan, SynthError> {
    use splice_kinematics::Kinematics;
    let v = &params.variation;
    let names = params.task.object_names();
    let t = targets(params, &objects);
    let pour_up = tilted_up(
        &tool_up,
        params.embodiment.tilt_axis,
        params.geometry.pour_tilt,
    )
    .ok_or(SynthError::InvalidParameter {
        name: "embodiment.tilt_axis",
        value: params.embodiment.tilt_axis[0],
        reason: "must not be parallel to the tool's upright direction",
    })?;
    let speed = time_factor(noise, v.total_time);
    let start_pose = robot
        .chain
        .forward(&start)
        .map_err(|source| SynthError::StartPose { source })?;
    let p0 = start_pose.translation.vector;
    let mut points = vec![PlannedPoint {
        via_point: ViaPoint::Start,
        target: [p0.x, p0.y, p0.z],
        tool_up: tool_up.into_inner().into(),
        q: start,
        arrive: 0.0,
        leave: 0.0,
        carried_upright: false,
    }];
    let ik = DlsIk::default();
    // The last via-point's position, for a via-point that inherits it (the pour: tilting in place).
    let mut previous = p0;
    for step in recipe(params) {
        let nominal = match step.via_point {
            ViaPoint::Start => p0,
            ViaPoint::PreGrasp => t.pre_grasp,
            ViaPoint::Grasp => t.grasp,
            ViaPoint::Lift => t.lift,
            ViaPoint::Carry => t.carry,
            ViaPoint::PrePour | ViaPoint::PrePlace => t.pre_release,
            ViaPoint::Pour | ViaPoint::Place => t.release,
            ViaPoint::Retreat => t.retreat,
        };
        let std = match step.precision {
            Precision::Inherited => None,
            Precision::Precise => Some(v.precise_jitter),
            Precision::Near => Some(v.near_jitter),
            Precision::Transfer => Some(v.transfer_jitter),
        };
        let up = if step.tilted { pour_up } else { tool_up };
        let (seed, last_leave) = points
            .last()
            .map(|p| (p.q.clone(), p.leave))
            .unwrap_or_default();
        let solve = |position: Vector3<f64>| {
            let goal = IkTarget::Upright {
                position,
                tool_up: up,
            };
            ik.solve(&robot.chain, &goal, &seed)
        };
        // A human adapts a via-point they cannot reach: a jittered target the arm cannot reach is
        // redrawn a few times, then the nominal one is used; only an unreachable nominal target
        // is an error.
        let mut solved = None;
        if let Some(std) = std {
            for _ in 0..d::SYNTH_JITTER_REDRAWS {
                let target = nominal + Vector3::from(noise.gauss3(std));
                if let Ok(sol) = solve(target) {
                    solved = Some((target, sol.q));
                    break;
                }
            }
        }
        let fallback = if std.is_some() { nominal } else { previous };
        let (target, q) = match solved {
            Some(found) => found,
            None => match solve(fallback) {
                Ok(sol) => (fallback, sol.q),
                Err(e) => {
                    let (pos_err, rot_err) = match e {
                        IkError::NotConverged {
                            pos_err, rot_err, ..
                        } => (pos_err, rot_err),
                        _ => (f64::INFINITY, f64::INFINITY),
                    };
                    return Err(SynthError::Unreachable {
                        demo,
                        via_point: step.via_point,
                        object: names[step.object],
                        target: [fallback.x, fallback.y, fallback.z],
                        pos_err,
                        rot_err,
                    });
                }
            },
        };
        previous = target;
        let arrive = last_leave + step.duration * speed * time_factor(noise, v.segment_time);
        let leave = arrive + step.dwell * speed * time_factor(noise, v.segment_time);
        points.push(PlannedPoint {
            via_point: step.via_point,
            target: [target.x, target.y, target.z],
            tool_up: up.into_inner().into(),
            q,
            arrive,
            leave,
            carried_upright: step.carried_upright,
        });
    }
    Ok(Plan {
        objects,
        tool_up: tool_up.into_inner().into(),
        points,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tilted_up_turns_by_the_angle_and_stays_perpendicular_to_the_axis() {
        let up = Vector3::z_axis();
        let t = tilted_up(&up, [1.0, 0.0, 0.3], 0.7).unwrap();
        assert!((t.dot(&up).acos() - 0.7).abs() < 1e-12);
        assert!(t.x.abs() < 1e-12);
        assert!(tilted_up(&up, [0.0, 0.0, 2.0], 0.7).is_none());
    }

    #[test]
    fn carried_flags_cover_grasp_to_pre_pour() {
        let p = SynthParams::katana(Task::GraspAndEmpty);
        let flags: Vec<_> = recipe(&p)
            .iter()
            .map(|s| (s.via_point, s.carried_upright))
            .collect();
        assert_eq!(
            flags,
            vec![
                (ViaPoint::PreGrasp, false),
                (ViaPoint::Grasp, true),
                (ViaPoint::Lift, true),
                (ViaPoint::Carry, true),
                (ViaPoint::PrePour, false),
                (ViaPoint::Pour, false),
            ]
        );
    }
}
