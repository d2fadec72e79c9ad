//! Integration tests of the `splice` binary.

mod plan;
