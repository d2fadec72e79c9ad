//! URDF collision geometry, side branches and the vendored spherized Panda.

use approx::assert_relative_eq;
use nalgebra::{Isometry3, Vector3};
use splice_kinematics::collision::{ArmCollision, Contact, Obstacle};
use splice_kinematics::panda_spherized::{self, VAMP_PANDA_SELF_PAIRS};
use splice_kinematics::urdf::{UrdfOptions, UrdfWarning, parse_urdf};
use splice_kinematics::{KinError, Kinematics, Primitive, Robot};

/// One revolute joint; the child link carries one shape of each kind, each with an origin.
const GEOMETRY: &str = r#"<robot name="g">
  <link name="base"/>
  <link name="arm">
    <collision><origin xyz="0.1 0 0"/><geometry><sphere radius="0.05"/></geometry></collision>
    <collision><origin xyz="0 0.2 0" rpy="0 0 1.5707963267948966"/>
      <geometry><box size="0.2 0.1 0.06"/></geometry></collision>
    <collision><origin xyz="0 0 0.3" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.02" length="0.4"/></geometry></collision>
    <collision><origin xyz="0.5 0 0"/><geometry><capsule radius="0.03" length="0.1"/></geometry></collision>
  </link>
  <joint name="j" type="revolute"><parent link="base"/><child link="arm"/>
    <origin xyz="0 0 1"/><axis xyz="0 0 1"/><limit lower="-3" upper="3"/></joint>
</robot>"#;

#[test]
fn collision_elements_become_shapes_at_their_origins() {
    let m = parse_urdf(GEOMETRY, &UrdfOptions::default()).unwrap();
    let s = &m.robot.shapes;
    assert_eq!(s.len(), 4);
    assert!(s.iter().all(|s| s.body == 1));
    assert_eq!(s[0].shape, Primitive::Sphere { radius: 0.05 });
    assert_eq!(
        s[1].shape,
        Primitive::Box {
            half_extents: [0.1, 0.05, 0.03]
        }
    );
    assert_eq!(
        s[2].shape,
        Primitive::Cylinder {
            radius: 0.02,
            half_length: 0.2
        }
    );
    assert_eq!(
        s[3].shape,
        Primitive::Capsule {
            radius: 0.03,
            half_length: 0.05
        }
    );
    assert_relative_eq!(
        s[0].pose.translation.vector,
        Vector3::new(0.1, 0.0, 0.0),
        epsilon = 1e-15
    );
    // The box turned a quarter about z: its long side (x) now runs along the link's y.
    assert_relative_eq!(
        s[1].pose.rotation * Vector3::x(),
        Vector3::y(),
        epsilon = 1e-12
    );
    // The cylinder turned a quarter about x: its axis (z) now runs along −y.
    assert_relative_eq!(
        s[2].pose.rotation * Vector3::z(),
        -Vector3::y(),
        epsilon = 1e-12
    );
    // In the world: joint at z = 1, turned by q = π/2 the sphere moves from +x to +y.
    let ball = Obstacle::new(
        "probe",
        Primitive::Sphere { radius: 0.01 },
        Isometry3::translation(0.0, 0.1, 1.0),
    );
    let cc = ArmCollision::new(&m.robot, &[ball], &[]).unwrap();
    let at = cc.shape_positions(&[std::f64::consts::FRAC_PI_2]).unwrap();
    assert_relative_eq!(
        Vector3::from(at[0]),
        Vector3::new(0.0, 0.1, 1.0),
        epsilon = 1e-12
    );
    assert!(!cc.is_free(&[std::f64::consts::FRAC_PI_2]));
    assert!(cc.is_free(&[-std::f64::consts::FRAC_PI_2]));
}

/// A hand with two fingers: a prismatic finger, a fixed finger and a tool frame hang off it.
const HAND: &str = r#"<robot name="hand">
  <link name="base"/>
  <link name="palm"><collision><geometry><sphere radius="0.02"/></geometry></collision></link>
  <link name="left"><collision><origin xyz="0 0 0.05"/><geometry><sphere radius="0.01"/></geometry></collision></link>
  <link name="right"><collision><geometry><sphere radius="0.01"/></geometry></collision></link>
  <link name="tcp"/>
  <joint name="wrist" type="revolute"><parent link="base"/><child link="palm"/>
    <origin xyz="0 0 0.5"/><axis xyz="0 0 1"/><limit lower="-1" upper="1"/></joint>
  <joint name="left_joint" type="prismatic"><parent link="palm"/><child link="left"/>
    <origin xyz="0 0.01 0"/><axis xyz="0 1 0"/><limit lower="0" upper="0.04"/></joint>
  <joint name="right_joint" type="fixed"><parent link="palm"/><child link="right"/>
    <origin xyz="0 -0.03 0"/><mimic joint="left_joint"/></joint>
  <joint name="tcp_joint" type="fixed"><parent link="palm"/><child link="tcp"/>
    <origin xyz="0 0 0.1"/></joint>
</robot>"#;

