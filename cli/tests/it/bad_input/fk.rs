//! `splice fk` on bad input.

use super::{dir, fails, file, refused, s, says};

#[test]
fn a_missing_urdf_is_named() {
    says(
        &fails(&["fk", "--urdf", "no/such/arm.urdf", "--q", "0"]),
        &["no/such/arm.urdf", "cannot read"],
    );
}

#[test]
fn a_malformed_urdf_gives_the_position() {
    let d = dir("fk-urdf");
    let p = file(
        &d,
        "broken.urdf",
        "<robot name=\"r\">\n  <link name=\"a\">\n</robot>\n",
    );
    let line = fails(&["fk", "--urdf", s(&p), "--q", "0"]);
    says(&line, &["broken.urdf", "not well-formed XML", "3:"]);
}

#[test]
fn an_unknown_robot_name_lists_the_built_in_ones() {
    says(
        &fails(&["fk", "--robot", "kuka", "--q", "0,0,0,0,0"]),
        &["--robot kuka", "katana", "panda"],
    );
}

#[test]
fn a_configuration_of_the_wrong_length_or_out_of_its_limits_is_named() {
    says(
        &fails(&["fk", "--robot", "katana", "--q", "0,0"]),
        &["--q", "expected 5 joint values, got 2"],
    );
    says(
        &fails(&["fk", "--robot", "katana", "--q", "0,0,x,0,0"]),
        &["--q: value 2 (`x`) is not a number"],
    );
    says(
        &fails(&["fk", "--robot", "katana", "--q", "0,0,0,0,NaN"]),
        &["--q", "joint", "not finite"],
    );
    says(
        &fails(&["fk", "--robot", "katana", "--q", "0,0,0,0,100"]),
        &["limits", "--allow-out-of-limits"],
    );
}

#[test]
fn a_missing_q_is_refused_by_the_parser() {
    says(
        &refused(&["fk", "--robot", "katana"]),
        &["required arguments were not provided: --q <Q>"],
    );
}
