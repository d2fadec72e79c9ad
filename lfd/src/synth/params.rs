//! What the synthetic demonstrator is asked for: the task, how the robot holds and approaches
//! objects (its [`Embodiment`]), the task geometry, and the human-like [`Variation`].

use splice_kinematics::robot::PANDA_READY;

use crate::defaults as d;
use crate::error::SynthError;

/// One of the paper's two tasks (sec. 3).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Task {
    /// Reach the `cup`, grasp it, carry it upright beside the `trash`, tilt it to empty it.
    GraspAndEmpty,
    /// Reach the `object`, grasp it, carry it upright to the `target`, place it, release it.
    PickAndPlace,
}

impl Task {
    /// The two objects' names: what is picked up, then where it goes.
    pub fn object_names(self) -> [&'static str; 2] {
        match self {
            Task::GraspAndEmpty => ["cup", "trash"],
            Task::PickAndPlace => ["object", "target"],
        }
    }
}

/// From where the hand comes to the grasp point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Approach {
    /// Horizontally, along the direction from the robot base to the object (a side grasp, as
    /// the Katana's horizontal approach axis does it).
    Radial,
    /// From above (a top grasp, as the Panda's hand pointing down does it).
    Down,
}

/// How a particular robot performs the task: where it starts and how it grasps. The tool's
/// orientation at `start` defines "upright": the tool direction that points up there must
/// point up whenever the object is carried (pitch and roll held, yaw about the vertical free).
#[derive(Debug, Clone, PartialEq)]
pub struct Embodiment {
    /// Nominal start configuration (rad), inside the limits; jittered per demonstration.
    pub start: Vec<f64>,
    /// The approach to the grasp and place points.
    pub approach: Approach,
    /// Axis in tool coordinates the cup is tilted about when emptying; its component
    /// perpendicular to the upright direction is used.
    pub tilt_axis: [f64; 3],
}

impl Embodiment {
    /// The Katana: arm raised with the approach axis (tool x) horizontal and the tool's z up
    /// (tilt coordinates e = q2 + q3 − q4 = 0, q5 = 0), side grasps, emptying by a wrist roll
    /// about the approach axis (METHOD §3.1). With the approach axis horizontal the 5-DOF arm
    /// reaches only a shell about 0.45–0.6 m from its axis, so the hand comes down onto the
    /// grasp point ([`Approach::Down`]) rather than along the radius.
    pub fn katana() -> Self {
        Self {
            start: d::SYNTH_KATANA_START.to_vec(),
            approach: Approach::Down,
            tilt_axis: [1.0, 0.0, 0.0],
        }
    }

    /// The Panda: the ready pose (hand pointing down), top grasps, emptying by a tilt about the
    /// hand's x axis. The redundancy is resolved by seeding every IK at the previous via-point,
    /// starting near the ready pose, so the arm stays close to it.
    pub fn panda() -> Self {
        Self {
            start: PANDA_READY.to_vec(),
            approach: Approach::Down,
            tilt_axis: [1.0, 0.0, 0.0],
        }
    }
}

/// Where things are relative to the objects; offsets are in the robot base frame (m).
#[derive(Debug, Clone, PartialEq)]
pub struct Geometry {
    /// Tool-frame origin at the grasp, relative to the picked object's position.
    pub grasp_offset: [f64; 3],
    /// Distance of the pre-grasp / pre-place point before the grasp / place point, along the
    /// approach ([`d::SYNTH_APPROACH_DISTANCE`]).
    pub approach_distance: f64,
    /// Straight lift after the grasp ([`d::SYNTH_LIFT_HEIGHT`]).
    pub lift_height: f64,
    /// Height of the carry via-point above the midpoint of lift and pre-pour / pre-place
    /// ([`d::SYNTH_CARRY_RAISE`]).
    pub carry_raise: f64,
    /// Tool-frame origin when emptying (grasp and empty) or placing (pick and place), relative to
    /// the second object's position.
    pub release_offset: [f64; 3],
    /// Rest at the grasp (s, [`d::SYNTH_GRASP_DWELL`]).
    pub grasp_dwell: f64,
    /// Rest while emptying or releasing (s, [`d::SYNTH_RELEASE_DWELL`]).
    pub release_dwell: f64,
    /// Tilt when emptying (rad, [`d::SYNTH_POUR_TILT`]).
    pub pour_tilt: f64,
    /// Grasp and empty only: after emptying, move back up by this much, turning the cup upright
    /// again (m; 0 = end at the trash, the paper's ending). Pick and place always retreats by
    /// `approach_distance`.
    pub retreat: f64,
}

