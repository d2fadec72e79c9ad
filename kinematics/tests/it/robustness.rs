//! Bad inputs of docs/ROBUSTNESS.md (`splice-kinematics` rows): URDF trees that are not
//! chains, numbers that are not numbers, degenerate obstacles. Each is a typed error naming the
//! element, link, joint or obstacle, or (for a degenerate but well-defined shape) a correct answer.

use nalgebra::Isometry3;
use splice_kinematics::collision::{ArmCollision, Obstacle};
use splice_kinematics::urdf::{UrdfOptions, parse_urdf};
use splice_kinematics::{KinError, Primitive, Robot, Scene, SceneError};

fn err(text: &str, options: &UrdfOptions) -> KinError {
    parse_urdf(text, options).unwrap_err()
}

const TWO_LINKS: &str = r#"<robot name="r"><link name="a"/><link name="b"/>
  <joint name="j" type="revolute"><parent link="a"/><child link="b"/>
  <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/><limit lower="LO" upper="HI"/></joint></robot>"#;

#[test]
fn a_cyclic_urdf_is_not_a_tree() {
    let cyclic = r#"<robot name="r"><link name="a"/><link name="b"/>
      <joint name="ab" type="fixed"><parent link="a"/><child link="b"/></joint>
      <joint name="ba" type="fixed"><parent link="b"/><child link="a"/></joint></robot>"#;
    let e = err(cyclic, &UrdfOptions::default());
    assert!(matches!(e, KinError::UrdfNotATree { .. }), "{e:?}");
}

#[test]
fn a_self_parented_joint_is_not_a_tree() {
    let self_loop = r#"<robot name="r"><link name="a"/>
      <joint name="aa" type="fixed"><parent link="a"/><child link="a"/></joint></robot>"#;
    let e = err(self_loop, &UrdfOptions::default());
    assert!(matches!(e, KinError::UrdfNotATree { .. }), "{e:?}");
}

#[test]
fn joint_limits_that_are_not_an_interval_are_named() {
    for (lo, hi) in [("1", "-1"), ("NaN", "1"), ("-inf", "inf")] {
        let text = TWO_LINKS.replace("LO", lo).replace("HI", hi);
        let e = err(&text, &UrdfOptions::default());
        assert!(
            e.to_string().contains('j') && e.to_string().contains("limit"),
            "{lo}..{hi}: {e}"
        );
    }
}

#[test]
fn a_nan_origin_is_named() {
    let text = TWO_LINKS
        .replace("LO", "-1")
        .replace("HI", "1")
        .replace("0 0 0.1", "0 NaN 0.1");
    let e = err(&text, &UrdfOptions::default());
    assert!(
        matches!(&e, KinError::UrdfBadValue { element, attribute: "xyz", .. } if element == "joint[j]/origin"),
        "{e:?}"
    );
}

#[test]
fn holding_a_joint_that_is_not_there_is_named() {
    let text = TWO_LINKS.replace("LO", "-1").replace("HI", "1");
    let options = UrdfOptions {
        branch_joint_values: vec![("finger".into(), 0.01)],
        ..UrdfOptions::default()
    };
    let e = err(&text, &options);
    assert!(
        matches!(&e, KinError::UrdfBranchJoint { joint, .. } if joint == "finger"),
        "{e:?}"
    );
}

#[test]
fn a_zero_size_or_misplaced_obstacle_is_refused_by_index() {
    let robot = Robot::katana();
    let free = Obstacle::new(
        "far",
        Primitive::Sphere { radius: 0.1 },
        Isometry3::translation(5.0, 5.0, 5.0),
    );
    let bad = [
        Obstacle::new(
            "point",
            Primitive::Sphere { radius: 0.0 },
            Isometry3::translation(0.3, 0.0, 0.1),
        ),
        Obstacle::new(
            "lost",
            Primitive::Sphere { radius: 0.1 },
            Isometry3::translation(f64::NAN, 0.0, 0.0),
        ),
        Obstacle::new(
            "flat",
            Primitive::Box {
                half_extents: [0.1, -0.1, 0.1],
            },
            Isometry3::identity(),
        ),
    ];
    for b in bad {
        let name = b.name.clone();
        let e = ArmCollision::new(&robot, &[free.clone(), b], &[]).unwrap_err();
        assert!(
            matches!(
                e,
                KinError::InvalidModel {
                    what: "obstacle",
                    index: 1,
                    ..
                }
            ),
            "{name}: {e:?}"
        );
    }
}

#[test]
fn degenerate_scene_shapes_are_named() {
    for (shape, why) in [
        (
            r#"{"box": {"half_extents": [0.1, 0.0, 0.1]}}"#,
            "zero half extent",
        ),
        (r#"{"sphere": {"radius": -0.1}}"#, "negative radius"),
        (
            r#"{"cylinder": {"radius": 0.1, "half_height": 1e999}}"#,
            "infinite height",
        ),
        (
            r#"{"capsule": {"radius": 0.0, "half_height": 0.1}}"#,
            "zero radius",
        ),
    ] {
        let text = format!(
            r#"{{"obstacles": [{{"name": "odd", "shape": {shape}, "position": [0.3, 0, 0.1]}}]}}"#
        );
        let e = Scene::from_json_str(&text);
        assert!(
            matches!(&e, Err(SceneError::Invalid { name, field: "shape", .. }) if name == "odd")
                || matches!(&e, Err(SceneError::Json(_))),
            "{why}: {e:?}"
        );
    }
}

#[test]
fn an_obstacle_named_like_the_table_is_a_duplicate() {
    let text = r#"{"table_height": 0.0, "obstacles": [{"name": "table",
        "shape": {"sphere": {"radius": 0.1}}, "position": [0.3, 0, 0.1]}]}"#;
    let e = Scene::from_json_str(text).unwrap_err();
    assert!(
        matches!(&e, SceneError::DuplicateName { what: "obstacle", name } if name == "table"),
        "{e:?}"
    );
}
