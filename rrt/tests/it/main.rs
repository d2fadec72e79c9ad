//! Integration tests of splice-rrt (one binary).

mod common;
mod files;
mod planning;
