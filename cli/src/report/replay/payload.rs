//! The replay's JSON payload (`"format": "splice-replay", "version": 1`): everything the page
//! draws, computed here so that the page does no kinematics and draws exactly what the planner
//! checked — the robot's collision shapes, their bodies' poses at every step (forward
//! kinematics), the scene's obstacles (the table included, as the checker sees it), the objects'
//! frames, each mode's end-effector path with its kind per step, its segments, and the contacts
//! [`ArmCollision::first_collision`] finds along it.
//!
//! Numbers are rounded ([`round`]) to 0.1 mm and 1e-4 in quaternions: far below what a screen
//! shows, and it keeps a demo-sized page small.

use anyhow::{Context, Result, bail};
use nalgebra::Isometry3;
use serde::{Deserialize, Serialize};
use splice_kinematics::collision::{ArmCollision, Contact, Obstacle, Part};
use splice_kinematics::scene::Shape;
use splice_kinematics::{Kinematics, Pose, Primitive, Robot};

use super::{ModeTrajectory, ReplayInput};
use crate::report::SegmentKind;

/// The payload's `format` field.
pub(crate) const FORMAT: &str = "splice-replay";
/// The payload's `version` field; bumped on any change that an older page cannot read.
pub(crate) const VERSION: u32 = 1;

/// Decimal places kept in positions (m) and quaternion components.
const POSE_DECIMALS: i32 = 4;
/// Decimal places kept in times (s).
const TIME_DECIMALS: i32 = 3;

/// The whole payload.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct Payload {
    /// Always [`FORMAT`].
    pub(crate) format: String,
    /// Always [`VERSION`].
    pub(crate) version: u32,
    /// A line for the page's header.
    pub(crate) title: String,
    /// Colour (`#rrggbb`) and legend label of every segment kind, by its JSON name.
    pub(crate) kinds: Vec<KindStyle>,
    /// The robot's bodies and collision shapes.
    pub(crate) robot: RobotGeometry,
    /// Obstacles, objects, table.
    pub(crate) scene: SceneGeometry,
    /// The motions, each with its own poses, path and contacts.
    pub(crate) modes: Vec<ModePayload>,
}

/// How one segment kind is drawn.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct KindStyle {
    /// `kept`, `planned`, `infeasible` or `gp`, as in the trajectory CSV's `source`.
    pub(crate) kind: String,
    /// Legend label.
    pub(crate) label: String,
    /// `#rrggbb`, the SVG figures' colour.
    pub(crate) colour: String,
}

/// The robot as the checker sees it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RobotGeometry {
    /// Robot name.
    pub(crate) name: String,
    /// Body names: 0 = base, i = the child link of joint i, dof + 1 = the tool frame.
    pub(crate) bodies: Vec<String>,
    /// Every collision shape, posed in its body's frame.
    pub(crate) shapes: Vec<BodyShape>,
}

/// One collision shape of the robot.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct BodyShape {
    /// Body index into [`RobotGeometry::bodies`].
    pub(crate) body: usize,
    /// The primitive, in the scene format's JSON form (`{"capsule": {"radius", "half_height"}}`,
    /// axis along local z).
    pub(crate) shape: Shape,
    /// Pose in the body's frame: `[x, y, z, qx, qy, qz, qw]`.
    pub(crate) pose: [f64; 7],
}

/// The scene as the checker sees it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct SceneGeometry {
    /// The checker's list: the scene's obstacles, the table (named `table`) if there is one,
    /// then any the command adds (e.g. scene objects that are not frames of the skill), so a
    /// contact's obstacle is found here by name.
    pub(crate) obstacles: Vec<ObstacleGeometry>,
    /// The objects (3-D ones only) with their frames.
    pub(crate) objects: Vec<ObjectFrame>,
    /// Height of the table top (m), if there is a table.
    pub(crate) table_height: Option<f64>,
}

/// One obstacle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ObstacleGeometry {
    /// Name (contacts refer to it).
    pub(crate) name: String,
    /// The primitive.
    pub(crate) shape: Shape,
    /// Pose in the base frame: `[x, y, z, qx, qy, qz, qw]`.
    pub(crate) pose: [f64; 7],
}

