//! [`Robot`]: a chain plus collision shapes; the built-in Katana 6M180 and Franka Panda.
//!
//! # Katana 6M180 (`Robot::katana`)
//! Joint table of the ROS `uos/katana_driver` 300/400-series 6M180 URDF
//! (`katana_description/urdf/katana_{300,400}_6m180.urdf.xacro`), as transcribed in the project's
//! method notes §3.1: five revolute joints about local z, wrist offset L4 = 0.1523 m, tool frame
//! `katana_gripper_tool_frame` 0.1505 m beyond joint 5 (so L34 = L3 + L4 = 0.3028 m, which matches
//! the closed-form FK of KNI's `kinematics6M180.cpp`). Limits are the URDF's (computed from the
//! 450-series encoder limits). The tool frame's x axis is the approach axis of the closed form;
//! its orientation is `R = Rz(q1) Ry(−e) Rx(−q5)` with `e = q2 + q3 − q4` (aligned with the base
//! at q = 0), so world-up seen from the tool depends on (e, q5) only.
//!
//! Collision capsules are our own enclosing estimates from the link lengths above and the
//! Katana's published outer dimensions (housing diameter about 0.09–0.15 m); they are not derived
//! from the meshes.
//!
//! # Katana sphere body (`Robot::katana_spherized`)
//! The same chain with every shape above replaced by its sphere cover
//! ([`crate::spherize::spherize_robot`], 1 cm excess, at most 8 spheres a shape): 19 spheres
//! that enclose the capsules and the base column (tested by sampling each shape). Per body:
//! base column 1 sphere (the 7.5 cm-radius, 14 cm-tall cylinder needs more than 8 spheres for
//! 1 cm, so its excess grows to 3.8 cm), pan housing 2, upper arm 5, forearm 4, wrist 4,
//! gripper 3, each sticking out by at most 1 cm. It is the body the vectorised checker
//! ([`crate::spheres::SphereCollision`]) tests the Katana with, as a broad phase: its answers
//! stay those of the capsules. As a body of its own it is a larger robot (a different
//! question), like the MotionBenchMaker Panda next to Franka's capsules.
//!
//! # Franka Panda (`Robot::panda`)
//! Modified DH table of Franka's documentation ("control_parameters", Denavit–Hartenberg
//! parameters), limits from libfranka (method notes §3.2), tool frame = flange = `panda_link8`,
//! 0.107 m beyond joint 7. The DH frames coincide with the link frames of Franka's URDF.
//! Collision capsules are Franka's own coarse capsules from `franka_description` (franka_ros
//! 0.10.2, `franka_arm.xacro` and `franka_hand.xacro`; the same numbers in franka_description
//! 0.4.x), one or two per link plus the hand's palm and fingertips, at their **base radii: not
//! inflated** by the 0.03 m safety distance that Franka's generated URDF adds. For Franka's
//! inflated body, add 0.03 m to every radius ([`PANDA_SAFETY_DISTANCE`]). The hand is rigid on
//! link 7 (hand frame = flange turned −π/4 about z), so its capsules are link 7's, written in the
//! link-7 frame; the tool frame stays the flange. For the MotionBenchMaker / VAMP 59-sphere body,
//! load its URDF instead: a different body answers a different question.

use std::f64::consts::{FRAC_PI_2, PI};

use nalgebra::Isometry3;

use crate::chain::{SerialChain, pose_from_xyz_rpy};
use crate::error::{KinError, Result};
use crate::joint::{DhConvention, DhRow, Joint, JointLimit};
use crate::kinematics::Kinematics;
use crate::shape::{LinkShape, Primitive};

/// A serial chain with collision shapes per body and the body pairs excluded from self-collision.
#[derive(Debug, Clone, PartialEq)]
pub struct Robot {
    /// Robot name.
    pub name: String,
    /// Kinematics.
    pub chain: SerialChain,
    /// Collision primitives; see [`LinkShape`] for body numbering.
    pub shapes: Vec<LinkShape>,
    /// Non-adjacent body pairs that touch in the model and are never checked against each other.
    pub allowed_pairs: Vec<(usize, usize)>,
    /// When set, exactly these body pairs are checked for self-collision, and adjacency and
    /// [`Robot::allowed_pairs`] play no part (VAMP's and MoveIt's SRDF-derived lists are of this
    /// kind); see [`Robot::with_checked_pairs`].
    pub checked_pairs: Option<Vec<(usize, usize)>>,
}

