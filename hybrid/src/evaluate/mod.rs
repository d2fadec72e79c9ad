//! How well a skill generalises, scene by scene (issue 12): synthesise demonstrations, learn
//! once, generate N random scenes (some impossible by construction), reproduce each in every
//! [`Mode`], and judge every trajectory with an [independent check](check()) rather than the
//! mode's own report.
//!
//! Modules, one job each: [`setup`] (demonstrations, skill, criteria, reach; shared by all
//! scenes), [`criteria`] (what success means, read from the demonstrations), [`scenes`]
//! (seeded scene generation and the impossible kinds), [`modes`] (the [`Mode`] trait, GP-only
//! and plan-only), [`check`](mod@check) (the independent check), [`trajectory`] (what a mode returns),
//! [`report`] (records, tallies and rates), [`seed`] (derived seeds).
//!
//! # Determinism
//! Scenes run in parallel on a rayon pool of [`EvalConfig::threads`] threads (learning runs
//! in it too). Scene `i` is generated from `seed::derive(seed, i)` and mode `m` in it plans
//! with `seed::derive(scene_seed, m + 1)`; planners are given iteration budgets, not time
//! limits. So a seed gives the same records whatever the thread count; only the times differ.
//!
//! # Examples
//! ```no_run
//! use splice_hybrid::evaluate::{self, EvalConfig, GpMode, Mode, PlanOnlyMode};
//! use splice_kinematics::Robot;
//! use splice_lfd::synth::{SynthParams, Task};
//!
//! let plan_only = PlanOnlyMode::default();
//! let modes: [&dyn Mode; 2] = [&GpMode, &plan_only];
//! let config = EvalConfig { scenes: 20, ..EvalConfig::default() };
//! let eval = evaluate::evaluate(
//!     &Robot::katana(),
//!     &SynthParams::katana(Task::GraspAndEmpty),
//!     &config,
//!     &modes,
//!     &|_| {},
//! )?;
//! println!("GP-only collides in {:.0} % of the feasible scenes",
//!          100.0 * eval.modes["gp"].collision_rate);
//! # Ok::<(), splice_hybrid::evaluate::EvalError>(())
//! ```

pub mod check;
pub mod criteria;
pub mod defaults;
mod error;
pub mod hybrid_mode;
pub mod modes;
pub mod report;
pub mod scenes;
pub mod seed;
pub mod setup;
pub mod trajectory;

use std::collections::BTreeMap;
use std::time::Instant;

use rayon::prelude::*;
use splice_kinematics::{Robot, Scene};
use splice_lfd::synth::{SynthParams, Task};

pub use check::{Verdict, check};
pub use criteria::Criteria;
pub use error::EvalError;
pub use hybrid_mode::HybridMode;
pub use modes::{Attempt, Cause, GpMode, Mode, PlanOnlyMode, Reported, SceneInput};
pub use report::{CauseKind, Evaluation, ModeOutcome, ModeSummary, ReportedKind, SceneRecord};
pub use scenes::{Impossibility, Label, SceneSpec};
pub use setup::Setup;
pub use trajectory::Trajectory;

/// What to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct EvalConfig {
    /// Number of scenes (at least 1).
    pub scenes: usize,
    /// Unknown obstacles per scene (1–3).
    pub obstacles: usize,
    /// The run's seed (demonstrations, scenes, planners).
    pub seed: u64,
    /// Threads of the pool (at least 1).
    pub threads: usize,
    /// Demonstrations to learn from (at least 1).
    pub demonstrations: usize,
}

impl Default for EvalConfig {
    /// 200 scenes, 1 obstacle, seed 1, 2 threads (this machine's cores), 4 demonstrations.
    fn default() -> Self {
        Self {
            scenes: 200,
            obstacles: 1,
            seed: 1,
            threads: 2,
            demonstrations: defaults::DEMONSTRATIONS,
        }
    }
}

impl EvalConfig {
    fn validate(&self) -> Result<(), EvalError> {
        let bad = |name, value: usize, reason| {
            Err(EvalError::Setting {
                name,
                value: value as f64,
                reason,
            })
        };
        if self.scenes == 0 {
            return bad("scenes", self.scenes, "at least one scene is needed");
        }
        if !(1..=3).contains(&self.obstacles) {
            return bad("obstacles", self.obstacles, "must be 1, 2 or 3");
        }
        if self.threads == 0 {
            return bad("threads", self.threads, "at least one thread is needed");
        }
        if self.demonstrations == 0 {
            return bad(
                "demonstrations",
                self.demonstrations,
                "at least one demonstration is needed",
            );
        }
        Ok(())
    }
}

/// The task's name on the command line and in reports.
pub fn task_name(task: Task) -> &'static str {
    match task {
        Task::GraspAndEmpty => "grasp-and-empty",
        Task::PickAndPlace => "pick-and-place",
    }
}

