//! Conditioning one frame's per-step estimates on its value at the start (the equations are
//! in the module docs of [`crate::coupling`]).

use nalgebra::{DMatrix, DVector};

use super::FrameCoupling;
use crate::estimates::StepEstimate;

/// The frame's estimates given its start context `z0`: mean μ_k + offset_k + G_k (z₀ − z̄₀),
/// noise r_k given the start = diag(C_k), full total covariance diag(v_k) + C_k. `coupling` has been
/// validated against `steps` (same count, dimension and context length).
pub(crate) fn condition(
    steps: &[StepEstimate],
    coupling: &FrameCoupling,
    z0: &[f64],
) -> Vec<StepEstimate> {
    let delta = DVector::from_column_slice(z0) - DVector::from_column_slice(&coupling.context_mean);
    steps
        .iter()
        .zip(coupling.gain.iter().zip(&coupling.cov))
        .zip(&coupling.offset)
        .map(|((e, (g, c)), off)| {
            let mean =
                DVector::from_column_slice(&e.mean) + DVector::from_column_slice(off) + g * &delta;
            let total = DMatrix::from_diagonal(&DVector::from_column_slice(&e.latent_var)) + c;
            StepEstimate::new(
                mean.iter().copied().collect(),
                e.latent_var.clone(),
                c.diagonal().iter().copied().collect(),
            )
            .with_cov(total)
        })
        .collect()
}
