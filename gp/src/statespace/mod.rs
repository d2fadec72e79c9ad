//! Exact O(N) GPs on one-dimensional inputs: Matérn-3/2 and 5/2 kernels in state-space form
//! (Hartikainen & Särkkä 2010; METHOD §6.3), with homoscedastic or per-point noise and repeated
//! inputs reduced exactly (METHOD §6.1).
//!
//! A Matérn kernel with ν = p + ½ is the covariance of the first component of a p-dimensional
//! linear SDE, so the GP prior on sorted inputs is a Markov chain: the Kalman filter gives the
//! exact log marginal likelihood in O(T p³) for T distinct inputs, and the Rauch–Tung–Striebel
//! smoother the exact posterior marginals. The gradient comes from running the filter on
//! forward-mode dual numbers (value and three partials), exact to rounding.
//!
//! The model and its results equal those of the dense [`crate::ExactGp`] with kernel
//! `Constant * Matern52` (or `Matern32`) to rounding; the integration tests check it.

mod dual;
mod filter;
mod gp;
mod lml;
mod model;
mod params;

pub use gp::StateSpaceGp;
pub use model::MaternOrder;
pub use params::StateSpaceParams;
