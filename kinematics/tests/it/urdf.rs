//! URDF loading: shipped files equal the built-ins; warnings; malformed input.

use approx::assert_relative_eq;
use nalgebra::{Point3, Vector3};
use proptest::prelude::*;
use splice_kinematics::urdf::{UrdfOptions, UrdfWarning, load_urdf, parse_urdf};
use splice_kinematics::{KinError, Kinematics, Primitive, Robot};

use crate::strategies::config;

fn shipped(name: &str) -> Robot {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("robots/{name}.urdf"));
    let m = load_urdf(&path, &UrdfOptions::default()).unwrap();
    assert!(
        m.warnings
            .iter()
            .all(|w| matches!(w, UrdfWarning::NoCollisionShape { .. })),
        "{:?}",
        m.warnings
    );
    m.robot
}

/// End points of a capsule's (or cylinder's) axis segment in its body frame (orientation about the axis is free).
fn segment(s: &splice_kinematics::LinkShape) -> (usize, Point3<f64>, Point3<f64>, f64) {
    let (Primitive::Capsule {
        radius,
        half_length,
    }
    | Primitive::Cylinder {
        radius,
        half_length,
    }) = s.shape
    else {
        panic!("capsules and cylinders only")
    };
    let a = s.pose * Point3::from(Vector3::z() * half_length);
    let b = s.pose * Point3::from(-Vector3::z() * half_length);
    // Order the two ends canonically.
    if (a.x, a.y, a.z) < (b.x, b.y, b.z) {
        (s.body, a, b, radius)
    } else {
        (s.body, b, a, radius)
    }
}

fn same_shapes(a: &Robot, b: &Robot) {
    assert_eq!(a.shapes.len(), b.shapes.len());
    let mut sa: Vec<_> = a.shapes.iter().map(segment).collect();
    let mut sb: Vec<_> = b.shapes.iter().map(segment).collect();
    let key = |s: &(usize, Point3<f64>, Point3<f64>, f64)| {
        (s.0, (s.1.z * 1e6) as i64, (s.1.x * 1e6) as i64)
    };
    sa.sort_by_key(key);
    sb.sort_by_key(key);
    for (x, y) in sa.iter().zip(&sb) {
        assert_eq!(x.0, y.0);
        assert_relative_eq!(x.1, y.1, epsilon = 1e-12);
        assert_relative_eq!(x.2, y.2, epsilon = 1e-12);
        assert_relative_eq!(x.3, y.3, epsilon = 1e-15);
    }
}

proptest! {
    #[test]
    fn shipped_katana_equals_builtin(q in config(&Robot::katana().chain)) {
        let (u, b) = (shipped("katana"), Robot::katana());
        let (fu, fb) = (u.chain.frames(&q).unwrap(), b.chain.frames(&q).unwrap());
        for (x, y) in fu.iter().zip(&fb) {
            assert_relative_eq!(x.to_homogeneous(), y.to_homogeneous(), epsilon = 1e-12);
        }
    }

    #[test]
    fn shipped_panda_equals_builtin(q in config(&Robot::panda().chain)) {
        let (u, b) = (shipped("panda"), Robot::panda());
        let (fu, fb) = (u.chain.frames(&q).unwrap(), b.chain.frames(&q).unwrap());
        for (x, y) in fu.iter().zip(&fb) {
            assert_relative_eq!(x.to_homogeneous(), y.to_homogeneous(), epsilon = 1e-12);
        }
    }
}

#[test]
fn shipped_files_carry_the_builtin_limits_names_and_shapes() {
    for (u, b) in [
        (shipped("katana"), Robot::katana()),
        (shipped("panda"), Robot::panda()),
    ] {
        assert_eq!(u.chain.limits(), b.chain.limits());
        assert_eq!(u.chain.joint_names(), b.chain.joint_names());
        assert_eq!(u.chain.link_names(), b.chain.link_names());
        same_shapes(&u, &b);
    }
}

const MESHY: &str = r#"<robot name="m">
  <link name="base"><collision><geometry><mesh filename="package://x/base.stl"/></geometry></collision></link>
  <link name="l1"><collision><origin xyz="0 0 0.1"/><geometry><cylinder radius="0.05" length="0.2"/></geometry></collision></link>
  <link name="tip"/>
  <joint name="j1" type="continuous"><parent link="base"/><child link="l1"/><axis xyz="0 1 0"/></joint>
  <joint name="j2" type="fixed"><parent link="l1"/><child link="tip"/><origin xyz="0 0 0.3"/></joint>