/// Katana L34 = L3 + L4 (m): wrist (0.1523) plus tool (0.1505), as in the 6M180 URDF.
pub const KATANA_L34: f64 = 0.3028;
/// Katana shoulder height above the base plate (m).
pub const KATANA_BASE_HEIGHT: f64 = 0.2015;
/// Katana upper arm L1 (m).
pub const KATANA_L1: f64 = 0.190;
/// Katana forearm L2 (m).
pub const KATANA_L2: f64 = 0.139;
/// Katana wrist segment L4 of the 300/400 6M180 URDF (m).
pub const KATANA_L4: f64 = 0.1523;
/// Katana joint limits (rad) of the URDF.
pub const KATANA_LIMITS: [(f64, f64); 5] = [
    (-3.025528, 2.891097),
    (-0.135228, 2.168572),
    (-2.221804, 2.054223),
    (-2.033309, 1.876133),
    (-2.993240, 2.870985),
];
/// Panda lower joint limits (rad), libfranka.
pub const PANDA_Q_MIN: [f64; 7] = [
    -2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973,
];
/// Panda upper joint limits (rad), libfranka.
pub const PANDA_Q_MAX: [f64; 7] = [2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973];
/// Panda flange distance beyond joint 7 (m).
pub const PANDA_FLANGE: f64 = 0.107;
/// Panda "ready" pose.
pub const PANDA_READY: [f64; 7] = [
    0.0,
    -PI / 4.0,
    0.0,
    -3.0 * PI / 4.0,
    0.0,
    PI / 2.0,
    PI / 4.0,
];

/// The Panda's modified DH table (a, d, α) per joint.
pub const PANDA_DH: [(f64, f64, f64); 7] = [
    (0.0, 0.333, 0.0),
    (0.0, 0.0, -FRAC_PI_2),
    (0.0, 0.316, FRAC_PI_2),
    (0.0825, 0.0, FRAC_PI_2),
    (-0.0825, 0.384, -FRAC_PI_2),
    (0.0, 0.0, FRAC_PI_2),
    (0.088, 0.0, FRAC_PI_2),
];

impl Robot {
    /// Builds a robot, validating shapes and pairs.
    ///
    /// # Errors
    /// [`KinError::InvalidModel`] for a bad shape, a body index beyond `dof + 1`, or too many
    /// shapes ([`crate::defaults::MAX_SHAPES`]).
    pub fn new(
        name: &str,
        chain: SerialChain,
        shapes: Vec<LinkShape>,
        allowed_pairs: Vec<(usize, usize)>,
    ) -> Result<Self> {
        let bodies = chain.dof() + 2;
        if shapes.len() > crate::defaults::MAX_SHAPES {
            return Err(KinError::InvalidModel {
                what: "shape list",
                index: shapes.len(),
                reason: "more shapes than defaults::MAX_SHAPES",
            });
        }
        for (i, s) in shapes.iter().enumerate() {
            s.shape.validate(i)?;
            if s.body >= bodies {
                return Err(KinError::InvalidModel {
                    what: "shape body",
                    index: i,
                    reason: "body index beyond dof + 1",
                });
            }
        }
        for (i, &(a, b)) in allowed_pairs.iter().enumerate() {
            if a >= bodies || b >= bodies {
                return Err(KinError::InvalidModel {
                    what: "allowed pair",
                    index: i,
                    reason: "body index beyond dof + 1",
                });
            }
        }
        Ok(Self {
            name: name.to_owned(),
            chain,
            shapes,
            allowed_pairs,
            checked_pairs: None,
        })
    }

