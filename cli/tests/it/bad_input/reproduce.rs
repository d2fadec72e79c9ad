//! `splice reproduce` on bad input: the skill file, the scene file, the robot, the start; the
//! trajectory file is never written on failure, and an existing one survives.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use super::{absent, existing_output, fails, file, refused, s, says, skill_and_scene, survives};
use crate::common;

/// One skill and scene for every test of this file (learning takes a second or two).
fn fixture() -> &'static (PathBuf, PathBuf) {
    static FIXTURE: OnceLock<(PathBuf, PathBuf)> = OnceLock::new();
    FIXTURE.get_or_init(|| skill_and_scene(&common::scratch("bad-reproduce-fixture")))
}

/// A scratch folder of its own for one test (the fixture's folder is shared).
fn own(name: &str) -> PathBuf {
    super::dir(&format!("reproduce-{name}"))
}

/// Runs a failing `splice reproduce SKILL --scene SCENE -o OUT extra…` and returns its line.
fn reproduce_fails(skill: &Path, scene: &Path, out: &Path, extra: &[&str]) -> String {
    let mut args = vec!["reproduce", s(skill), "--scene", s(scene), "-o", s(out)];
    args.extend_from_slice(extra);
    fails(&args)
}

#[test]
fn missing_files_are_named_and_the_trajectory_survives() {
    let (skill, scene) = fixture();
    let d = own("missing");
    let out = existing_output(&d, "traj.csv");
    says(
        &reproduce_fails(Path::new("no/such/skill.json"), scene, &out, &[]),
        &["no/such/skill.json", "No such file"],
    );
    says(
        &reproduce_fails(skill, Path::new("no/such/scene.json"), &out, &[]),
        &["no/such/scene.json", "No such file"],
    );
    survives(&out);
}

#[test]
fn malformed_skills_are_named_with_the_position_or_field() {
    let (skill, scene) = fixture();
    let d = own("skill");
    let out = d.join("traj.csv");
    let text = std::fs::read_to_string(skill).unwrap();
    let truncated = file(&d, "truncated.json", &text[..text.len() / 2]);
    let line = reproduce_fails(&truncated, scene, &out, &[]);
    says(
        &line,
        &["skill", "truncated.json", "EOF while parsing", "line"],
    );
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["format"] = "not-a-skill".into();
    let tag = file(&d, "tag.json", &v.to_string());
    says(
        &reproduce_fails(&tag, scene, &out, &[]),
        &["tag.json", "not-a-skill"],
    );
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["version"] = 99.into();
    let version = file(&d, "version.json", &v.to_string());
    says(
        &reproduce_fails(&version, scene, &out, &[]),
        &["version.json", "99"],
    );
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["steps"] = 31.into();
    let steps = file(&d, "steps.json", &v.to_string());
    says(
        &reproduce_fails(&steps, scene, &out, &[]),
        &["steps.json", "31"],
    );
    absent(&out);
}

#[test]
fn malformed_scenes_are_named_with_the_object_or_field() {
    let (skill, _) = fixture();
    let d = own("scene");
    let out = existing_output(&d, "traj.csv");
    let cases: [(&str, &str, &[&str]); 5] = [
        (
            "syntax.json",
            r#"{"objects": [{"name": "cup""#,
            &["syntax.json", "scene JSON", "EOF"],
        ),
        (
            "unknown.json",
            r#"{"objects": [], "obstacle": []}"#,
            &["unknown.json", "unknown field `obstacle`"],
        ),
        (
            "negative.json",
            r#"{"objects": [{"name": "cup", "position": [0.48, 0.18, 0.0]},
                            {"name": "trash", "position": [0.48, -0.18, 0.0]}],
                "obstacles": [{"name": "crate", "shape": {"box": {"half_extents": [0.1, -0.1, 0.1]}},
                               "position": [0.3, 0.0, 0.1]}]}"#,
            &["negative.json", "obstacle `crate`: shape"],
        ),
        (
            "duplicate.json",
            r#"{"objects": [{"name": "cup", "position": [0.48, 0.18, 0.0]},
                            {"name": "cup", "position": [0.48, -0.18, 0.0]}]}"#,
            &["duplicate.json", "two objects are named `cup`"],
        ),
        (
            "nan.json",
            r#"{"objects": [{"name": "cup", "position": [0.48, 0.18]}], "table_height": 1e999}"#,
            &["nan.json"],
        ),
    ];
    for (name, text, parts) in cases {
        let scene = file(&d, name, text);
        says(&reproduce_fails(skill, &scene, &out, &[]), parts);
    }
    survives(&out);
}

#[test]
fn a_wrong_robot_is_named() {
    let (skill, scene) = fixture();
    let d = own("robot");
    let out = existing_output(&d, "traj.csv");
    says(
        &reproduce_fails(skill, scene, &out, &["--robot", "kuka"]),
        &["--robot kuka", "not a built-in robot"],
    );
    says(
        &reproduce_fails(skill, scene, &out, &["--robot", "panda"]),
        &["robot `katana` with 5 joints got a chain with 7 joints"],
    );
    survives(&out);
}

#[test]
fn bad_starts_name_the_value_or_joint() {
    let (skill, scene) = fixture();
    let d = own("start");
    let out = existing_output(&d, "traj.csv");
    says(
        &reproduce_fails(skill, scene, &out, &["--start", "0,1.6,x,0.4,0"]),
        &["--start: value 2 (`x`) is not a number"],
    );
    says(
        &reproduce_fails(skill, scene, &out, &["--start", "0,1.6"]),
        &["start", "5", "2"],
    );
    says(
        &reproduce_fails(skill, scene, &out, &["--start", "0,1.6,NaN,0.4,0"]),
        &["start", "not finite"],
    );
    survives(&out);
}

#[test]
fn out_of_range_arguments_are_refused_and_a_bad_report_folder_writes_nothing() {
    let (skill, scene) = fixture();
    let d = own("range");
    let out = existing_output(&d, "traj.csv");
    says(
        &refused(&[
            "reproduce",
            s(skill),
            "--scene",
            s(scene),
            "-o",
            s(&out),
            "--space",
            "both-ish",
        ]),
        &[
            "invalid value 'both-ish' for '--space <SPACE>'",
            "possible values: joint, task, both",
        ],
    );
    let report = existing_output(&d, "report-is-a-file");
    says(
        &reproduce_fails(skill, scene, &out, &["--report", s(&report)]),
        &["--report", "report-is-a-file", "not a folder"],
    );
    survives(&out);
    survives(&report);
}

#[test]
fn an_object_out_of_reach_is_an_error_in_both_modes_not_a_trajectory() {
    let (skill, _) = fixture();
    let d = own("reach");
    let out = existing_output(&d, "traj.csv");
    let far = file(
        &d,
        "far.json",
        r#"{"objects": [{"name": "cup", "position": [5.0, 5.0, 0.0]},
                        {"name": "trash", "position": [0.48, -0.18, 0.0]}]}"#,
    );
    // before: exit 0 with a trajectory (GP: 184 clamps; hybrid: "cup attached" 5 m away)
    for mode in ["gp", "hybrid"] {
        says(
            &reproduce_fails(skill, &far, &out, &["--mode", mode]),
            &[
                "out of reach in",
                "far.json",
                "the `cup` frame needs the hand at",
                "m short",
                "no trajectory written",
            ],
        );
        survives(&out);
    }
}
