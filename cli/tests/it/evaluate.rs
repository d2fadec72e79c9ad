//! `splice evaluate`: the JSON shape, the report folder (a failure replayed with `splice
//! reproduce`), and bad command lines.

use std::path::Path;

use serde_json::Value;

use crate::common::{scratch, splice};

fn run(args: &[&str]) -> (Option<i32>, String, String) {
    let out = splice().args(args).output().unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn json_has_the_issues_shape() {
    let (code, out, err) = run(&["evaluate", "--scenes", "10", "--seed", "2", "--json"]);
    assert_eq!(code, Some(0), "{err}");
    // No progress bar with --json (and none off a terminal).
    assert!(!err.contains("scenes"), "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["task"], "grasp-and-empty");
    assert_eq!(v["robot"], "katana");
    assert_eq!(v["scenes"], 10);
    assert_eq!(v["feasible"], 9);
    let modes = v["modes"].as_object().unwrap();
    for key in ["gp", "hybrid", "plan_only"] {
        let m = &modes[key];
        for rate in ["success_rate", "collision_rate"] {
            let r = m[rate].as_f64().unwrap();
            assert!((0.0..=1.0).contains(&r), "{key}.{rate} = {r}");
        }
        for count in ["infeasible_reported", "false_success"] {
            assert!(m[count].is_u64(), "{key}.{count}");
        }
        for q in ["median", "p95"] {
            assert!(m["planning_time_s"][q].as_f64().unwrap() >= 0.0);
        }
        assert!(m["causes"].is_object());
    }
    // Every obstacle is on the GP path: GP-only collides in every feasible scene.
    assert_eq!(modes["gp"]["collision_rate"].as_f64(), Some(1.0));
}

#[test]
fn report_writes_the_table_the_figure_and_replayable_failures() {
    let dir = scratch("evaluate-report");
    let report = dir.join("report");
    let (code, out, err) = run(&[
        "evaluate",
        "--scenes",
        "4",
        "--robot",
        "panda",
        "--obstacles",
        "2",
        "--report",
        s(&report),
    ]);
    assert_eq!(code, Some(0), "{err}");
    assert!(
        out.contains("gp") && out.contains("hybrid") && out.contains("plan_only"),
        "{out}"
    );
    let svg = std::fs::read_to_string(report.join("evaluation.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("collision rate"));
    let csv = std::fs::read_to_string(report.join("scenes.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().collect();
    assert!(rows[0].starts_with("scene,seed,label,obstacles"));
    assert_eq!(rows.len(), 1 + 4 * 3, "one row per scene and mode");
    // GP-only fails scene 0 (its obstacles are on its path): the scene is written, and
    // `splice reproduce` replays it from the evaluation's start.
    let scene = report.join("failures/scene-000.json");
    assert!(rows[1].contains("failures/scene-000.json"), "{}", rows[1]);
    // ... and its replay, linked from the same row, holds every mode that made a trajectory,
    // with the contact the independent check found for GP-only.
    assert!(rows[1].contains("failures/scene-000.html"), "{}", rows[1]);
    let html = std::fs::read_to_string(report.join("failures/scene-000.html")).unwrap();
    assert!(html.contains("splice-replay") && html.contains("\"gp\""));
    assert!(html.contains("\"plan_only\""));
    assert!(
        html.contains("\"contacts\":[{\"step\""),
        "no contact marked"
    );
    let summary: Value =
        serde_json::from_str(&std::fs::read_to_string(report.join("evaluation.json")).unwrap())
            .unwrap();
    let start: Vec<String> = summary["start"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap().to_string())
        .collect();
    let traj = dir.join("replay.csv");
    let (code, _, err) = run(&[
        "reproduce",
        s(&report.join("skill.json")),
        "--scene",
        s(&scene),
        "--start",
        &start.join(","),
        "-o",
        s(&traj),
    ]);
    assert_eq!(code, Some(0), "{err}");
    assert!(std::fs::read_to_string(&traj).unwrap().lines().count() > 10);
}

#[test]
fn bad_command_lines_are_refused() {
    for (args, needle) in [
        (&["evaluate", "--obstacles", "4"][..], "--obstacles"),
        (&["evaluate", "--obstacles", "0"], "--obstacles"),
        (&["evaluate", "--scenes", "0"], "--scenes"),
        (&["evaluate", "--threads", "0"], "--threads"),
        (&["evaluate", "--robot", "ur5"], "--robot"),
        (&["evaluate", "--task", "juggle"], "--task"),
        (&["evaluate", "--seed", "x"], "--seed"),
    ] {
        let (code, _, err) = run(args);
        assert_eq!(code, Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}

#[test]
fn an_unwritable_report_folder_is_an_error() {
    let dir = scratch("evaluate-unwritable");
    let file = dir.join("a-file");
    std::fs::write(&file, "not a folder").unwrap();
    let (code, _, err) = run(&["evaluate", "--scenes", "1", "--report", s(&file)]);
    assert_eq!(code, Some(1), "{err}");
    // refused before the evaluation runs (bad_input::evaluate times it)
    assert!(
        err.contains("--report") && err.contains("not a folder"),
        "{err}"
    );
}
