//! Bad input: typed errors or documented floors, never a panic.

use faer::Mat;
use splice_gp::FitSpec;
use splice_gp::GpError;
use splice_hetero_gp::{Estimator, HeteroError, HeteroGp, HeteroParams, Stage};

use crate::common::column;

fn fit(x: &[f64], y: &[f64]) -> Result<HeteroGp, HeteroError> {
    HeteroParams::default()
        .max_iter(3)
        .fit(column(x).as_ref(), y)
}

#[test]
fn too_few_distinct_inputs() {
    let x = [0.0, 0.0, 1.0, 1.0];
    let e = fit(&x, &[0.1, 0.2, 0.3, 0.5]).unwrap_err();
    assert_eq!(
        e,
        HeteroError::TooFewDistinctInputs {
            distinct: 2,
            required: 3
        }
    );
}

#[test]
fn non_finite_and_mismatched_data_are_gp_errors() {
    let x = [0.0, 0.5, 1.0, 1.5];
    let e = fit(&x, &[0.1, f64::NAN, 0.3, 0.5]).unwrap_err();
    assert_eq!(
        e,
        HeteroError::Gp(GpError::NonFinite {
            what: "y",
            index: 1
        })
    );
    let e = fit(&[0.0, f64::INFINITY, 1.0, 2.0], &[0.1, 0.2, 0.3, 0.5]).unwrap_err();
    assert!(
        matches!(e, HeteroError::Gp(GpError::NonFinite { index: 1, .. })),
        "{e:?}"
    );
    let e = fit(&x, &[0.1, 0.2]).unwrap_err();
    assert!(
        matches!(e, HeteroError::Gp(GpError::DimensionMismatch { .. })),
        "{e:?}"
    );
    let e = fit(&[], &[]).unwrap_err();
    assert!(
        matches!(e, HeteroError::Gp(GpError::EmptyData { .. })),
        "{e:?}"
    );
}

#[test]
fn identical_targets_are_floored_not_log_zero() {
    let t: Vec<f64> = (0..40).map(|i| (i % 10) as f64 / 9.0).collect();
    let y = vec![2.5; 40];
    for est in [Estimator::ClosedForm, Estimator::Replicates] {
        let m: HeteroGp = HeteroParams::default()
            .estimator(est)
            .max_iter(3)
            .fit(column(&t).as_ref(), &y)
            .unwrap();
        let p = m
            .predict(Mat::from_fn(3, 1, |i, _| i as f64 * 0.4).as_ref())
            .unwrap();
        for k in 0..3 {
            assert!((p.mean[k] - 2.5).abs() < 1e-6, "{:?}", p.mean);
            assert!(p.noise_var[k].is_finite() && p.noise_var[k] > 0.0);
            // far below the data's magnitude
            assert!(p.noise_var[k] < 1e-3, "{:?}", p.noise_var);
        }
    }
}

#[test]
fn replicate_estimator_needs_replicates() {
    let x: Vec<f64> = (0..10).map(|i| i as f64).collect();
    let y: Vec<f64> = x.iter().map(|v| v.sin()).collect();
    let e = HeteroParams::<splice_gp::SquaredExponential>::default()
        .estimator(Estimator::Replicates)
        .fit(column(&x).as_ref(), &y)
        .unwrap_err();
    assert_eq!(e, HeteroError::TooFewReplicates { input: 0, count: 1 });
}

#[test]
fn invalid_parameters() {
    let x: Vec<f64> = (0..10).map(|i| i as f64).collect();
    let y: Vec<f64> = x.iter().map(|v| v.sin()).collect();
    let bad = [
        HeteroParams::<splice_gp::SquaredExponential>::default().max_iter(0),
        HeteroParams::default().tol_lml(f64::NAN),
        HeteroParams::default().noise_floor(0.0),
        HeteroParams::default().estimator(Estimator::MonteCarlo {
            samples: 0,
            seed: 0,
        }),
    ];
    for p in bad {
        let e = p.fit(column(&x).as_ref(), &y).unwrap_err();
        assert!(matches!(e, HeteroError::InvalidParameter { .. }), "{e:?}");
    }
}

#[test]
fn prediction_with_wrong_columns_is_an_error() {
    let x: Vec<f64> = (0..12).map(|i| i as f64 / 11.0).collect();
    let y: Vec<f64> = x.iter().map(|v| (6.0 * v).sin()).collect();
    let m = fit(&x, &y).unwrap();
    let e = m.predict(Mat::<f64>::zeros(2, 2).as_ref()).unwrap_err();
    assert!(matches!(e, GpError::DimensionMismatch { .. }), "{e:?}");
    let e = m
        .predict(Mat::from_fn(1, 1, |_, _| f64::NAN).as_ref())
        .unwrap_err();
    assert!(matches!(e, GpError::NonFinite { .. }), "{e:?}");
}

/// Issue 9, item 3: y values around 1e200 used to give a "converged" fit with an infinite
/// signal variance, an LML of −inf and NaN predictions. Every estimator now stops with a typed
/// error naming the value and what to do; so does a many-channel fit, naming the channel.
#[test]
fn values_too_large_for_f64_are_an_error_not_a_nan_model() {
    let (x, y) = crate::common::hetero_train();
    let x = &x[..60];
    let big: Vec<f64> = y[..60].iter().map(|v| v * 1e200).collect();
    for est in [
        Estimator::Auto,
        Estimator::ClosedForm,
        Estimator::monte_carlo(1),
    ] {
        let r: Result<HeteroGp, _> = HeteroParams::default()
            .estimator(est)
            .max_iter(3)
            .fit(column(x).as_ref(), &big);
        match r {
            Err(HeteroError::Gp(
                ref e @ GpError::ValueTooLarge {
                    what: "y",
                    index: 0,
                    ..
                },
            )) => {
                assert!(e.to_string().contains("rescale y"), "{est:?}: {e}");
            }
            other => panic!("{est:?}: expected ValueTooLarge for y[0], got {other:?}"),
        }
    }
    // two channels, the second too large: the error says which
    let ys = Mat::from_fn(60, 2, |i, c| if c == 0 { y[i] } else { big[i] });
    let r = splice_gp::fit_channels(
        &HeteroParams::<splice_gp::SquaredExponential>::default().max_iter(3),
        column(x).as_ref(),
        ys.as_ref(),
    );
    match r {
        Err(ref e @ HeteroError::Channel { channel: 1, .. }) => {
            assert!(e.to_string().contains("channel 1"), "{e}");
            assert!(e.to_string().contains("too large"), "{e}");
        }
        other => panic!("expected channel 1 to fail, got {:?}", other.err()),
    }
}

/// Issue 9, item 4: the restart limit of `gp` holds for the homoscedastic start G1 as well.
#[test]
fn too_many_restarts_are_rejected() {
    let (x, y) = crate::common::hetero_train();
    let r: Result<HeteroGp, _> = HeteroParams::default()
        .mean_restarts(1_000_000_000_000)
        .fit(column(&x).as_ref(), &y);
    match r {
        Err(
            ref e @ HeteroError::Stage {
                stage: Stage::Homoscedastic,
                iteration: 0,
                source:
                    GpError::TooManyRestarts {
                        requested: 1_000_000_000_000,
                        max: splice_gp::defaults::MAX_RESTARTS,
                    },
            },
        ) => assert!(
            e.to_string()
                .starts_with("homoscedastic start G1: 1000000000000 random restarts"),
            "{e}"
        ),
        other => panic!("expected TooManyRestarts in G1, got {:?}", other.err()),
    }
}