/// One object and its frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ObjectFrame {
    /// Name.
    pub(crate) name: String,
    /// Pose in the base frame: `[x, y, z, qx, qy, qz, qw]`.
    pub(crate) pose: [f64; 7],
}

/// One motion.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ModePayload {
    /// Its name (`GP only`, `hybrid`).
    pub(crate) label: String,
    /// Time of each step (s).
    pub(crate) times: Vec<f64>,
    /// Kind of each step (`kept`, `planned`, `infeasible`, `gp`).
    pub(crate) kinds: Vec<String>,
    /// Runs of equal kind.
    pub(crate) segments: Vec<Segment>,
    /// Per step, the pose `[x, y, z, qx, qy, qz, qw]` of every body (as
    /// [`RobotGeometry::bodies`]).
    pub(crate) poses: Vec<Vec<[f64; 7]>>,
    /// The end effector (tool frame origin) at each step.
    pub(crate) ee: Vec<[f64; 3]>,
    /// Every step at which the checker finds a collision, with what touches what.
    pub(crate) contacts: Vec<ContactMark>,
    /// The object carried by the tool, if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(crate) carried: Option<CarriedGeometry>,
}

/// An object attached to the tool frame from one step on (checked with the arm from then).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct CarriedGeometry {
    /// Its name (contacts name it as the touching part).
    pub(crate) name: String,
    /// The primitive.
    pub(crate) shape: Shape,
    /// Pose in the tool frame: `[x, y, z, qx, qy, qz, qw]`.
    pub(crate) pose: [f64; 7],
    /// The first step it is carried at.
    pub(crate) from_step: usize,
}

/// A run of steps of one kind.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct Segment {
    /// The kind.
    pub(crate) kind: String,
    /// First step.
    pub(crate) first: usize,
    /// Last step (inclusive).
    pub(crate) last: usize,
}

/// A collision at one step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ContactMark {
    /// The step.
    pub(crate) step: usize,
    /// The touching robot body's name.
    pub(crate) link: String,
    /// Its index into [`RobotGeometry::bodies`].
    pub(crate) body: usize,
    /// The obstacle touched, or for a self-collision the other body's name.
    pub(crate) obstacle: String,
    /// Whether the other part is one of the robot's own bodies.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub(crate) self_collision: bool,
    /// Whether the touching part is the carried object (`link` is then its name).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub(crate) carried: bool,
}

/// The JSON name of a kind (the trajectory CSV's `source`).
pub(crate) fn kind_name(kind: SegmentKind) -> &'static str {
    match kind {
        SegmentKind::Kept => "kept",
        SegmentKind::Planned => "planned",
        SegmentKind::Infeasible => "infeasible",
        SegmentKind::Gp => "gp",
    }
}

/// `x` rounded to `decimals` places (non-finite values are refused before this).
fn round(x: f64, decimals: i32) -> f64 {
    let s = 10f64.powi(decimals);
    let r = (x * s).round() / s;
    // No "-0" in the page.
    if r == 0.0 { 0.0 } else { r }
}

/// A pose as `[x, y, z, qx, qy, qz, qw]`, rounded.
fn pose7(p: &Pose) -> [f64; 7] {
    let t = p.translation.vector;
    let q = p.rotation.coords;
    [t.x, t.y, t.z, q.x, q.y, q.z, q.w].map(|v| round(v, POSE_DECIMALS))
}

/// The scene format's form of a primitive.
fn shape_of(p: &Primitive) -> Shape {
    match *p {
        Primitive::Box { half_extents } => Shape::Box { half_extents },
        Primitive::Sphere { radius } => Shape::Sphere { radius },
        Primitive::Cylinder {
            radius,
            half_length,
        } => Shape::Cylinder {
            radius,
            half_height: half_length,
        },
        Primitive::Capsule {
            radius,
            half_length,
        } => Shape::Capsule {
            radius,
            half_height: half_length,
        },
    }
}

