//! The scene format: reading, validation with named errors, collision obstacles, round trips.

use approx::assert_relative_eq;
use nalgebra::{Point3, Vector3};
use proptest::prelude::*;
use splice_kinematics::chain::pose_from_xyz_rpy;
use splice_kinematics::scene::{Orientation, SceneObject, SceneObstacle, Shape, TABLE_NAME};
use splice_kinematics::{Primitive, Scene, SceneError};

const EXAMPLE: &str = r#"{
  "objects":   [{"name": "cup", "position": [0.4, 0.1, 0.05]},
                {"name": "trash", "position": [0.2, -0.3, 0.0], "rotation_rpy": [0, 0, 1.0]}],
  "obstacles": [{"name": "box", "shape": {"box": {"half_extents": [0.05, 0.05, 0.1]}},
                 "position": [0.3, 0.0, 0.1], "rotation_rpy": [0.1, 0.2, 0.3]},
                {"name": "Can1", "shape": {"cylinder": {"radius": 0.03, "half_height": 0.07}},
                 "position": [0.44, -0.93, 0.24],
                 "quaternion_xyzw": [0.0, 0.0, -0.6210521869474326, 0.7837692141745626]},
                {"name": "ball", "shape": {"sphere": {"radius": 0.05}}, "position": [0, 0.5, 0.3]},
                {"name": "pole", "shape": {"capsule": {"radius": 0.02, "half_height": 0.2}},
                 "position": [0.5, 0.5, 0.2]}],
  "table_height": 0.0
}"#;

#[test]
fn reads_every_shape_and_pose_form() {
    let s = Scene::from_json_str(EXAMPLE).unwrap();
    assert_eq!(s.objects.len(), 2);
    assert_eq!(s.object("cup").unwrap().position, vec![0.4, 0.1, 0.05]);
    let obstacles = s.collision_obstacles().unwrap();
    let names: Vec<&str> = obstacles.iter().map(|o| o.name.as_str()).collect();
    assert_eq!(names, ["box", "Can1", "ball", "pole", TABLE_NAME]);
    // rpy is URDF's convention.
    let expect = pose_from_xyz_rpy([0.3, 0.0, 0.1], [0.1, 0.2, 0.3]);
    assert_relative_eq!(
        obstacles[0].pose.to_homogeneous(),
        expect.to_homogeneous(),
        epsilon = 1e-15
    );
    // MotionBenchMaker's quaternion (x, y, z, w): a turn about z by 2·atan2(z, w).
    let angle = 2.0 * (-0.6210521869474326f64).atan2(0.7837692141745626);
    let turned = obstacles[1].pose.rotation * Vector3::x();
    assert_relative_eq!(
        turned,
        Vector3::new(angle.cos(), angle.sin(), 0.0),
        epsilon = 1e-12
    );
    assert_eq!(
        obstacles[1].shape,
        Primitive::Cylinder {
            radius: 0.03,
            half_length: 0.07
        }
    );
    assert_eq!(
        obstacles[3].shape,
        Primitive::Capsule {
            radius: 0.02,
            half_length: 0.2
        }
    );
    let trash = s.object_pose("trash").unwrap();
    assert_relative_eq!(trash.rotation.angle(), 1.0, epsilon = 1e-15);
}

#[test]
fn the_table_top_is_at_its_height() {
    let s = Scene {
        table_height: Some(0.1),
        ..Scene::default()
    };
    let table = &s.collision_obstacles().unwrap()[0];
    let Primitive::Box { half_extents } = table.shape else {
        panic!("the table is a box, got {:?}", table.shape)
    };
    let top = table.pose * Point3::new(0.0, 0.0, half_extents[2]);
    assert_relative_eq!(top.z, 0.1, epsilon = 1e-15);
}

#[test]
fn a_byte_order_mark_is_read_as_without() {
    let with_bom = format!("\u{feff}{EXAMPLE}");
    assert_eq!(
        Scene::from_json_str(&with_bom),
        Scene::from_json_str(EXAMPLE)
    );
}