impl Geometry {
    /// Defaults for a robot grasping from the side (Katana-sized): grasp 10 cm above the
    /// object's base; empty with the tool 22 cm above the trash's base, or place the object on
    /// the target as it was grasped.
    pub fn side_grasp(task: Task) -> Self {
        let grasp_offset = d::SYNTH_SIDE_GRASP_OFFSET;
        Self {
            grasp_offset,
            release_offset: match task {
                Task::GraspAndEmpty => d::SYNTH_SIDE_EMPTY_OFFSET,
                Task::PickAndPlace => grasp_offset,
            },
            ..Self::common()
        }
    }

    /// Defaults for a robot grasping from above with a flange tool frame (Panda-sized): the
    /// flange 15 cm above the object's base (fingers reach down to it); empty with the flange
    /// 32 cm above the trash's base, or place the object on the target as it was grasped.
    pub fn top_grasp(task: Task) -> Self {
        let grasp_offset = d::SYNTH_TOP_GRASP_OFFSET;
        Self {
            grasp_offset,
            release_offset: match task {
                Task::GraspAndEmpty => d::SYNTH_TOP_EMPTY_OFFSET,
                Task::PickAndPlace => grasp_offset,
            },
            ..Self::common()
        }
    }

    fn common() -> Self {
        Self {
            grasp_offset: [0.0; 3],
            approach_distance: d::SYNTH_APPROACH_DISTANCE,
            lift_height: d::SYNTH_LIFT_HEIGHT,
            carry_raise: d::SYNTH_CARRY_RAISE,
            release_offset: [0.0; 3],
            grasp_dwell: d::SYNTH_GRASP_DWELL,
            release_dwell: d::SYNTH_RELEASE_DWELL,
            pour_tilt: d::SYNTH_POUR_TILT,
            retreat: 0.0,
        }
    }
}

/// Human-like variation between demonstrations (all drawn from the one seed). Jitters are
/// standard deviations of Gaussian noise; the via-point jitter is small where a human must be
/// precise and large in the free transfer, which is what gives demonstrations the variance
/// structure of the paper's Fig. 2 (tight relative to the cup at the grasp and to the trash at
/// the end, loose in between).
#[derive(Debug, Clone, PartialEq)]
pub struct Variation {
    /// Half-width of the uniform box of object positions about the nominal ones (m per axis,
    /// [`d::SYNTH_OBJECT_RANGE`]).
    pub object_range: [f64; 3],
    /// Start-pose jitter per joint (rad, [`d::SYNTH_START_JITTER`]).
    pub start_jitter: f64,
    /// Via-point jitter at the grasp, pour and place points (m, [`d::SYNTH_PRECISE_JITTER`]).
    pub precise_jitter: f64,
    /// Via-point jitter near objects: pre-grasp, lift, pre-place, retreat (m,
    /// [`d::SYNTH_NEAR_JITTER`]).
    pub near_jitter: f64,
    /// Via-point jitter in the free transfer (m, [`d::SYNTH_TRANSFER_JITTER`]).
    pub transfer_jitter: f64,
    /// Relative std of each segment's duration ([`d::SYNTH_SEGMENT_TIME_STD`]).
    pub segment_time: f64,
    /// Relative std of the overall speed ([`d::SYNTH_TOTAL_TIME_STD`]).
    pub total_time: f64,
    /// Joint sensor noise added to the recording (rad, [`d::SYNTH_SENSOR_NOISE`]); recorded
    /// values are clamped to the joint limits.
    pub sensor_noise: f64,
}

impl Default for Variation {
    fn default() -> Self {
        Self {
            object_range: d::SYNTH_OBJECT_RANGE,
            start_jitter: d::SYNTH_START_JITTER,
            precise_jitter: d::SYNTH_PRECISE_JITTER,
            near_jitter: d::SYNTH_NEAR_JITTER,
            transfer_jitter: d::SYNTH_TRANSFER_JITTER,
            segment_time: d::SYNTH_SEGMENT_TIME_STD,
            total_time: d::SYNTH_TOTAL_TIME_STD,
            sensor_noise: d::SYNTH_SENSOR_NOISE,
        }
    }
}

