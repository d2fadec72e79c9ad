//! The synthetic demonstrator: demonstrations of the paper's two tasks (sec. 3) for any robot
//! with a kinematic chain, for any object positions, with human-like variation.
//!
//! A demonstration is planned as via-points of the task ([`ViaPoint`]: pre-grasp, grasp, lift,
//! carry, pre-pour, pour for [`Task::GraspAndEmpty`]; … pre-place, place, retreat for
//! [`Task::PickAndPlace`]), each solved by damped-least-squares IK
//! ([`splice_kinematics::ik::DlsIk`]) as an *upright* target (the tool direction that points up
//! at the start pose keeps pointing up; the pour turns it by the pouring tilt). The via-points
//! are joined by minimum-jerk segments in joint space ([`minjerk`]), with rests at the grasp and
//! while emptying or releasing; carried segments are kept upright sample by sample. The joint
//! angles are recorded at [`SynthParams::rate_hz`] as channels `q0…q{n-1}` (rad, times in s),
//! with the two objects' positions (robot base frame) as the demonstration's objects.
//!
//! # Human-like variation
//! Everything below is drawn from one seed ([`Variation`] holds the sizes, the defaults are in
//! [`crate::defaults`]):
//! - the objects lie anywhere (uniformly) in a box about their nominal positions (±5 cm in x and
//!   y; ±3 cm for the Katana, whose reach with the tool horizontal is a narrow shell);
//! - the start pose is jittered (0.05 rad per joint);
//! - every via-point's position is jittered, *little where a human is precise* (grasp, pour,
//!   place: 0.2 mm), more near objects (pre-grasp, lift: 4 mm) and *a lot in the free transfer*
//!   (the carry point: 3 cm). This is what makes the spread across demonstrations small relative
//!   to the cup at the grasp and relative to the trash while emptying, and large in between —
//!   the variance structure the skill learns (the paper's Fig. 2);
//! - each segment's duration varies (12 %), and so does the whole demonstration's speed (10 %);
//! - the recorded joints carry sensor noise (0.5 mrad).
//!
//! # Robots
//! [`SynthParams::katana`] and [`SynthParams::panda`] set up the built-in robots; for another
//! robot build a [`SynthParams`] with its own [`Embodiment`] (start configuration, approach,
//! tilt axis) and [`Geometry`] (offsets in the base frame, lift height, dwells, tilt).
//!
//! # Examples
//! ```
//! use splice_kinematics::Robot;
//! use splice_lfd::synth::{self, SynthParams, Task};
//!
//! let demos = synth::generate(&Robot::katana(), &SynthParams::katana(Task::GraspAndEmpty), 2, 7)?;
//! assert_eq!(demos.len(), 2);
//! assert_eq!(demos[0].channel_names()[4], "q4");
//! assert!(demos[0].object("cup").is_some() && demos[0].object("trash").is_some());
//! # Ok::<(), splice_lfd::SynthError>(())
//! ```

pub mod minjerk;
mod noise;
pub mod params;
mod plan;
mod record;

use std::path::{Path, PathBuf};

use nalgebra::{Unit, Vector3};
use splice_kinematics::{Kinematics, Robot};

use crate::demo::{Demonstration, ObjectStorage, SceneObject};
use crate::error::{DemoError, SynthError};
use noise::Noise;

pub use params::{Approach, Embodiment, Geometry, SynthParams, Task, Variation};
pub use plan::{Plan, PlannedPoint, ViaPoint};

/// One synthetic demonstration with the plan it was recorded from (for tests and plots).
#[derive(Debug, Clone, PartialEq)]
pub struct Generated {
    /// The recorded demonstration.
    pub demonstration: Demonstration,
    /// Its via-points, times and objects.
    pub plan: Plan,
}

/// The joint channel names `q0…q{n-1}`.
pub fn channel_names(dof: usize) -> Vec<String> {
    (0..dof).map(|j| format!("q{j}")).collect()
}

