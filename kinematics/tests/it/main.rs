//! Integration tests of splice-kinematics (one binary).

mod alloc;
mod chain;
mod collision;
mod fuzz_regressions;
mod ik;
mod jacobian;
mod pinv;
mod robots;
mod robustness;
mod scene;
mod strategies;
mod urdf;
mod urdf_bodies;
