//! Integration tests of splice-kinematics (one binary).

mod chain;
mod robots;
