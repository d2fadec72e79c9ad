//! `splice demo`: the whole method in one command.

use std::path::Path;

use serde_json::Value;

use crate::common::{scratch, splice};

/// Runs `splice demo ARGS --out DIR`; returns success, stdout, stderr.
fn demo(dir: &Path, args: &[&str]) -> (bool, String, String) {
    let out = splice()
        .arg("demo")
        .args(args)
        .arg("--out")
        .arg(dir)
        .output()
        .unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn summary(dir: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

/// The figures that depend on the seed only (no timings, no paths).
fn figures(s: &Value) -> Value {
    serde_json::json!({
        "gp": s["gp"],
        "hybrid_figures": s["hybrid"]["figures"],
        "segments": s["hybrid"]["segments"],
        "scene": s["scene"],
        "steps": s["steps"],
    })
}

#[test]
fn demo_writes_every_file_and_hybrid_avoids_the_box_that_gp_only_hits() {
    let dir = scratch("demo-katana");
    let (ok, out, err) = demo(&dir, &["--seed", "1"]);
    assert!(ok, "{err}");
    // The table names both modes and the files.
    for word in [
        "GP only",
        "hybrid",
        "collisions",
        "min clearance",
        "grasp error",
        "summary.json",
    ] {
        assert!(out.contains(word), "`{word}` missing from:\n{out}");
    }
    for f in [
        "demos/demo1.csv",
        "demos/demo1.objects.json",
        "demos/demo4.csv",
        "skill.json",
        "scene.json",
        "policies.svg",
        "policy.svg",
        "scene.svg",
        "trajectory.csv",
        "trajectory_gp.csv",
        "summary.json",
        "replay.html",
    ] {
        assert!(dir.join(f).is_file(), "{f} not written");
    }
    // The replay holds both motions (its payload names them).
    let replay = std::fs::read_to_string(dir.join("replay.html")).unwrap();
    assert!(replay.contains("\"GP only\"") && replay.contains("\"hybrid\""));
    for f in ["policies.svg", "policy.svg", "scene.svg"] {
        let text = std::fs::read_to_string(dir.join(f)).unwrap();
        let doc = roxmltree::Document::parse(&text)
            .unwrap_or_else(|e| panic!("{f} is not well-formed XML: {e}"));
        assert_eq!(doc.root_element().tag_name().name(), "svg");
    }
    let s = summary(&dir);
    assert_eq!(s["format"], "splice-demo-summary");
    assert_eq!(s["robot"], "katana");
    assert!(s["gp"]["collision_steps"].as_u64().unwrap() >= 1, "{s:#}");
    // GP-only touches the one obstacle the scene added.
    assert_eq!(s["scene"]["obstacles"].as_array().unwrap().len(), 1);
    assert_eq!(
        s["gp"]["touches"][0]["obstacle"], s["scene"]["obstacles"][0]["name"],
        "{s:#}"
    );
    assert_eq!(s["hybrid"]["feasible"], true);
    assert_eq!(s["hybrid"]["figures"]["collision_steps"], 0, "{s:#}");
    assert!(s["hybrid"]["figures"]["min_clearance_m"].as_f64().unwrap() > 0.0);
    // The hybrid keeps the grasp (within 1 cm) and still reaches the trash.
    assert!(s["hybrid"]["figures"]["grasp_error_m"].as_f64().unwrap() < 0.01);
    assert!(s["hybrid"]["figures"]["target_error_m"].as_f64().unwrap() < 0.01);
    // The segments partition the steps, in order, with kept and planned ones.
    let segs = s["hybrid"]["segments"].as_array().unwrap();
    let mut next = 0;
    for seg in segs {
        assert_eq!(seg["first"].as_u64().unwrap(), next, "{segs:?}");
        next = seg["last"].as_u64().unwrap() + 1;
    }
    assert_eq!(next, s["steps"].as_u64().unwrap());
    // The trajectory CSV: one row per step, `kept` and `planned` sources.
    let csv = std::fs::read_to_string(dir.join("trajectory.csv")).unwrap();
    let mut lines = csv.lines();
    let header = lines.next().unwrap();
    assert!(
        header.starts_with("t,q0,") && header.ends_with(",source"),
        "{header}"
    );
    let sources: Vec<&str> = lines.map(|l| l.rsplit(',').next().unwrap()).collect();
    assert_eq!(sources.len() as u64, s["steps"].as_u64().unwrap());
    assert!(sources.contains(&"kept") && sources.contains(&"planned"));
    assert!(sources.iter().all(|s| *s == "kept" || *s == "planned"));
    // The same seed gives the same figures; the scene JSON reads back.
    let again = scratch("demo-katana-again");
    let (ok, _, err) = demo(&again, &["--seed", "1", "--json"]);
    assert!(ok, "{err}");
    assert_eq!(figures(&summary(&again)), figures(&s));
    // The skill and scene files are the formats the other commands read.
    let out = splice()
        .arg("reproduce")
        .arg(dir.join("skill.json"))
        .arg("--scene")
        .arg(dir.join("scene.json"))
        .arg("-o")
        .arg(dir.join("again.csv"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    std::fs::remove_dir_all(&dir).ok();
    std::fs::remove_dir_all(&again).ok();
}

#[test]
fn demo_json_is_one_object_with_both_modes() {
    let dir = scratch("demo-json");
    let (ok, out, err) = demo(&dir, &["--task", "pick-and-place", "--seed", "3", "--json"]);
    assert!(ok, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["task"], "pick-and-place");
    assert_eq!(v["seed"], 3);
    assert!(v["gp"]["collision_steps"].as_u64().unwrap() >= 1);
    assert_eq!(v["hybrid"]["figures"]["collision_steps"], 0, "{v:#}");
    assert_eq!(figures(&v), figures(&summary(&dir)));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_arguments_give_one_clear_line_and_fail() {
    let dir = scratch("demo-bad");
    for (args, needle) in [
        (&["--task", "juggle"][..], "--task"),
        (&["--robot", "kuka"][..], "--robot"),
        (&["--seed", "1.5"][..], "--seed"),
    ] {
        let (ok, out, err) = demo(&dir, args);
        assert!(!ok, "{args:?} succeeded: {out}");
        let first = err.lines().next().unwrap_or_default();
        assert!(
            first.starts_with("error:") && first.contains(needle),
            "{args:?}: {err}"
        );
    }
    // An output folder that is a file.
    let file = dir.join("taken");
    std::fs::write(&file, "x").unwrap();
    let (ok, _, err) = demo(&file, &[]);
    assert!(!ok);
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(err.contains("taken"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_box_at_the_grasp_is_reported_infeasible_and_no_trajectory_is_written() {
    let dir = scratch("demo-at-grasp");
    let (ok, out, err) = demo(&dir, &["--obstacle", "at-grasp", "--seed", "2"]);
    // Infeasible is what this scene is built to show: exit status 0, the reason on the table.
    assert!(ok, "{err}");
    assert!(out.contains("hybrid infeasible in steps"), "{out}");
    assert!(out.contains("`box`"), "{out}");
    let s = summary(&dir);
    assert_eq!(s["scene"]["built_to_show"], "infeasible");
    assert_eq!(s["hybrid"]["feasible"], false);
    assert!(s["hybrid"]["figures"].is_null());
    let why: Vec<&str> = s["hybrid"]["segments"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|seg| seg["kind"] == "infeasible")
        .map(|seg| seg["why"].as_str().unwrap())
        .collect();
    assert!(!why.is_empty(), "{s:#}");
    assert!(why[0].contains("cup") && why[0].contains("box"), "{why:?}");
    // GP-only runs the cup into the box; its pictures and trajectory are still written.
    assert!(s["gp"]["collision_steps"].as_u64().unwrap() >= 1);
    for f in [
        "policies.svg",
        "policy.svg",
        "scene.svg",
        "trajectory_gp.csv",
    ] {
        assert!(dir.join(f).is_file(), "{f} not written");
    }
    assert!(!dir.join("trajectory.csv").exists());
    std::fs::remove_dir_all(&dir).ok();
}
