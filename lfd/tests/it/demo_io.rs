//! Reading and writing the demonstration CSV format; round trips.

use proptest::prelude::*;
use splice_lfd::demo::{Demonstration, ObjectStorage, SceneObject, io::sidecar_path};
use splice_lfd::{DemoError, Location};

use crate::scratch;

fn sample() -> Demonstration {
    Demonstration::new(
        "sample",
        vec![0.0, 0.1, 0.25],
        vec!["q0".into(), "q1".into()],
        vec![vec![0.1, -0.2, 1e-300], vec![3.5, 1e21, -0.0]],
        vec![
            SceneObject::at("cup", &[0.4, 0.1, 0.02]),
            SceneObject {
                rotation_rpy: Some([0.0, 0.0, std::f64::consts::FRAC_PI_2]),
                ..SceneObject::at("bowl", &[0.1, 0.5, 0.0])
            },
        ],
    )
    .unwrap()
}

#[test]
fn sidecar_round_trip_through_files() {
    let dir = scratch("sidecar_round_trip");
    let path = dir.join("demo1.csv");
    let demo = sample();
    demo.write(&path, ObjectStorage::Sidecar).unwrap();
    assert!(dir.join("demo1.objects.json").exists());
    let back = Demonstration::read(&path).unwrap();
    assert_eq!(back.source(), path.display().to_string());
    assert_eq!(back.with_source("sample"), demo);
}

#[test]
fn column_round_trip_and_stale_sidecar_removed() {
    let dir = scratch("column_round_trip");
    let path = dir.join("d.csv");
    let mut objects = sample().objects().to_vec();
    objects[1].rotation_rpy = None;
    objects.push(SceneObject::at("pen", &[7.0])); // a 1-D position: obj.pen.x only
    let demo = Demonstration::new(
        "d",
        sample().times().to_vec(),
        sample().channel_names().to_vec(),
        sample().channels().to_vec(),
        objects,
    )
    .unwrap();
    sample().write(&path, ObjectStorage::Sidecar).unwrap();
    demo.write(&path, ObjectStorage::Columns).unwrap();
    assert!(!sidecar_path(&path).exists(), "stale sidecar must go");
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(
        text.starts_with("t,q0,q1,obj.cup.x,obj.cup.y,obj.cup.z,obj.bowl.x"),
        "{text}"
    );
    assert_eq!(Demonstration::read(&path).unwrap().with_source("d"), demo);
}

#[test]
fn columns_refuse_orientation_and_more_than_three_axes() {
    let err = sample().to_csv(ObjectStorage::Columns).unwrap_err();
    assert!(
        matches!(&err, DemoError::ObjectNotColumnar { object, .. } if object == "bowl"),
        "{err}"
    );
}

#[test]
fn byte_order_marks_are_accepted() {
    let csv = "\u{feff}t,x\n0,1\n1,2\n";
    let json = "\u{feff}{\"objects\": [{\"name\": \"goal\", \"position\": [0, 0]}]}";
    let demo = Demonstration::parse("bom.csv", csv.as_bytes(), Some(json.as_bytes())).unwrap();
    assert_eq!(demo.channel_names(), &["x".to_string()]);
    assert_eq!(demo.object("goal").unwrap().position, vec![0.0, 0.0]);
}

#[test]
fn object_columns_take_the_first_row_and_are_not_channels() {
    let csv = "t, x ,obj.cup.x,obj.cup.y,y\n0,1,0.5,0.25,9\n1,2,,,8\n2,3,99,99,7\n";
    let demo = Demonstration::parse("c.csv", csv.as_bytes(), None).unwrap();
    assert_eq!(demo.channel_names(), &["x".to_string(), "y".to_string()]);
    assert_eq!(demo.channel(1), &[9.0, 8.0, 7.0]);
    assert_eq!(demo.objects(), &[SceneObject::at("cup", &[0.5, 0.25])]);
}

#[test]
fn orientation_forms_in_the_sidecar() {
    let json = r#"{"objects": [
        {"name": "a", "position": [1, 2, 3], "quaternion_xyzw": [0, 0, 0, 1]},
        {"name": "b", "position": [1, 2, 3], "rotation_rpy": [0.1, 0.2, 0.3]}]}"#;
    let demo = Demonstration::parse("o", b"t,x\n0,0\n1,1\n", Some(json.as_bytes())).unwrap();
    assert_eq!(
        demo.objects()[0].quaternion_xyzw,
        Some([0.0, 0.0, 0.0, 1.0])
    );
    assert_eq!(demo.objects()[1].rotation_rpy, Some([0.1, 0.2, 0.3]));
}

