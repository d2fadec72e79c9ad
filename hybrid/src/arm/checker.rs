//! State validity for a robot arm: joint limits and [`ArmCollision`], as an RRT checker, with
//! the vectorised [`SphereCollision`] for bodies of spheres.

use splice_kinematics::collision::{ArmCollision, Attachment, Contact, Obstacle, Part};
use splice_kinematics::spheres::{LANES, SphereCollision};
use splice_kinematics::{KinError, Kinematics, Robot};
use splice_rrt::{
    BATCH_LANES, DiscreteMotionValidator, RakeMotionValidator, StateBatch, ValidityChecker,
};

use super::motion::RobotMotion;

// A batch of states fills the sphere checker's lanes exactly.
const _: () = assert!(BATCH_LANES == LANES);

/// An arm's validity checker: a configuration is valid when it is within the chain's joint
/// limits (inclusive) and [`ArmCollision::is_free`] says no part touches an obstacle or another
/// non-adjacent part.
///
/// Built with [`vectorised`](Self::vectorised), it answers batches with [`SphereCollision`],
/// which gives the same answers (its uncertain pairs are decided by the scalar checker) and
/// checks a [`StateBatch`] of 8 states at once ([`ValidityChecker::all_valid`]).
///
/// Read-only through `&self` and allocation-free per query, like the collision checkers it
/// wraps, so one instance can serve planners on several threads.
#[derive(Debug, Clone)]
pub struct ArmChecker {
    collision: ArmCollision,
    spheres: Option<SphereCollision>,
}

impl ArmChecker {
    /// A checker over a collision model (which knows its obstacles' names for messages).
    pub fn new(collision: ArmCollision) -> Self {
        Self {
            collision,
            spheres: None,
        }
    }

    /// A checker answering with the vectorised sphere checker (messages still come from its
    /// scalar twin).
    pub fn vectorised(spheres: SphereCollision) -> Self {
        Self {
            collision: spheres.scalar().clone(),
            spheres: Some(spheres),
        }
    }

    /// The vectorised checker of a robot among obstacles with attached objects when it can be
    /// built (any body whose sphere covers fit [`splice_kinematics::defaults::MAX_SHAPES`]),
    /// else the scalar one: the answers are the same, the vectorised checker answers batches
    /// faster.
    ///
    /// # Errors
    /// As [`ArmCollision::new`] (an obstacle or attachment that does not validate).
    pub fn auto(
        robot: &Robot,
        obstacles: &[Obstacle],
        attachments: &[Attachment],
    ) -> splice_kinematics::error::Result<Self> {
        match SphereCollision::with_attachments(robot, obstacles, attachments) {
            Ok(spheres) => Ok(Self::vectorised(spheres)),
            Err(KinError::InvalidModel {
                what: "sphere cover" | "shape list",
                ..
            }) => Ok(Self::new(ArmCollision::new(robot, obstacles, attachments)?)),
            Err(e) => Err(e),
        }
    }

    /// The motion rule `discrete` as this checker checks it fastest: the rake (batches of 8
    /// states) with a vectorised checker, state by state without one. Both accept exactly the
    /// edges of `discrete`.
    pub fn motion_rule(&self, discrete: DiscreteMotionValidator) -> RobotMotion {
        if self.spheres.is_some() {
            RobotMotion::Rake(RakeMotionValidator::new(discrete))
        } else {
            RobotMotion::Discrete(discrete)
        }
    }

    /// The vectorised checker, when this checker uses one.
    pub fn spheres(&self) -> Option<&SphereCollision> {
        self.spheres.as_ref()
    }

    /// The wrapped collision model.
    pub fn collision(&self) -> &ArmCollision {
        &self.collision
    }

    /// Whether `q` is within the joint limits.
    pub fn within_limits(&self, q: &[f64]) -> bool {
        self.collision.robot().chain.check_limits(q).is_ok()
    }

