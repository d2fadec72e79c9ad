//! Integration tests of the `splice` binary.

mod plan;
//! Integration tests of the `splice` binary (one test binary).

mod fk;
