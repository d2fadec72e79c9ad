//! `splice evaluate` on bad input: every argument out of its range is refused before any work,
//! and a report folder that cannot be one is refused before the evaluation runs.

use super::{dir, existing_output, fails, refused, s, says, survives};

#[test]
fn out_of_range_arguments_are_refused_with_the_range() {
    for (args, parts) in [
        (
            vec!["--scenes", "0"],
            vec!["'0' for '--scenes <SCENES>'", "1..=100000"],
        ),
        (vec!["--scenes", "100001"], vec!["1..=100000"]),
        (
            vec!["--obstacles", "4"],
            vec!["'4' for '--obstacles <OBSTACLES>'", "1..=3"],
        ),
        (
            vec!["--threads", "0"],
            vec!["'0' for '--threads <THREADS>'", "1..=256"],
        ),
        (
            vec!["--robot", "kuka"],
            vec!["'kuka' for '--robot <ROBOT>'", "katana, panda"],
        ),
        (vec!["--seed", "-1"], vec!["unexpected argument '-1'"]),
    ] {
        let mut all = vec!["evaluate"];
        all.extend(args);
        says(&refused(&all), &parts);
    }
}

#[test]
fn a_report_path_that_is_a_file_is_refused_before_evaluating() {
    let d = dir("evaluate-report");
    let report = existing_output(&d, "report");
    // Refused up front, without reading the clock: 100 000 scenes take many minutes, so
    // a command that evaluated before it looked at the folder would hold the suite up for that
    // long instead of passing.
    let line = fails(&["evaluate", "--scenes", "100000", "--report", s(&report)]);
    says(&line, &["--report", "report", "not a folder"]);
    survives(&report);
}
