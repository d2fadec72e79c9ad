//! Integration tests of splice-rrt (one binary).

mod budget;
mod common;
mod conformance;
mod constrained;
mod files;
mod fuzz_regressions;
mod laws;
mod narrow;
mod parallel;
mod path_ops;
mod planning;
mod regressions;
mod replan;
mod robustness;
mod simplify;
mod trivial;
