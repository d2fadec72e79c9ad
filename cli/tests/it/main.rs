//! Integration tests of the `splice` binary (one test binary).

mod bad_input;
mod common;
mod demo;
mod evaluate;
mod fk;
mod gp;
mod hetero;
mod hybrid;
mod lfd;
mod plan;
mod replay;
mod report;
