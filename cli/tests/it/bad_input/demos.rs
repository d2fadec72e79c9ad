//! `splice demos` on bad input.

use super::{dir, existing_output, fails, refused, s, says, survives};

#[test]
fn a_wrong_robot_or_task_is_refused_with_the_choices() {
    let d = dir("demos-robot");
    says(
        &refused(&[
            "demos",
            "--task",
            "grasp-and-empty",
            "--robot",
            "kuka",
            "--out",
            s(&d),
        ]),
        &[
            "invalid value 'kuka' for '--robot <ROBOT>'",
            "possible values: katana, panda",
        ],
    );
    says(
        &refused(&["demos", "--task", "juggle", "--out", s(&d)]),
        &[
            "invalid value 'juggle' for '--task <TASK>'",
            "grasp-and-empty, pick-and-place",
        ],
    );
    assert_eq!(std::fs::read_dir(&d).unwrap().count(), 0, "files written");
}

#[test]
fn out_of_range_counts_are_refused_before_any_work() {
    let d = dir("demos-count");
    says(
        &fails(&[
            "demos",
            "--task",
            "grasp-and-empty",
            "--count",
            "0",
            "--out",
            s(&d),
        ]),
        &["count", "at least one demonstration is needed"],
    );
    // once an allocation of 21.6 TB and an abort; now a typed error
    says(
        &fails(&[
            "demos",
            "--task",
            "grasp-and-empty",
            "--count",
            "100000000000",
            "--out",
            s(&d),
        ]),
        &["count", "at most 1000"],
    );
    assert_eq!(std::fs::read_dir(&d).unwrap().count(), 0, "files written");
}

#[test]
fn an_output_that_is_a_file_is_named_and_survives() {
    let d = dir("demos-out");
    let out = existing_output(&d, "not-a-folder");
    says(
        &fails(&[
            "demos",
            "--task",
            "pick-and-place",
            "--count",
            "1",
            "--out",
            s(&out),
        ]),
        &["not-a-folder"],
    );
    survives(&out);
}