fn obstacle(name: &str, shape: Shape, orientation: Orientation) -> SceneObstacle {
    SceneObstacle {
        name: name.into(),
        shape,
        position: [0.0, 0.0, 0.5],
        rotation_rpy: orientation.rotation_rpy,
        quaternion_xyzw: orientation.quaternion_xyzw,
    }
}

fn invalid_field(s: &Scene) -> (String, &'static str) {
    match s.validate() {
        Err(SceneError::Invalid { name, field, .. }) => (name, field),
        other => panic!("expected an invalid field, got {other:?}"),
    }
}

#[test]
fn bad_numbers_are_named() {
    let ball = Shape::Sphere { radius: 0.1 };
    let mut s = Scene {
        obstacles: vec![obstacle(
            "b",
            Shape::Sphere { radius: -1.0 },
            Orientation::default(),
        )],
        ..Scene::default()
    };
    assert_eq!(invalid_field(&s), ("b".into(), "shape"));
    s.obstacles = vec![obstacle(
        "c",
        Shape::Cylinder {
            radius: 0.1,
            half_height: f64::INFINITY,
        },
        Orientation::default(),
    )];
    assert_eq!(invalid_field(&s), ("c".into(), "shape"));
    let both = Orientation {
        rotation_rpy: Some([0.0; 3]),
        quaternion_xyzw: Some([0.0, 0.0, 0.0, 1.0]),
    };
    s.obstacles = vec![obstacle("q", ball, both)];
    assert_eq!(invalid_field(&s), ("q".into(), "orientation"));
    let zero = Orientation {
        rotation_rpy: None,
        quaternion_xyzw: Some([0.0; 4]),
    };
    s.obstacles = vec![obstacle("z", ball, zero)];
    assert_eq!(invalid_field(&s), ("z".into(), "orientation"));
    s.obstacles = vec![SceneObstacle {
        position: [0.0, f64::NAN, 0.0],
        ..obstacle("n", ball, Orientation::default())
    }];
    assert_eq!(invalid_field(&s), ("n".into(), "position"));
    s.obstacles.clear();
    s.objects = vec![SceneObject::at("cup", &[])];
    assert_eq!(invalid_field(&s), ("cup".into(), "position"));
    s.objects = vec![SceneObject {
        rotation_rpy: Some([0.0; 3]),
        ..SceneObject::at("pen", &[0.1, 0.2])
    }];
    assert_eq!(invalid_field(&s), ("pen".into(), "orientation"));
    s.objects.clear();
    s.table_height = Some(f64::NEG_INFINITY);
    assert_eq!(invalid_field(&s), (TABLE_NAME.into(), "table_height"));
}

#[test]
fn duplicate_names_are_rejected() {
    let ball = Shape::Sphere { radius: 0.1 };
    let s = Scene {
        obstacles: vec![
            obstacle("b", ball, Orientation::default()),
            obstacle("b", ball, Orientation::default()),
        ],
        ..Scene::default()
    };
    assert_eq!(
        s.validate(),
        Err(SceneError::DuplicateName {
            what: "obstacle",
            name: "b".into()
        })
    );
    let s = Scene {
        obstacles: vec![obstacle(TABLE_NAME, ball, Orientation::default())],
        table_height: Some(0.0),
        ..Scene::default()
    };
    assert!(
        matches!(s.validate(), Err(SceneError::DuplicateName { .. })),
        "an obstacle named like the table clashes with it"
    );
}

#[test]
fn malformed_json_is_a_json_error() {
    for text in [
        "",
        "[]",
        r#"{"obstacles": [{"name": "x", "shape": {"cone": {"radius": 1}}, "position": [0,0,0]}]}"#,
        r#"{"obstacles": [{"name": "x", "shape": {"box": {"half_extents": [1, 1]}}, "position": [0,0,0]}]}"#,
        r#"{"objects": [], "obstcles": []}"#,
        // A misspelt rotation must not silently become the identity.
        r#"{"obstacles": [{"name": "x", "shape": {"sphere": {"radius": 1}}, "position": [0,0,0], "quaternion_wxyz": [1,0,0,0]}]}"#,
        r#"{"objects": [{"name": "cup", "position": [0,0,0], "rotation": [0,0,1]}]}"#,
    ] {
        assert!(
            matches!(Scene::from_json_str(text), Err(SceneError::Json(_))),
            "{text:?} must be a JSON error"
        );
    }
}

