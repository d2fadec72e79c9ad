//! `splice reproduce … --report DIR`: the three SVG pictures are written, well-formed, and
//! show what they should.

use std::path::Path;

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

/// An SVG file's text, after checking that it parses and that its root is `<svg>`.
fn svg(path: &Path) -> String {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let doc = roxmltree::Document::parse(&text)
        .unwrap_or_else(|e| panic!("{} is not well-formed XML: {e}", path.display()));
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    text
}

/// How many elements `tag` the SVG has.
fn count(text: &str, tag: &str) -> usize {
    let doc = roxmltree::Document::parse(text).unwrap();
    doc.descendants().filter(|n| n.has_tag_name(tag)).count()
}

/// Every `<text>` of the SVG.
fn texts(text: &str) -> Vec<String> {
    let doc = roxmltree::Document::parse(text).unwrap();
    doc.descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text().map(|t| t.trim().to_owned()))
        .collect()
}

fn learn(dir: &Path, demos: &[String], robot: &str, steps: &str) -> std::path::PathBuf {
    let skill = dir.join("skill.json");
    let mut args = vec!["learn"];
    args.extend(demos.iter().map(String::as_str));
    args.extend([
        "--robot",
        robot,
        "-T",
        steps,
        "--homoscedastic",
        "-o",
        s(&skill),
    ]);
    let (ok, _, err) = run(&args);
    assert!(ok, "{err}");
    skill
}

