//! Validation of one demonstration in memory and of a set of them.

use splice_lfd::demo::{Demonstration, SceneObject, validate_set};
use splice_lfd::{DemoError, Location};

fn demo(name: &str, channels: &[&str], objects: Vec<SceneObject>) -> Demonstration {
    let n = 3;
    Demonstration::new(
        name,
        vec![0.0, 1.0, 2.0],
        channels.iter().map(|c| c.to_string()).collect(),
        channels.iter().map(|_| vec![0.0; n]).collect(),
        objects,
    )
    .unwrap()
}

#[test]
fn in_memory_errors_name_sample_and_channel() {
    let new = |times: Vec<f64>, names: Vec<&str>, channels: Vec<Vec<f64>>, objects| {
        Demonstration::new(
            "mem",
            times,
            names.into_iter().map(String::from).collect(),
            channels,
            objects,
        )
        .unwrap_err()
    };
    let e = new(vec![0.0, 1.0, 0.5], vec!["x"], vec![vec![0.0; 3]], vec![]);
    assert!(
        matches!(
            e,
            DemoError::TimeNotIncreasing {
                at: Location::Sample(2),
                ..
            }
        ),
        "{e:?}"
    );
    let e = new(
        vec![0.0, 1.0],
        vec!["x", "y"],
        vec![vec![0.0; 2], vec![0.0, f64::INFINITY]],
        vec![],
    );
    assert!(
        matches!(&e, DemoError::NonFinite { at: Location::Sample(1), column, .. } if column == "y"),
        "{e:?}"
    );
    let e = new(vec![0.0, 1.0], vec!["x"], vec![vec![0.0; 3]], vec![]);
    assert!(
        matches!(&e, DemoError::ChannelLength { channel, expected: 2, got: 3, .. } if channel == "x"),
        "{e:?}"
    );
    let e = new(vec![0.0, 1.0], vec!["x", "y"], vec![vec![0.0; 2]], vec![]);
    assert!(
        matches!(
            e,
            DemoError::ChannelCount {
                names: 2,
                channels: 1,
                ..
            }
        ),
        "{e:?}"
    );
    let e = new(vec![0.0], vec!["x"], vec![vec![0.0]], vec![]);
    assert!(
        matches!(e, DemoError::TooFewSamples { got: 1, .. }),
        "{e:?}"
    );
    for bad in ["t", "", "obj.cup.x", " x"] {
        let e = new(vec![0.0, 1.0], vec![bad], vec![vec![0.0; 2]], vec![]);
        assert!(
            matches!(
                e,
                DemoError::ReservedName {
                    what: "channel",
                    ..
                }
            ),
            "{bad:?}: {e:?}"
        );
    }
    let cup = || SceneObject::at("cup", &[0.0]);
    let e = new(
        vec![0.0, 1.0],
        vec!["x"],
        vec![vec![0.0; 2]],
        vec![cup(), cup()],
    );
    assert!(
        matches!(&e, DemoError::DuplicateObject { name, .. } if name == "cup"),
        "{e:?}"
    );
    let e = new(
        vec![0.0, 1.0],
        vec!["x"],
        vec![vec![0.0; 2]],
        vec![SceneObject::at("cup", &[])],
    );
    assert!(matches!(e, DemoError::BadObject { .. }), "{e:?}");
    let e = new(
        vec![0.0, 1.0],
        vec!["x"],
        vec![vec![0.0; 2]],
        vec![SceneObject::at("cup", &[f64::NAN])],
    );
    assert!(matches!(e, DemoError::BadObject { .. }), "{e:?}");
}

#[test]
fn set_needs_same_channels_in_same_order() {
    let a = demo("a.csv", &["x", "y"], vec![]);
    let b = demo("b.csv", &["y", "x"], vec![]);
    let e = validate_set(&[a, b]).unwrap_err();
    assert!(
        matches!(&e, DemoError::ChannelsDiffer { demo, reference, .. } if demo == "b.csv" && reference == "a.csv"),
        "{e:?}"
    );
    assert!(matches!(
        validate_set(&[]),
        Err(DemoError::NoDemonstrations)
    ));
}

#[test]
fn set_error_says_which_demo_lacks_which_object() {
    let both = || {
        vec![
            SceneObject::at("cup", &[0.0, 0.0]),
            SceneObject::at("bowl", &[1.0, 0.0]),
        ]
    };
    let a = demo("a.csv", &["x"], both());
    let b = demo("b.csv", &["x"], both());
    let c = demo("c.csv", &["x"], vec![SceneObject::at("cup", &[0.5, 0.0])]);
    let e = validate_set(&[a.clone(), b.clone(), c.clone()]).unwrap_err();
    assert!(
        matches!(&e, DemoError::MissingObject { demo, object, present_in }
        if demo == "c.csv" && object == "bowl" && present_in == "a.csv"),
        "{e:?}"
    );
    assert_eq!(
        e.to_string(),
        "c.csv: lacks object `bowl` (present in a.csv)"
    );
    // also when the first demonstration is the one lacking it
    let e = validate_set(&[c, a.clone()]).unwrap_err();
    assert!(
        matches!(&e, DemoError::MissingObject { demo, object, .. } if demo == "c.csv" && object == "bowl"),
        "{e:?}"
    );
    let flat = demo(
        "d.csv",
        &["x"],
        vec![
            SceneObject::at("cup", &[0.0]),
            SceneObject::at("bowl", &[1.0, 0.0]),
        ],
    );
    let e = validate_set(&[a.clone(), flat]).unwrap_err();
    assert!(
        matches!(
            e,
            DemoError::ObjectDimension {
                expected: 2,
                got: 1,
                ..
            }
        ),
        "{e:?}"
    );
    validate_set(&[a, b]).unwrap();
}

#[test]
fn a_duration_beyond_f64_is_rejected() {
    let e = Demonstration::new(
        "huge",
        vec![-1e308, 1e308],
        vec!["x".into()],
        vec![vec![0.0, 1.0]],
        vec![],
    )
    .unwrap_err();
    assert!(
        matches!(
            e,
            DemoError::NonFinite {
                at: Location::Sample(1),
                ..
            }
        ),
        "{e:?}"
    );
}

#[test]
fn read_set_names_the_file_that_lacks_an_object() {
    let dir = crate::scratch("read_set");
    let a = demo("a", &["x"], vec![SceneObject::at("cup", &[0.0, 0.0])]);
    let b = demo("b", &["x"], vec![]);
    a.write(dir.join("a.csv"), Default::default()).unwrap();
    b.write(dir.join("b.csv"), Default::default()).unwrap();
    let e = splice_lfd::demo::read_set(&[dir.join("a.csv"), dir.join("b.csv")]).unwrap_err();
    assert!(
        matches!(&e, DemoError::MissingObject { demo, object, .. }
        if demo.ends_with("b.csv") && object == "cup"),
        "{e:?}"
    );
}
