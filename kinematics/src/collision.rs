//! Scene and arm collision checking with parry3d-f64.
//!
//! [`ArmCollision`] answers "is configuration q collision-free?" for every link shape against
//! every obstacle, for attached objects (a grasped cup moving with the tool frame) against every
//! obstacle, and for link pairs that are neither adjacent nor in the robot's allowed list.
//! Queries take `&self`, allocate nothing (per-query data lives in fixed-size stack arrays of
//! [`crate::defaults::MAX_DOF`] / [`crate::defaults::MAX_SHAPES`] entries) and can run from
//! many threads at once.
//!
//! Self-collision pairs are the robot's [`Robot::checked_pairs`] when it has them, else every
//! pair of non-adjacent bodies minus [`Robot::allowed_pairs`].
//!
//! Culling is hierarchical: each body's shapes (in runs of at most six) are enclosed by one
//! sphere, so a body far from an obstacle (or from another body) costs one distance test however
//! many shapes it carries (the 59-sphere Panda has 690 sphere pairs to check, most skipped this
//! way), and only the shapes of groups that pass are placed in the world. Then every
//! pair is tested with the shapes' bounding spheres; only overlapping spheres reach parry's exact
//! test. Two spheres are tested directly and collide only when they overlap (centre distance
//! strictly below the sum of the radii), as in VAMP, whose spheres define the validity of the
//! shared robot problems; parry's test, used for every other pair, also counts touching shapes
//! as colliding (the difference is a contact at exactly zero distance). Attached objects are not checked against the robot's own links (a grasped object touches
//! the gripper by construction). A pair parry cannot handle counts as a collision (conservative).

use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use parry3d_f64::query;
use parry3d_f64::shape::{Ball, Capsule, Cuboid, Cylinder, Shape};

use crate::Pose;
use crate::defaults::{MAX_DOF, MAX_SHAPES};
use crate::error::{KinError, Result};
use crate::frame::Frame;
use crate::kinematics::Kinematics;
use crate::robot::Robot;
use crate::scene::Scene;
use crate::shape::Primitive;

/// A static obstacle of the scene.
#[derive(Debug, Clone, PartialEq)]
pub struct Obstacle {
    /// Name, reported in contacts.
    pub name: String,
    /// Shape.
    pub shape: Primitive,
    /// Pose in the robot's base frame.
    pub pose: Pose,
}

impl Obstacle {
    /// An obstacle.
    pub fn new(name: &str, shape: Primitive, pose: Pose) -> Self {
        Self {
            name: name.to_owned(),
            shape,
            pose,
        }
    }
}

/// An object rigidly attached to the tool frame (e.g. a grasped cup).
#[derive(Debug, Clone, PartialEq)]
pub struct Attachment {
    /// Name, reported in contacts.
    pub name: String,
    /// Shape.
    pub shape: Primitive,
    /// Pose in the tool frame.
    pub pose: Pose,
}

/// What is in contact with what.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Part {
    /// A robot body (0 = base, i = child link of joint i, dof + 1 = tool frame).
    Link(usize),
    /// An attached object (index into the attachments).
    Attached(usize),
}

/// A collision found by [`ArmCollision::first_collision`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Contact {
    /// A robot part touches an obstacle (index into the scene's obstacles).
    Obstacle {
        /// The robot part.
        part: Part,
        /// Obstacle index.
        obstacle: usize,
    },
    /// Two robot bodies touch.
    SelfCollision {
        /// First body.
        a: usize,
        /// Second body.
        b: usize,
    },
}

#[derive(Debug, Clone, Copy)]
enum ParryShape {
    Cuboid(Cuboid),
    Ball(Ball),
    Cylinder(Cylinder),
    Capsule(Capsule),
}

