//! The problem format: parsing, validation, the C-space checker against the labelled samples.

use splice_rrt::{Contact, PlanError, ProblemFile, ProblemKind, StateDefect, ValidityChecker};

use crate::common::{cspace_files, problem_texts};

#[test]
fn every_shared_file_parses() {
    for (name, text) in problem_texts() {
        let f = ProblemFile::from_json_str(text).unwrap();
        assert_eq!(f.name, name);
        assert_eq!(f.start.len(), f.dimension);
        let extent = f.space().unwrap();
        if let Some(e) = f.extent {
            assert!(
                (splice_rrt::StateSpace::maximum_extent(&extent) - e).abs() < 1e-6,
                "{name}"
            );
        }
        if let (Some(ms), Ok(mv)) = (f.max_step, f.motion_validator()) {
            assert!((mv.max_step() - ms).abs() < 1e-6, "{name}");
        }
        if f.kind == ProblemKind::Robot {
            assert_eq!(f.robot.as_ref().unwrap()["dof"], 7);
            assert_eq!(
                f.fk_reference.as_ref().unwrap().as_array().unwrap().len(),
                5
            );
            assert!(matches!(
                f.cspace_problem(),
                Err(PlanError::RobotProblem { .. })
            ));
        }
    }
}

#[test]
fn checker_matches_validity_samples() {
    for f in cspace_files() {
        let w = f.sphere_world().unwrap();
        let vs = f.validity_samples.as_ref().unwrap();
        assert_eq!(vs.configs.len(), vs.valid.len());
        assert_eq!(vs.configs.len(), 200);
        let disagree = vs
            .configs
            .iter()
            .zip(&vs.valid)
            .filter(|(q, v)| w.is_valid(q) != **v)
            .count();
        assert_eq!(disagree, 0, "{}", f.name);
        assert!(
            vs.valid.iter().any(|v| *v) && vs.valid.iter().any(|v| !*v),
            "{}",
            f.name
        );
    }
}

#[test]
fn reference_solutions_are_valid() {
    for f in cspace_files() {
        let p = f.cspace_problem().unwrap();
        let r = f.reference_solution.as_ref().unwrap();
        let path = splice_rrt::Path::from_states(f.dimension, r.path.iter().map(Vec::as_slice));
        assert_eq!(path.check(&p), Ok(()), "{}", f.name);
    }
}

fn edited(mutate: impl FnOnce(&mut serde_json::Value)) -> Result<ProblemFile, PlanError> {
    let mut v: serde_json::Value = serde_json::from_str(problem_texts()[0].1).unwrap();
    mutate(&mut v);
    ProblemFile::from_json_str(&v.to_string()).and_then(|f| f.cspace_problem().map(|_| f))
}

