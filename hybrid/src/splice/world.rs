//! What the splicer plans against: every obstacle of the scene, the scene's objects that are
//! not frames of the skill, and after the grasp the carried object attached to the tool.
//!
//! Scene objects are points (the scene format gives them no shape). An object the skill does not
//! know is an obstacle shaped like the default cup ([`crate::defaults::CUP_RADIUS`], …), standing
//! on its position. The skill's own objects are never obstacles: the demonstrations touch them
//! on purpose (the grasp). The carried object is modelled the same way and fixed to the tool
//! where the tool is at the end of the grasp.

use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use splice_kinematics::collision::{ArmCollision, Attachment, Contact, Obstacle, Part};
use splice_kinematics::{Kinematics, Primitive, Robot, Scene};
use splice_rrt::ValidityChecker;

use crate::arm::ArmChecker;
use crate::defaults::{CUP_BASE_CLEARANCE, CUP_HALF_HEIGHT, CUP_RADIUS};
use crate::error::Result;

/// Who touches what: the robot part (a link, or the attached object) and the obstacle.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Touch {
    /// `"link"`, `"attached object"` or `"self-collision"`.
    pub part_kind: &'static str,
    /// The link's or attached object's name.
    pub part: String,
    /// The obstacle's name (for a self-collision: the other link's).
    pub obstacle: String,
}

impl std::fmt::Display for Touch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.part_kind {
            "self-collision" => write!(
                f,
                "link `{}` touches link `{}` (self-collision)",
                self.part, self.obstacle
            ),
            kind => write!(
                f,
                "{kind} `{}` touches obstacle `{}`",
                self.part, self.obstacle
            ),
        }
    }
}

/// The shape of the default cup (a cylinder along world z).
pub fn cup_shape() -> Primitive {
    Primitive::Cylinder {
        radius: CUP_RADIUS,
        half_length: CUP_HALF_HEIGHT,
    }
}

/// The world pose of a cup standing on `position` (its base).
pub fn cup_pose(position: &[f64]) -> Isometry3<f64> {
    let p = |i: usize| position.get(i).copied().unwrap_or(0.0);
    Isometry3::from_parts(
        Translation3::new(p(0), p(1), p(2) + CUP_BASE_CLEARANCE + CUP_HALF_HEIGHT),
        UnitQuaternion::identity(),
    )
}

/// The collision world of one reproduction.
#[derive(Debug, Clone)]
pub struct World {
    /// Without the carried object.
    pub free: ArmChecker,
    /// With the carried object attached, if there is one.
    pub carrying: Option<ArmChecker>,
}

impl World {
    /// Builds both checkers. `frames` are the skill's objects (not obstacles); `carried` is the
    /// object attached from configuration `grasp` on, if any.
    ///
    /// # Errors
    /// [`crate::HybridError::Kinematics`] for a scene that does not validate or a bad
    /// configuration.
    pub fn new(
        robot: &Robot,
        scene: &Scene,
        frames: &[String],
        carried: Option<(&str, &[f64])>,
    ) -> Result<Self> {
        let mut obstacles: Vec<Obstacle> = scene
            .collision_obstacles()
            .map_err(splice_kinematics::KinError::from)?;
        for o in &scene.objects {
            if !frames.contains(&o.name) {
                obstacles.push(Obstacle::new(&o.name, cup_shape(), cup_pose(&o.position)));
            }
        }
        let free = ArmChecker::new(ArmCollision::new(robot, &obstacles, &[])?);
        let carrying = match carried {
            None => None,
            Some((name, q)) => {
                let position = scene
                    .object(name)
                    .map(|o| o.position.clone())
                    .unwrap_or_default();
                let tool = robot.chain.forward(q)?;
                let attachment = Attachment {
                    name: name.to_owned(),
                    shape: cup_shape(),
                    pose: tool.inverse() * cup_pose(&position),
                };
                Some(ArmChecker::new(ArmCollision::new(
                    robot,
                    &obstacles,
                    &[attachment],
                )?))
            }
        };
        Ok(Self { free, carrying })
    }

    /// The checker for a step: carrying from `attach_step` on.
    pub fn at(&self, step: usize, attach_step: Option<usize>) -> &ArmChecker {
        match (&self.carrying, attach_step) {
            (Some(c), Some(a)) if step >= a => c,
            _ => &self.free,
        }
    }
}

/// What touches what at `q` (`None` when `q` is valid or only out of limits).
pub fn touch(checker: &ArmChecker, q: &[f64]) -> Option<Touch> {
    let c = checker.collision();
    match c.first_collision(q).ok().flatten()? {
        Contact::Obstacle { part, obstacle } => Some(Touch {
            part_kind: match part {
                Part::Link(_) => "link",
                Part::Attached(_) => "attached object",
            },
            part: c.part_name(part).to_owned(),
            obstacle: c.obstacle_name(obstacle).to_owned(),
        }),
        Contact::SelfCollision { a, b } => Some(Touch {
            part_kind: "self-collision",
            part: c.part_name(Part::Link(a)).to_owned(),
            obstacle: c.part_name(Part::Link(b)).to_owned(),
        }),
    }
}

/// A borrowed [`ArmChecker`] as an `rrt` validity checker (problems own their checker).
#[derive(Debug, Clone, Copy)]
pub struct Borrowed<'a>(pub &'a ArmChecker);

impl ValidityChecker for Borrowed<'_> {
    #[inline]
    fn is_valid(&self, q: &[f64]) -> bool {
        self.0.is_valid(q)
    }

    fn contact(&self, q: &[f64]) -> Option<splice_rrt::Contact> {
        self.0.contact(q)
    }
}
