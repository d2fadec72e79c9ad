//! Planning-problem JSON (`splice_rrt::ProblemFile::from_json_str`) and its robot half
//! (`splice_hybrid::arm::RobotSpec::from_problem`, `FkReference::from_problem`).
//!
//! Invariants: `Ok` or an error with a message; an `Ok` file validates, writes and reads back
//! equal; a C-space file builds its space and sphere world, or says why not (the start or goal
//! in collision); a robot file's `robot` section is typed with `dof` equal to the dimension.
#![no_main]

use libfuzzer_sys::fuzz_target;
use splice_fuzz::check_message;
use splice_hybrid::arm::{FkReference, RobotSpec};
use splice_rrt::{ProblemFile, ProblemKind, StateSpace};

fuzz_target!(|text: &str| {
    let file = match ProblemFile::from_json_str(text) {
        Ok(file) => file,
        Err(e) => return check_message(&e),
    };
    assert!(file.validate().is_ok());
    let written = serde_json::to_string(&file).expect("a problem file serialises");
    let back = ProblemFile::from_json_str(&written)
        .unwrap_or_else(|e| panic!("a written problem does not read back: {e}\n{written}"));
    assert_eq!(back, file, "round trip");
    assert_eq!(
        file.space().expect("a valid file has a space").dimension(),
        file.dimension
    );
    match file.kind {
        ProblemKind::Cspace => match file.cspace_problem() {
            Ok(problem) => {
                assert_eq!(problem.start(), file.start.as_slice());
                assert_eq!(problem.goal(), file.goal.as_slice());
            }
            Err(e) => check_message(&e),
        },
        ProblemKind::Robot => match RobotSpec::from_problem(&file) {
            Ok(spec) => {
                assert_eq!(spec.dof, file.dimension);
                assert!(spec.lower.is_empty() || spec.lower.len() == file.dimension);
                assert!(spec.upper.is_empty() || spec.upper.len() == file.dimension);
            }
            Err(e) => check_message(&e),
        },
    }
    if let Err(e) = FkReference::from_problem(&file) {
        check_message(&e);
    }
});