    /// A readable account of why `q` is invalid ("link `panda_link4` touches obstacle
    /// `sphere3`", "joint 2 = 1.9 outside [-1.76, 1.76]"), or `None` when `q` is valid.
    pub fn explain(&self, q: &[f64]) -> Option<String> {
        if let Err(e) = self.collision.robot().chain.check_limits(q) {
            return Some(e.to_string());
        }
        match self.collision.first_collision(q) {
            Err(e) => Some(e.to_string()),
            Ok(None) => None,
            Ok(Some(Contact::Obstacle { part, obstacle })) => {
                let what = match part {
                    Part::Link(_) => "link",
                    Part::Attached(_) => "attached object",
                };
                let name = self.collision.obstacle_name(obstacle);
                Some(format!(
                    "{what} `{}` touches obstacle `{name}` (#{obstacle})",
                    self.collision.part_name(part)
                ))
            }
            Ok(Some(Contact::SelfCollision { a, b })) => Some(format!(
                "link `{}` touches link `{}` (self-collision)",
                self.collision.part_name(Part::Link(a)),
                self.collision.part_name(Part::Link(b))
            )),
        }
    }
}

impl ValidityChecker for ArmChecker {
    /// One state: the scalar checker even with a vectorised one, which computes all 8 lanes
    /// for one state and is slower there (`sphere_check/*/vectorised_single_x8` against
    /// `scalar_x8` in the `spheres` bench); the answers are the same.
    #[inline]
    fn is_valid(&self, q: &[f64]) -> bool {
        self.within_limits(q) && self.collision.is_free(q)
    }

    /// The joint limits lane by lane, then the vectorised checker on all lanes at once; the
    /// scalar checker state by state without one.
    #[inline]
    fn all_valid(&self, batch: &StateBatch) -> bool {
        let Some(spheres) = &self.spheres else {
            return splice_rrt::batch::each_valid(self, batch);
        };
        let limits = self.collision.robot().chain.limits();
        if batch.dim() != limits.len() {
            return batch.is_empty();
        }
        if batch.is_empty() {
            return true;
        }
        // All 8 lanes, branch-free (the lanes past `len` repeat state 0 of the batch, so they
        // change nothing): packed compares per joint instead of a loop that exits early.
        let mut outside = [0u64; BATCH_LANES];
        for (row, l) in batch.lanes().iter().zip(limits) {
            for (o, &x) in outside.iter_mut().zip(row) {
                *o |= u64::from(!l.contains(x));
            }
        }
        outside.iter().fold(0, |a, &o| a | o) == 0 && spheres.all_free(batch.lanes(), batch.len())
    }

    fn contact(&self, q: &[f64]) -> Option<splice_rrt::Contact> {
        match self.collision.first_collision(q).ok().flatten()? {
            Contact::Obstacle { part, obstacle } => Some(splice_rrt::Contact {
                body: match part {
                    Part::Link(b) => Some(b),
                    Part::Attached(i) => Some(self.collision.robot().chain.dof() + 2 + i),
                },
                obstacle: Some(obstacle),
            }),
            Contact::SelfCollision { a, .. } => Some(splice_rrt::Contact {
                body: Some(a),
                obstacle: None,
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The branch-free limit test of a batch: an empty batch is valid, a state outside the
    /// limits in any filled lane makes the batch invalid, and padding lanes count for nothing.
    #[test]
    fn batch_limits_are_checked_on_the_filled_lanes() {
        let robot = Robot::panda_spherized();
        let checker = ArmChecker::auto(&robot, &[], &[]).unwrap();
        assert!(checker.spheres().is_some());
        let ready = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];
        let mut beyond = ready;
        beyond[3] = 0.5; // above joint 4's upper limit
        let mut batch = StateBatch::new(7).unwrap();
        batch.push(&beyond);
        batch.clear();
        assert!(
            checker.all_valid(&batch),
            "an empty batch, whatever its stale lanes"
        );
        batch.push(&ready);
        batch.push(&ready);
        assert!(checker.all_valid(&batch));
        batch.push(&beyond);
        assert!(!checker.all_valid(&batch));
        assert!(!checker.is_valid(&beyond) && checker.is_valid(&ready));
    }
}
