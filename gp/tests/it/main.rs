//! Integration tests of splice-gp (one binary).

mod common;
mod errors;
mod fuzz_regressions;
mod gpr;
mod kernels;
mod multi;
mod optimize;
mod reduction;
mod robustness;
mod sklearn;
mod statespace;
