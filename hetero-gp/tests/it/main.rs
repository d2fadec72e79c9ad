//! Integration tests of splice-hetero-gp (one binary).

mod common;
mod errors;
mod hetero_1d;
mod lfd;
mod model;
