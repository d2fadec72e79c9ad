//! A reader that closes standard output early (`splice … | head`): no panic, no message.

use std::process::Stdio;

use super::{demos, dir, s};
use crate::common;

/// Runs `splice args` with standard output a pipe whose reading end is closed at once, so every
/// write fails with a broken pipe; returns the status code and standard error.
fn with_closed_stdout(args: &[&str]) -> (Option<i32>, String) {
    let mut child = common::splice()
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn a_closed_pipe_ends_learn_quietly_and_the_skill_is_written() {
    let d = dir("pipe-learn");
    let [a, b] = demos(&d);
    let skill = d.join("skill.json");
    // before the fix: status 101, "failed printing to stdout: Broken pipe"
    let (code, stderr) = with_closed_stdout(&[
        "learn",
        s(&a),
        s(&b),
        "--robot",
        "katana",
        "-T",
        "20",
        "-o",
        s(&skill),
    ]);
    assert_eq!(code, Some(0), "{stderr}");
    assert!(stderr.is_empty(), "{stderr}");
    assert!(
        std::fs::read_to_string(&skill)
            .unwrap()
            .contains("splice-skill")
    );
}

#[test]
fn a_closed_pipe_ends_fk_and_plan_quietly() {
    let plan = format!(
        "{}/../rrt/tests/problems/cspace_2d_open.json",
        env!("CARGO_MANIFEST_DIR")
    );
    for args in [
        vec![
            "fk",
            "--robot",
            "panda",
            "--q",
            "0,0,0,-1,0,1,0",
            "--frames",
        ],
        vec!["plan", plan.as_str(), "--json"],
        vec!["--help"],
    ] {
        let (code, stderr) = with_closed_stdout(&args);
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
        assert!(code.is_some(), "{args:?}: killed by a signal");
        if args[0] != "--help" {
            assert_eq!(code, Some(0), "{args:?}: {stderr}");
            assert!(stderr.is_empty(), "{args:?}: {stderr}");
        }
    }
}

#[test]
fn a_full_disk_on_stdout_is_one_error_line() {
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .unwrap();
    let out = common::splice()
        .args(["fk", "--robot", "katana", "--q", "0,0,0,0,0"])
        .stdout(Stdio::from(full))
        .stderr(Stdio::piped())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    // before the fix: a panic, "failed printing to stdout"
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert_eq!(
        stderr.trim_end(),
        "error: writing to standard output: No space left on device (os error 28)"
    );
}
