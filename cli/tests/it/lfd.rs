//! `splice demos`, `splice learn`, `splice reproduce`.

use std::path::{Path, PathBuf};

use crate::common::{scratch, splice};

fn run(args: &[&str]) -> (bool, String, String) {
    let out = splice().args(args).output().unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A scene with the grasp-and-empty objects near their nominal places, optionally with a BOM.
fn write_scene(dir: &Path, bom: bool) -> PathBuf {
    let path = dir.join(if bom { "scene_bom.json" } else { "scene.json" });
    let body = r#"{"objects": [{"name": "cup", "position": [0.47, 0.19, 0.0]},
        {"name": "trash", "position": [0.49, -0.17, 0.0]}]}"#;
    let text = if bom {
        format!("\u{feff}{body}")
    } else {
        body.to_owned()
    };
    std::fs::write(&path, text).unwrap();
    path
}

/// `splice demos` (3, Katana) then `splice learn` (T = 30, homoscedastic) in `dir`.
fn demos_and_skill(dir: &Path) -> PathBuf {
    let demos = dir.join("demos");
    let (ok, out, err) = run(&[
        "demos",
        "--task",
        "grasp-and-empty",
        "--count",
        "3",
        "--seed",
        "5",
        "--out",
        s(&demos),
    ]);
    assert!(ok, "{err}");
    assert!(out.contains("3 demonstrations"), "{out}");
    for i in 1..=3 {
        assert!(demos.join(format!("demo{i}.csv")).is_file());
        assert!(demos.join(format!("demo{i}.objects.json")).is_file());
    }
    assert!(!demos.join("demo4.csv").exists());
    let skill = dir.join("skill.json");
    let d: Vec<String> = (1..=3)
        .map(|i| demos.join(format!("demo{i}.csv")).display().to_string())
        .collect();
    let mut args = vec!["learn"];
    args.extend(d.iter().map(String::as_str));
    args.extend([
        "--robot",
        "katana",
        "-T",
        "30",
        "--homoscedastic",
        "-o",
        s(&skill),
        "--json",
    ]);
    let (ok, out, err) = run(&args);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["steps"], 30);
    assert_eq!(v["frames"], serde_json::json!(["joint", "cup", "trash"]));
    assert_eq!(v["channels"].as_array().unwrap().len(), 5 + 3 + 3);
    assert!(v["fit_time_s"].as_f64().unwrap() > 0.0);
    assert_eq!(v["variance"].as_array().unwrap().len(), 2);
    assert!(skill.is_file());
    skill
}