#[test]
fn file_errors_name_the_line_and_column() {
    let parse = |csv: &str| Demonstration::parse("f.csv", csv.as_bytes(), None).unwrap_err();
    match parse("t,x,y\n0,1,2\n1,2\n") {
        DemoError::RowLength {
            demo,
            at: Location::Line(3),
            expected: 3,
            got: 2,
        } => {
            assert_eq!(demo, "f.csv")
        }
        e => panic!("{e:?}"),
    }
    match parse("t,x,y\n0,1,2\n1,2,abc\n") {
        DemoError::Parse {
            at: Location::Line(3),
            column,
            text,
            ..
        } => {
            assert_eq!((column.as_str(), text.as_str()), ("y", "abc"))
        }
        e => panic!("{e:?}"),
    }
    match parse("t,x,y\n0,1,2\n1,2,NaN\n") {
        DemoError::NonFinite {
            at: Location::Line(3),
            column,
            ..
        } => assert_eq!(column, "y"),
        e => panic!("{e:?}"),
    }
    let e = parse("t,x\n0,1\n0.5,1\n0.5,2\n");
    assert!(
        matches!(
            e,
            DemoError::TimeNotIncreasing {
                at: Location::Line(4),
                ..
            }
        ),
        "{e:?}"
    );
    assert_eq!(
        e.to_string(),
        "f.csv: line 4: time 0.5 does not come after the previous time 0.5"
    );
    assert!(
        matches!(parse("time,x\n0,1\n1,2\n"), DemoError::MissingTimeColumn { found, .. } if found == "time")
    );
    assert!(matches!(parse(""), DemoError::MissingTimeColumn { .. }));
    assert!(matches!(parse("t\n0\n1\n"), DemoError::NoChannels { .. }));
    assert!(matches!(
        parse("t,x\n0,1\n"),
        DemoError::TooFewSamples { got: 1, .. }
    ));
    assert!(
        matches!(parse("t,x,x\n0,1,1\n1,2,2\n"), DemoError::DuplicateChannel { name, .. } if name == "x")
    );
    assert!(
        matches!(parse("t,x,obj.cup.w\n0,1,1\n1,2,2\n"), DemoError::ObjectColumn { column, .. } if column == "obj.cup.w")
    );
    assert!(matches!(
        parse("t,x,obj.cup.x,obj.cup.z\n0,1,1,1\n1,2,2,2\n"),
        DemoError::ObjectColumn { .. }
    ));
    assert!(matches!(
        parse("t,x,obj.cup.x,obj.cup.x\n0,1,1,1\n1,2,2,2\n"),
        DemoError::ObjectColumn { .. }
    ));
    let e = Demonstration::parse(
        "f.csv",
        b"t,x,obj.a.x\n0,1,1\n1,2,2\n",
        Some(b"{\"objects\": []}"),
    )
    .unwrap_err();
    assert!(matches!(e, DemoError::ObjectsTwice { .. }), "{e:?}");
    let e = Demonstration::parse(
        "f.csv",
        b"t,x\n0,1\n1,2\n",
        Some(b"{\"objects\": [{\"name\": \"a\", \"pos\": [1]}]}"),
    )
    .unwrap_err();
    assert!(matches!(e, DemoError::Json { .. }), "{e:?}");
}

#[test]
fn missing_file_is_an_io_error_naming_it() {
    let dir = scratch("missing_file");
    let e = Demonstration::read(dir.join("nope.csv")).unwrap_err();
    assert!(
        matches!(&e, DemoError::Io { path, .. } if path.ends_with("nope.csv")),
        "{e:?}"
    );
}

