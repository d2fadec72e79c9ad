#![doc = include_str!("../README.md")]
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

pub mod arm;
pub mod classify;
pub mod defaults;
pub mod error;
pub mod evaluate;
pub mod scenario;
pub mod splice;

pub use error::{HybridError, Result};
pub use splice::{Replan, Reproduction, SpliceParams, Splicer, TiltParams};
