//! Random scenes, seeded: the objects moved within the demonstrated range, and unknown
//! obstacles put on the GP path; every [`IMPOSSIBLE_EVERY`]-th scene impossible by construction.
//!
//! # Feasible scenes
//! The objects are drawn uniformly in the box the demonstrations' objects span
//! ([`Setup::object_range`]). The skill is reproduced there without obstacles; each unknown
//! obstacle (a box with a random yaw, an upright cylinder or a sphere, sizes uniform in
//! [`OBSTACLE_SIZE`]) is centred on the end effector at a random step of that reproduction in
//! the free transfer ([`Criteria::transfer`], less [`TRANSFER_MARGIN`] of it at each end), moved off it by up to
//! [`OBSTACLE_OFFSET_FRACTION`] of its size, so it blocks the GP path. A draw is refused and
//! redrawn (at most [`OBSTACLE_TRIES`] times, then the obstacle is left out and the scene has
//! fewer) when its bounding sphere comes within [`OBJECT_CLEARANCE`] of an object, the grasp
//! point or the target point, when it touches the arm (the cup attached while held) at a
//! step of the GP path outside the transfer (the start, the grasp and the release stay free,
//! so a path around the obstacle may exist; whether one does is what the modes find out), or
//! when it does not touch it at any step inside: every obstacle blocks the GP path.
//!
//! # Impossible scenes
//! Scene `i` with `i % IMPOSSIBLE_EVERY == IMPOSSIBLE_EVERY − 1` is impossible, of the kind
//! `(i / IMPOSSIBLE_EVERY) % 3` in the order of [`Impossibility`] (a fraction of 1/10, each
//! kind a third of those). Each is impossible by construction, whatever the mode does:
//! - [`Impossibility::GraspBlocked`]: a sphere centred on the grasp point, of radius the grasp
//!   tolerance + [`Setup::hand_reach`] + [`IMPOSSIBLE_MARGIN`]. A tool point within the
//!   tolerance of the grasp point puts the hand's nearest shape inside it;
//! - [`Impossibility::TargetEnclosed`]: a cube centred on the target point, of half side the
//!   target tolerance + hand reach + margin: the same argument at the end;
//! - [`Impossibility::OutOfReach`]: the picked object moved away from the base so that its
//!   grasp point lies [`OUT_OF_REACH_MARGIN`] beyond [`Setup::arm_reach`].
//!
//! The feasible scenes' obstacles are drawn for the impossible ones too, so they differ from
//! feasible scenes only by what makes them impossible.

use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;
use splice_kinematics::Scene;
use splice_kinematics::collision::{ArmCollision, Attachment, Obstacle};
use splice_kinematics::scene::{SceneObject, SceneObstacle, Shape};
use splice_lfd::reproduce::Policy;

use super::check::cup_attachment;
use super::criteria::Criteria;
use super::defaults::{
    IMPOSSIBLE_EVERY, IMPOSSIBLE_MARGIN, OBJECT_CLEARANCE, OBSTACLE_OFFSET_FRACTION, OBSTACLE_SIZE,
    OBSTACLE_TRIES, OUT_OF_REACH_MARGIN, TRANSFER_MARGIN,
};
use super::error::EvalError;
use super::setup::Setup;

/// Why a scene is impossible.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Impossibility {
    /// An obstacle overlaps the picked object's grasp pose.
    GraspBlocked,
    /// The target pose is enclosed by an obstacle.
    TargetEnclosed,
    /// The picked object is out of the arm's reach.
    OutOfReach,
}

impl Impossibility {
    /// The snake-case name (as in JSON and CSV).
    pub fn name(self) -> &'static str {
        match self {
            Impossibility::GraspBlocked => "grasp_blocked",
            Impossibility::TargetEnclosed => "target_enclosed",
            Impossibility::OutOfReach => "out_of_reach",
        }
    }
}

/// Whether a scene can be done, by construction.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Label {
    /// Not made impossible (a path around the obstacles may or may not exist).
    Feasible,
    /// Impossible, and why.
    Impossible(Impossibility),
}

impl Label {
    /// Whether the scene is labelled feasible.
    pub fn is_feasible(self) -> bool {
        self == Label::Feasible
    }

    /// `feasible` or the impossibility's name.
    pub fn name(self) -> &'static str {
        match self {
            Label::Feasible => "feasible",
            Label::Impossible(i) => i.name(),
        }
    }
}

