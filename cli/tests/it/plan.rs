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
    // The default race is by iteration count (--first-to-connect's winner is a matter of
    // timing; --threads 1 never races).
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
}

#[test]
fn bad_time_limits_are_refused_by_the_program_itself() {
    // `--time-limit=-1` (with `=`): clap would refuse `--time-limit -1` as an unknown flag
    // before the program's own check runs.
    for bad in ["--time-limit=-1", "--time-limit=0", "--time-limit=nan"] {
        let out = splice(&["plan", &problem("cspace_2d_open"), bad]);
        assert_eq!(out.status.code(), Some(1), "{bad}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains("--time-limit must be a positive number of seconds"),
            "{bad}: {err}"
        );
        assert!(out.stdout.is_empty(), "{bad}");
    }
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
    assert_eq!(default["deterministic"], true);
    assert_eq!(json(&["--first-to-connect"])["deterministic"], false);
    // The same settings give the same path: one worker, or the race by iteration count.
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

/// The exit status of a plan that found no solution within its budget (`splice plan --help`).
const EXIT_UNSOLVED: i32 = 3;

/// The budget every time-limit test gives, and the margin `splice_rrt::defaults::
/// TIME_LIMIT_MARGIN` documents (0.3 s, generous for a loaded 2-core machine; this includes the
/// process start and reading the file). The old code ran for more than 20 s on these inputs.
const LIMIT_S: f64 = 0.2;
const MARGIN_S: f64 = 0.3;

/// A copy of problem `name` with `edit` applied, in a scratch folder (removed by the caller).
fn edited(name: &str, tag: &str, edit: impl FnOnce(&mut serde_json::Value)) -> std::path::PathBuf {
    let text = std::fs::read_to_string(problem(name)).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    edit(&mut v);
    let dir = crate::common::scratch(tag);
    let file = dir.join(format!("{name}.json"));
    std::fs::write(&file, v.to_string()).unwrap();
    file
}

/// Runs `splice plan FILE --json --time-limit LIMIT_S EXTRA...` and returns the output and the
/// wall-clock time of the whole process.
fn timed_plan(file: &std::path::Path, extra: &[&str]) -> (std::process::Output, f64) {
    let limit = LIMIT_S.to_string();
    let mut args = vec![
        "plan",
        file.to_str().unwrap(),
        "--json",
        "--time-limit",
        &limit,
    ];
    args.extend_from_slice(extra);
    let t = std::time::Instant::now();
    let out = splice(&args);
    (out, t.elapsed().as_secs_f64())
}

fn assert_unsolved_within_budget(out: &std::process::Output, secs: f64, what: &str) {
    assert!(
        secs < LIMIT_S + MARGIN_S,
        "{what}: took {secs:.3} s on a {LIMIT_S} s limit"
    );
    assert_eq!(
        out.status.code(),
        Some(EXIT_UNSOLVED),
        "{what}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    // No motion check of these problems can finish within the limit: no success.
    assert_eq!(v["solved"], false, "{what}");
    assert!(v.get("length").is_none(), "{what}: {v}");
}

#[test]
fn time_limit_holds_on_the_panda_cage_at_resolution_1e_9() {
    // Each motion check has ~10^8 states at this resolution: one check alone took minutes.
    let file = edited("robot_panda_sphere_cage", "plan-panda-1e-9", |v| {
        v["resolution"] = serde_json::json!(1e-9);
        v["max_step"] = serde_json::Value::Null;
    });
    for threads in ["1", "2"] {
        let (out, secs) = timed_plan(&file, &["--threads", threads]);
        assert_unsolved_within_budget(&out, secs, &format!("panda, {threads} thread(s)"));
    }
    let (out, secs) = timed_plan(&file, &["--simplify"]);
    assert_unsolved_within_budget(&out, secs, "panda, --simplify");
    std::fs::remove_dir_all(file.parent().unwrap()).unwrap();
}

#[test]
fn time_limit_holds_on_a_cspace_problem_at_resolution_1e_12_discrete() {
    let file = edited("cspace_7d_open", "plan-cspace-1e-12", |v| {
        v["resolution"] = serde_json::json!(1e-12);
        v["max_step"] = serde_json::Value::Null;
    });
    for threads in ["1", "2", "64"] {
        let (out, secs) = timed_plan(&file, &["--motion", "discrete", "--threads", threads]);
        assert_unsolved_within_budget(&out, secs, &format!("cspace 1e-12, {threads} thread(s)"));
    }
    std::fs::remove_dir_all(file.parent().unwrap()).unwrap();
}

#[test]
fn thread_counts_above_the_maximum_are_refused() {
    // Refused before any worker starts: an input error with no plan on stdout.
    let out = splice(&["plan", &problem("cspace_2d_open"), "--threads", "100000"]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--threads") && err.contains("at most 64"),
        "{err}"
    );
    assert!(out.stdout.is_empty());
}

#[test]
fn start_equal_to_goal_is_the_trivial_path() {
    for name in ["cspace_2d_cluttered", "robot_panda_sphere_cage"] {
        let file = edited(name, &format!("plan-start-goal-{name}"), |v| {
            v["goal"] = v["start"].clone();
        });
        for threads in ["1", "2"] {
            let out = splice(&[
                "plan",
                file.to_str().unwrap(),
                "--json",
                "--threads",
                threads,
            ]);
            assert!(
                out.status.success(),
                "{name}: {}",
                String::from_utf8_lossy(&out.stderr)
            );
            let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
            let start = v["path"][0].clone();
            assert_eq!(v["solved"], true, "{name}");
            assert_eq!(v["path"], serde_json::json!([start]), "{name}: no detour");
            // Exactly 0, and not -0.0 (the sum of no edges).
            assert_eq!(v["length"].to_string(), "0.0", "{name}");
            assert_eq!(v["stats"]["iterations"], 0, "{name}");
        }
        std::fs::remove_dir_all(file.parent().unwrap()).unwrap();
    }
}

#[test]
fn an_unsolved_plan_has_its_own_exit_status_and_no_length() {
    let file = edited("cspace_2d_open", "plan-unsolved", |v| {
        v["resolution"] = serde_json::json!(1e-12);
    });
    let limit = LIMIT_S.to_string();
    let args = [
        "plan",
        file.to_str().unwrap(),
        "--motion",
        "discrete",
        "--time-limit",
        &limit,
    ];
    let out = splice(&args);
    assert_eq!(out.status.code(), Some(EXIT_UNSOLVED));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("solved         not solved"), "{text}");
    assert!(!text.contains("length"), "{text}");
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("no solution within"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut json_args = args.to_vec();
    json_args.push("--json");
    let out = splice(&json_args);
    assert_eq!(out.status.code(), Some(EXIT_UNSOLVED));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["solved"], false);
    assert!(v.get("length").is_none(), "{v}");
    assert!(v.get("path").is_none(), "{v}");
    assert_eq!(v["approximate_path"][0], serde_json::json!([-0.8, -0.8]));
    std::fs::remove_dir_all(file.parent().unwrap()).unwrap();
}

#[test]
fn a_byte_order_mark_is_skipped() {
    let text = std::fs::read_to_string(problem("cspace_2d_open")).unwrap();
    let dir = crate::common::scratch("plan-bom");
    let file = dir.join("bom.json");
    std::fs::write(&file, format!("\u{feff}{text}")).unwrap();
    let out = splice(&["plan", file.to_str().unwrap(), "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn huge_bounds_are_reported_as_bounds() {
    let file = edited("cspace_2d_open", "plan-huge-bounds", |v| {
        v["bounds"] = serde_json::json!({"lower": [-1e300, -1e300], "upper": [1e300, 1e300]});
        v["extent"] = serde_json::Value::Null;
        v["max_step"] = serde_json::Value::Null;
    });
    let out = splice(&["plan", file.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("bounds") && err.contains("extent"), "{err}");
    assert!(!err.contains("max_step"), "{err}");
    std::fs::remove_dir_all(file.parent().unwrap()).unwrap();
}

#[test]
fn robot_dof_must_agree_with_the_dimension() {
    let file = edited("robot_panda_sphere_cage", "plan-dof", |v| {
        v["robot"]["dof"] = serde_json::json!(6);
    });
    let out = splice(&["plan", file.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("robot.dof") && err.contains('6'), "{err}");
    std::fs::remove_dir_all(file.parent().unwrap()).unwrap();
}

#[test]
fn a_urdf_named_beside_the_problem_is_found_from_any_working_directory() {
    // A body with no collision shapes and wide limits: the cage's start and goal are valid for
    // it, so the plan succeeds only if this body (not the Panda) was loaded.
    let file = edited("robot_panda_sphere_cage", "plan-urdf-beside", |v| {
        v["robot"]["model"] = "seven.urdf".into();
        v["robot"]["n_spheres"] = serde_json::Value::Null;
        v["robot"]["lower"] = serde_json::json!([]);
        v["robot"]["upper"] = serde_json::json!([]);
    });
    let dir = file.parent().unwrap();
    let mut urdf = String::from(r#"<robot name="seven"><link name="l0"/>"#);
    for i in 1..=7 {
        urdf += &format!(
            r#"<link name="l{i}"/><joint name="j{i}" type="revolute"><parent link="l{}"/>
               <child link="l{i}"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>
               <limit lower="-4" upper="4"/></joint>"#,
            i - 1
        );
    }
    std::fs::write(dir.join("seven.urdf"), urdf + "</robot>").unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_splice"))
        .current_dir(std::env::temp_dir())
        .args(["plan", file.to_str().unwrap(), "--json"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["solved"], true, "{v}");
    std::fs::remove_dir_all(dir).unwrap();
}

/// The issue's acceptance for `splice plan` itself: a robot path, simplified or not, is valid
/// under the file's body (the scalar checker) re-checked state by state at 10× the file's
/// resolution. About 1 run in 200 of the MBM files needs a second plan at the finer resolution;
/// at a coarse resolution (0.05 of the extent) nearly every first path clips an obstacle
/// between its checked states, so that branch is taken on every seed here.
#[test]
fn robot_paths_are_certified_at_ten_times_the_resolution() {
    use splice_hybrid::arm::{Checking, robot_problem_checked};
    use splice_rrt::{Path, ProblemFile, StateSpace};
    let dir = format!(
        "{}/../hybrid/tests/problems/mbm",
        env!("CARGO_MANIFEST_DIR")
    );
    let scratch = crate::common::scratch("plan-certified");
    let coarse = |name: &str| {
        let text = std::fs::read_to_string(format!("{dir}/{name}.json")).unwrap();
        let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
        v["resolution"] = serde_json::json!(0.05);
        let file = scratch.join(format!("{name}_coarse.json"));
        std::fs::write(&file, v.to_string()).unwrap();
        file.to_str().unwrap().to_owned()
    };
    let cases = [
        (coarse("mbm_bookshelf_thin_panda_0075"), "1", Some(true)),
        (coarse("mbm_bookshelf_thin_panda_0075"), "2", Some(true)),
        (format!("{dir}/mbm_cage_panda_0019.json"), "1", None),
        (format!("{dir}/mbm_table_pick_panda_0011.json"), "2", None),
    ];
    for (file, seed, refined) in &cases {
        let f = ProblemFile::from_json_str(&std::fs::read_to_string(file).unwrap()).unwrap();
        let reference = robot_problem_checked(&f, None, Checking::Scalar).unwrap();
        let fine = f.resolution * f.space().unwrap().maximum_extent() / 10.0;
        for simplify in [false, true] {
            let mut args = vec!["plan", file, "--seed", seed, "--json", "--time-limit", "5"];
            if simplify {
                args.push("--simplify");
            }
            let out = splice(&args);
            assert!(
                out.status.success(),
                "{}",
                String::from_utf8_lossy(&out.stderr)
            );
            let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
            assert_eq!(v["certified"]["factor"], 10, "{file}");
            assert_eq!(v["certified"]["valid"], true, "{file}");
            if let Some(r) = refined {
                assert_eq!(v["certified"]["refined"], *r, "{file} seed {seed}");
            }
            let states: Vec<Vec<f64>> = serde_json::from_value(v["path"].clone()).unwrap();
            let path = Path::from_states(7, states.iter().map(Vec::as_slice));
            if let Err(e) = path.check_at_resolution(&reference, fine) {
                panic!("{file} seed {seed} simplify {simplify}: {e:?}");
            }
        }
    }
    std::fs::remove_dir_all(&scratch).unwrap();
}
