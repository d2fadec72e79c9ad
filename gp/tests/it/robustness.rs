//! Bad and degenerate data of docs/ROBUSTNESS.md (`splice-gp` rows): a typed error, or a fit
//! whose predictions are finite with variances ≥ 0; never a panic, an abort or a NaN model.

use faer::Mat;
use splice_gp::{FitSpec, GpError, GpParams, Matern52, PaperKernel, SquaredExponential, defaults};

fn se() -> GpParams<PaperKernel<SquaredExponential>> {
    GpParams::<PaperKernel<SquaredExponential>>::paper()
}

fn column(v: &[f64]) -> Mat<f64> {
    Mat::from_fn(v.len(), 1, |i, _| v[i])
}

/// Fits, predicts at a few inputs, and checks the prediction is finite with variances ≥ 0.
fn fits_sanely(x: &[f64], y: &[f64]) {
    let gp = se().fit(column(x).as_ref(), y).unwrap();
    let p = gp.predict(column(&[-1.0, 0.0, 0.5, 2.0]).as_ref()).unwrap();
    for i in 0..4 {
        assert!(p.mean[i].is_finite(), "mean {i}: {}", p.mean[i]);
        assert!(p.latent_var[i] >= 0.0 && p.latent_var[i].is_finite());
        assert!(p.noise_var[i] >= 0.0 && p.noise_var[i].is_finite());
    }
}

#[test]
fn one_point_fits_and_predicts_finitely() {
    fits_sanely(&[0.3], &[1.7]);
}

#[test]
fn every_input_the_same_fits_and_predicts_finitely() {
    fits_sanely(
        &[0.5; 12],
        &[1.0, 1.1, 0.9, 1.05, 0.95, 1.0, 1.2, 0.8, 1.0, 1.0, 1.1, 0.9],
    );
}

#[test]
fn constant_targets_fit_and_predict_finitely() {
    let x: Vec<f64> = (0..10).map(|i| i as f64 / 9.0).collect();
    fits_sanely(&x, &[3.0; 10]);
}

#[test]
fn tiny_values_fit_and_predict_finitely() {
    let x: Vec<f64> = (0..10).map(|i| i as f64 * 1e-300).collect();
    let y: Vec<f64> = (0..10).map(|i| (i as f64).sin() * 1e-300).collect();
    fits_sanely(&x, &y);
}

#[test]
fn too_many_distinct_inputs_for_the_dense_solver_are_refused_at_once() {
    let n = defaults::MAX_DENSE_POINTS + 1;
    let x: Vec<f64> = (0..n).map(|i| i as f64 / n as f64).collect();
    let y: Vec<f64> = x.iter().map(|t| (6.0 * t).sin()).collect();
    // Refused before any Gram matrix, without reading the clock: fitting would build an 800 MB
    // matrix and run an O(N³) Cholesky per likelihood evaluation, holding the suite up for
    // minutes instead of returning this error.
    let e = se().fit(column(&x).as_ref(), &y).unwrap_err();
    assert_eq!(
        e,
        GpError::TooManyPoints {
            points: n,
            max: defaults::MAX_DENSE_POINTS
        }
    );
    assert!(e.to_string().contains("state-space"), "{e}");
}

#[test]
fn many_rows_on_few_distinct_inputs_are_not_refused() {
    // the limit counts distinct inputs: the repeated-input reduction leaves 3
    let n = 3 * defaults::MAX_DENSE_POINTS;
    let x: Vec<f64> = (0..n).map(|i| (i % 3) as f64).collect();
    let y: Vec<f64> = (0..n)
        .map(|i| (i % 3) as f64 + 0.01 * ((i % 7) as f64))
        .collect();
    let gp = se().fit(column(&x).as_ref(), &y).unwrap();
    assert_eq!(gp.report().n_distinct, 3);
}

#[test]
fn a_matern_fit_on_one_input_takes_the_state_space_solver_past_the_dense_limit() {
    let n = defaults::MAX_DENSE_POINTS + 1;
    let x: Vec<f64> = (0..n).map(|i| i as f64 / n as f64).collect();
    let y: Vec<f64> = x.iter().map(|t| (6.0 * t).sin()).collect();
    let gp = GpParams::<PaperKernel<Matern52>>::paper()
        .restarts(0)
        .fit(column(&x).as_ref(), &y)
        .unwrap();
    assert!(gp.is_state_space());
    assert!(gp.log_marginal_likelihood().is_finite());
}
