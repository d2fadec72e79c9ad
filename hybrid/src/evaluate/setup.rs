//! Everything an evaluation shares between its scenes: the robot, the synthetic
//! demonstrations, the skill learned once from them, the success criteria and the robot's
//! reach, computed once before the scenes run.

use std::time::{Duration, Instant};

use nalgebra::{Isometry3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use splice_kinematics::collision::{ArmCollision, Obstacle};
use splice_kinematics::{Kinematics, Primitive, Robot, Scene};
use splice_lfd::demo::Demonstration;
use splice_lfd::reproduce::{Policy, Space};
use splice_lfd::skill::{LearnConfig, Skill};
use splice_lfd::synth::{Generated, SynthParams, Task, generate_detailed};

use super::criteria::Criteria;
use super::defaults::REPRODUCE_ITERATIONS;
use super::error::EvalError;

/// The shared state of one evaluation.
#[derive(Debug, Clone)]
pub struct Setup {
    /// The task.
    pub task: Task,
    /// The robot (its body is the one every check uses).
    pub robot: Robot,
    /// The demonstrator's settings.
    pub params: SynthParams,
    /// The demonstrations with their plans.
    pub demos: Vec<Generated>,
    /// The skill learned from them.
    pub skill: Skill,
    /// How long learning took.
    pub learn_time: Duration,
    /// What success means.
    pub criteria: Criteria,
    /// The start configuration of every scene: the mean of the demonstrations' first samples.
    pub start: Vec<f64>,
    /// Per object (the task's order), the lower and upper corner of the box the demonstrations'
    /// objects lie in: "the demonstrated range".
    pub object_range: [([f64; 3], [f64; 3]); 2],
    /// Distance (m) from the tool point to the nearest shape of the hand (the bodies that move
    /// rigidly with the tool); 0 when the tool point is inside one.
    pub hand_reach: f64,
    /// No configuration puts the tool point farther than this (m) from the base origin: the sum
    /// of the distances between consecutive frame origins, which revolute joints keep.
    pub arm_reach: f64,
}

impl Setup {
    /// Synthesises `demos` demonstrations of `params.task` on `robot` from `seed`, learns the
    /// skill (heteroscedastic, the defaults of [`LearnConfig`]) and derives the criteria.
    ///
    /// # Errors
    /// [`EvalError::Synth`], [`EvalError::Skill`], [`EvalError::Criteria`] (also for a robot
    /// without a shape on its hand), [`EvalError::Kinematics`].
    pub fn new(
        robot: &Robot,
        params: &SynthParams,
        demos: usize,
        seed: u64,
    ) -> Result<Self, EvalError> {
        let generated = generate_detailed(robot, params, demos, seed)?;
        let set: Vec<Demonstration> = generated.iter().map(|g| g.demonstration.clone()).collect();
        let started = Instant::now();
        let (skill, _) = Skill::learn(&set, Some(robot), &LearnConfig::default())?;
        let learn_time = started.elapsed();
        let criteria = Criteria::from_demonstrations(robot, params.task, &generated)?;
        let dof = robot.chain.dof();
        let mut start = vec![0.0; dof];
        for d in &set {
            for (s, c) in start.iter_mut().zip(d.channels()) {
                *s += c.first().copied().unwrap_or(0.0) / set.len() as f64;
            }
        }
        for (s, l) in start.iter_mut().zip(robot.chain.limits()) {
            *s = l.clamp(*s);
        }
        let mut object_range = [([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]); 2];
        for g in &generated {
            for (range, p) in object_range.iter_mut().zip(&g.plan.objects) {
                for ((lo, hi), &x) in range.0.iter_mut().zip(range.1.iter_mut()).zip(p) {
                    *lo = lo.min(x);
                    *hi = hi.max(x);
                }
            }
        }
        Ok(Self {
            task: params.task,
            hand_reach: hand_reach(robot, &start)?,
            arm_reach: arm_reach(robot, &start, seed)?,
            robot: robot.clone(),
            params: params.clone(),
            demos: generated,
            skill,
            learn_time,
            criteria,
            start,
            object_range,
        })
    }

    /// The GP policy in `scene` from [`Setup::start`] (joint and task estimates fused, with
    /// [`REPRODUCE_ITERATIONS`] Gauss–Newton iterations per step).
    ///
    /// # Errors
    /// Reproduction's own, as a message.
    pub fn reproduce(&self, scene: &Scene) -> Result<Policy, String> {
        self.skill
            .reproducer()
            .with_iterations(REPRODUCE_ITERATIONS)
            .reproduce(&self.robot.chain, scene, &self.start, Space::Both)
            .map_err(|e| e.to_string())
    }

    /// The picked object's grasp point in `scene` (`None` when the scene lacks the object).
    pub fn grasp_point(&self, scene: &Scene) -> Option<Vector3<f64>> {
        object_point(scene, &self.criteria.picked, self.criteria.grasp_offset)
    }

    /// The target point in `scene` (`None` when the scene lacks the object).
    pub fn target_point(&self, scene: &Scene) -> Option<Vector3<f64>> {
        object_point(scene, &self.criteria.target, self.criteria.target_offset)
    }
}

fn object_point(scene: &Scene, name: &str, offset: [f64; 3]) -> Option<Vector3<f64>> {
    let p = &scene.object(name)?.position;
    (p.len() == 3).then(|| Vector3::new(p[0], p[1], p[2]) + Vector3::from(offset))
}

/// Distance from the tool point to the nearest shape on the hand (bodies `dof` and `dof + 1`,
/// which move rigidly with the tool, so the distance is the same at every configuration).
fn hand_reach(robot: &Robot, q: &[f64]) -> Result<f64, EvalError> {
    const PROBE: f64 = 1e-4;
    let dof = robot.chain.dof();
    let mut hand = robot.clone();
    hand.shapes.retain(|s| s.body >= dof);
    hand.checked_pairs = None;
    hand.allowed_pairs.clear();
    let tool = robot.chain.forward(q)?.translation.vector;
    let probe = Obstacle::new(
        "probe",
        Primitive::Sphere { radius: PROBE },
        Isometry3::translation(tool.x, tool.y, tool.z),
    );
    let d = ArmCollision::new(&hand, &[probe], &[])?.clearance(q)?;
    if !d.is_finite() {
        return Err(EvalError::Criteria(format!(
            "robot `{}` has no collision shape on its hand (bodies {dof} and {})",
            robot.name,
            dof + 1
        )));
    }
    Ok(d + PROBE)
}

/// The sum of the distances between consecutive frame origins, from the base origin to the
/// tool: a bound on the tool's distance from the base at any configuration. Each distance is
/// constant for revolute joints (DH or URDF), and the largest sum over the start and a few
/// seeded random configurations is taken in case a chain's is not.
fn arm_reach(robot: &Robot, start: &[f64], seed: u64) -> Result<f64, EvalError> {
    let chain = &robot.chain;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut best: f64 = 0.0;
    let mut q = start.to_vec();
    for trial in 0..16 {
        if trial > 0 {
            for (x, l) in q.iter_mut().zip(chain.limits()) {
                *x = l.lo + (l.hi - l.lo) * rng.random::<f64>();
            }
        }
        let frames = chain.frames(&q)?;
        let mut previous = Vector3::zeros();
        let mut sum = 0.0;
        for f in &frames {
            sum += (f.translation.vector - previous).norm();
            previous = f.translation.vector;
        }
        best = best.max(sum);
    }
    Ok(best)
}
