//! Integration tests of `splice-hybrid`.

mod evaluate;
mod mbm;
mod robot_problem;
mod splice;
mod subspace;
mod upright;
mod vamp_labels;