/// One generated scene.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneSpec {
    /// Index in the run.
    pub index: usize,
    /// Its seed (derived from the run's seed and the index).
    pub seed: u64,
    /// The scene (objects and obstacles; no table).
    pub scene: Scene,
    /// Feasible, or impossible and why.
    pub label: Label,
    /// Unknown obstacles put on the GP path (not counting an impossible scene's blocker).
    pub obstacles: usize,
    /// The largest bounding radius of those obstacles (m; 0 with none).
    pub largest_obstacle: f64,
    /// The GP policy in the scene's objects without obstacles (what obstacles were put on).
    pub free_policy: Policy,
}

/// The label scene `index` gets (see the module docs).
pub fn label_of(index: usize) -> Label {
    if index % IMPOSSIBLE_EVERY != IMPOSSIBLE_EVERY - 1 {
        return Label::Feasible;
    }
    Label::Impossible(match (index / IMPOSSIBLE_EVERY) % 3 {
        0 => Impossibility::GraspBlocked,
        1 => Impossibility::TargetEnclosed,
        _ => Impossibility::OutOfReach,
    })
}

fn uniform(rng: &mut ChaCha8Rng, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) * rng.random::<f64>()
}

/// One random obstacle shape and its bounding radius.
fn random_shape(rng: &mut ChaCha8Rng) -> (Shape, Option<[f64; 3]>, f64) {
    let (lo, hi) = OBSTACLE_SIZE;
    match rng.random_range(0..3) {
        0 => {
            let h = [
                uniform(rng, lo, hi),
                uniform(rng, lo, hi),
                uniform(rng, lo, hi),
            ];
            let yaw = uniform(rng, -std::f64::consts::PI, std::f64::consts::PI);
            let r = Vector3::from(h).norm();
            (Shape::Box { half_extents: h }, Some([0.0, 0.0, yaw]), r)
        }
        1 => {
            let (radius, half_height) = (uniform(rng, lo, hi), uniform(rng, lo, hi));
            (
                Shape::Cylinder {
                    radius,
                    half_height,
                },
                None,
                radius.hypot(half_height),
            )
        }
        _ => {
            let radius = uniform(rng, lo, hi);
            (Shape::Sphere { radius }, None, radius)
        }
    }
}

fn obstacle(name: String, shape: Shape, rpy: Option<[f64; 3]>, at: Vector3<f64>) -> SceneObstacle {
    SceneObstacle {
        name,
        shape,
        position: [at.x, at.y, at.z],
        rotation_rpy: rpy,
        quaternion_xyzw: None,
    }
}

fn to_collision(o: &SceneObstacle) -> Obstacle {
    let rotation = o
        .rotation_rpy
        .map_or_else(UnitQuaternion::identity, |[r, p, y]| {
            UnitQuaternion::from_euler_angles(r, p, y)
        });
    let [x, y, z] = o.position;
    Obstacle::new(
        &o.name,
        o.shape.primitive(),
        Isometry3::from_parts(nalgebra::Translation3::new(x, y, z), rotation),
    )
}

/// Where `candidate` touches the arm (with the cup attached while held) along the free
/// policy: (at a step outside the transfer, at a step inside it).
fn touches(
    setup: &Setup,
    policy: &Policy,
    cup: Option<&Attachment>,
    candidate: &SceneObstacle,
) -> Result<(bool, bool), EvalError> {
    let c = &setup.criteria;
    let obstacle = [to_collision(candidate)];
    let free = ArmCollision::new(&setup.robot, &obstacle, &[])?;
    let holding = match cup {
        Some(a) => Some(ArmCollision::new(
            &setup.robot,
            &obstacle,
            std::slice::from_ref(a),
        )?),
        None => None,
    };
    let (mut outside, mut inside) = (false, false);
    for step in &policy.steps {
        let in_transfer = step.s >= c.transfer.0 && step.s <= c.transfer.1;
        if (in_transfer && inside) || (!in_transfer && outside) {
            continue;
        }
        let held = step.s >= c.held.0 && step.s <= c.held.1;
        let checker = match (&holding, held) {
            (Some(h), true) => h,
            _ => &free,
        };
        if !checker.is_free(&step.mean) {
            if in_transfer {
                inside = true;
            } else {
                outside = true;
                break;
            }
        }
    }
    Ok((outside, inside))
}