fn shape() -> impl Strategy<Value = Shape> {
    let r = 0.001..1.0f64;
    prop_oneof![
        prop::array::uniform3(r.clone()).prop_map(|h| Shape::Box { half_extents: h }),
        r.clone().prop_map(|radius| Shape::Sphere { radius }),
        (r.clone(), 0.0..1.0f64).prop_map(|(radius, half_height)| Shape::Cylinder {
            radius,
            half_height
        }),
        (r, 0.0..1.0f64).prop_map(|(radius, half_height)| Shape::Capsule {
            radius,
            half_height
        }),
    ]
}

fn orientation() -> impl Strategy<Value = Orientation> {
    prop_oneof![
        Just(Orientation::default()),
        prop::array::uniform3(-3.0..3.0f64).prop_map(|rpy| Orientation {
            rotation_rpy: Some(rpy),
            quaternion_xyzw: None
        }),
        prop::array::uniform4(-1.0..1.0f64)
            .prop_filter("not zero", |q| q.iter().map(|x| x * x).sum::<f64>() > 1e-3)
            .prop_map(|q| {
                let n = q.iter().map(|x| x * x).sum::<f64>().sqrt();
                Orientation {
                    rotation_rpy: None,
                    quaternion_xyzw: Some(q.map(|x| x / n)),
                }
            }),
    ]
}

proptest! {
    #[test]
    fn written_scenes_read_back_equal(
        obstacles in prop::collection::vec((shape(), prop::array::uniform3(-2.0..2.0f64), orientation()), 0..5),
        table in prop::option::of(-1.0..1.0f64),
    ) {
        let s = Scene {
            objects: vec![SceneObject::at("cup", &[0.1, 0.2, 0.3])],
            obstacles: obstacles
                .into_iter()
                .enumerate()
                .map(|(i, (shape, position, orientation))| SceneObstacle {
                    position,
                    ..obstacle(&format!("o{i}"), shape, orientation)
                })
                .collect(),
            table_height: table,
        };
        prop_assert_eq!(Scene::from_json_str(&s.to_json_string()), Ok(s));
    }
}

#[test]
fn a_collision_model_built_from_a_scene_names_its_obstacles() {
    use splice_kinematics::Robot;
    use splice_kinematics::collision::{ArmCollision, Contact};
    let s = Scene::from_json_str(
        r#"{"obstacles": [
              {"name": "far ball", "shape": {"sphere": {"radius": 0.05}}, "position": [-1, -1, 1]},
              {"name": "wall", "shape": {"box": {"half_extents": [0.05, 1, 1]}}, "position": [0.5, 0, 0.2]}],
            "table_height": 0.0}"#,
    )
    .unwrap();
    let cc = ArmCollision::from_scene(&Robot::katana(), &s, &[]).unwrap();
    // Stretched along +x the Katana reaches through the wall (0.45–0.55 m), clear of the table.
    match cc.first_collision(&[0.0; 5]).unwrap() {
        Some(Contact::Obstacle { obstacle, .. }) => assert_eq!(cc.obstacle_name(obstacle), "wall"),
        other => panic!("expected the wall, got {other:?}"),
    }
    // A table top above the base plate: the base column is inside it at any configuration.
    let high = Scene {
        table_height: Some(0.1),
        ..s.clone()
    };
    let cc_high = ArmCollision::from_scene(&Robot::katana(), &high, &[]).unwrap();
    match cc_high.first_collision(&[1.5, 0.0, 0.0, 0.0, 0.0]).unwrap() {
        Some(Contact::Obstacle { obstacle, .. }) => {
            assert_eq!(cc_high.obstacle_name(obstacle), TABLE_NAME)
        }
        other => panic!("expected the table, got {other:?}"),
    }
    assert_eq!(cc.obstacle_name(99), "?");
    let bad = Scene {
        table_height: Some(f64::NAN),
        ..Scene::default()
    };
    assert!(matches!(
        ArmCollision::from_scene(&Robot::katana(), &bad, &[]),
        Err(splice_kinematics::KinError::InvalidScene(_))
    ));
}