/// Sizes rounded like positions, but never to zero (a 0.03 mm radius stays visible and valid).
fn rounded_shape(s: Shape) -> Shape {
    let r = |x: f64| {
        let v = round(x, POSE_DECIMALS);
        if v == 0.0 && x > 0.0 { x } else { v }
    };
    match s {
        Shape::Box { half_extents } => Shape::Box {
            half_extents: half_extents.map(r),
        },
        Shape::Sphere { radius } => Shape::Sphere { radius: r(radius) },
        Shape::Cylinder {
            radius,
            half_height,
        } => Shape::Cylinder {
            radius: r(radius),
            half_height: r(half_height),
        },
        Shape::Capsule {
            radius,
            half_height,
        } => Shape::Capsule {
            radius: r(radius),
            half_height: r(half_height),
        },
    }
}

fn hex(c: plotters::style::RGBColor) -> String {
    format!("#{:02x}{:02x}{:02x}", c.0, c.1, c.2)
}

/// Builds the payload: forward kinematics and the collision check of every step of every mode.
///
/// # Errors
/// No mode; a mode whose `q`, `times` and `kinds` differ in length or that has no step; a
/// configuration of the wrong length or with a non-finite value (named by mode and step); a
/// scene the checker refuses.
pub(crate) fn build(input: &ReplayInput<'_>) -> Result<Payload> {
    let robot = input.robot;
    if input.modes.is_empty() {
        bail!("a replay needs at least one motion");
    }
    let mut all: Vec<Obstacle> = input
        .scene
        .collision_obstacles()
        .context("the replay's scene")?;
    all.extend(input.extra_obstacles.iter().cloned());
    let checker = ArmCollision::new(robot, &all, &[]).context("the replay's obstacles")?;
    let obstacles = all
        .iter()
        .map(|o| ObstacleGeometry {
            name: o.name.clone(),
            shape: rounded_shape(shape_of(&o.shape)),
            pose: pose7(&o.pose),
        })
        .collect();
    let objects = input
        .scene
        .objects
        .iter()
        .filter_map(|o| {
            input.scene.object_pose(&o.name).map(|p| ObjectFrame {
                name: o.name.clone(),
                pose: pose7(&p),
            })
        })
        .collect();
    // `link_names` has `dof + 2` entries (base, each joint's child link, tool frame): the
    // body numbering of the shapes.
    let names = robot.chain.link_names();
    let bodies: Vec<String> = (0..robot.chain.dof() + 2)
        .map(|b| names.get(b).cloned().unwrap_or_else(|| format!("body {b}")))
        .collect();
    let shapes = robot
        .shapes
        .iter()
        .map(|s| BodyShape {
            body: s.body,
            shape: rounded_shape(shape_of(&s.shape)),
            pose: pose7(&s.pose),
        })
        .collect();
    let modes = input
        .modes
        .iter()
        .map(|m| mode_payload(robot, &all, &checker, &bodies, m))
        .collect::<Result<Vec<_>>>()?;
    Ok(Payload {
        format: FORMAT.to_owned(),
        version: VERSION,
        title: input.title.clone(),
        kinds: SegmentKind::ALL
            .iter()
            .map(|&k| KindStyle {
                kind: kind_name(k).to_owned(),
                label: k.label().to_owned(),
                colour: hex(k.colour()),
            })
            .collect(),
        robot: RobotGeometry {
            name: robot.name.clone(),
            bodies,
            shapes,
        },
        scene: SceneGeometry {
            obstacles,
            objects,
            table_height: input.scene.table_height,
        },
        modes,
    })
}

