//! Integration tests of the `splice` binary.

mod gp;
mod hetero;