#[test]
fn demos_learn_reproduce_end_to_end() {
    let dir = scratch("lfd-e2e");
    let skill = demos_and_skill(&dir);
    let scene = write_scene(&dir, false);
    let traj = dir.join("traj.csv");
    let (ok, out, err) = run(&[
        "reproduce",
        s(&skill),
        "--scene",
        s(&scene),
        "--mode",
        "gp",
        "-o",
        s(&traj),
        "--json",
    ]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["steps"], 30);
    assert_eq!(v["skipped"], serde_json::json!([]));
    assert_eq!(v["end_position"].as_array().unwrap().len(), 3);
    let text = std::fs::read_to_string(&traj).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "t,q0,q1,q2,q3,q4,var_q0,var_q1,var_q2,var_q3,var_q4,source"
    );
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 30);
    let mut last_t = f64::NEG_INFINITY;
    for row in &rows {
        let cells: Vec<&str> = row.split(',').collect();
        assert_eq!(cells.len(), 12, "{row}");
        assert_eq!(cells[11], "gp");
        let t: f64 = cells[0].parse().unwrap();
        assert!(t > last_t);
        last_t = t;
        for c in &cells[6..11] {
            assert!(c.parse::<f64>().unwrap() >= 0.0, "variance {c}");
        }
    }
    // The end effector ends near the trash (0.49, -0.17): within 5 cm in the plane.
    let end = v["end_position"].as_array().unwrap();
    let (x, y) = (end[0].as_f64().unwrap(), end[1].as_f64().unwrap());
    assert!(
        ((x - 0.49).powi(2) + (y + 0.17).powi(2)).sqrt() < 0.05,
        "{end:?}"
    );

    // An object the scene lacks is skipped and reported.
    let cup_only = dir.join("cup_only.json");
    std::fs::write(
        &cup_only,
        r#"{"objects": [{"name": "cup", "position": [0.47, 0.19, 0.0]}]}"#,
    )
    .unwrap();
    let (ok, out, err) = run(&[
        "reproduce",
        s(&skill),
        "--scene",
        s(&cup_only),
        "-o",
        s(&dir.join("traj2.csv")),
    ]);
    assert!(ok, "{err}");
    assert!(out.contains("skipped   trash"), "{out}");

    // A BOM in the scene file is accepted and gives the same trajectory.
    let bom = write_scene(&dir, true);
    let traj_bom = dir.join("traj_bom.csv");
    let (ok, _, err) = run(&[
        "reproduce",
        s(&skill),
        "--scene",
        s(&bom),
        "-o",
        s(&traj_bom),
    ]);
    assert!(ok, "{err}");
    assert_eq!(std::fs::read_to_string(&traj_bom).unwrap(), text);

    // Errors write nothing, and an existing output stays as it was.
    let keep = dir.join("keep.csv");
    std::fs::write(&keep, "untouched").unwrap();
    let (ok, _, err) = run(&[
        "reproduce",
        s(&skill),
        "--scene",
        s(&scene),
        "--start",
        "0,0",
        "-o",
        s(&keep),
    ]);
    assert!(!ok);
    assert!(!err.is_empty());
    assert_eq!(std::fs::read_to_string(&keep).unwrap(), "untouched");

    let bad_scene = dir.join("bad_scene.json");
    std::fs::write(&bad_scene, "{\"objects\": [{\"name\": \"cup\"").unwrap();
    let (ok, _, err) = run(&[
        "reproduce",
        s(&skill),
        "--scene",
        s(&bad_scene),
        "-o",
        s(&keep),
    ]);
    assert!(!ok);
    assert!(err.contains("bad_scene.json"), "{err}");
    assert_eq!(std::fs::read_to_string(&keep).unwrap(), "untouched");

    // A wrong start (3 values for the Katana's 5 joints) fails, output untouched.
    let (ok, _, err) = run(&[
        "reproduce",
        s(&skill),
        "--scene",
        s(&scene),
        "--start",
        "0,1,2",
        "-o",
        s(&keep),
    ]);
    assert!(!ok, "a 3-value start on a 5-joint robot");
    assert!(!err.is_empty());
    assert_eq!(std::fs::read_to_string(&keep).unwrap(), "untouched");
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains(".tmp-"))
        .collect();
    assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn learn_errors_name_the_file_and_write_nothing() {
    let dir = scratch("lfd-learn-errors");
    let good = dir.join("good.csv");
    std::fs::write(&good, "t,x\n0,0\n1,1\n2,2\n").unwrap();
    std::fs::write(
        dir.join("good.objects.json"),
        r#"{"objects": [{"name": "cup", "position": [0.4, 0.1, 0.0]}]}"#,
    )
    .unwrap();
    let bad = dir.join("bad.csv");
    std::fs::write(&bad, "t,x\n0,0\n1,oops\n").unwrap();
    std::fs::write(
        dir.join("bad.objects.json"),
        r#"{"objects": [{"name": "cup", "position": [0.4, 0.1, 0.0]}]}"#,
    )
    .unwrap();
    let out = dir.join("skill.json");
    std::fs::write(&out, "untouched").unwrap();
    let missing = dir.join("missing.csv");
    for (file, what) in [(&missing, "missing.csv"), (&bad, "bad.csv")] {
        let (ok, stdout, err) = run(&[
            "learn",
            s(&good),
            s(file),
            "--robot",
            "none",
            "-T",
            "5",
            "--homoscedastic",
            "-o",
            s(&out),
        ]);
        assert!(!ok, "{what}");
        assert!(stdout.is_empty());
        assert!(err.contains(what), "stderr `{err}` does not name {what}");
        assert_eq!(std::fs::read_to_string(&out).unwrap(), "untouched");
    }
    // An unknown robot is named.
    let (ok, _, err) = run(&["learn", s(&good), "--robot", "ur5", "-o", s(&out)]);
    assert!(!ok);
    assert!(err.contains("ur5"), "{err}");
    // A robot whose joint count does not match the channels.
    let (ok, _, err) = run(&[
        "learn",
        s(&good),
        "--robot",
        "katana",
        "-T",
        "5",
        "--homoscedastic",
        "-o",
        s(&out),
    ]);
    assert!(!ok);
    assert!(err.contains("good.csv"), "{err}");
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "untouched");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn robot_free_skill_learns_and_reproduces() {
    let dir = scratch("lfd-free");
    let mut paths = Vec::new();
    for (i, off) in [0.0, 0.1, -0.05].iter().enumerate() {
        let p = dir.join(format!("d{i}.csv"));
        let mut text = String::from("t,x,y\n");
        for k in 0..20 {
            let t = k as f64 / 19.0;
            text.push_str(&format!("{t},{},{}\n", t + off, t * t));
        }
        std::fs::write(&p, text).unwrap();
        std::fs::write(
            dir.join(format!("d{i}.objects.json")),
            format!(
                r#"{{"objects": [{{"name": "goal", "position": [{}, 1.0]}}]}}"#,
                1.0 + off
            ),
        )
        .unwrap();
        paths.push(p.display().to_string());
    }
    let skill = dir.join("free.json");
    let mut args = vec!["learn"];
    args.extend(paths.iter().map(String::as_str));
    args.extend([
        "--robot",
        "none",
        "-T",
        "10",
        "--homoscedastic",
        "-o",
        s(&skill),
    ]);
    let (ok, out, err) = run(&args);
    assert!(ok, "{err}");
    assert!(out.contains("frames    joint, goal"), "{out}");
    let scene = dir.join("scene.json");
    std::fs::write(
        &scene,
        r#"{"objects": [{"name": "goal", "position": [1.0, 1.0]}]}"#,
    )
    .unwrap();
    let traj = dir.join("traj.csv");
    let (ok, _, err) = run(&[
        "reproduce",
        s(&skill),
        "--scene",
        s(&scene),
        "--space",
        "task",
        "-o",
        s(&traj),
    ]);
    assert!(ok, "{err}");
    let text = std::fs::read_to_string(&traj).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next().unwrap(), "t,x,y,var_x,var_y,source");
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 10);
    // The demonstrations end on their goal: so does the reproduction, at the new goal.
    let last: Vec<f64> = rows[9]
        .split(',')
        .take(3)
        .map(|c| c.parse().unwrap())
        .collect();
    assert!(
        (last[1] - 1.0).abs() < 0.05 && (last[2] - 1.0).abs() < 0.05,
        "{last:?}"
    );
    assert!(rows.iter().all(|r| r.ends_with(",gp")));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn demos_and_reproduce_refuse_bad_input() {
    let dir = scratch("lfd-bad-input");
    let out = dir.join("none");
    let (ok, _, err) = run(&[
        "demos",
        "--task",
        "pick-and-place",
        "--count",
        "0",
        "--out",
        s(&out),
    ]);
    assert!(!ok);
    assert!(err.contains("count"), "{err}");
    assert!(!out.exists(), "a failed `demos` created its folder");
    let missing = dir.join("no_skill.json");
    let scene = write_scene(&dir, false);
    let traj = dir.join("traj.csv");
    let (ok, _, err) = run(&[
        "reproduce",
        s(&missing),
        "--scene",
        s(&scene),
        "-o",
        s(&traj),
    ]);
    assert!(!ok);
    assert!(err.contains("no_skill.json"), "{err}");
    assert!(!traj.exists());
    std::fs::remove_dir_all(&dir).unwrap();
}