    /// The same robot with an explicit list of the body pairs checked for self-collision
    /// (instead of "non-adjacent bodies minus the allowed pairs"). The tool frame (`dof + 1`)
    /// counts as body `dof`, as everywhere in self-collision; a pair within one body is refused.
    ///
    /// # Errors
    /// [`KinError::InvalidModel`] for a body index beyond `dof + 1` or a pair within one body.
    pub fn with_checked_pairs(mut self, pairs: Vec<(usize, usize)>) -> Result<Self> {
        let dof = self.chain.dof();
        for (i, &(a, b)) in pairs.iter().enumerate() {
            if a > dof + 1 || b > dof + 1 {
                return Err(KinError::InvalidModel {
                    what: "checked pair",
                    index: i,
                    reason: "body index beyond dof + 1",
                });
            }
            if a.min(dof) == b.min(dof) {
                return Err(KinError::InvalidModel {
                    what: "checked pair",
                    index: i,
                    reason: "both bodies are the same body",
                });
            }
        }
        self.checked_pairs = Some(pairs);
        Ok(self)
    }

    /// The same robot with every non-adjacent body pair whose shapes touch at `q` added to the
    /// allowed pairs (what MoveIt's setup assistant calls "in collision by default"; use a
    /// configuration where the arm is known to be free, e.g. all zeros for the Katana). URDF
    /// carries no such list, so call this after [`crate::urdf::parse_urdf`].
    ///
    /// # Errors
    /// As [`crate::collision::ArmCollision::first_collision`].
    pub fn allow_pairs_touching_at(mut self, q: &[f64]) -> Result<Self> {
        loop {
            let cc = crate::collision::ArmCollision::new(&self, &[], &[])?;
            match cc.first_collision(q)? {
                Some(crate::collision::Contact::SelfCollision { a, b }) => {
                    // With an explicit list, "allowed" means "no longer checked".
                    let dof = self.chain.dof();
                    let key = |x: usize, y: usize| {
                        let (x, y) = (x.min(dof), y.min(dof));
                        (x.min(y), x.max(y))
                    };
                    match &mut self.checked_pairs {
                        Some(list) => list.retain(|&(x, y)| key(x, y) != key(a, b)),
                        None => self.allowed_pairs.push((a, b)),
                    }
                }
                _ => return Ok(self),
            }
        }
    }

    /// A built-in robot by name (`katana`, `katana_spherized`, `panda` or `panda_spherized`,
    /// case-insensitive).
    ///
    /// # Errors
    /// [`KinError::UnknownRobot`].
    pub fn builtin(name: &str) -> Result<Self> {
        match name.to_ascii_lowercase().as_str() {
            "katana" | "katana6m180" => Ok(Self::katana()),
            "panda" | "franka" => Ok(Self::panda()),
            "panda_spherized" | "vamp_panda" => Ok(Self::panda_spherized()),
            "katana_spherized" => Ok(Self::katana_spherized()),
            _ => Err(KinError::UnknownRobot {
                name: name.to_owned(),
            }),
        }
    }

    /// The Neuronics Katana 6M180 (5 arm joints, URDF convention); see the module docs.
    pub fn katana() -> Self {
        match katana_model() {
            Ok(r) => r,
            Err(e) => unreachable!("built-in Katana model is valid: {e}"),
        }
    }

    /// The Katana's sphere body: each of its shapes replaced by the sphere cover the vectorised
    /// checker tests it with ([`crate::spherize::spherize_robot`] with
    /// [`crate::spheres::COVER_EXCESS`] and [`crate::spheres::COVER_MAX_SPHERES`]); it encloses
    /// every link of [`Robot::katana`]. See the module docs for its spheres and excess.
    pub fn katana_spherized() -> Self {
        let katana = Self::katana();
        match crate::spherize::spherize_robot(
            &katana,
            crate::spheres::COVER_EXCESS,
            crate::spheres::COVER_MAX_SPHERES,
        ) {
            Ok(r) => r,
            Err(e) => unreachable!("the Katana's sphere cover builds: {e}"),
        }
    }

    /// The Franka Emika Panda (7 joints, flange tool frame); see the module docs.
    pub fn panda() -> Self {
        match panda_model() {
            Ok(r) => r,
            Err(e) => unreachable!("built-in Panda model is valid: {e}"),
        }
    }

    /// The MotionBenchMaker / VAMP Panda: 59 collision spheres, hand and fingers included,
    /// VAMP's joint limits and self-collision pairs; see [`crate::panda_spherized`].
    pub fn panda_spherized() -> Self {
        match crate::panda_spherized::model() {
            Ok(m) => m.robot,
            Err(e) => unreachable!("vendored spherized Panda loads: {e}"),
        }
    }
}

