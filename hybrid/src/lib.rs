#![doc = include_str!("../README.md")]
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

pub mod arm;
pub mod defaults;
pub mod error;
pub mod evaluate;

pub use error::{HybridError, Result};