fn mode_payload(
    robot: &Robot,
    obstacles: &[Obstacle],
    checker: &ArmCollision,
    bodies: &[String],
    m: &ModeTrajectory,
) -> Result<ModePayload> {
    let n = m.q.len();
    if n == 0 {
        bail!("motion `{}` has no step", m.label);
    }
    if m.times.len() != n || m.kinds.len() != n {
        bail!(
            "motion `{}`: {} configurations, {} times, {} kinds (one each per step)",
            m.label,
            n,
            m.times.len(),
            m.kinds.len()
        );
    }
    // With a carried object: a second checker, used from its first step on.
    let carrying = match &m.carried {
        None => None,
        Some(c) => Some(
            ArmCollision::new(robot, obstacles, std::slice::from_ref(&c.attachment)).with_context(
                || format!("motion `{}`: the carried `{}`", m.label, c.attachment.name),
            )?,
        ),
    };
    let dof = robot.chain.dof();
    let mut frames = vec![Isometry3::identity(); dof + 1];
    let mut poses = Vec::with_capacity(n);
    let mut ee = Vec::with_capacity(n);
    let mut contacts = Vec::new();
    for (step, q) in m.q.iter().enumerate() {
        let at = || format!("motion `{}`, step {step}", m.label);
        if let Some(t) = m.times.get(step)
            && !t.is_finite()
        {
            bail!("{}: time {t} is not finite", at());
        }
        robot.chain.frames_into(q, &mut frames).with_context(at)?;
        let mut step_poses = Vec::with_capacity(dof + 2);
        step_poses.push(pose7(&Isometry3::identity()));
        step_poses.extend(frames.iter().map(pose7));
        poses.push(step_poses);
        let tool = frames[dof].translation.vector;
        ee.push([tool.x, tool.y, tool.z].map(|v| round(v, POSE_DECIMALS)));
        let name = |b: usize| {
            bodies
                .get(b)
                .cloned()
                .unwrap_or_else(|| format!("body {b}"))
        };
        let checker = match (&carrying, &m.carried) {
            (Some(c), Some(from)) if step >= from.from_step => c,
            _ => checker,
        };
        match checker.first_collision(q).with_context(at)? {
            None => {}
            Some(Contact::Obstacle { part, obstacle }) => {
                let (body, link, carried) = match part {
                    Part::Link(b) => (b, name(b), false),
                    Part::Attached(_) => (dof + 1, checker.part_name(part).to_owned(), true),
                };
                contacts.push(ContactMark {
                    step,
                    link,
                    body,
                    obstacle: checker.obstacle_name(obstacle).to_owned(),
                    self_collision: false,
                    carried,
                });
            }
            Some(Contact::SelfCollision { a, b }) => contacts.push(ContactMark {
                step,
                link: name(a),
                body: a,
                obstacle: name(b),
                self_collision: true,
                carried: false,
            }),
        }
    }
    let mut segments: Vec<Segment> = Vec::new();
    for (step, &k) in m.kinds.iter().enumerate() {
        let kind = kind_name(k);
        match segments.last_mut() {
            Some(s) if s.kind == kind => s.last = step,
            _ => segments.push(Segment {
                kind: kind.to_owned(),
                first: step,
                last: step,
            }),
        }
    }
    Ok(ModePayload {
        label: m.label.clone(),
        times: m.times.iter().map(|&t| round(t, TIME_DECIMALS)).collect(),
        kinds: m.kinds.iter().map(|&k| kind_name(k).to_owned()).collect(),
        segments,
        poses,
        ee,
        contacts,
        carried: m.carried.as_ref().map(|c| CarriedGeometry {
            name: c.attachment.name.clone(),
            shape: rounded_shape(shape_of(&c.attachment.shape)),
            pose: pose7(&c.attachment.pose),
            from_step: c.from_step,
        }),
    })
}

/// The payload as JSON that can sit inside a `<script>` element: `</` is written `<\/` (the
/// same string to a JSON reader), so no name can close the element.
pub(crate) fn to_script_json(payload: &Payload) -> Result<String> {
    let text = serde_json::to_string(payload).context("writing the replay's JSON")?;
    Ok(text.replace("</", "<\\/"))
}

/// Quaternion check used by the tests: a rounded pose's rotation is still a rotation.
#[cfg(test)]
pub(crate) fn rotation_of(p: &[f64; 7]) -> nalgebra::UnitQuaternion<f64> {
    nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(p[6], p[3], p[4], p[5]))
}
