//! `splice reproduce --mode hybrid`: a box on the GP path is avoided and the CSV says which rows
//! were planned; an obstacle touching the cup at the grasp is infeasible, one line names the
//! segment, the part and the obstacle, and nothing is written.

use std::path::{Path, PathBuf};

use splice_kinematics::Scene;
use splice_lfd::reproduce::Space;
use splice_lfd::skill::Skill;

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

/// 4 Katana demonstrations, a skill, and the scene of the first demonstration's objects.
fn skill_and_scene(dir: &Path) -> (PathBuf, Scene) {
    let demos = dir.join("demos");
    let (code, _, err) = run(&[
        "demos",
        "--task",
        "grasp-and-empty",
        "--count",
        "4",
        "--seed",
        "7",
        "--out",
        s(&demos),
    ]);
    assert_eq!(code, Some(0), "{err}");
    let skill = dir.join("skill.json");
    let files: Vec<String> = (1..=4)
        .map(|i| demos.join(format!("demo{i}.csv")).display().to_string())
        .collect();
    let mut args = vec!["learn"];
    args.extend(files.iter().map(String::as_str));
    args.extend(["--robot", "katana", "-o", s(&skill)]);
    let (code, _, err) = run(&args);
    assert_eq!(code, Some(0), "{err}");
    let objects = std::fs::read_to_string(demos.join("demo2.objects.json")).unwrap();
    let v: serde_json::Value = serde_json::from_str(&objects).unwrap();
    let scene = Scene::from_json_str(&serde_json::json!({ "objects": v["objects"] }).to_string())
        .unwrap_or_else(|e| panic!("{e}: {objects}"));
    (skill, scene)
}

#[test]
fn hybrid_reproduction_avoids_a_box_and_refuses_a_touching_obstacle() {
    let dir = scratch("hybrid");
    let (skill_path, scene) = skill_and_scene(&dir);
    // Where the GP path goes: reproduce with the library, as the command does.
    let skill = Skill::from_json_str(&std::fs::read_to_string(&skill_path).unwrap()).unwrap();
    let robot = splice_kinematics::Robot::katana();
    let start = skill.model().joint().unwrap().steps[0].mean.clone();
    let policy = skill
        .reproduce(Some(&robot.chain), &scene, &start, Space::Both)
        .unwrap();
    let mid = policy.steps.len() * 57 / 100;
    let boxed = splice_hybrid::scenario::obstacle_on_path(&policy, &scene, mid, 0.03).unwrap();
    assert!(
        splice_hybrid::scenario::first_gp_collision(&robot, &boxed, &policy)
            .unwrap()
            .is_some()
    );
    let scene_path = dir.join("boxed.json");
    std::fs::write(&scene_path, boxed.to_json_string()).unwrap();
    let traj = dir.join("traj.csv");
    let (code, out, err) = run(&[
        "reproduce",
        s(&skill_path),
        "--scene",
        s(&scene_path),
        "--mode",
        "hybrid",
        "--replan",
        "colliding",
        "--seed",
        "3",
        "-o",
        s(&traj),
        "--json",
    ]);
    assert_eq!(code, Some(0), "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["mode"], "hybrid");
    assert!(
        v["segments"]
            .as_array()
            .unwrap()
            .iter()
            .any(|s| s["outcome"] == "planned"),
        "{out}"
    );
    let text = std::fs::read_to_string(&traj).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    assert!(
        header.starts_with("t,q0,") && header.ends_with(",source"),
        "{header}"
    );
    let sources: Vec<&str> = lines.map(|l| l.rsplit(',').next().unwrap()).collect();
    assert_eq!(sources.len(), policy.steps.len());
    assert!(sources.iter().all(|s| *s == "kept" || *s == "planned"));
    assert!(sources.contains(&"planned") && sources.contains(&"kept"));
    // Same seed, same file.
    let again = dir.join("again.csv");
    let (code, _, err) = run(&[
        "reproduce",
        s(&skill_path),
        "--scene",
        s(&scene_path),
        "--mode",
        "hybrid",
        "--replan",
        "colliding",
        "--seed",
        "3",
        "-o",
        s(&again),
    ]);
    assert_eq!(code, Some(0), "{err}");
    assert_eq!(std::fs::read_to_string(&again).unwrap(), text);

    // An obstacle touching the cup: infeasible, one line, nothing written.
    let touching = splice_hybrid::scenario::obstacle_touching(&scene, "cup", 0.01).unwrap();
    let scene_path = dir.join("touching.json");
    std::fs::write(&scene_path, touching.to_json_string()).unwrap();
    let none = dir.join("none.csv");
    let (code, _, err) = run(&[
        "reproduce",
        s(&skill_path),
        "--scene",
        s(&scene_path),
        "--mode",
        "hybrid",
        "-o",
        s(&none),
    ]);
    assert_eq!(code, Some(1), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(
        err.contains("segment") && err.contains("`obstacle`"),
        "{err}"
    );
    assert!(
        err.contains("attached object `cup`") || err.contains("link `"),
        "{err}"
    );
    assert!(!none.exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `--tool-up`: the cup's axis in the tool frame. Three numbers hold it from world up (the
/// JSON's segments say so); anything else is one line naming the option, and no file.
#[test]
fn tool_up_holds_the_given_axis_and_refuses_a_bad_one() {
    let dir = scratch("hybrid-tool-up");
    let (skill, scene) = skill_and_scene(&dir);
    let scene_path = dir.join("scene.json");
    std::fs::write(&scene_path, scene.to_json_string()).unwrap();
    let out = dir.join("traj.csv");
    let base = [
        "reproduce",
        s(&skill),
        "--scene",
        s(&scene_path),
        "--mode",
        "hybrid",
        "-o",
        s(&out),
    ];
    let mut ok = base.to_vec();
    ok.extend(["--tool-up", "0,0,1", "--json"]);
    let (code, stdout, err) = run(&ok);
    assert_eq!(code, Some(0), "{err}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert!(
        v["segments"]
            .as_array()
            .unwrap()
            .iter()
            .any(|s| s["orientation"]
                .as_str()
                .is_some_and(|o| o.starts_with("upright"))),
        "{stdout}"
    );
    std::fs::remove_file(&out).unwrap();
    for bad in ["0,1", "0,0,x"] {
        let mut args = base.to_vec();
        args.extend(["--tool-up", bad]);
        let (code, _, err) = run(&args);
        assert_eq!(code, Some(1), "{bad}: {err}");
        assert!(err.contains("--tool-up"), "{bad}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{bad}: {err}");
        assert!(!out.exists(), "{bad}: no file on a failed run");
    }
}
