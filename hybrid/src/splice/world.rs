//! What the splicer plans against: every obstacle of the scene, the scene's objects that are
//! not frames of the skill, and after the grasp the carried object attached to the tool.
//!
//! Scene objects are points (the scene format gives them no shape). An object the skill does not
//! know is an obstacle shaped like the default cup ([`crate::defaults::CUP_RADIUS`], …), standing
//! on its position. The skill's own objects are never obstacles: the demonstrations touch them
//! on purpose (the grasp). The carried object is modelled the same way and fixed to the tool
//! where the tool is at the end of the grasp.

use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use splice_kinematics::KinError;
use splice_kinematics::collision::{ArmCollision, Attachment, Contact, Obstacle, Part};
use splice_kinematics::error::Result as KinResult;
use splice_kinematics::{Kinematics, Primitive, Robot, Scene};
use splice_rrt::{StateBatch, ValidityChecker};

use crate::arm::{ArmChecker, Checking};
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

/// The collision world of one reproduction: vectorised checkers where they build
/// ([`ArmChecker::auto`]), which answer as the scalar ones.
#[derive(Debug, Clone)]
pub struct World {
    /// Without the carried object.
    pub free: ArmChecker,
    /// With the carried object attached, if there is one.
    pub carrying: Option<ArmChecker>,
}

impl World {
    /// Builds both checkers, vectorised where they build. `frames` are the skill's objects
    /// (not obstacles); `carried` is the object attached from configuration `grasp` on, if any.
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
        Self::checked(robot, scene, frames, carried, Checking::Auto)
    }

    /// [`World::new`] with the checkers `checking` chooses (the same answers either way).
    ///
    /// # Errors
    /// As [`World::new`].
    pub fn checked(
        robot: &Robot,
        scene: &Scene,
        frames: &[String],
        carried: Option<(&str, &[f64])>,
        checking: Checking,
    ) -> Result<Self> {
        let obstacles = obstacles_of(scene, frames)?;
        let build = |attachments: &[Attachment]| -> KinResult<ArmChecker> {
            match checking {
                Checking::Auto => ArmChecker::auto(robot, &obstacles, attachments),
                Checking::Scalar => Ok(ArmChecker::new(ArmCollision::new(
                    robot,
                    &obstacles,
                    attachments,
                )?)),
            }
        };
        let free = build(&[])?;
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
                Some(build(&[attachment])?)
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

/// Every obstacle of the scene, then the scene's objects that are not frames of the skill, as
/// cups.
fn obstacles_of(scene: &Scene, frames: &[String]) -> KinResult<Vec<Obstacle>> {
    let mut obstacles: Vec<Obstacle> = scene.collision_obstacles().map_err(KinError::from)?;
    for o in &scene.objects {
        if !frames.contains(&o.name) {
            obstacles.push(Obstacle::new(&o.name, cup_shape(), cup_pose(&o.position)));
        }
    }
    Ok(obstacles)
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

    #[inline]
    fn all_valid(&self, batch: &StateBatch) -> bool {
        self.0.all_valid(batch)
    }

    fn contact(&self, q: &[f64]) -> Option<splice_rrt::Contact> {
        self.0.contact(q)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;
    use splice_rrt::BATCH_LANES;

    /// A scene with a table (below the Panda's first capsule), a box, a cylinder and a cup the
    /// skill does not know.
    fn scene() -> Scene {
        let json = r#"{"objects": [{"name": "cup", "position": [0.35, 0.1, 0.0]},
                                   {"name": "stranger", "position": [0.3, -0.25, 0.0]}],
                       "obstacles": [
                         {"name": "box", "shape": {"box": {"half_extents": [0.05, 0.05, 0.15]}},
                          "position": [0.25, 0.3, 0.15], "rotation_rpy": [0, 0, 0.4]},
                         {"name": "post",
                          "shape": {"cylinder": {"radius": 0.04, "half_height": 0.25}},
                          "position": [-0.3, 0.2, 0.25]}],
                       "table_height": -0.1}"#;
        serde_json::from_str(json).unwrap()
    }

    #[test]
    fn vectorised_and_scalar_worlds_agree_state_by_state_and_in_batches() {
        let scene = scene();
        let frames = vec!["cup".to_owned()];
        for robot in [Robot::katana(), Robot::panda()] {
            let mut rng = ChaCha8Rng::seed_from_u64(17);
            let limits = robot.chain.limits().to_vec();
            let grasp: Vec<f64> = limits.iter().map(|l| 0.5 * (l.lo + l.hi)).collect();
            let carried = Some(("cup", grasp.as_slice()));
            let fast = World::new(&robot, &scene, &frames, carried).unwrap();
            let slow = World::checked(&robot, &scene, &frames, carried, Checking::Scalar).unwrap();
            let pairs = [
                (&fast.free, &slow.free),
                (
                    fast.carrying.as_ref().unwrap(),
                    slow.carrying.as_ref().unwrap(),
                ),
            ];
            for (f, s) in pairs {
                assert!(f.spheres().is_some() && s.spheres().is_none());
                let mut invalid = 0;
                for _ in 0..100 {
                    let mut batch = StateBatch::new(robot.chain.dof()).unwrap();
                    let mut want = true;
                    for _ in 0..BATCH_LANES {
                        let q: Vec<f64> = limits
                            .iter()
                            .map(|l| rng.random_range(l.lo - 0.1..l.hi + 0.1))
                            .collect();
                        assert_eq!(f.is_valid(&q), s.is_valid(&q));
                        want &= s.is_valid(&q);
                        invalid += usize::from(!s.is_valid(&q));
                        batch.push(&q);
                    }
                    assert_eq!(f.all_valid(&batch), want, "{}", robot.name);
                    assert_eq!(Borrowed(f).all_valid(&batch), want);
                }
                assert!(invalid > 50 && invalid < 750, "{}: {invalid}", robot.name);
            }
        }
    }
}
