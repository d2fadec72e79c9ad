//! Every subcommand on bad input (issue 14, item 4): a missing file, a malformed file, a wrong
//! robot name or an out-of-range argument gives a non-zero exit status and exactly one line on
//! standard error naming the file, the line or field, and what was expected; no panic; nothing
//! written to an output path, and an output file that was there before survives. The rows of
//! docs/ROBUSTNESS.md's "command line" class point at these tests.

mod demo;
mod demos;
mod evaluate;
mod fk;
mod gp;
mod learn;
mod pipe;
mod plan;
mod reproduce;

use std::path::{Path, PathBuf};

use crate::common;

/// What an output file holds before a run that must fail: it must hold it after.
pub(crate) const SENTINEL: &str = "written before the failed run\n";

/// Runs `splice args` and checks that it failed as a bad input must: status `code` (1: bad
/// input, 2: a bad command line), exactly one non-empty line on standard error starting with
/// `error: `, no panic, nothing on standard output. Returns the line.
pub(crate) fn fails_with(code: i32, args: &[&str]) -> String {
    let out = common::splice().args(args).output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(code), "{args:?}: {stderr}");
    assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
    let lines: Vec<&str> = stderr.lines().filter(|l| !l.trim().is_empty()).collect();
    assert_eq!(lines.len(), 1, "{args:?}: not one line: {stderr}");
    assert!(lines[0].starts_with("error: "), "{args:?}: {stderr}");
    assert!(stdout.is_empty(), "{args:?}: printed {stdout}");
    lines[0].to_owned()
}

/// [`fails_with`] status 1: bad input found by the program.
pub(crate) fn fails(args: &[&str]) -> String {
    fails_with(1, args)
}

/// [`fails_with`] status 2: a command line the parser refuses.
pub(crate) fn refused(args: &[&str]) -> String {
    fails_with(2, args)
}

/// Asserts that `line` contains every one of `parts`.
pub(crate) fn says(line: &str, parts: &[&str]) {
    for p in parts {
        assert!(line.contains(p), "`{p}` not in: {line}");
    }
}

/// A scratch folder for one test.
pub(crate) fn dir(name: &str) -> PathBuf {
    let d = common::scratch(&format!("bad-{name}"));
    for entry in std::fs::read_dir(&d).unwrap() {
        let p = entry.unwrap().path();
        if p.is_dir() {
            std::fs::remove_dir_all(&p).unwrap();
        } else {
            std::fs::remove_file(&p).unwrap();
        }
    }
    d
}

/// Writes `text` to `dir/name` and returns the path.
pub(crate) fn file(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// An output file that already exists, holding [`SENTINEL`].
pub(crate) fn existing_output(dir: &Path, name: &str) -> PathBuf {
    file(dir, name, SENTINEL)
}

/// Asserts that `path` still holds [`SENTINEL`] and that no temporary file was left beside it.
pub(crate) fn survives(path: &Path) {
    assert_eq!(
        std::fs::read_to_string(path).unwrap(),
        SENTINEL,
        "{} was overwritten",
        path.display()
    );
    no_temporaries(path.parent().unwrap());
}

/// Asserts that the failed run created nothing at `path` and left no temporary file beside it.
pub(crate) fn absent(path: &Path) {
    assert!(!path.exists(), "{} was written", path.display());
    if let Some(parent) = path.parent().filter(|p| p.is_dir()) {
        no_temporaries(parent);
    }
}

fn no_temporaries(dir: &Path) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let name = entry.unwrap().file_name().to_string_lossy().into_owned();
        assert!(
            !name.contains(".tmp-"),
            "temporary file {name} left in {}",
            dir.display()
        );
    }
}

/// Path as `&str`.
pub(crate) fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Two synthetic Katana demonstrations (`demo1.csv`, `demo2.csv` and their sidecars) in `dir`.
pub(crate) fn demos(dir: &Path) -> [PathBuf; 2] {
    let out = common::splice()
        .args([
            "demos",
            "--task",
            "grasp-and-empty",
            "--count",
            "2",
            "--out",
            s(dir),
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    [dir.join("demo1.csv"), dir.join("demo2.csv")]
}

/// A Katana skill learned from [`demos`], at `dir/skill.json`, with a scene holding its objects
/// at `dir/scene.json`.
pub(crate) fn skill_and_scene(dir: &Path) -> (PathBuf, PathBuf) {
    let [a, b] = demos(dir);
    let skill = dir.join("skill.json");
    let out = common::splice()
        .args([
            "learn",
            s(&a),
            s(&b),
            "--robot",
            "katana",
            "-T",
            "30",
            "-o",
            s(&skill),
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let scene = file(
        dir,
        "scene.json",
        r#"{"objects": [{"name": "cup", "position": [0.48, 0.18, 0.0]},
                        {"name": "trash", "position": [0.48, -0.18, 0.0]}]}"#,
    );
    (skill, scene)
}