/// Random demonstrations: 1–4 channels, 2–20 samples, 0–3 objects of dimension 1–3, optional
/// orientations; names from a small alphabet (never reserved).
fn demo() -> impl Strategy<Value = Demonstration> {
    (1usize..=4, 2usize..=20, 0usize..=3).prop_flat_map(|(c, n, o)| {
        (
            -1e3..1e3f64,
            proptest::collection::vec(1e-6..10.0f64, n - 1),
            proptest::collection::vec(proptest::collection::vec(-1e6..1e6f64, n), c),
            proptest::collection::vec(
                (
                    proptest::collection::vec(-10.0..10.0f64, 1..=3),
                    proptest::option::of(proptest::array::uniform4(-1.0..1.0f64)),
                    proptest::option::of(proptest::array::uniform3(-3.0..3.0f64)),
                ),
                o,
            ),
        )
            .prop_map(move |(t0, dts, channels, objects)| {
                let mut times = vec![t0];
                for dt in dts {
                    times.push(times[times.len() - 1] + dt);
                }
                let names = (0..c).map(|k| format!("ch {k}")).collect();
                let objects = objects
                    .into_iter()
                    .enumerate()
                    .map(|(k, (mut position, quat, rpy))| {
                        let mut o = SceneObject::at(&format!("obj{k}"), &[]);
                        // An orientation needs a 3-D position; a quaternion is normalised here
                        // (the scene format wants unit norm) and written as is.
                        match (quat, rpy) {
                            (Some(q), _) if q.iter().any(|v| v.abs() > 1e-3) => {
                                position.resize(3, 0.5);
                                let n = q.iter().map(|v| v * v).sum::<f64>().sqrt();
                                o.quaternion_xyzw = Some(q.map(|v| v / n));
                            }
                            (_, Some(r)) => {
                                position.resize(3, 0.5);
                                o.rotation_rpy = Some(r);
                            }
                            _ => {}
                        }
                        o.position = position;
                        o
                    })
                    .collect();
                Demonstration::new("random", times, names, channels, objects)
            })
            .prop_filter_map("times collided", Result::ok)
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn random_demo_round_trips_in_memory(demo in demo()) {
        let (csv, sidecar) = demo.to_csv(ObjectStorage::Sidecar).unwrap();
        let back = Demonstration::parse("random", csv.as_bytes(), sidecar.as_deref().map(str::as_bytes)).unwrap();
        prop_assert_eq!(back, demo.clone());
        // without orientations the objects also round-trip as columns
        if demo.objects().iter().all(|o| !o.orientation().is_given()) {
            let (csv, sidecar) = demo.to_csv(ObjectStorage::Columns).unwrap();
            prop_assert!(sidecar.is_none());
            let back = Demonstration::parse("random", csv.as_bytes(), None).unwrap();
            prop_assert_eq!(back, demo);
        }
    }

    /// Written to files and read back (sidecar for every demo, columns where possible).
    #[test]
    fn random_demo_round_trips_through_files(demo in demo()) {
        let dir = scratch("proptest_files");
        let path = dir.join("random.csv");
        demo.write(&path, ObjectStorage::Sidecar).unwrap();
        prop_assert_eq!(Demonstration::read(&path).unwrap().with_source("random"), demo.clone());
        if demo.objects().iter().all(|o| !o.orientation().is_given()) {
            demo.write(&path, ObjectStorage::Columns).unwrap();
            prop_assert_eq!(Demonstration::read(&path).unwrap().with_source("random"), demo);
        }
    }

    /// Arbitrary bytes (the `demo_parse` fuzz target of STYLE.md G10 as a proptest): an error or
    /// a valid demonstration, never a panic.
    #[test]
    fn arbitrary_input_never_panics(
        csv in proptest::collection::vec(
            prop_oneof![
                Just(b't'), Just(b','), Just(b'\n'), Just(b'.'), Just(b'0'), Just(b'1'),
                Just(b'x'), Just(b'-'), Just(b'"'), Just(b' '), any::<u8>(),
            ],
            0..80,
        ),
        prefix in prop_oneof![Just(&b"t,x,obj.a.x\n"[..]), Just(&b""[..]), Just(&b"\xEF\xBB\xBFt,"[..])],
        sidecar in proptest::option::of(proptest::collection::vec(any::<u8>(), 0..40)),
    ) {
        let bytes = [prefix, &csv[..]].concat();
        if let Ok(d) = Demonstration::parse("fuzz", &bytes, sidecar.as_deref()) {
            prop_assert!(d.len() >= 2 && d.duration() > 0.0);
        }
    }
}

/// The sidecar's objects are a scene's objects: a scene's objects copied into a demonstration
/// are written as the scene writes them and read back by the scene reader unchanged.
#[test]
fn scene_objects_copy_into_a_sidecar_and_back() {
    let scene = splice_kinematics::Scene::from_json_str(
        r#"{"objects": [{"name": "cup", "position": [0.4, 0.1, 0.05], "rotation_rpy": [0, 0, 0.3]},
                        {"name": "trash", "position": [0.2, -0.3, 0.0],
                         "quaternion_xyzw": [0, 0, 0.6, 0.8]}]}"#,
    )
    .unwrap();
    let demo = Demonstration::new(
        "d",
        vec![0.0, 1.0],
        vec!["q0".into()],
        vec![vec![0.0, 1.0]],
        scene.objects.clone(),
    )
    .unwrap();
    let (_, sidecar) = demo.to_csv(ObjectStorage::Sidecar).unwrap();
    let back = splice_kinematics::Scene::from_json_str(&sidecar.unwrap()).unwrap();
    assert_eq!(back.objects, scene.objects);
}

#[test]
fn sidecar_orientation_is_checked_as_in_a_scene() {
    let parse = |json: &str| {
        Demonstration::parse("o", b"t,x\n0,0\n1,1\n", Some(json.as_bytes())).unwrap_err()
    };
    let e = parse(
        r#"{"objects": [{"name": "a", "position": [1, 2, 3], "quaternion_xyzw": [0, 0, 0, 2]}]}"#,
    );
    assert!(
        matches!(&e, DemoError::BadObject { object, reason, .. } if object == "a" && reason.contains("norm")),
        "{e}"
    );
    let e = parse(r#"{"objects": [{"name": "b", "position": [1, 2], "rotation_rpy": [0, 0, 1]}]}"#);
    assert!(
        matches!(&e, DemoError::BadObject { object, .. } if object == "b"),
        "{e}"
    );
    let e = parse(
        r#"{"objects": [{"name": "c", "position": [1, 2, 3], "orientation": {"rpy": [0, 0, 1]}}]}"#,
    );
    assert!(
        matches!(e, DemoError::Json { .. }),
        "the old form is gone: {e}"
    );
}
