//! `splice plan` on bad input.

use serde_json::Value;

use super::{dir, fails, file, refused, s, says};

fn problem(name: &str) -> String {
    format!(
        "{}/../rrt/tests/problems/{name}.json",
        env!("CARGO_MANIFEST_DIR")
    )
}

/// `cspace_2d_open` with `edit` applied, written to `dir/name`.
fn edited(d: &std::path::Path, name: &str, edit: impl FnOnce(&mut Value)) -> String {
    let mut v: Value =
        serde_json::from_str(&std::fs::read_to_string(problem("cspace_2d_open")).unwrap()).unwrap();
    edit(&mut v);
    s(&file(d, name, &v.to_string())).to_owned()
}

#[test]
fn a_missing_problem_file_is_named() {
    let line = fails(&["plan", "no/such/problem.json"]);
    says(&line, &["no/such/problem.json", "No such file"]);
}

#[test]
fn malformed_json_gives_the_line_and_column() {
    let d = dir("plan-json");
    let p = file(
        &d,
        "truncated.json",
        "{\n  \"format\": \"rrtc-bench-problem\",\n  \"dim",
    );
    let line = fails(&["plan", s(&p)]);
    says(&line, &["truncated.json", "line 3"]);
}

#[test]
fn a_field_of_the_wrong_type_is_named() {
    let d = dir("plan-field");
    let p = edited(&d, "dimension.json", |v| v["dimension"] = "two".into());
    says(
        &fails(&["plan", &p]),
        &["dimension.json", "invalid type", "line 1"],
    );
}

#[test]
fn a_start_of_the_wrong_dimension_is_named() {
    let d = dir("plan-start");
    let p = edited(&d, "start.json", |v| {
        v["start"] = serde_json::json!([0.1, 0.2, 0.3])
    });
    says(&fails(&["plan", &p]), &["start.json", "start", "3", "2"]);
}

#[test]
fn a_start_outside_the_bounds_is_named() {
    let d = dir("plan-bounds");
    let p = edited(&d, "outside.json", |v| {
        v["start"] = serde_json::json!([-1.5, -0.8])
    });
    says(&fails(&["plan", &p]), &["outside.json", "start"]);
}

#[test]
fn a_negative_radius_is_named() {
    let d = dir("plan-radius");
    let p = edited(&d, "radius.json", |v| {
        v["obstacles"][1]["radius"] = (-0.3).into()
    });
    says(
        &fails(&["plan", &p]),
        &["radius.json", "obstacle 1", "radius"],
    );
}

#[test]
fn an_unknown_robot_in_a_robot_problem_is_named() {
    let d = dir("plan-robot");
    let mut v: Value =
        serde_json::from_str(&std::fs::read_to_string(problem("robot_panda_sphere_cage")).unwrap())
            .unwrap();
    // the body comes from a URDF named in `robot.model`, else from `robot.name`
    v["robot"]["model"] = "a robot of our own".into();
    v["robot"]["name"] = "kuka".into();
    let p = file(&d, "kuka.json", &v.to_string());
    says(
        &fails(&["plan", s(&p)]),
        &["kuka.json", "unknown robot `kuka`"],
    );
    // a URDF named in the model that is not there
    v["robot"]["model"] = "see arms/missing.urdf".into();
    let p = file(&d, "missing_urdf.json", &v.to_string());
    says(
        &fails(&["plan", s(&p)]),
        &["missing_urdf.json", "arms/missing.urdf"],
    );
}

#[test]
fn out_of_range_arguments_are_refused() {
    let p = problem("cspace_2d_open");
    // a negative number reaches the program's own check (not clap's "unexpected argument")
    says(
        &fails(&["plan", &p, "--time-limit", "-1"]),
        &["--time-limit must be a positive number of seconds, got -1"],
    );
    says(
        &fails(&["plan", &p, "--threads", "65"]),
        &["--threads must be at most 64"],
    );
    says(
        &refused(&["plan", &p, "--seed", "abc"]),
        &["invalid value 'abc' for '--seed <SEED>'"],
    );
    says(
        &refused(&["plan", &p, "--motion", "sideways"]),
        &[
            "invalid value 'sideways' for '--motion <MOTION>'",
            "possible values",
        ],
    );
}

#[test]
fn a_file_that_is_not_utf8_or_is_a_folder_is_named() {
    let d = dir("plan-bytes");
    let p = d.join("latin1.json");
    std::fs::write(&p, b"\xff\xfe{}").unwrap();
    says(
        &fails(&["plan", s(&p)]),
        &["cannot read", "latin1.json", "did not contain valid UTF-8"],
    );
    says(&fails(&["plan", s(&d)]), &["cannot read", "Is a directory"]);
}
