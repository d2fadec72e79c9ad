//! Scenes built around a reproduced policy, for tests, the demo and evaluation: an obstacle
//! nobody demonstrated, put where the GP path will hit it. Deterministic: the same policy and
//! arguments give the same scene.

use splice_kinematics::Scene;
use splice_kinematics::scene::{SceneObstacle, Shape};
use splice_lfd::reproduce::Policy;

use crate::defaults::{CUP_BASE_CLEARANCE, CUP_HALF_HEIGHT, CUP_RADIUS};
use crate::error::{HybridError, Result};

/// The name of the obstacles these builders add.
pub const OBSTACLE_NAME: &str = "obstacle";

fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

/// `scene` plus a cube of half size `half` centred on the tool's position at `step` of the GP
/// path, named [`OBSTACLE_NAME`].
///
/// # Errors
/// [`HybridError::Scenario`] for a step outside the policy, a half size that is not finite
/// and > 0, or a cube that would not be clear of the scene's objects (each object's default cup
/// shape plus `half`, horizontally).
pub fn obstacle_on_path(policy: &Policy, scene: &Scene, step: usize, half: f64) -> Result<Scene> {
    let st = policy
        .steps
        .get(step)
        .ok_or_else(|| HybridError::Scenario {
            reason: format!(
                "step {step} is outside the policy's {} steps",
                policy.steps.len()
            ),
        })?;
    if !(half.is_finite() && half > 0.0) {
        return Err(HybridError::Scenario {
            reason: format!("the obstacle's half size {half} must be finite and > 0"),
        });
    }
    let p = &st.position;
    if p.len() != 3 {
        return Err(HybridError::Scenario {
            reason: "the policy is not in 3-D space".into(),
        });
    }
    for o in &scene.objects {
        let horizontal = distance(&o.position[..2.min(o.position.len())], &p[..2]);
        if horizontal < half + CUP_RADIUS {
            return Err(HybridError::Scenario {
                reason: format!(
                    "a cube of half size {half} m at step {step} would touch object `{}` ({horizontal:.3} m away)",
                    o.name
                ),
            });
        }
    }
    let mut out = scene.clone();
    out.obstacles.push(SceneObstacle {
        name: OBSTACLE_NAME.into(),
        shape: Shape::Box {
            half_extents: [half; 3],
        },
        position: [p[0], p[1], p[2]],
        rotation_rpy: None,
        quaternion_xyzw: None,
    });
    Ok(out)
}

/// `scene` plus a box standing right beside object `object`, overlapping its default cup shape by
/// `overlap` metres on the side away from the robot's base (so the arm, which reaches from the
/// base, does not touch it before the grasp), named [`OBSTACLE_NAME`]. The cup is attached at
/// the grasp, so the carried cup collides from there on.
///
/// # Errors
/// [`HybridError::Scenario`] for an unknown object, one not in 3-D, an overlap not in
/// `(0, CUP_RADIUS)`, or an object at the base's axis (no direction away from it).
pub fn obstacle_touching(scene: &Scene, object: &str, overlap: f64) -> Result<Scene> {
    let o = scene.object(object).ok_or_else(|| HybridError::Scenario {
        reason: format!("the scene has no object `{object}`"),
    })?;
    if o.position.len() != 3 {
        return Err(HybridError::Scenario {
            reason: format!("object `{object}` is not in 3-D space"),
        });
    }
    if !(overlap > 0.0 && overlap < CUP_RADIUS) {
        return Err(HybridError::Scenario {
            reason: format!("the overlap {overlap} must be in (0, {CUP_RADIUS}) m"),
        });
    }
    let (x, y) = (o.position[0], o.position[1]);
    let r = x.hypot(y);
    if r.is_nan() || r <= 1e-6 {
        return Err(HybridError::Scenario {
            reason: format!("object `{object}` stands on the base's axis"),
        });
    }
    let half = [0.03, 0.05, CUP_HALF_HEIGHT];
    let along = CUP_RADIUS + half[0] - overlap;
    let (ux, uy) = (x / r, y / r);
    let mut out = scene.clone();
    out.obstacles.push(SceneObstacle {
        name: OBSTACLE_NAME.into(),
        shape: Shape::Box { half_extents: half },
        position: [
            x + along * ux,
            y + along * uy,
            o.position[2] + CUP_BASE_CLEARANCE + CUP_HALF_HEIGHT,
        ],
        rotation_rpy: Some([0.0, 0.0, uy.atan2(ux)]),
        quaternion_xyzw: None,
    });
    Ok(out)
}

/// Whether the GP path of `policy` collides with `scene` (no attachments): the first colliding
/// step, if any, for the record.
///
/// # Errors
/// [`HybridError::Kinematics`] for a scene that does not validate.
pub fn first_gp_collision(
    robot: &splice_kinematics::Robot,
    scene: &Scene,
    policy: &Policy,
) -> Result<Option<usize>> {
    let cc = splice_kinematics::collision::ArmCollision::from_scene(robot, scene, &[])?;
    Ok(policy.steps.iter().position(|s| !cc.is_free(&s.mean)))
}
