//! State validity for a robot arm: joint limits and [`ArmCollision`], as an RRT checker.

use splice_kinematics::Kinematics;
use splice_kinematics::collision::{ArmCollision, Contact, Part};
use splice_rrt::ValidityChecker;

/// An arm's validity checker: a configuration is valid when it is within the chain's joint
/// limits (inclusive) and [`ArmCollision::is_free`] says no part touches an obstacle or another
/// non-adjacent part.
///
/// Read-only through `&self` and allocation-free per query, like the collision checker it wraps,
/// so one instance can serve planners on several threads.
#[derive(Debug, Clone)]
pub struct ArmChecker {
    collision: ArmCollision,
}

impl ArmChecker {
    /// A checker over a collision model (which knows its obstacles' names for messages).
    pub fn new(collision: ArmCollision) -> Self {
        Self { collision }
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
    #[inline]
    fn is_valid(&self, q: &[f64]) -> bool {
        self.within_limits(q) && self.collision.is_free(q)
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
