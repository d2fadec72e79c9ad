//! Integration tests of the `splice` binary (one test binary).

mod fk;
mod gp;
mod hetero;
mod plan;