</robot>"#;

#[test]
fn meshes_are_skipped_with_warnings_naming_the_links() {
    let m = parse_urdf(MESHY, &UrdfOptions::default()).unwrap();
    assert_eq!(
        m.warnings,
        vec![
            UrdfWarning::MeshSkipped {
                link: "base".into(),
                filename: "package://x/base.stl".into()
            },
            UrdfWarning::NoCollisionShape {
                link: "base".into()
            },
            UrdfWarning::NoCollisionShape { link: "tip".into() },
        ]
    );
    assert_eq!(m.robot.chain.dof(), 1);
    assert!(!m.robot.chain.limits()[0].is_finite());
    // Axis y, tool 0.3 above: at q = π/2 the tool moves to +x.
    let p = m
        .robot
        .chain
        .forward(&[std::f64::consts::FRAC_PI_2])
        .unwrap();
    assert_relative_eq!(
        p.translation.vector,
        Vector3::new(0.3, 0.0, 0.0),
        epsilon = 1e-12
    );
    assert_eq!(m.robot.shapes.len(), 1);
    assert_eq!(m.robot.shapes[0].body, 1);
}

fn err(text: &str) -> KinError {
    parse_urdf(text, &UrdfOptions::default()).unwrap_err()
}

#[test]
fn malformed_urdf_names_the_element() {
    assert!(matches!(
        err("<robot><link name='a'>"),
        KinError::UrdfXml { .. }
    ));
    assert!(matches!(
        err("<notarobot/>"),
        KinError::UrdfMissing {
            missing: "robot",
            ..
        }
    ));
    let bad_origin = r#"<robot><link name="a"/><link name="b"/>
      <joint name="j" type="revolute"><parent link="a"/><child link="b"/>
      <origin xyz="0 zero 0"/><limit lower="-1" upper="1"/></joint></robot>"#;
    assert_eq!(
        err(bad_origin),
        KinError::UrdfBadValue {
            element: "joint[j]/origin".into(),
            attribute: "xyz",
            value: "0 zero 0".into()
        }
    );
    let no_limit = r#"<robot><link name="a"/><link name="b"/>
      <joint name="j" type="prismatic"><parent link="a"/><child link="b"/></joint></robot>"#;
    assert_eq!(
        err(no_limit),
        KinError::UrdfMissing {
            element: "joint[j]".into(),
            missing: "limit"
        }
    );
    let floating = r#"<robot><link name="a"/><link name="b"/>
      <joint name="f" type="floating"><parent link="a"/><child link="b"/></joint></robot>"#;
    assert!(matches!(err(floating), KinError::UrdfUnsupportedJoint { joint, .. } if joint == "f"));
    let unknown = r#"<robot><link name="a"/>
      <joint name="j" type="fixed"><parent link="a"/><child link="zz"/></joint></robot>"#;
    assert!(matches!(err(unknown), KinError::UrdfUnknownLink { link, .. } if link == "zz"));
    let bad_radius = r#"<robot><link name="a"><collision><geometry><sphere radius="-1"/></geometry></collision></link></robot>"#;
    assert!(matches!(
        err(bad_radius),
        KinError::UrdfBadValue { element, attribute: "radius", .. } if element == "link[a]/collision[0]/geometry/sphere"
    ));
    // Two branches with movable joints (two arms): the user must choose.
    let branching = r#"<robot><link name="a"/><link name="b"/><link name="c"/>
      <joint name="j1" type="continuous"><parent link="a"/><child link="b"/></joint>
      <joint name="j2" type="continuous"><parent link="a"/><child link="c"/></joint></robot>"#;
    assert!(matches!(err(branching), KinError::UrdfAmbiguousTip { leaves } if leaves.len() == 2));
    let chosen = parse_urdf(
        branching,
        &UrdfOptions {
            tip_link: Some("c".into()),
            ..UrdfOptions::default()
        },
    )
    .unwrap();
    assert_eq!(
        chosen.robot.chain.link_names().last().map(String::as_str),
        Some("c")
    );
    assert!(matches!(
        parse_urdf(
            branching,
            &UrdfOptions {
                tip_link: Some("nope".into()),
                ..UrdfOptions::default()
            }
        ),
        Err(KinError::UrdfNoSuchLink { .. })
    ));
    let two_parents = r#"<robot><link name="a"/><link name="b"/><link name="c"/>
      <joint name="j1" type="fixed"><parent link="a"/><child link="c"/></joint>
      <joint name="j2" type="fixed"><parent link="b"/><child link="c"/></joint></robot>"#;
    assert!(matches!(err(two_parents), KinError::UrdfNotATree { link } if link == "c"));
    assert!(matches!(
        load_urdf(
            std::path::Path::new("/nonexistent/x.urdf"),
            &UrdfOptions::default()
        ),
        Err(KinError::Io { .. })
    ));
}