impl ParryShape {
    /// The parry shape and the rotation from its frame to ours (parry cylinders run along y).
    fn from_primitive(p: &Primitive) -> (Self, Option<UnitQuaternion<f64>>) {
        match *p {
            Primitive::Box { half_extents } => {
                (Self::Cuboid(Cuboid::new(Vector3::from(half_extents))), None)
            }
            Primitive::Sphere { radius } => (Self::Ball(Ball::new(radius)), None),
            Primitive::Cylinder {
                radius,
                half_length,
            } => (
                Self::Cylinder(Cylinder::new(half_length, radius)),
                Some(UnitQuaternion::from_axis_angle(
                    &Vector3::x_axis(),
                    std::f64::consts::FRAC_PI_2,
                )),
            ),
            Primitive::Capsule {
                radius,
                half_length,
            } => (Self::Capsule(Capsule::new_z(half_length, radius)), None),
        }
    }

    fn ball_radius(&self) -> Option<f64> {
        match self {
            Self::Ball(b) => Some(b.radius),
            _ => None,
        }
    }

    fn as_dyn(&self) -> &dyn Shape {
        match self {
            Self::Cuboid(s) => s,
            Self::Ball(s) => s,
            Self::Cylinder(s) => s,
            Self::Capsule(s) => s,
        }
    }
}

/// Whether two spheres overlap: centre distance strictly below the sum of the radii (VAMP's
/// rule; touching spheres are free).
#[inline]
fn balls_overlap(a: &Vector3<f64>, ra: f64, b: &Vector3<f64>, rb: f64) -> bool {
    let r = ra + rb;
    (a - b).norm_squared() < r * r
}

/// Whether shapes on bodies `a` and `b` are tested against each other: the robot's checked
/// pairs when it has them, else non-adjacent bodies minus the allowed pairs (the tool frame
/// `dof + 1` counts as body `dof`). Shared by every checker, so all apply one rule.
pub(crate) fn checks_body_pair(robot: &Robot, a: usize, b: usize) -> bool {
    let dof = robot.chain.dof();
    let group = |b: usize| b.min(dof);
    let listed = |list: &[(usize, usize)]| {
        list.iter().any(|&(x, y)| {
            (group(x), group(y)) == (group(a), group(b))
                || (group(y), group(x)) == (group(a), group(b))
        })
    };
    match &robot.checked_pairs {
        Some(list) => listed(list),
        None => group(a).abs_diff(group(b)) > 1 && !listed(&robot.allowed_pairs),
    }
}

/// Most shapes in one culling group. A body with more (the spherized Panda's hand carries 18
/// spheres with its link) is split into consecutive runs, which in a URDF are neighbouring
/// spheres, so each run's enclosing sphere stays tight.
pub(crate) const GROUP_SIZE: usize = 6;

/// The shapes grouped by body (in order of first appearance; runs of at most [`GROUP_SIZE`]),
/// each group with an enclosing sphere: centred at the mean of the shape origins, radius
/// reaching every shape's bounding sphere.
fn body_groups(shapes: &[BodyShape]) -> Vec<BodyGroup> {
    let mut groups: Vec<BodyGroup> = Vec::new();
    for (i, s) in shapes.iter().enumerate() {
        match groups
            .iter_mut()
            .rev()
            .find(|g| g.body == s.body && g.shapes.len() < GROUP_SIZE)
        {
            Some(g) => g.shapes.push(i),
            None => groups.push(BodyGroup {
                body: s.body,
                center: Vector3::zeros(),
                radius: 0.0,
                shapes: vec![i],
            }),
        }
    }
    for g in &mut groups {
        let sum: Vector3<f64> = g.shapes.iter().map(|&i| shapes[i].local.p).sum();
        g.center = sum / g.shapes.len() as f64;
        g.radius = g
            .shapes
            .iter()
            .map(|&i| (shapes[i].local.p - g.center).norm() + shapes[i].radius)
            .fold(0.0, f64::max);
    }
    groups
}

/// A robot-side shape, expressed in its internal body frame.
#[derive(Debug, Clone)]
struct BodyShape {
    body: usize,
    part: Part,
    local: Frame,
    shape: ParryShape,
    radius: f64,
}

/// Robot-side shapes of one body (all, or a run of them) and a sphere enclosing them, in the
/// internal body frame.
#[derive(Debug, Clone)]
struct BodyGroup {
    body: usize,
    center: Vector3<f64>,
    radius: f64,
    shapes: Vec<usize>,
}