#[test]
fn bad_files_give_typed_errors() {
    assert!(matches!(
        ProblemFile::from_json_str("{"),
        Err(PlanError::Parse { .. })
    ));
    assert!(matches!(
        edited(|v| v["format_version"] = 2.into()),
        Err(PlanError::UnsupportedFormat { version: 2, .. })
    ));
    assert_eq!(
        edited(|v| v["start"] = serde_json::json!([0.0])).err(),
        Some(PlanError::DimensionMismatch {
            what: "start",
            expected: 2,
            got: 1
        })
    );
    assert_eq!(
        edited(|v| v["bounds"]["upper"][1] = (-2.0).into()).err(),
        Some(PlanError::InvalidBounds {
            index: 1,
            lower: -1.0,
            upper: -2.0
        })
    );
    assert_eq!(
        edited(|v| v["bounds"]["upper"][0] = (-1.0).into()).err(),
        Some(PlanError::InvalidBounds {
            index: 0,
            lower: -1.0,
            upper: -1.0
        })
    );
    assert!(matches!(
        edited(|v| v["resolution"] = 0.0.into()),
        Err(PlanError::InvalidParameter {
            name: "resolution",
            ..
        })
    ));
    assert_eq!(
        edited(|v| v["dimension"] = 0.into()).err(),
        Some(PlanError::ZeroDimension)
    );
    assert_eq!(
        edited(|v| v["obstacles"][2]["radius"] = (-1.0).into()).err(),
        Some(PlanError::InvalidRadius {
            index: 2,
            radius: -1.0
        })
    );
    // JSON has no NaN; a number too large for f64 is infinite.
    let text = problem_texts()[0]
        .1
        .replacen("\"goal\": [", "\"goal\": [1e999, ", 1);
    let text = text.replacen("0.8, 0.8]", "0.8]", 1);
    let r = ProblemFile::from_json_str(&text);
    assert!(
        matches!(
            r,
            Err(PlanError::NonFinite {
                what: "goal",
                index: 0
            }) | Err(PlanError::Parse { .. })
        ),
        "{r:?}"
    );
    // The goal moved into obstacle 0 (r = 0.5 at the origin).
    assert_eq!(
        edited(|v| v["goal"] = serde_json::json!([0.1, 0.0])).err(),
        Some(PlanError::InvalidGoal {
            defect: StateDefect::Invalid {
                contact: Some(Contact {
                    body: None,
                    obstacle: Some(0)
                })
            }
        })
    );
    assert_eq!(
        edited(|v| v["start"] = serde_json::json!([-0.8, 1.2])).err(),
        Some(PlanError::InvalidStart {
            defect: StateDefect::OutOfBounds {
                index: 1,
                value: 1.2,
                lower: -1.0,
                upper: 1.0
            }
        })
    );
}

#[test]
fn a_byte_order_mark_is_skipped() {
    let (name, text) = problem_texts()[0];
    let f = ProblemFile::from_json_str(&format!("\u{feff}{text}")).unwrap();
    assert_eq!(f.name, name);
    // Only one, and only at the start: anywhere else it is not JSON.
    assert!(matches!(
        ProblemFile::from_json_str(&format!("\u{feff}\u{feff}{text}")),
        Err(PlanError::Parse { .. })
    ));
}

#[test]
fn the_robot_section_is_kept_as_it_was_written() {
    // rrt knows no robot: the section round-trips untouched, and even a robot.dof that
    // disagrees with the dimension is left to the crate that reads robots (hybrid).
    let robot = problem_texts()
        .into_iter()
        .find(|(n, _)| *n == "robot_panda_sphere_cage")
        .unwrap()
        .1;
    let v: serde_json::Value = serde_json::from_str(robot).unwrap();
    let f = ProblemFile::from_json_str(robot).unwrap();
    assert_eq!(f.robot.as_ref(), Some(&v["robot"]));
    assert_eq!(f.fk_reference.as_ref(), Some(&v["fk_reference"]));
    let back = serde_json::to_value(&f).unwrap();
    assert_eq!(back["robot"], v["robot"]);
    let mut v = v;
    v["robot"]["dof"] = 6.into();
    assert!(ProblemFile::from_json_str(&v.to_string()).is_ok());
}

#[test]
fn huge_bounds_are_reported_as_bounds() {
    // ±1e300: every bound is finite, but the extent ‖upper − lower‖ overflows, and with it the
    // derived max_step; the error must be about the bounds.
    let err = edited(|v| {
        v["bounds"] = serde_json::json!({"lower": [-1e300, -1e300], "upper": [1e300, 1e300]});
    })
    .unwrap_err();
    assert!(
        matches!(err, PlanError::ExtentNotFinite { index: 0, .. }),
        "{err:?}"
    );
    let text = err.to_string();
    assert!(
        text.contains("bounds") && text.contains("extent") && !text.contains("max_step"),
        "{text}"
    );
    // Each span finite, the sum of their squares not: still the bounds.
    let err = splice_rrt::RealVectorSpace::new(vec![-1e154; 3], vec![1e154; 3]).unwrap_err();
    assert!(matches!(err, PlanError::ExtentNotFinite { .. }), "{err:?}");
}