/// A hand whose fingers and tool frame hang from it by fixed joints (as UR and Robotiq URDFs
/// have them) needs no tip: the chain ends at the hand, and the body is the one any of its
/// leaves as the tip would give; so does a fixed branch beside the arm (a head).
#[test]
fn a_tree_branching_only_through_fixed_joints_ends_at_the_rigid_hand() {
    let hand = r#"<robot>
      <link name="base"><collision><geometry><sphere radius="0.1"/></geometry></collision></link>
      <link name="arm"><collision><origin xyz="0 0 0.2"/><geometry><sphere radius="0.05"/></geometry></collision></link>
      <link name="hand"><collision><geometry><sphere radius="0.04"/></geometry></collision></link>
      <link name="finger_l"><collision><geometry><sphere radius="0.01"/></geometry></collision></link>
      <link name="finger_r"><collision><geometry><sphere radius="0.01"/></geometry></collision></link>
      <link name="tool0"/>
      <joint name="shoulder" type="revolute"><parent link="base"/><child link="arm"/>
        <axis xyz="0 0 1"/><limit lower="-3" upper="3"/></joint>
      <joint name="wrist" type="fixed"><parent link="arm"/><child link="hand"/><origin xyz="0 0 0.4"/></joint>
      <joint name="fl" type="fixed"><parent link="hand"/><child link="finger_l"/><origin xyz="0 0.02 0.05"/></joint>
      <joint name="fr" type="fixed"><parent link="hand"/><child link="finger_r"/><origin xyz="0 -0.02 0.05"/></joint>
      <joint name="flange" type="fixed"><parent link="hand"/><child link="tool0"/><origin xyz="0 0 0.1"/></joint>
    </robot>"#;
    let auto = parse_urdf(hand, &UrdfOptions::default()).unwrap();
    assert_eq!(
        auto.robot.chain.link_names().last().map(String::as_str),
        Some("hand")
    );
    assert_eq!(auto.robot.chain.dof(), 1);
    assert_eq!(
        auto.robot.shapes.len(),
        5,
        "every link's sphere is on the body"
    );
    for tip in ["finger_l", "finger_r", "tool0"] {
        let chosen = parse_urdf(
            hand,
            &UrdfOptions {
                tip_link: Some(tip.into()),
                ..UrdfOptions::default()
            },
        )
        .unwrap();
        // The same spheres (in another order) in the frame of the body they move with: so at
        // every configuration.
        let sorted = |r: &Robot| {
            let mut v: Vec<String> = r.shapes.iter().map(|s| format!("{s:?}")).collect();
            v.sort();
            v
        };
        assert_eq!(sorted(&auto.robot), sorted(&chosen.robot), "tip {tip}");
    }
    // One sliding finger: the chain runs through it (every movable joint is a degree of
    // freedom), and the other finger and the tool frame hang from the hand.
    let slide = |text: &str, joint: &str, child: &str| {
        text.replace(
            &format!(r#"<joint name="{joint}" type="fixed"><parent link="hand"/><child link="{child}"/>"#),
            &format!(r#"<joint name="{joint}" type="prismatic"><parent link="hand"/><child link="{child}"/><limit lower="0" upper="0.04"/>"#),
        )
    };
    let one = parse_urdf(&slide(hand, "fl", "finger_l"), &UrdfOptions::default()).unwrap();
    assert_eq!(
        one.robot.chain.link_names().last().map(String::as_str),
        Some("finger_l")
    );
    assert_eq!((one.robot.chain.dof(), one.robot.shapes.len()), (2, 5));
    // Two sliding fingers are two branches with movable joints: the user's choice.
    let two = slide(&slide(hand, "fl", "finger_l"), "fr", "finger_r");
    assert!(matches!(err(&two), KinError::UrdfAmbiguousTip { leaves } if leaves.len() == 3));
}