/// The self-collision shape pairs between two body groups (indices into the groups).
#[derive(Debug, Clone)]
struct SelfGroup {
    a: usize,
    b: usize,
    pairs: Vec<(usize, usize)>,
}

#[derive(Debug, Clone)]
struct ObstacleShape {
    pose: Isometry3<f64>,
    shape: ParryShape,
    center: Vector3<f64>,
    radius: f64,
}

/// Collision checker of one robot in one scene, with optional attached objects.
///
/// # Examples
/// ```
/// use nalgebra::Isometry3;
/// use splice_kinematics::collision::{ArmCollision, Obstacle};
/// use splice_kinematics::{Primitive, Robot};
/// let wall = Obstacle::new("wall", Primitive::Box { half_extents: [0.05, 1.0, 1.0] },
///                          Isometry3::translation(0.5, 0.0, 0.0));
/// let cc = ArmCollision::new(&Robot::katana(), &[wall], &[]).unwrap();
/// assert!(!cc.is_free(&[0.0; 5]));                 // stretched along +x: hits the wall
/// assert!(cc.is_free(&[1.5, 0.0, 0.0, 0.0, 0.0]));    // turned away
/// ```
#[derive(Debug, Clone)]
pub struct ArmCollision {
    robot: Robot,
    shapes: Vec<BodyShape>,
    obstacles: Vec<ObstacleShape>,
    groups: Vec<BodyGroup>,
    self_groups: Vec<SelfGroup>,
    names: Vec<String>,
    attachment_names: Vec<String>,
    obstacle_names: Vec<String>,
}

fn check_pose(pose: &Pose, what: &'static str, index: usize) -> Result<()> {
    if pose.translation.vector.iter().all(|x| x.is_finite())
        && pose.rotation.coords.iter().all(|x| x.is_finite())
    {
        Ok(())
    } else {
        Err(KinError::InvalidModel {
            what,
            index,
            reason: "pose is not finite",
        })
    }
}

impl ArmCollision {
    /// Builds the checker.
    ///
    /// # Errors
    /// [`KinError::InvalidModel`] for a non-finite pose or invalid size of an obstacle
    /// (`what = "obstacle"`) or attachment, or more than [`MAX_SHAPES`] robot-side shapes.
    pub fn new(robot: &Robot, obstacles: &[Obstacle], attachments: &[Attachment]) -> Result<Self> {
        let dof = robot.chain.dof();
        if robot.shapes.len() + attachments.len() > MAX_SHAPES {
            return Err(KinError::InvalidModel {
                what: "attachments",
                index: attachments.len(),
                reason: "more robot-side shapes than defaults::MAX_SHAPES",
            });
        }
        let mut shapes = Vec::new();
        let mut push = |body: usize, part: Part, prim: &Primitive, pose: &Pose| {
            let (shape, fix) = ParryShape::from_primitive(prim);
            let pose = match fix {
                Some(r) => pose * r,
                None => *pose,
            };
            let local = robot.chain.body_offset(body).mul(&Frame::from_iso(&pose));
            shapes.push(BodyShape {
                body,
                part,
                local,
                shape,
                radius: prim.bounding_radius(),
            });
        };
        for s in &robot.shapes {
            push(s.body, Part::Link(s.body), &s.shape, &s.pose);
        }
        for (i, a) in attachments.iter().enumerate() {
            a.shape.validate(i)?;
            check_pose(&a.pose, "attachment", i)?;
            push(dof + 1, Part::Attached(i), &a.shape, &a.pose);
        }
        let mut obs = Vec::new();
        for (i, o) in obstacles.iter().enumerate() {
            o.shape.validate(i).map_err(|_| KinError::InvalidModel {
                what: "obstacle",
                index: i,
                reason: "sizes must be finite, radii positive, lengths non-negative",
            })?;
            check_pose(&o.pose, "obstacle", i)?;
            let (shape, fix) = ParryShape::from_primitive(&o.shape);
            obs.push(ObstacleShape {
                pose: match fix {
                    Some(r) => o.pose * r,
                    None => o.pose,
                },
                shape,
                center: o.pose.translation.vector,
                radius: o.shape.bounding_radius(),
            });
        }
        let checked = |a: usize, b: usize| checks_body_pair(robot, a, b);
        let mut self_pairs = Vec::new();
        let n_link = robot.shapes.len();
        for i in 0..n_link {
            for j in i + 1..n_link {
                if checked(shapes[i].body, shapes[j].body) {
                    self_pairs.push((i, j));
                }
            }
        }
        let groups = body_groups(&shapes);
        let group_of = |i: usize| {
            groups
                .iter()
                .position(|g| g.shapes.contains(&i))
                .unwrap_or(0)
        };
        let mut self_groups: Vec<SelfGroup> = Vec::new();
        for (i, j) in self_pairs {
            let (a, b) = (group_of(i), group_of(j));
            match self_groups.iter_mut().find(|g| (g.a, g.b) == (a, b)) {
                Some(g) => g.pairs.push((i, j)),
                None => self_groups.push(SelfGroup {
                    a,
                    b,
                    pairs: vec![(i, j)],
                }),
            }
        }
        Ok(Self {
            robot: robot.clone(),
            shapes,
            obstacles: obs,
            groups,
            self_groups,
            names: robot.chain.link_names().to_vec(),
            attachment_names: attachments.iter().map(|a| a.name.clone()).collect(),
            obstacle_names: obstacles.iter().map(|o| o.name.clone()).collect(),
        })
    }