/// The Katana's tilt coordinates `(q2 + q3 − q4, q5)`: world-up seen from the tool frame depends
/// on these two only (method notes §3.1), so keeping pitch and roll fixed is the linear
/// constraint "both constant". `None` unless `q` has 5 entries.
pub fn katana_tilt(q: &[f64]) -> Option<(f64, f64)> {
    match q {
        [_, q2, q3, q4, q5] => Some((q2 + q3 - q4, *q5)),
        _ => None,
    }
}

fn lim(i: usize, table: &[(f64, f64)]) -> JointLimit {
    JointLimit::new(table[i].0, table[i].1)
}

/// Joints of the Katana 6M180 URDF (without the fixed tool frame).
pub(crate) fn katana_joints() -> Vec<Joint> {
    let l = &KATANA_LIMITS;
    vec![
        Joint::revolute(
            "katana_motor1_pan_joint",
            pose_from_xyz_rpy([0.0, 0.0, KATANA_BASE_HEIGHT], [0.0; 3]),
            lim(0, l),
        )
        .with_child_link("katana_motor1_pan_link"),
        Joint::revolute(
            "katana_motor2_lift_joint",
            pose_from_xyz_rpy([0.0; 3], [FRAC_PI_2, 0.0, 0.0]),
            lim(1, l),
        )
        .with_child_link("katana_motor2_lift_link"),
        Joint::revolute(
            "katana_motor3_lift_joint",
            pose_from_xyz_rpy([KATANA_L1, 0.0, 0.0], [0.0; 3]),
            lim(2, l),
        )
        .with_child_link("katana_motor3_lift_link"),
        Joint::revolute(
            "katana_motor4_lift_joint",
            pose_from_xyz_rpy([KATANA_L2, 0.0, 0.0], [PI, 0.0, 0.0]),
            lim(3, l),
        )
        .with_child_link("katana_motor4_lift_link"),
        Joint::revolute(
            "katana_motor5_wrist_roll_joint",
            pose_from_xyz_rpy([KATANA_L4, 0.0, 0.0], [FRAC_PI_2, 0.0, -FRAC_PI_2]),
            lim(4, l),
        )
        .with_child_link("katana_motor5_wrist_roll_link"),
    ]
}

/// Fixed transform from the wrist-roll link to the 6M180 tool centre point.
pub(crate) fn katana_tool() -> Isometry3<f64> {
    pose_from_xyz_rpy([0.0, 0.0, -(KATANA_L34 - KATANA_L4)], [0.0, FRAC_PI_2, 0.0])
}

fn katana_model() -> Result<Robot> {
    let chain = SerialChain::from_joints(
        "katana_base_link",
        &katana_joints(),
        katana_tool(),
        "katana_gripper_tool_frame",
    )?;
    // At joint 2's lower limit the upper arm dips onto the base column: they touch in the model.
    Robot::new("katana", chain, katana_shapes(), vec![(0, 2)])
}

/// Enclosing capsules of the Katana, per body (link frames of the URDF).
pub(crate) fn katana_shapes() -> Vec<LinkShape> {
    vec![
        // Base column up to the pan housing: a flat-bottomed cylinder, z in [0.01, 0.15], so a
        // table at z = 0 does not touch it.
        LinkShape {
            body: 0,
            shape: Primitive::Cylinder {
                radius: 0.075,
                half_length: 0.07,
            },
            pose: Isometry3::translation(0.0, 0.0, 0.08),
        },
        // Pan housing around the shoulder (joint 2 axis at the link-1 origin).
        LinkShape::capsule_between(1, [0.0, 0.0, -0.07], [0.0, 0.0, 0.0], 0.06),
        // Upper arm, shoulder to elbow along local x.
        LinkShape::capsule_between(2, [0.0, 0.0, 0.0], [KATANA_L1, 0.0, 0.0], 0.045),
        // Forearm, elbow to wrist.
        LinkShape::capsule_between(3, [0.0, 0.0, 0.0], [KATANA_L2, 0.0, 0.0], 0.04),
        // Wrist segment up to joint 5.
        LinkShape::capsule_between(4, [0.0, 0.0, 0.0], [KATANA_L4, 0.0, 0.0], 0.035),
        // Gripper along −z of the wrist-roll link, up to the fingertips near the TCP.
        LinkShape::capsule_between(5, [0.0, 0.0, -0.02], [0.0, 0.0, -0.12], 0.045),
    ]
}

