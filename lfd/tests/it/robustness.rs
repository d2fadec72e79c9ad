//! Bad inputs of docs/ROBUSTNESS.md ("numerics" and "file formats" rows of `splice-lfd`): each
//! gives a typed error that names what was wrong, never a panic, a hang or a silent answer.

use splice_kinematics::{Robot, Scene};
use splice_lfd::demo::resample::grid;
use splice_lfd::skill::Regression;
use splice_lfd::synth::{SynthParams, Task, generate};
use splice_lfd::{
    DemoError, Demonstration, LearnConfig, Location, SceneObject, Skill, SkillError, Space,
    SynthError, defaults,
};

/// A robot-free demonstration of one 2-D point moving towards `goal`, `n` samples.
fn planar(name: &str, n: usize, shift: f64) -> Demonstration {
    let t: Vec<f64> = (0..n).map(|k| k as f64 / (n - 1) as f64).collect();
    let x = t.iter().map(|s| shift + s).collect();
    let y = t.iter().map(|s| shift - s * s).collect();
    Demonstration::new(
        name,
        t,
        vec!["x".into(), "y".into()],
        vec![x, y],
        vec![SceneObject::at("goal", &[1.0 + shift, -1.0 + shift])],
    )
    .unwrap()
}

fn quick() -> LearnConfig {
    LearnConfig {
        steps: 20,
        regression: Regression::Homoscedastic,
        ..LearnConfig::default()
    }
}

#[test]
fn a_nan_sample_names_the_demonstration_sample_and_channel() {
    let e = Demonstration::new(
        "hand-recorded",
        vec![0.0, 0.5, 1.0],
        vec!["x".into()],
        vec![vec![0.0, f64::NAN, 1.0]],
        Vec::new(),
    )
    .unwrap_err();
    assert!(
        matches!(&e, DemoError::NonFinite { column, at: Location::Sample(1), .. } if column == "x"),
        "{e:?}"
    );
    assert!(e.to_string().contains("hand-recorded"), "{e}");
}

#[test]
fn times_that_do_not_increase_are_named() {
    let e = Demonstration::new(
        "stuck-clock",
        vec![0.0, 0.5, 0.5],
        vec!["x".into()],
        vec![vec![0.0, 0.5, 1.0]],
        Vec::new(),
    )
    .unwrap_err();
    assert!(matches!(e, DemoError::TimeNotIncreasing { .. }), "{e:?}");
}

#[test]
fn no_demonstrations_is_an_error_not_an_empty_skill() {
    let e = Skill::learn(&[], None, &quick()).unwrap_err();
    assert!(
        matches!(e, SkillError::Demo(DemoError::NoDemonstrations)),
        "{e:?}"
    );
}

#[test]
fn demonstrations_with_different_channels_are_refused() {
    let a = planar("a", 30, 0.0);
    let b = Demonstration::new(
        "b",
        vec![0.0, 0.5, 1.0],
        vec!["x".into(), "z".into()],
        vec![vec![0.0, 0.5, 1.0], vec![0.0, 0.1, 0.2]],
        vec![SceneObject::at("goal", &[1.0, -1.0])],
    )
    .unwrap();
    let e = Skill::learn(&[a, b], None, &quick()).unwrap_err();
    assert!(
        matches!(&e, SkillError::Demo(DemoError::ChannelsDiffer { demo, .. }) if demo == "b"),
        "{e:?}"
    );
}

#[test]
fn a_robot_with_another_joint_count_is_refused() {
    let e = Skill::learn(&[planar("a", 30, 0.0)], Some(&Robot::katana()), &quick()).unwrap_err();
    assert!(
        matches!(
            e,
            SkillError::RobotDof {
                dof: 5,
                channels: 2,
                ..
            }
        ),
        "{e:?}"
    );
}

#[test]
fn step_counts_out_of_range_are_refused_before_any_work() {
    assert!(matches!(grid(1), Err(DemoError::TooFewSteps { steps: 1 })));
    let max = defaults::MAX_RESAMPLE_STEPS;
    assert_eq!(grid(max).unwrap().len(), max);
    let e = grid(max + 1).unwrap_err();
    assert!(matches!(e, DemoError::TooManySteps { steps, max: m } if steps == max + 1 && m == max));
    // through learning: refused at once (was an out-of-memory kill at T = 10⁸)
    let config = LearnConfig {
        steps: 100_000_000,
        ..quick()
    };
    let e = Skill::learn(&[planar("a", 30, 0.0)], None, &config).unwrap_err();
    assert!(
        matches!(
            e,
            SkillError::Demo(DemoError::TooManySteps {
                steps: 100_000_000,
                ..
            })
        ),
        "{e:?}"
    );
}

#[test]
fn synthetic_demonstration_counts_out_of_range_are_refused() {
    let robot = Robot::katana();
    let params = SynthParams::katana(Task::GraspAndEmpty);
    for count in [defaults::SYNTH_MAX_COUNT + 1, 100_000_000_000] {
        let e = generate(&robot, &params, count, 1).unwrap_err();
        assert!(
            matches!(e, SynthError::InvalidParameter { name: "count", value, .. } if value.to_bits() == (count as f64).to_bits()),
            "{e:?}"
        );
        assert!(
            e.to_string()
                .contains(&format!("at most {}", defaults::SYNTH_MAX_COUNT)),
            "{e}"
        );
    }
}

#[test]
fn damaged_skill_files_are_typed_errors() {
    let demos = [planar("a", 30, 0.0), planar("b", 30, 0.05)];
    let (skill, _) = Skill::learn(&demos, None, &quick()).unwrap();
    let text = skill.to_json_string();
    assert!(matches!(
        Skill::from_json_str(&text[..text.len() / 3]),
        Err(SkillError::Json(_))
    ));
    assert!(matches!(Skill::from_json_str(""), Err(SkillError::Json(_))));
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["format"] = "a-recipe".into();
    let e = Skill::from_json_str(&v.to_string()).unwrap_err();
    assert!(
        matches!(&e, SkillError::Format { found } if found == "a-recipe"),
        "{e:?}"
    );
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["version"] = 99.into();
    let e = Skill::from_json_str(&v.to_string()).unwrap_err();
    assert!(matches!(e, SkillError::Version { found: 99, .. }), "{e:?}");
}

#[test]
fn a_scene_without_any_of_the_skills_objects_is_an_error_in_task_space() {
    let demos = [planar("a", 30, 0.0), planar("b", 30, 0.05)];
    let (skill, _) = Skill::learn(&demos, None, &quick()).unwrap();
    let empty = Scene::from_json_str(r#"{"objects": []}"#).unwrap();
    let e = skill
        .reproduce::<splice_kinematics::SerialChain>(None, &empty, &[], Space::Task)
        .unwrap_err();
    assert!(e.to_string().contains("goal"), "{e}");
}

#[test]
fn a_header_separated_by_semicolons_or_tabs_says_so() {
    for (sep, what) in [(";", "`;`"), ("\t", "tabs")] {
        let text = format!("t{sep}x\n0{sep}1\n1{sep}2\n");
        let e = Demonstration::parse("excel.csv", text.as_bytes(), None).unwrap_err();
        assert!(matches!(e, DemoError::MissingTimeColumn { .. }), "{e:?}");
        let msg = e.to_string();
        assert!(msg.contains(&format!("separated by {what}")), "{msg}");
    }
    // a plain wrong first column gets no hint
    let e = Demonstration::parse("plain.csv", b"q0,t\n0,0\n1,1\n", None).unwrap_err();
    assert!(!e.to_string().contains("separated"), "{e}");
}