/// `count` demonstrations of `params.task` on `robot`, all variation drawn from `seed` (same seed,
/// same demonstrations). They are named `demo1`, `demo2`, ….
///
/// # Errors
/// [`SynthError::InvalidParameter`] (also for `count` = 0 or above [`crate::defaults::SYNTH_MAX_COUNT`]), [`SynthError::StartPose`],
/// [`SynthError::Unreachable`] naming the via-point and the object, [`SynthError::UprightLost`].
pub fn generate(
    robot: &Robot,
    params: &SynthParams,
    count: usize,
    seed: u64,
) -> Result<Vec<Demonstration>, SynthError> {
    Ok(generate_detailed(robot, params, count, seed)?
        .into_iter()
        .map(|g| g.demonstration)
        .collect())
}

/// As [`generate`], with each demonstration's [`Plan`].
///
/// # Errors
/// As [`generate`].
pub fn generate_detailed(
    robot: &Robot,
    params: &SynthParams,
    count: usize,
    seed: u64,
) -> Result<Vec<Generated>, SynthError> {
    params.validate()?;
    if count == 0 {
        return Err(SynthError::InvalidParameter {
            name: "count",
            value: 0.0,
            reason: "at least one demonstration is needed",
        });
    }
    if count > crate::defaults::SYNTH_MAX_COUNT {
        return Err(SynthError::InvalidParameter {
            name: "count",
            value: count as f64,
            reason: "at most 1000 demonstrations (defaults::SYNTH_MAX_COUNT) are generated at once",
        });
    }
    let chain = &robot.chain;
    let nominal_start = &params.embodiment.start;
    chain
        .check_limits(nominal_start)
        .map_err(|source| SynthError::StartPose { source })?;
    let start_pose = chain
        .forward(nominal_start)
        .map_err(|source| SynthError::StartPose { source })?;
    // World up seen from the tool at the start pose: "upright" for the whole task.
    let tool_up = Unit::new_normalize(start_pose.rotation.inverse() * Vector3::z());
    let v = &params.variation;
    let names = params.task.object_names();
    let mut noise = Noise::new(seed);
    let mut out = Vec::with_capacity(count);
    for demo in 0..count {
        let objects = params
            .nominal
            .map(|p| std::array::from_fn(|k| p[k] + noise.symmetric(v.object_range[k])));
        let start = nominal_start
            .iter()
            .zip(chain.limits())
            .map(|(&q, l)| l.clamp(q + noise.gauss(v.start_jitter)))
            .collect();
        let plan = plan::plan(robot, params, demo, objects, start, tool_up, &mut noise)?;
        let (times, channels) = record::record(
            robot,
            &plan,
            demo,
            params.rate_hz,
            v.sensor_noise,
            &mut noise,
        )?;
        let scene_objects = names
            .iter()
            .zip(&objects)
            .map(|(name, p)| SceneObject::at(name, p))
            .collect();
        let demonstration = Demonstration::new(
            format!("demo{}", demo + 1),
            times,
            channel_names(chain.dof()),
            channels,
            scene_objects,
        )?;
        out.push(Generated {
            demonstration,
            plan,
        });
    }
    Ok(out)
}

/// Writes demonstrations as `dir/demo1.csv` + `dir/demo1.objects.json`, `demo2…`, through
/// [`Demonstration::write`] (the same files a user's recorded data would be), creating `dir` if
/// needed. Returns the CSV paths.
///
/// # Errors
/// [`DemoError::Io`], and as [`Demonstration::write`].
pub fn write_demos(
    dir: impl AsRef<Path>,
    demos: &[Demonstration],
) -> Result<Vec<PathBuf>, DemoError> {
    let dir = dir.as_ref();
    std::fs::create_dir_all(dir).map_err(|source| DemoError::Io {
        path: dir.to_owned(),
        source,
    })?;
    demos
        .iter()
        .enumerate()
        .map(|(i, d)| {
            let path = dir.join(format!("demo{}.csv", i + 1));
            d.write(&path, ObjectStorage::Sidecar).map(|()| path)
        })
        .collect()
}
