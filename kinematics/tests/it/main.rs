//! Integration tests of splice-kinematics (one binary).

mod chain;
mod fusion;
mod jacobian;
mod pinv;
mod robots;
mod strategies;