#[test]
fn side_branches_are_attached_at_their_held_values() {
    let opts = |v: Option<f64>| UrdfOptions {
        tip_link: Some("tcp".into()),
        branch_joint_values: v
            .map(|v| vec![("left_joint".into(), v)])
            .unwrap_or_default(),
        ..UrdfOptions::default()
    };
    let m = parse_urdf(HAND, &opts(Some(0.03))).unwrap();
    assert_eq!(m.robot.chain.dof(), 1);
    assert_eq!(m.robot.shapes.len(), 3);
    assert!(m.robot.shapes.iter().all(|s| s.body == 1));
    // left: origin y 0.01 + held 0.03 along y, sphere 0.05 up; right: fixed at y −0.03.
    assert_relative_eq!(
        m.robot.shapes[1].pose.translation.vector,
        Vector3::new(0.0, 0.04, 0.05),
        epsilon = 1e-15
    );
    assert_relative_eq!(
        m.robot.shapes[2].pose.translation.vector,
        Vector3::new(0.0, -0.03, 0.0),
        epsilon = 1e-15
    );
    assert_eq!(m.body_of("left"), Some(1));
    assert_eq!(m.body_of("tcp"), Some(1));
    assert_eq!(m.body_of("base"), Some(0));
    assert_eq!(
        m.warnings,
        vec![
            UrdfWarning::MimicIgnored {
                joint: "right_joint".into(),
                mimicked: "left_joint".into()
            },
            UrdfWarning::NoCollisionShape {
                link: "base".into()
            },
            UrdfWarning::NoCollisionShape { link: "tcp".into() },
        ]
    );
    // Without a value the finger is held at 0, and the loader says so.
    let m = parse_urdf(HAND, &opts(None)).unwrap();
    assert_relative_eq!(
        m.robot.shapes[1].pose.translation.vector,
        Vector3::new(0.0, 0.01, 0.05),
        epsilon = 1e-15
    );
    assert!(m.warnings.contains(&UrdfWarning::BranchJointHeld {
        joint: "left_joint".into()
    }));
    // Values that cannot be used are errors naming the joint.
    for (v, why) in [(0.5, "limits"), (f64::NAN, "finite")] {
        let e = parse_urdf(HAND, &opts(Some(v))).unwrap_err();
        assert!(
            matches!(&e, KinError::UrdfBranchJoint { joint, reason } if joint == "left_joint" && reason.contains(why)),
            "{e:?}"
        );
    }
    let e = parse_urdf(
        HAND,
        &UrdfOptions {
            tip_link: Some("tcp".into()),
            branch_joint_values: vec![("wrist".into(), 0.1)],
            ..UrdfOptions::default()
        },
    )
    .unwrap_err();
    assert!(
        matches!(&e, KinError::UrdfBranchJoint { joint, .. } if joint == "wrist"),
        "a chain joint is not a branch joint: {e:?}"
    );
}

#[test]
fn a_base_link_starts_the_chain_below_the_root() {
    let m = parse_urdf(
        HAND,
        &UrdfOptions {
            base_link: Some("palm".into()),
            tip_link: Some("left".into()),
            ..UrdfOptions::default()
        },
    )
    .unwrap();
    assert_eq!(m.robot.chain.dof(), 1);
    assert_eq!(m.robot.chain.joint_names(), ["left_joint"]);
    assert_eq!(
        m.body_of("base"),
        None,
        "links above the base are not part of the robot"
    );
    // A tip that is not below the base.
    let e = parse_urdf(
        HAND,
        &UrdfOptions {
            base_link: Some("left".into()),
            tip_link: Some("tcp".into()),
            ..UrdfOptions::default()
        },
    )
    .unwrap_err();
    assert_eq!(
        e,
        KinError::UrdfTipNotBelowBase {
            tip: "tcp".into(),
            base: "left".into()
        }
    );
}

#[test]
fn duplicate_names_are_reported_as_duplicates() {
    let links = r#"<robot><link name="a"/><link name="b"/><link name="b"/>
      <joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint></robot>"#;
    let e = parse_urdf(links, &UrdfOptions::default()).unwrap_err();
    assert_eq!(
        e,
        KinError::UrdfDuplicate {
            kind: "link",
            name: "b".into()
        }
    );
    let joints = r#"<robot><link name="a"/><link name="b"/><link name="c"/>
      <joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint>
      <joint name="j" type="fixed"><parent link="b"/><child link="c"/></joint></robot>"#;
    let e = parse_urdf(joints, &UrdfOptions::default()).unwrap_err();
    assert_eq!(
        e,
        KinError::UrdfDuplicate {
            kind: "joint",
            name: "j".into()
        }
    );
    assert!(e.to_string().contains("two joints named `j`"), "{e}");
}

