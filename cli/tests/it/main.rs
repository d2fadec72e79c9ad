//! Integration tests of the `splice` binary.

mod gp;
