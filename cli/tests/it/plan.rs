//! `splice plan`.

use std::process::Command;

fn problem(name: &str) -> String {
    format!(
        "{}/../rrt/tests/problems/{name}.json",
        env!("CARGO_MANIFEST_DIR")
    )
}

fn splice(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_splice"))
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn json_output_has_the_promised_fields() {
    let file = problem("cspace_2d_cluttered");
    let out = splice(&["plan", &file, "--seed", "3", "--json", "--simplify"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["solved"], true);
    assert!(v["time_s"].as_f64().unwrap() > 0.0);
    let path = v["path"].as_array().unwrap();
    assert!(path.len() >= 2);
    assert_eq!(path[0], serde_json::json!([-0.9, -0.9]));
    assert_eq!(path[path.len() - 1], serde_json::json!([0.9, 0.9]));
    for key in [
        "iterations",
        "start_tree_size",
        "goal_tree_size",
        "state_checks",
        "motion_checks",
    ] {
        assert!(v["stats"][key].as_u64().unwrap() > 0, "{key}");
    }
    assert!(
        v["simplify"]["length_after"].as_f64().unwrap()
            <= v["simplify"]["length_before"].as_f64().unwrap()
    );
}

#[test]
fn same_seed_same_path_different_seed_other_path() {
    let file = problem("cspace_6d_cluttered");
    let path = |seed: &str| {
        let out = splice(&["plan", &file, "--seed", seed, "--json"]);
        assert!(out.status.success());
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        v["path"].clone()
    };
    assert_eq!(path("7"), path("7"));
    assert_ne!(path("7"), path("8"));
}

#[test]
fn human_output_says_solved() {
    let out = splice(&["plan", &problem("cspace_2d_open")]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("solved         yes"), "{text}");
    assert!(text.contains("checks"), "{text}");
}

#[test]
fn robot_problems_are_planned_with_the_builtin_robot() {
    let out = splice(&[
        "plan",
        &problem("robot_panda_sphere_cage"),
        "--seed",
        "2",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["solved"], true);
    let path = v["path"].as_array().unwrap();
    assert_eq!(path[0].as_array().unwrap().len(), 7);
    assert_eq!(path[0][3], serde_json::json!(-2.356)); // the start, exactly
}

#[test]
fn robot_start_in_collision_names_link_and_obstacle() {
    let text = std::fs::read_to_string(problem("robot_panda_sphere_cage")).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["start"] = serde_json::json!([0.0, 1.0, 0.0, -1.2, 0.0, 2.0, 0.785]);
    let dir = crate::common::scratch("plan-bad-start");
    let file = dir.join("bad_start.json");
    std::fs::write(&file, v.to_string()).unwrap();
    let out = splice(&["plan", file.to_str().unwrap()]);
    assert!(!out.status.success());
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(err.contains("start configuration is in collision"), "{err}");
    assert!(err.contains("touches obstacle `sphere"), "{err}");
    assert!(out.stdout.is_empty());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_input_names_what_is_wrong() {
    let out = splice(&["plan", "/nonexistent/problem.json"]);
    assert!(!out.status.success());
    assert!(
        String::from_utf8(out.stderr)
            .unwrap()
            .contains("cannot read")
    );

    let text = std::fs::read_to_string(problem("cspace_2d_open")).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["goal"] = serde_json::json!([0.0, 0.1]);
    let tmp =
        std::env::temp_dir().join(format!("splice_plan_bad_goal_{}.json", std::process::id()));
    std::fs::write(&tmp, v.to_string()).unwrap();
    let out = splice(&["plan", tmp.to_str().unwrap()]);
    let _ = std::fs::remove_file(&tmp);
    assert!(!out.status.success());
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.contains("goal state is invalid") && err.contains("obstacle 0"),
        "{err}"
    );

    let out = splice(&["plan", &problem("cspace_2d_open"), "--time-limit", "-1"]);
    assert!(!out.status.success());
}

#[test]
fn motion_rule_and_threads_are_reported_and_change_the_planner() {
    let file = problem("cspace_2d_narrow");
    let json = |extra: &[&str]| {
        let mut args = vec!["plan", file.as_str(), "--seed", "4", "--json"];
        args.extend_from_slice(extra);
        let out = splice(&args);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        serde_json::from_slice::<serde_json::Value>(&out.stdout).unwrap()
    };
    let default = json(&[]);
    assert_eq!(default["motion"], "exact");
    assert_eq!(default["threads"], 2);
    let single_discrete = json(&["--motion", "discrete", "--threads", "1"]);
    assert_eq!(single_discrete["motion"], "discrete");
    assert_eq!(single_discrete["threads"], 1);
    assert_eq!(single_discrete["solved"], true);
    // The same settings give the same path; the parallel planner is deterministic too.
    assert_eq!(json(&[])["path"], default["path"]);
    assert_eq!(
        json(&["--motion", "discrete", "--threads", "1"])["path"],
        single_discrete["path"]
    );
}

#[test]
fn exact_motion_is_refused_for_robot_problems() {
    let out = splice(&[
        "plan",
        &problem("robot_panda_sphere_cage"),
        "--motion",
        "exact",
    ]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--motion exact"), "{err}");
}
