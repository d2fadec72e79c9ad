#![doc = include_str!("../README.md")]
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

pub mod defaults;
pub mod error;
pub mod estimator;
mod fit;
mod model;
mod params;

pub use error::{HeteroError, Result, Stage};
pub use estimator::Estimator;
pub use model::{EmReport, HeteroGp, IterationRecord};
pub use params::HeteroParams;