#[test]
fn the_vendored_spherized_panda_loads_as_is() {
    let m = panda_spherized::model().unwrap();
    let r = &m.robot;
    assert_eq!(r.chain.dof(), 7);
    assert_eq!(r.shapes.len(), 59);
    assert!(
        r.shapes
            .iter()
            .all(|s| matches!(s.shape, Primitive::Sphere { .. }))
    );
    // Spheres per body: link0 1, link1–4 4 each, link5 12, link6 3, link7 + hand + fingers 27.
    let per_body: Vec<usize> = (0..=8)
        .map(|b| r.shapes.iter().filter(|s| s.body == b).count())
        .collect();
    assert_eq!(per_body, [1, 4, 4, 4, 4, 12, 3, 27, 0]);
    // Only expected warnings: frames without spheres and the finger mimic.
    for w in &m.warnings {
        assert!(
            matches!(w, UrdfWarning::NoCollisionShape { link } if link == "panda_link8" || link == "panda_grasptarget")
                || matches!(w, UrdfWarning::MimicIgnored { joint, .. } if joint == "panda_finger_joint2"),
            "{w}"
        );
    }
    // VAMP's 21 link pairs are 9 body pairs once hand and fingers join link7.
    assert_eq!(VAMP_PANDA_SELF_PAIRS.len(), 21);
    let mut pairs = r.checked_pairs.clone().unwrap();
    pairs.sort_unstable();
    assert_eq!(
        pairs,
        [
            (0, 5),
            (0, 6),
            (0, 7),
            (1, 5),
            (1, 6),
            (1, 7),
            (2, 5),
            (2, 7),
            (5, 7)
        ]
    );
    // Every sphere of each pair's bodies against every other: 690 sphere pairs, as VAMP.
    let cc = ArmCollision::new(r, &[], &[]).unwrap();
    assert_eq!(cc.self_pair_count(), 690);
    assert_eq!(
        Robot::builtin("panda_spherized").map(|r| r.shapes.len()),
        Ok(59)
    );
    // The tool frame is VAMP's grasp target, 0.107 + 0.105 m beyond joint 7's frame.
    let ready = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];
    let flange = r.chain.frames(&ready).unwrap()[6];
    let tool = r.chain.forward(&ready).unwrap();
    assert_relative_eq!(
        (tool.translation.vector - flange.translation.vector).norm(),
        0.212,
        epsilon = 1e-12
    );
}

#[test]
fn checked_pairs_replace_adjacency_and_allowed_pairs() {
    let robot = panda_spherized::model().unwrap().robot;
    let n_all = ArmCollision::new(&robot.clone(), &[], &[])
        .unwrap()
        .self_pair_count();
    let only_05 = robot.clone().with_checked_pairs(vec![(0, 5)]).unwrap();
    assert_eq!(
        ArmCollision::new(&only_05, &[], &[])
            .unwrap()
            .self_pair_count(),
        12
    );
    assert!(n_all > 12);
    // Allowing the pairs that touch at a folded configuration removes them from the list.
    let folded = [0.0, 1.8, 0.0, -3.0, 0.0, 3.5, 0.0];
    let touching = ArmCollision::new(&robot, &[], &[])
        .unwrap()
        .first_collision(&folded)
        .unwrap();
    assert!(
        matches!(touching, Some(Contact::SelfCollision { .. })),
        "{touching:?}"
    );
    let relaxed = robot.clone().allow_pairs_touching_at(&folded).unwrap();
    let left = relaxed.checked_pairs.as_ref().unwrap().len();
    assert!(left < 9, "{left} of 9 pairs left");
    assert!(
        ArmCollision::new(&relaxed, &[], &[])
            .unwrap()
            .is_free(&folded)
    );
    assert!(matches!(
        robot.clone().with_checked_pairs(vec![(7, 8)]),
        Err(KinError::InvalidModel {
            what: "checked pair",
            ..
        })
    ));
    assert!(matches!(
        robot.with_checked_pairs(vec![(0, 9)]),
        Err(KinError::InvalidModel {
            what: "checked pair",
            ..
        })
    ));
}

#[test]
fn touching_spheres_do_not_collide_overlapping_ones_do() {
    // VAMP's rule: a collision is a centre distance strictly below the sum of the radii.
    // A sphere of radius 1/16 at x = 1/8; an obstacle of radius 1/16 at x = 1/4 touches it
    // exactly (binary fractions, no rounding).
    let chain = splice_kinematics::SerialChain::from_joints(
        "b",
        &[splice_kinematics::Joint::revolute(
            "j",
            Isometry3::identity(),
            splice_kinematics::JointLimit::new(-1.0, 1.0),
        )],
        Isometry3::identity(),
        "t",
    )
    .unwrap();
    let robot = Robot::new(
        "ball",
        chain,
        vec![splice_kinematics::LinkShape::sphere(
            1,
            [0.125, 0.0, 0.0],
            0.0625,
        )],
        vec![],
    )
    .unwrap();
    let at = |x: f64| {
        ArmCollision::new(
            &robot,
            &[Obstacle::new(
                "o",
                Primitive::Sphere { radius: 0.0625 },
                Isometry3::translation(x, 0.0, 0.0),
            )],
            &[],
        )
        .unwrap()
        .first_collision(&[0.0])
        .unwrap()
    };
    assert_eq!(at(0.25), None, "touching");
    assert_eq!(
        at(0.25 - 1.0 / 1024.0),
        Some(Contact::Obstacle {
            part: splice_kinematics::collision::Part::Link(1),
            obstacle: 0
        })
    );
}
