//! Exact GP regression on any inputs: the spec ([`GpParams`]), the fit with its choice of
//! solver, and the fitted model ([`ExactGp`]).
//!
//! `params` (the builder) and `dense` (the Cholesky fit) sit beside [`crate::statespace`] and
//! know nothing of it; `solver` is the one module above both that dispatches between them, and
//! `gp` the model that predicts from either factor.

mod dense;
mod gp;
mod params;
mod solver;

pub use gp::ExactGp;
pub use params::{GpParams, PaperKernel, Reduction, Solver, Units};
