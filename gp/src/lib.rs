#![doc = include_str!("../README.md")]
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

pub mod check;
mod data;
pub mod defaults;
pub mod error;
mod exact;
mod fit;
pub mod grouped;
pub mod hyperparameter;
pub mod kernel;
mod linalg;
mod lml;
mod model;
pub mod optimize;
pub mod statespace;
pub use linalg::Jitter;

pub use error::{GpError, Result};
pub use exact::{ExactGp, GpParams, PaperKernel, Reduction, Solver, Units};
pub use fit::{Erased, FitError, FitSpec, fit_channels};
pub use grouped::GroupedData;
pub use hyperparameter::{Bounds, Hyperparameter};
pub use kernel::{
    Constant, Kernel, LengthScaleKernel, LengthScales, Matern32, Matern52, Points, Product,
    SquaredExponential, StateSpaceForm, Sum, White,
};
pub use model::{FitReport, Noise, Prediction, PriorMean, Regressor};
pub use optimize::{OptimizationReport, Optimizer, RestartResult, StopParams};
pub use statespace::{MaternOrder, StateSpaceGp, StateSpaceParams};
