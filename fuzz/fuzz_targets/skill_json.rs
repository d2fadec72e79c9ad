//! Skill JSON (`splice_lfd::Skill::from_json_str`).
//!
//! Invariants: `Ok` or an error with a message; an `Ok` skill has `steps()` equal to the
//! length of its phase grid `s`, which is finite; it writes and reads back equal, and writing
//! that again gives the same text.
#![no_main]

use libfuzzer_sys::fuzz_target;
use splice_fuzz::{all_finite, check_message};
use splice_lfd::Skill;

fuzz_target!(|text: &str| {
    let skill = match Skill::from_json_str(text) {
        Ok(skill) => skill,
        Err(e) => return check_message(&e),
    };
    assert_eq!(skill.steps(), skill.s().len());
    assert!(all_finite(skill.s()));
    assert!(skill.duration().is_finite());
    let written = skill.to_json_string();
    assert!(!written.is_empty(), "a skill that does not serialise");
    let back = Skill::from_json_str(&written)
        .unwrap_or_else(|e| panic!("a written skill does not read back: {e}\n{written}"));
    assert_eq!(back, skill, "round trip");
    assert_eq!(back.to_json_string(), written, "second write");
});