#[test]
fn katana_report_draws_frames_joints_and_obstacles() {
    let dir = scratch("report-katana");
    let demos = dir.join("demos");
    let (ok, _, err) = run(&[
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
    let files: Vec<String> = (1..=3)
        .map(|i| demos.join(format!("demo{i}.csv")).display().to_string())
        .collect();
    let skill = learn(&dir, &files, "katana", "30");
    let scene = dir.join("scene.json");
    std::fs::write(
        &scene,
        r#"{"objects": [{"name": "cup", "position": [0.47, 0.19, 0.0]},
            {"name": "trash", "position": [0.49, -0.17, 0.0]}],
          "obstacles": [
            {"name": "crate", "shape": {"box": {"half_extents": [0.04, 0.06, 0.08]}},
             "position": [0.5, 0.02, 0.15], "rotation_rpy": [0, 0, 0.5]},
            {"name": "lamp", "shape": {"sphere": {"radius": 0.05}}, "position": [0.3, -0.2, 0.25]},
            {"name": "post <1> & \"co\"", "shape": {"capsule": {"radius": 0.02, "half_height": 0.1}},
             "position": [0.65, 0.1, 0.15]}],
          "table_height": 0.0}"#,
    )
    .unwrap();
    let report = dir.join("report");
    let traj = dir.join("traj.csv");
    let (ok, out, err) = run(&[
        "reproduce",
        s(&skill),
        "--scene",
        s(&scene),
        "-o",
        s(&traj),
        "--report",
        s(&report),
        "--json",
    ]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    // The three pictures and, with a robot, the replay (cli/tests/it/replay.rs opens it).
    assert_eq!(v["report"].as_array().unwrap().len(), 4, "{v}");
    assert!(report.join("replay.html").is_file());
    assert!(traj.is_file());

    // Fig. 2: a panel per frame and coordinate, each with a total and a latent band.
    let policies = svg(&report.join("policies.svg"));
    let t = texts(&policies);
    for frame in ["cup", "trash"] {
        for c in ["x", "y", "z"] {
            let caption = format!("{frame} frame: {c}");
            assert_eq!(
                t.iter().filter(|x| **x == caption).count(),
                1,
                "{caption} in {t:?}"
            );
            let axis = format!("{c} rel. {frame} (m)");
            assert!(t.contains(&axis), "{axis} in {t:?}");
        }
    }
    assert_eq!(count(&policies, "polygon"), 2 * 6);
    assert_eq!(t.iter().filter(|x| *x == "time (s)").count(), 6);

    // Fig. 3: a panel per joint with its band; GP mode is one GP segment.
    let policy = svg(&report.join("policy.svg"));
    let t = texts(&policy);
    for q in 0..5 {
        assert!(t.contains(&format!("q{q} (rad)")), "q{q} in {t:?}");
    }
    assert_eq!(count(&policy, "polygon"), 5);
    assert!(t.iter().any(|x| x == "GP only"), "{t:?}");

    // The scene: every obstacle's outline in both views, with names; objects; the table.
    let scene_svg = svg(&report.join("scene.svg"));
    let t = texts(&scene_svg);
    assert_eq!(count(&scene_svg, "polygon"), 3 * 2);
    // Names are escaped: the one with markup characters comes out as written.
    for name in ["crate", "lamp", "post <1> & \"co\"", "cup", "trash"] {
        assert_eq!(
            t.iter().filter(|x| *x == name).count(),
            2,
            "{name} in {t:?}"
        );
    }
    assert!(t.iter().any(|x| x.starts_with("from above")));
    assert!(t.iter().any(|x| x.starts_with("from the side")));
    assert!(t.iter().any(|x| x.starts_with("table top")));

    // A report folder that cannot be made is an error that names it.
    let blocked = dir.join("blocked");
    std::fs::write(&blocked, "a file").unwrap();
    let (ok, _, err) = run(&[
        "reproduce",
        s(&skill),
        "--scene",
        s(&scene),
        "-o",
        s(&traj),
        "--report",
        s(&blocked),
    ]);
    assert!(!ok);
    assert!(err.contains("blocked"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn robot_free_report_has_a_top_view_and_a_panel_per_coordinate() {
    let dir = scratch("report-free");
    let mut paths = Vec::new();
    for (i, off) in [0.0, 0.1, -0.05].iter().enumerate() {
        let p = dir.join(format!("d{i}.csv"));
        let mut text = String::from("t,u,w\n");
        for k in 0..20 {
            let t = k as f64 / 19.0;
            text.push_str(&format!("{t},{},{}\n", t + off, t * t));
        }
        std::fs::write(&p, text).unwrap();
        std::fs::write(
            dir.join(format!("d{i}.objects.json")),
            format!(
                r#"{{"objects": [{{"name": "start", "position": [{off}, 0.0]}},
                    {{"name": "goal", "position": [{}, 1.0]}}]}}"#,
                1.0 + off
            ),
        )
        .unwrap();
        paths.push(p.display().to_string());
    }
    let skill = learn(&dir, &paths, "none", "10");
    let scene = dir.join("scene.json");
    std::fs::write(
        &scene,
        r#"{"objects": [{"name": "start", "position": [0.0, 0.0]},
            {"name": "goal", "position": [1.0, 1.0]}]}"#,
    )
    .unwrap();
    let report = dir.join("out/report");
    let (ok, out, err) = run(&[
        "reproduce",
        s(&skill),
        "--scene",
        s(&scene),
        "-o",
        s(&dir.join("traj.csv")),
        "--report",
        s(&report),
    ]);
    assert!(ok, "{err}");
    assert!(out.contains("report"), "{out}");
    let policies = svg(&report.join("policies.svg"));
    let t = texts(&policies);
    for caption in [
        "start frame: u",
        "start frame: w",
        "goal frame: u",
        "goal frame: w",
    ] {
        assert!(t.iter().any(|x| x == caption), "{caption} in {t:?}");
    }
    assert_eq!(count(&policies, "polygon"), 2 * 4);
    let policy = svg(&report.join("policy.svg"));
    let t = texts(&policy);
    assert!(
        t.iter().any(|x| x == "u") && t.iter().any(|x| x == "w"),
        "{t:?}"
    );
    assert_eq!(count(&policy, "polygon"), 2);
    let scene_svg = svg(&report.join("scene.svg"));
    let t = texts(&scene_svg);
    assert!(t.iter().any(|x| x.starts_with("from above")));
    assert!(!t.iter().any(|x| x.starts_with("from the side")), "{t:?}");
    assert!(!t.iter().any(|x| x == "robot base"), "{t:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}
