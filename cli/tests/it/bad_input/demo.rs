//! `splice demo` on bad input.

use super::{dir, existing_output, fails, refused, s, says, survives};

#[test]
fn an_output_that_is_a_file_is_refused_and_survives() {
    let d = dir("demo-out");
    let out = existing_output(&d, "splice-demo");
    says(
        &fails(&["demo", "--out", s(&out)]),
        &["--out", "splice-demo", "exists and is not a folder"],
    );
    survives(&out);
}

#[test]
fn wrong_choices_and_values_are_refused_with_the_choices() {
    let d = dir("demo-choices");
    let out = d.join("out");
    for (args, parts) in [
        (
            vec!["--robot", "kuka"],
            vec!["'kuka' for '--robot <ROBOT>'", "katana, panda"],
        ),
        (
            vec!["--obstacle", "nowhere"],
            vec!["'nowhere' for '--obstacle <OBSTACLE>'", "on-path, at-grasp"],
        ),
        (vec!["--seed", "1.5"], vec!["'1.5' for '--seed <SEED>'"]),
    ] {
        let mut all = vec!["demo", "--out", s(&out)];
        all.extend(args);
        says(&refused(&all), &parts);
    }
    assert!(!out.exists(), "the output folder was created");
}