/// The Panda's DH rows with limits.
pub(crate) fn panda_rows() -> Vec<DhRow> {
    PANDA_DH
        .iter()
        .enumerate()
        .map(|(i, &(a, d, alpha))| {
            DhRow::revolute(
                a,
                d,
                alpha,
                0.0,
                JointLimit::new(PANDA_Q_MIN[i], PANDA_Q_MAX[i]),
            )
        })
        .collect()
}

fn panda_model() -> Result<Robot> {
    let chain = SerialChain::from_dh(
        &panda_rows(),
        DhConvention::Modified,
        Isometry3::translation(0.0, 0.0, PANDA_FLANGE),
    )?
    .with_names(
        (1..=7).map(|i| format!("panda_joint{i}")).collect(),
        (0..=8).map(|i| format!("panda_link{i}")).collect(),
    )?;
    Robot::new("panda", chain, panda_shapes(), vec![(5, 7)])
}

/// Franka's safety distance (m): the inflation its generated URDF adds to every capsule radius.
/// [`Robot::panda`] does not add it.
pub const PANDA_SAFETY_DISTANCE: f64 = 0.03;

/// Franka's coarse capsules of the Panda per link (link frames = modified DH frames), base radii.
pub(crate) fn panda_shapes() -> Vec<LinkShape> {
    // A capsule given as franka_description gives it: centre, unit axis, centre-to-centre length.
    let capsule = |body: usize, c: [f64; 3], axis: [f64; 3], len: f64, r: f64| {
        let end = |s: f64| std::array::from_fn(|k| c[k] + s * axis[k] * len / 2.0);
        LinkShape::capsule_between(body, end(-1.0), end(1.0), r)
    };
    let (x, z) = ([1.0, 0.0, 0.0], [0.0, 0.0, 1.0]);
    let h = std::f64::consts::FRAC_1_SQRT_2;
    // The hand's y axis seen from link 7: the hand frame is the flange turned −π/4 about z.
    let hand_y = [h, h, 0.0];
    vec![
        capsule(0, [-0.075, 0.0, 0.06], x, 0.03, 0.06),
        capsule(1, [0.0, 0.0, -0.1915], z, 0.283, 0.06),
        capsule(2, [0.0, 0.0, 0.0], z, 0.12, 0.06),
        capsule(3, [0.0, 0.0, -0.145], z, 0.15, 0.06),
        capsule(4, [0.0, 0.0, 0.0], z, 0.12, 0.06),
        capsule(5, [0.0, 0.0, -0.26], z, 0.10, 0.06),
        // Forearm ridge.
        capsule(5, [0.0, 0.08, -0.13], z, 0.14, 0.025),
        capsule(6, [0.0, 0.0, -0.03], z, 0.08, 0.05),
        capsule(7, [0.0, 0.0, 0.01], z, 0.14, 0.04),
        // Link 7's side bump: (0.06, 0, 0.082) along x in a frame turned +π/4 about z.
        capsule(7, [0.06 * h, 0.06 * h, 0.082], [h, h, 0.0], 0.01, 0.03),
        // Hand palm and fingertips (hand frame z = 0.04 and 0.10, axis the hand's y).
        capsule(7, [0.0, 0.0, PANDA_FLANGE + 0.04], hand_y, 0.10, 0.04),
        capsule(7, [0.0, 0.0, PANDA_FLANGE + 0.10], hand_y, 0.10, 0.02),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtins_build_and_names_resolve() {
        assert_eq!(Robot::katana().chain.dof(), 5);
        assert_eq!(Robot::panda().chain.dof(), 7);
        assert_eq!(
            Robot::builtin("Panda").map(|r| r.name),
            Ok("panda".to_owned())
        );
        assert!(matches!(
            Robot::builtin("ur5"),
            Err(KinError::UnknownRobot { name }) if name == "ur5"
        ));
        assert_eq!(Robot::panda().chain.link_names()[8], "panda_link8");
    }
}