    /// The checker of a robot in a scene: every obstacle of the scene and its table.
    ///
    /// # Errors
    /// [`KinError::InvalidScene`] for a scene that does not validate; as [`ArmCollision::new`].
    pub fn from_scene(robot: &Robot, scene: &Scene, attachments: &[Attachment]) -> Result<Self> {
        let obstacles = scene.collision_obstacles()?;
        Self::new(robot, &obstacles, attachments)
    }

    /// Name of obstacle `index` (as given to [`ArmCollision::new`]), for messages.
    pub fn obstacle_name(&self, index: usize) -> &str {
        self.obstacle_names.get(index).map_or("?", String::as_str)
    }

    /// The robot being checked.
    pub fn robot(&self) -> &Robot {
        &self.robot
    }

    /// Name of a part (link name or attachment name), for messages.
    pub fn part_name(&self, part: Part) -> &str {
        match part {
            Part::Link(b) => self.names.get(b).map_or("?", String::as_str),
            Part::Attached(i) => self.attachment_names.get(i).map_or("?", String::as_str),
        }
    }

    /// Number of self-collision shape pairs checked per query.
    pub fn self_pair_count(&self) -> usize {
        self.self_groups.iter().map(|g| g.pairs.len()).sum()
    }

    /// World frames of the shapes of group `g` into `frames`, once per query.
    #[inline]
    fn place(
        &self,
        g: usize,
        bodies: &[Frame; MAX_DOF + 2],
        frames: &mut [Frame; MAX_SHAPES],
        placed: &mut [bool; MAX_SHAPES],
    ) {
        if !placed[g] {
            let grp = &self.groups[g];
            let body = &bodies[grp.body];
            for &i in &grp.shapes {
                let s = &self.shapes[i];
                // A sphere's orientation does not matter: its centre is all a test needs.
                frames[i] = match s.shape {
                    ParryShape::Ball(_) => Frame {
                        r: Frame::IDENTITY.r,
                        p: body.apply(&s.local.p),
                    },
                    _ => body.mul(&s.local),
                };
            }
            placed[g] = true;
        }
    }

    /// World frames of all robot-side shapes into `out`.
    #[inline]
    fn shape_frames(&self, q: &[f64], out: &mut [Frame; MAX_SHAPES]) {
        let mut bodies = [Frame::IDENTITY; MAX_DOF + 2];
        self.robot.chain.body_frames(q, &mut bodies);
        for (o, s) in out.iter_mut().zip(&self.shapes) {
            *o = bodies[s.body].mul(&s.local);
        }
    }