/// Runs the evaluation: learns once, then every scene in every mode, in parallel.
/// `progress` is called (from a worker thread) after each scene.
///
/// # Errors
/// [`EvalError::Setting`] for a setting out of range; [`EvalError::Threads`]; as
/// [`Setup::new`] and [`run_scene`].
pub fn evaluate(
    robot: &Robot,
    params: &SynthParams,
    config: &EvalConfig,
    modes: &[&dyn Mode],
    progress: &(dyn Fn(&SceneRecord) + Sync),
) -> Result<Evaluation, EvalError> {
    config.validate()?;
    let started = Instant::now();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(config.threads)
        .build()
        .map_err(|e| EvalError::Threads(e.to_string()))?;
    pool.install(|| {
        let setup = Setup::new(robot, params, config.demonstrations, config.seed)?;
        let records = (0..config.scenes)
            .into_par_iter()
            .map(|i| {
                let record = run_scene(&setup, i, config, modes)?;
                progress(&record);
                Ok(record)
            })
            .collect::<Result<Vec<_>, EvalError>>()?;
        let summaries = modes
            .iter()
            .map(|m| (m.key().to_owned(), ModeSummary::of(m.key(), &records)))
            .collect();
        Ok(Evaluation {
            task: task_name(params.task).into(),
            robot: robot.name.clone(),
            scenes: records.len(),
            feasible: records.iter().filter(|r| r.label.is_feasible()).count(),
            obstacles: config.obstacles,
            seed: config.seed,
            learn_time_s: setup.learn_time.as_secs_f64(),
            total_time_s: started.elapsed().as_secs_f64(),
            criteria: setup.criteria.clone(),
            start: setup.start.clone(),
            modes: summaries,
            records,
            skill: setup.skill.clone(),
        })
    })
}

/// Generates scene `index` of the run and reproduces it in every mode.
///
/// # Errors
/// As [`scenes::generate`] and [`outcome`].
pub fn run_scene(
    setup: &Setup,
    index: usize,
    config: &EvalConfig,
    modes: &[&dyn Mode],
) -> Result<SceneRecord, EvalError> {
    let scene_seed = seed::derive(config.seed, index as u64);
    let spec = scenes::generate(setup, index, scene_seed, config.obstacles)?;
    let started = Instant::now();
    let policy = setup.reproduce(&spec.scene);
    let reproduce_time = started.elapsed();
    let mut outcomes = BTreeMap::new();
    for (m, mode) in modes.iter().enumerate() {
        let input = SceneInput {
            setup,
            scene: &spec.scene,
            policy: &policy,
            reproduce_time,
            seed: seed::derive(scene_seed, m as u64 + 1),
        };
        let attempt = mode.run(&input);
        outcomes.insert(
            mode.key().to_owned(),
            outcome(setup, &spec.scene, &attempt)?,
        );
    }
    Ok(SceneRecord {
        index,
        seed: scene_seed,
        label: spec.label,
        obstacles: spec.obstacles,
        largest_obstacle: spec.largest_obstacle,
        modes: outcomes,
        scene: spec.scene,
    })
}

/// Judges one attempt in `scene`: the check of its trajectory against its own report.
///
/// # Errors
/// As [`check()`].
pub fn outcome(setup: &Setup, scene: &Scene, attempt: &Attempt) -> Result<ModeOutcome, EvalError> {
    let verdict = match &attempt.trajectory {
        Some(t) => Some(check(setup, scene, t)?),
        None => None,
    };
    let failure = verdict
        .as_ref()
        .map_or(Some(CauseKind::InvalidTrajectory), |v| v.failure(setup));
    let (reported, own) = match &attempt.reported {
        Reported::Success => (ReportedKind::Success, None),
        Reported::Infeasible(c) => (ReportedKind::Infeasible, Some(c)),
        Reported::Failed(c) => (ReportedKind::Failed, Some(c)),
    };
    let success = reported == ReportedKind::Success && failure.is_none();
    let false_success = reported == ReportedKind::Success && failure.is_some();
    let (cause, segment, detail) = match (own, success) {
        (Some(c), _) => (Some(c.kind), c.segment, c.detail.clone()),
        (None, true) => (None, None, String::new()),
        (None, false) => (
            failure,
            None,
            verdict.as_ref().map_or_else(String::new, |v| {
                v.defect
                    .clone()
                    .or_else(|| v.collision.clone())
                    .or_else(|| v.out_of_limits.clone())
                    .unwrap_or_else(|| {
                        format!(
                            "grasp error {:.4} m, max tilt {:.3} rad, end error {:.4} m",
                            v.grasp_error, v.max_tilt, v.end_error
                        )
                    })
            }),
        ),
    };
    let finite = |x: f64| x.is_finite().then_some(x);
    Ok(ModeOutcome {
        reported,
        success,
        collided: verdict.as_ref().is_some_and(|v| v.collision.is_some()),
        false_success,
        cause,
        segment,
        detail,
        grasp_error: verdict.as_ref().and_then(|v| finite(v.grasp_error)),
        end_error: verdict.as_ref().and_then(|v| finite(v.end_error)),
        max_tilt: verdict.as_ref().and_then(|v| finite(v.max_tilt)),
        min_clearance: verdict.as_ref().and_then(|v| finite(v.min_clearance)),
        time_s: attempt.time.as_secs_f64(),
        trajectory: attempt.trajectory.clone(),
    })
}