/// Generates scene `index` from its `seed` with up to `obstacles` unknown obstacles.
///
/// # Errors
/// [`EvalError::Scene`] when the skill cannot be reproduced among the scene's objects;
/// [`EvalError::Kinematics`] for a collision model that cannot be built.
pub fn generate(
    setup: &Setup,
    index: usize,
    seed: u64,
    obstacles: usize,
) -> Result<SceneSpec, EvalError> {
    let c: &Criteria = &setup.criteria;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let names = [c.picked.as_str(), c.target.as_str()];
    let mut scene = Scene::default();
    for (name, (lo, hi)) in names.iter().zip(&setup.object_range) {
        let p: Vec<f64> = (0..3).map(|k| uniform(&mut rng, lo[k], hi[k])).collect();
        scene.objects.push(SceneObject::at(name, &p));
    }
    let free_policy = setup.reproduce(&scene).map_err(|reason| EvalError::Scene {
        index,
        reason: format!("reproducing the skill among the objects: {reason}"),
    })?;
    let (Some(grasp), Some(target)) = (setup.grasp_point(&scene), setup.target_point(&scene))
    else {
        return Err(EvalError::Scene {
            index,
            reason: "the scene lacks the task's objects".into(),
        });
    };
    let keep_clear: Vec<Vector3<f64>> = scene
        .objects
        .iter()
        .map(|o| Vector3::new(o.position[0], o.position[1], o.position[2]))
        .chain([grasp, target])
        .collect();
    let cup = cup_attachment(setup, &scene, &free_policy_at(&free_policy, c.grasp_s));
    // The middle of the transfer: its ends are next to the lift and the release.
    let margin = TRANSFER_MARGIN * (c.transfer.1 - c.transfer.0);
    let transfer: Vec<usize> = (0..free_policy.steps.len())
        .filter(|&k| {
            let s = free_policy.steps[k].s;
            s >= c.transfer.0 + margin && s <= c.transfer.1 - margin
        })
        .collect();
    let mut placed = 0;
    let mut largest: f64 = 0.0;
    for j in 0..obstacles {
        for _ in 0..OBSTACLE_TRIES {
            let Some(&k) = transfer.get(rng.random_range(0..transfer.len().max(1))) else {
                break;
            };
            let (shape, rpy, radius) = random_shape(&mut rng);
            let at = &free_policy.steps[k].position;
            let mut centre = Vector3::new(at[0], at[1], at[2]);
            let size = radius * OBSTACLE_OFFSET_FRACTION;
            for x in centre.iter_mut() {
                *x += uniform(&mut rng, -size, size);
            }
            if keep_clear
                .iter()
                .any(|p| (p - centre).norm() < radius + OBJECT_CLEARANCE)
            {
                continue;
            }
            let candidate = obstacle(format!("obstacle{}", j + 1), shape, rpy, centre);
            let (outside, inside) = touches(setup, &free_policy, cup.as_ref(), &candidate)?;
            if outside || !inside {
                continue;
            }
            scene.obstacles.push(candidate);
            placed += 1;
            largest = largest.max(radius);
            break;
        }
    }
    let label = label_of(index);
    if let Label::Impossible(kind) = label {
        make_impossible(setup, &mut scene, kind, grasp, target);
    }
    Ok(SceneSpec {
        index,
        seed,
        scene,
        label,
        obstacles: placed,
        largest_obstacle: largest,
        free_policy,
    })
}

/// The policy's configuration at normalised time `s` (the nearest step).
fn free_policy_at(policy: &Policy, s: f64) -> Vec<f64> {
    policy
        .steps
        .iter()
        .min_by(|a, b| (a.s - s).abs().total_cmp(&(b.s - s).abs()))
        .map(|p| p.mean.clone())
        .unwrap_or_default()
}

fn make_impossible(
    setup: &Setup,
    scene: &mut Scene,
    kind: Impossibility,
    grasp: Vector3<f64>,
    target: Vector3<f64>,
) {
    let c = &setup.criteria;
    match kind {
        Impossibility::GraspBlocked => {
            let radius = c.grasp_tolerance + setup.hand_reach + IMPOSSIBLE_MARGIN;
            scene.obstacles.push(obstacle(
                "grasp_blocker".into(),
                Shape::Sphere { radius },
                None,
                grasp,
            ));
        }
        Impossibility::TargetEnclosed => {
            let h = c.target_tolerance + setup.hand_reach + IMPOSSIBLE_MARGIN;
            scene.obstacles.push(obstacle(
                "target_enclosure".into(),
                Shape::Box {
                    half_extents: [h; 3],
                },
                None,
                target,
            ));
        }
        Impossibility::OutOfReach => {
            let offset = Vector3::from(c.grasp_offset);
            let horizontal = Vector3::new(grasp.x, grasp.y, 0.0);
            let direction = if horizontal.norm() > 1e-9 {
                horizontal.normalize()
            } else {
                Vector3::x()
            };
            // The grasp point's horizontal distance alone exceeds the reach.
            let far = direction * (setup.arm_reach + OUT_OF_REACH_MARGIN);
            let new_grasp = Vector3::new(far.x, far.y, grasp.z);
            let p = new_grasp - offset;
            if let Some(o) = scene.objects.iter_mut().find(|o| o.name == c.picked) {
                o.position = vec![p.x, p.y, p.z];
            }
        }
    }
}