    /// Finds a collision, scanning obstacles first, then self-collision pairs; `None` when free.
    /// `prune` disables the bounding-sphere tests (for testing the pruning itself).
    fn scan(&self, q: &[f64], prune: bool) -> Result<Option<Contact>> {
        self.robot.chain.validate(q)?;
        let mut bodies = [Frame::IDENTITY; MAX_DOF + 2];
        self.robot.chain.body_frames(q, &mut bodies);
        let mut centres = [Vector3::zeros(); MAX_SHAPES];
        for (c, g) in centres.iter_mut().zip(&self.groups) {
            *c = bodies[g.body].apply(&g.center);
        }
        let mut placed = [false; MAX_SHAPES];
        let mut frames = [Frame::IDENTITY; MAX_SHAPES];
        let mut isos: [Option<Isometry3<f64>>; MAX_SHAPES] = [None; MAX_SHAPES];
        let mut iso = |i: usize, frames: &[Frame; MAX_SHAPES]| {
            *isos[i].get_or_insert_with(|| frames[i].to_iso())
        };
        let far =
            |a: &Vector3<f64>, b: &Vector3<f64>, r: f64| prune && (a - b).norm_squared() > r * r;
        for (g, grp) in self.groups.iter().enumerate() {
            for (k, o) in self.obstacles.iter().enumerate() {
                if far(&centres[g], &o.center, grp.radius + o.radius) {
                    continue;
                }
                self.place(g, &bodies, &mut frames, &mut placed);
                for &i in &grp.shapes {
                    let s = &self.shapes[i];
                    let c = frames[i].p;
                    if far(&c, &o.center, s.radius + o.radius) {
                        continue;
                    }
                    let hit = match (s.shape.ball_radius(), o.shape.ball_radius()) {
                        (Some(a), Some(b)) => balls_overlap(&c, a, &o.center, b),
                        _ => query::intersection_test(
                            &iso(i, &frames),
                            s.shape.as_dyn(),
                            &o.pose,
                            o.shape.as_dyn(),
                        )
                        .unwrap_or(true),
                    };
                    if hit {
                        return Ok(Some(Contact::Obstacle {
                            part: s.part,
                            obstacle: k,
                        }));
                    }
                }
            }
        }
        for sg in &self.self_groups {
            let (ga, gb) = (&self.groups[sg.a], &self.groups[sg.b]);
            if far(&centres[sg.a], &centres[sg.b], ga.radius + gb.radius) {
                continue;
            }
            self.place(sg.a, &bodies, &mut frames, &mut placed);
            self.place(sg.b, &bodies, &mut frames, &mut placed);
            for &(i, j) in &sg.pairs {
                let (a, b) = (&self.shapes[i], &self.shapes[j]);
                if far(&frames[i].p, &frames[j].p, a.radius + b.radius) {
                    continue;
                }
                let hit = match (a.shape.ball_radius(), b.shape.ball_radius()) {
                    (Some(ra), Some(rb)) => balls_overlap(&frames[i].p, ra, &frames[j].p, rb),
                    _ => query::intersection_test(
                        &iso(i, &frames),
                        a.shape.as_dyn(),
                        &iso(j, &frames),
                        b.shape.as_dyn(),
                    )
                    .unwrap_or(true),
                };
                if hit {
                    return Ok(Some(Contact::SelfCollision {
                        a: a.body,
                        b: b.body,
                    }));
                }
            }
        }
        Ok(None)
    }

    /// The first collision found at `q` (obstacles before self-collision), or `None` if free.
    ///
    /// # Errors
    /// [`KinError::DofMismatch`], [`KinError::NonFinite`].
    pub fn first_collision(&self, q: &[f64]) -> Result<Option<Contact>> {
        self.scan(q, true)
    }

    /// Whether `q` is collision-free. Invalid configurations (wrong length, NaN) are not free.
    /// Limits are not checked here; combine with [`Kinematics::check_limits`].
    pub fn is_free(&self, q: &[f64]) -> bool {
        matches!(self.scan(q, true), Ok(None))
    }

