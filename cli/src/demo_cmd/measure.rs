//! The comparison's figures for one reproduction: collisions re-checked between the steps at
//! ten times the steps' resolution, minimum clearance, the cup's largest tilt while carried
//! upright, and how far the hand is from where the demonstrations held the objects.

use std::collections::BTreeMap;

use anyhow::{Context, Result};
use nalgebra::Vector3;
use splice_kinematics::collision::{ArmCollision, Contact, Part};
use splice_kinematics::{Kinematics, Robot, Scene};

use super::task::{TaskFacts, nearest_step};
use super::world::Judge;

/// Samples per step interval when re-checking collisions (10× the steps' resolution).
pub(crate) const FINE: usize = 10;

/// Which robot part touched which obstacle, and at how many fine samples.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Touch {
    /// The link or held object.
    pub(crate) part: String,
    /// The obstacle (or `self: <link>` for a self-collision).
    pub(crate) obstacle: String,
    /// Fine samples in contact.
    pub(crate) samples: usize,
    /// The first step whose interval has the contact.
    pub(crate) first_step: usize,
}

/// The figures of one reproduction.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Figures {
    /// Steps whose interval to the next step (or the step itself, for the last) has a colliding
    /// fine sample.
    pub(crate) collision_steps: usize,
    /// What touched what.
    pub(crate) touches: Vec<Touch>,
    /// Smallest distance between the robot (and the held object) and any obstacle over the
    /// fine samples (m; 0 when touching, +∞ with no obstacle).
    pub(crate) min_clearance: f64,
    /// Largest angle between the cup's axis and the vertical while it is carried upright (rad).
    pub(crate) max_tilt: f64,
    /// Distance from the tool to where the demonstrations held the grasped object, relative to
    /// its new position, at the grasp step (m).
    pub(crate) grasp_error: f64,
    /// The same at the target object, at the release step (the pour or the place, m).
    pub(crate) target_error: f64,
}

fn contact_names(model: &ArmCollision, c: Contact) -> (String, String) {
    match c {
        Contact::Obstacle { part, obstacle } => (
            model.part_name(part).to_owned(),
            model.obstacle_name(obstacle).to_owned(),
        ),
        Contact::SelfCollision { a, b } => (
            model.part_name(Part::Link(a)).to_owned(),
            format!("self: {}", model.part_name(Part::Link(b))),
        ),
    }
}

/// Tool origin at `q`.
fn tool_position(robot: &Robot, q: &[f64]) -> Result<Vector3<f64>> {
    Ok(robot
        .chain
        .forward(q)
        .context("forward kinematics of the trajectory")?
        .translation
        .vector)
}

fn object_position(scene: &Scene, name: &str) -> Result<Vector3<f64>> {
    let p = &scene
        .object(name)
        .with_context(|| format!("the scene has no object `{name}`"))?
        .position;
    Ok(Vector3::new(
        p.first().copied().unwrap_or(f64::NAN),
        p.get(1).copied().unwrap_or(f64::NAN),
        p.get(2).copied().unwrap_or(0.0),
    ))
}

/// Calls `visit(step, model, q)` for every fine sample of `trajectory`: [`FINE`] per step
/// interval (linear in joint space, as a controller moves between steps), the last step once;
/// `model` is the collision model at the sample's time.
///
/// # Errors
/// The first error of `visit`.
pub(crate) fn for_each_sample(
    judge: &Judge,
    facts: &TaskFacts,
    grid: &[f64],
    trajectory: &[Vec<f64>],
    mut visit: impl FnMut(usize, &ArmCollision, &[f64]) -> Result<()>,
) -> Result<()> {
    let n = trajectory.len().min(grid.len());
    let mut q = Vec::new();
    for t in 0..n {
        let samples = if t + 1 < n { FINE } else { 1 };
        let next = trajectory.get(t + 1).unwrap_or(&trajectory[t]);
        for k in 0..samples {
            let f = k as f64 / FINE as f64;
            q.clear();
            q.extend(trajectory[t].iter().zip(next).map(|(a, b)| a + f * (b - a)));
            let s = grid[t] + f * (grid.get(t + 1).unwrap_or(&grid[t]) - grid[t]);
            visit(t, judge.at(facts, s), &q)?;
        }
    }
    Ok(())
}

/// The steps whose interval has a colliding fine sample (see [`for_each_sample`]).
///
/// # Errors
/// A configuration the checker refuses.
pub(crate) fn colliding_steps(
    judge: &Judge,
    facts: &TaskFacts,
    grid: &[f64],
    trajectory: &[Vec<f64>],
) -> Result<Vec<usize>> {
    let mut out: Vec<usize> = Vec::new();
    for_each_sample(judge, facts, grid, trajectory, |t, model, q| {
        if out.last() != Some(&t) && !model.is_free(q) {
            out.push(t);
        }
        Ok(())
    })?;
    Ok(out)
}

/// The figures of `trajectory` (one configuration per step of `grid`, normalised times).
///
/// # Errors
/// A configuration FK or the checker refuses (wrong length, not finite), a scene lacking the
/// task's objects.
pub(crate) fn measure(
    robot: &Robot,
    scene: &Scene,
    judge: &Judge,
    facts: &TaskFacts,
    grid: &[f64],
    trajectory: &[Vec<f64>],
) -> Result<Figures> {
    let mut hit_steps: Vec<usize> = Vec::new();
    let mut touches: BTreeMap<(String, String), Touch> = BTreeMap::new();
    let mut min_clearance = f64::INFINITY;
    for_each_sample(judge, facts, grid, trajectory, |t, model, q| {
        if let Some(c) = model
            .first_collision(q)
            .with_context(|| format!("checking step {t}"))?
        {
            if hit_steps.last() != Some(&t) {
                hit_steps.push(t);
            }
            let (part, obstacle) = contact_names(model, c);
            touches
                .entry((part.clone(), obstacle.clone()))
                .or_insert(Touch {
                    part,
                    obstacle,
                    samples: 0,
                    first_step: t,
                })
                .samples += 1;
        }
        min_clearance = min_clearance.min(model.clearance(q)?);
        Ok(())
    })?;
    let collision_steps = hit_steps.len();
    let up = Vector3::from(facts.tool_up);
    let mut max_tilt = 0.0_f64;
    for (t, qt) in trajectory.iter().enumerate() {
        if facts.is_upright(grid[t]) {
            let r = robot.chain.forward(qt).context("FK of the trajectory")?;
            let axis = r.rotation * up;
            max_tilt = max_tilt.max(axis.z.clamp(-1.0, 1.0).acos());
        }
    }
    let [grasped, target] = facts.task.object_names();
    let g = nearest_step(grid, facts.grasp_s);
    let r = nearest_step(grid, facts.release_s);
    let grasp_error = (tool_position(robot, &trajectory[g])?
        - object_position(scene, grasped)?
        - Vector3::from(facts.grasp_offset))
    .norm();
    let target_error = (tool_position(robot, &trajectory[r])?
        - object_position(scene, target)?
        - Vector3::from(facts.release_offset))
    .norm();
    let mut touches: Vec<Touch> = touches.into_values().collect();
    touches.sort_by_key(|t| t.first_step);
    Ok(Figures {
        collision_steps,
        touches,
        min_clearance,
        max_tilt,
        grasp_error,
        target_error,
    })
}
