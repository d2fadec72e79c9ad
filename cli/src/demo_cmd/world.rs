//! The demo's new scene: the objects moved within the demonstrated range, an unknown box
//! placed on the GP-only path in the transfer (`hybrid::scenario`), and the collision models a
//! reproduction is judged with (the arm alone, and the arm holding the cup: the splicer's cup
//! model, held from the demonstrations' grasp on).

use anyhow::{Context, Result, bail};
use splice_hybrid::scenario::{obstacle_on_path, obstacle_touching};
use splice_hybrid::splice::world::{cup_pose, cup_shape};
use splice_kinematics::collision::{ArmCollision, Attachment};
use splice_kinematics::{Kinematics, Robot, Scene};
use splice_lfd::reproduce::Policy;
use splice_lfd::synth::{self, SynthParams, Task};

use super::task::{TaskFacts, nearest_step};

/// Seed offset of the new scene's object placement (a seed the demonstrations did not use).
pub(crate) const SCENE_SEED_OFFSET: u64 = 1_000;
/// Half size of the unknown box (m): an 8 cm cube, wider than the hand and the cup, so the
/// GP-only path cannot slip past it, small enough for the Katana to reach around.
const BOX_HALF: f64 = 0.04;
/// How far the box at the grasp reaches into the cup (m).
const TOUCH_OVERLAP: f64 = 0.01;
/// The unknown box's name in the scene and in contacts.
const BOX_NAME: &str = "box";

/// The new scene's objects: where one more synthetic demonstration (a seed none of the four
/// used) would have found them, so they are moved within the demonstrated range.
///
/// # Errors
/// The synthesis of that demonstration failing (an unreachable object).
pub(crate) fn moved_objects(robot: &Robot, params: &SynthParams, seed: u64) -> Result<Scene> {
    let g = synth::generate_detailed(robot, params, 1, seed.wrapping_add(SCENE_SEED_OFFSET))
        .context("placing the objects of the new scene")?;
    let plan = &g.first().context("no scene plan")?.plan;
    Ok(plan.scene(params.task))
}

/// `scene` with the unknown box centred on the end effector's GP-only path in the free
/// transfer, where the demonstrations disagree: the step nearest the transfer's middle at
/// which the GP-only reproduction `trajectory` then collides in the transfer, and only in step
/// intervals `replanned` says the splicer re-plans (the approach and the start pose may pass
/// the same place; a box there would block what the demonstrations agree on, and the scene
/// would show infeasibility instead). Returns the scene and the step the box is on.
///
/// # Errors
/// No such step, or a scene that does not validate.
pub(crate) fn with_box_on_path(
    replanned: impl Fn(usize) -> bool,
    robot: &Robot,
    scene: &Scene,
    grid: &[f64],
    trajectory: &[Vec<f64>],
    policy: &Policy,
    facts: &TaskFacts,
) -> Result<(Scene, usize)> {
    let [grasped, _] = facts.task.object_names();
    let first = nearest_step(grid, facts.transfer.0);
    let last = nearest_step(grid, facts.transfer.1);
    let middle = nearest_step(grid, 0.5 * (facts.transfer.0 + facts.transfer.1));
    let mut candidates: Vec<usize> = (first..=last).collect();
    candidates.sort_by_key(|&t| t.abs_diff(middle));
    let q_grasp = &trajectory[nearest_step(grid, facts.grasp_s)];
    for step in candidates {
        // Too close to an object (the builder refuses): try the next step.
        let Ok(mut candidate) = obstacle_on_path(policy, scene, step, BOX_HALF) else {
            continue;
        };
        if let Some(o) = candidate.obstacles.last_mut() {
            o.name = BOX_NAME.to_owned();
        }
        let judge = Judge::new(robot, &candidate, grasped, q_grasp)?;
        let hits = super::measure::colliding_steps(&judge, facts, grid, trajectory)?;
        let inside = hits.iter().any(|t| (first..last).contains(t));
        let outside = hits.iter().any(|&t| !replanned(t));
        if inside && !outside {
            candidate.validate().context("the new scene")?;
            return Ok((candidate, step));
        }
    }
    bail!(
        "no point of the GP-only path in the transfer (steps {first}-{last}) takes a box that only re-planned steps meet"
    )
}

/// `scene` with the box standing right beside the grasped object, overlapping it by
/// [`TOUCH_OVERLAP`] on the side away from the robot (`hybrid::scenario::obstacle_touching`):
/// the carried cup touches it from the grasp on, so no reproduction can be collision-free.
///
/// # Errors
/// The builder refusing the scene (an object on the robot's axis).
pub(crate) fn with_box_at_grasp(scene: &Scene, task: Task) -> Result<Scene> {
    let [grasped, _] = task.object_names();
    let mut out = obstacle_touching(scene, grasped, TOUCH_OVERLAP)
        .with_context(|| format!("a box touching the {grasped}"))?;
    if let Some(o) = out.obstacles.last_mut() {
        o.name = BOX_NAME.to_owned();
    }
    out.validate().context("the new scene")?;
    Ok(out)
}

/// The collision models of one reproduction: the arm against the scene's obstacles, and the
/// arm holding the grasped object where its grasp configuration held it.
#[derive(Debug, Clone)]
pub(crate) struct Judge {
    /// The arm alone.
    pub(crate) free: ArmCollision,
    /// The arm with the object attached to the tool.
    pub(crate) held: ArmCollision,
}

impl Judge {
    /// The models for a reproduction that grasps at `q_grasp`.
    ///
    /// # Errors
    /// A scene that does not validate, or a grasp configuration FK refuses.
    pub(crate) fn new(robot: &Robot, scene: &Scene, object: &str, q_grasp: &[f64]) -> Result<Self> {
        let free = ArmCollision::from_scene(robot, scene, &[]).context("the scene's obstacles")?;
        let tool = robot
            .chain
            .forward(q_grasp)
            .context("the tool pose at the grasp")?;
        let position = &scene
            .object(object)
            .with_context(|| format!("the scene has no object `{object}` to grasp"))?
            .position;
        // The splicer's cup model, so both modes are judged with the body the planner saw.
        let attachment = Attachment {
            name: object.to_owned(),
            shape: cup_shape(),
            pose: tool.inverse() * cup_pose(position),
        };
        let held =
            ArmCollision::from_scene(robot, scene, &[attachment]).context("the held object")?;
        Ok(Self { free, held })
    }

    /// The model at normalised time `s`.
    pub(crate) fn at(&self, facts: &TaskFacts, s: f64) -> &ArmCollision {
        if facts.is_held(s) {
            &self.held
        } else {
            &self.free
        }
    }
}