    /// Smallest distance between any robot part and any obstacle (0 when touching; +∞ with no
    /// obstacles). Self-distances are not included.
    ///
    /// # Errors
    /// [`KinError::DofMismatch`], [`KinError::NonFinite`].
    pub fn clearance(&self, q: &[f64]) -> Result<f64> {
        self.robot.chain.validate(q)?;
        let mut frames = [Frame::IDENTITY; MAX_SHAPES];
        self.shape_frames(q, &mut frames);
        let mut best = f64::INFINITY;
        for (i, s) in self.shapes.iter().enumerate() {
            let c = frames[i].p;
            let mut iso: Option<Isometry3<f64>> = None;
            for o in &self.obstacles {
                // Lower bound from the bounding spheres.
                if (c - o.center).norm() - s.radius - o.radius >= best {
                    continue;
                }
                let pose = *iso.get_or_insert_with(|| frames[i].to_iso());
                let d = query::distance(&pose, s.shape.as_dyn(), &o.pose, o.shape.as_dyn())
                    .unwrap_or(0.0);
                best = best.min(d.max(0.0));
                if best <= 0.0 {
                    return Ok(0.0);
                }
            }
        }
        Ok(best)
    }

    /// World positions of the robot's link shapes at `q` (each shape's own origin: a sphere's
    /// centre), in the order of [`Robot::shapes`]. Allocates; for inspection and tests.
    ///
    /// # Errors
    /// [`KinError::DofMismatch`], [`KinError::NonFinite`].
    pub fn shape_positions(&self, q: &[f64]) -> Result<Vec<[f64; 3]>> {
        self.robot.chain.validate(q)?;
        let mut frames = [Frame::IDENTITY; MAX_SHAPES];
        self.shape_frames(q, &mut frames);
        Ok(frames[..self.robot.shapes.len()]
            .iter()
            .map(|f| [f.p.x, f.p.y, f.p.z])
            .collect())
    }

    #[cfg(test)]
    fn first_collision_unpruned(&self, q: &[f64]) -> Result<Option<Contact>> {
        self.scan(q, false)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn clutter(seed: u64) -> Vec<Obstacle> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        (0..10)
            .map(|i| {
                let p = Isometry3::new(
                    Vector3::new(
                        rng.random_range(-0.7..0.7),
                        rng.random_range(-0.7..0.7),
                        rng.random_range(0.0..0.8),
                    ),
                    Vector3::new(
                        rng.random_range(-1.0..1.0),
                        rng.random_range(-1.0..1.0),
                        0.0,
                    ),
                );
                let shape = match i % 4 {
                    0 => Primitive::Box {
                        half_extents: [0.05, 0.08, 0.1],
                    },
                    1 => Primitive::Sphere { radius: 0.07 },
                    2 => Primitive::Cylinder {
                        radius: 0.04,
                        half_length: 0.1,
                    },
                    _ => Primitive::Capsule {
                        radius: 0.03,
                        half_length: 0.1,
                    },
                };
                Obstacle::new(&format!("o{i}"), shape, p)
            })
            .collect()
    }

    #[test]
    fn pruning_never_changes_the_answer() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for robot in [Robot::katana(), Robot::panda(), Robot::panda_spherized()] {
            let cup = Attachment {
                name: "cup".into(),
                shape: Primitive::Cylinder {
                    radius: 0.04,
                    half_length: 0.05,
                },
                pose: Isometry3::translation(0.0, 0.0, 0.05),
            };
            let cc = ArmCollision::new(&robot, &clutter(9), &[cup]).unwrap();
            let mut hits = 0;
            for _ in 0..300 {
                let q: Vec<f64> = robot
                    .chain
                    .limits()
                    .iter()
                    .map(|l| rng.random_range(l.lo..l.hi))
                    .collect();
                let a = cc.first_collision(&q).unwrap();
                let b = cc.first_collision_unpruned(&q).unwrap();
                assert_eq!(a.is_some(), b.is_some());
                hits += usize::from(a.is_some());
            }
            assert!(
                hits > 10 && hits < 290,
                "{}: {hits} of 300 in collision",
                robot.name
            );
        }
    }
}