impl Variation {
    /// No variation at all, object positions included: every demonstration is the nominal one
    /// (useful to look at the plan itself).
    pub fn none() -> Self {
        Self {
            object_range: [0.0; 3],
            start_jitter: 0.0,
            precise_jitter: 0.0,
            near_jitter: 0.0,
            transfer_jitter: 0.0,
            segment_time: 0.0,
            total_time: 0.0,
            sensor_noise: 0.0,
        }
    }
}

/// Everything [`super::generate`] needs besides the robot and the seed.
#[derive(Debug, Clone, PartialEq)]
pub struct SynthParams {
    /// The task.
    pub task: Task,
    /// Nominal positions of the task's two objects ([`Task::object_names`] order), robot base
    /// frame (m).
    pub nominal: [[f64; 3]; 2],
    /// How the robot does it.
    pub embodiment: Embodiment,
    /// Task geometry.
    pub geometry: Geometry,
    /// Variation between demonstrations.
    pub variation: Variation,
    /// Recording rate (Hz, [`d::SYNTH_RATE_HZ`]).
    pub rate_hz: f64,
}

impl SynthParams {
    /// The task on the Katana, objects on the table in front of it, about 0.5 m from its axis
    /// (inside the shell it reaches with the tool horizontal), varying by ±3 cm in x and y.
    pub fn katana(task: Task) -> Self {
        Self {
            task,
            nominal: d::SYNTH_KATANA_NOMINAL,
            embodiment: Embodiment::katana(),
            geometry: Geometry::side_grasp(task),
            variation: Variation {
                object_range: d::SYNTH_KATANA_OBJECT_RANGE,
                ..Variation::default()
            },
            rate_hz: d::SYNTH_RATE_HZ,
        }
    }

    /// The task on the Panda, objects on the table in front of it.
    pub fn panda(task: Task) -> Self {
        Self {
            task,
            nominal: d::SYNTH_PANDA_NOMINAL,
            embodiment: Embodiment::panda(),
            geometry: Geometry::top_grasp(task),
            variation: Variation::default(),
            rate_hz: d::SYNTH_RATE_HZ,
        }
    }

    /// Checks every number.
    ///
    /// # Errors
    /// [`SynthError::InvalidParameter`] naming the field.
    pub fn validate(&self) -> Result<(), SynthError> {
        let bad = |name: &'static str, value: f64, reason: &'static str| {
            Err(SynthError::InvalidParameter {
                name,
                value,
                reason,
            })
        };
        let finite = |name, values: &[f64]| match values.iter().find(|v| !v.is_finite()) {
            Some(&v) => bad(name, v, "must be finite"),
            None => Ok(()),
        };
        let non_negative = |name, v: f64| {
            if v.is_finite() && v >= 0.0 {
                Ok(())
            } else {
                bad(name, v, "must be finite and non-negative")
            }
        };
        finite("nominal", self.nominal.as_flattened())?;
        finite("embodiment.start", &self.embodiment.start)?;
        finite("embodiment.tilt_axis", &self.embodiment.tilt_axis)?;
        let g = &self.geometry;
        finite("geometry.grasp_offset", &g.grasp_offset)?;
        finite("geometry.release_offset", &g.release_offset)?;
        finite("geometry.pour_tilt", &[g.pour_tilt])?;
        non_negative("geometry.approach_distance", g.approach_distance)?;
        non_negative("geometry.lift_height", g.lift_height)?;
        non_negative("geometry.carry_raise", g.carry_raise)?;
        non_negative("geometry.grasp_dwell", g.grasp_dwell)?;
        non_negative("geometry.release_dwell", g.release_dwell)?;
        non_negative("geometry.retreat", g.retreat)?;
        let v = &self.variation;
        for (name, x) in [
            ("variation.object_range", v.object_range[0]),
            ("variation.object_range", v.object_range[1]),
            ("variation.object_range", v.object_range[2]),
            ("variation.start_jitter", v.start_jitter),
            ("variation.precise_jitter", v.precise_jitter),
            ("variation.near_jitter", v.near_jitter),
            ("variation.transfer_jitter", v.transfer_jitter),
            ("variation.segment_time", v.segment_time),
            ("variation.total_time", v.total_time),
            ("variation.sensor_noise", v.sensor_noise),
        ] {
            non_negative(name, x)?;
        }
        if !(self.rate_hz.is_finite() && self.rate_hz > 0.0) {
            return bad("rate_hz", self.rate_hz, "must be finite and positive");
        }
        Ok(())
    }
}
