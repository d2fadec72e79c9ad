//! Every bad input gets a typed error naming what was wrong (issue 2, item 7).

use faer::Mat;
use splice_gp::FitSpec;
use splice_gp::{
    Bounds, Constant, GpError, GpParams, GroupedData, Kernel, Noise, SquaredExponential,
};

/// `assert!(matches!(value, pattern))` that prints the value found when it fails.
macro_rules! assert_matches {
    ($e:expr, $p:pat) => {
        match $e {
            $p => {}
            ref other => panic!("expected {}, got {other:?}", stringify!($p)),
        }
    };
}

fn params() -> GpParams<splice_gp::PaperKernel> {
    GpParams::new(Constant::new(1.0).unwrap() * SquaredExponential::new(0.3).unwrap())
}

fn data() -> (Mat<f64>, Vec<f64>) {
    let x = Mat::from_fn(8, 1, |i, _| i as f64 / 7.0);
    (x, (0..8).map(|i| (i as f64).cos()).collect())
}

#[test]
fn empty_data() {
    let x = Mat::<f64>::zeros(0, 1);
    assert_matches!(
        params().fit(x.as_ref(), &[]),
        Err(GpError::EmptyData { .. })
    );
    let x0 = Mat::<f64>::zeros(3, 0);
    assert_matches!(
        params().fit(x0.as_ref(), &[1.0, 2.0, 3.0]),
        Err(GpError::EmptyData { .. })
    );
}

#[test]
fn non_finite_values_name_the_index() {
    let (mut x, mut y) = data();
    y[5] = f64::NAN;
    assert_eq!(
        params().fit(x.as_ref(), &y).unwrap_err(),
        GpError::NonFinite {
            what: "y",
            index: 5
        }
    );
    y[5] = 0.0;
    x[(3, 0)] = f64::INFINITY;
    assert_eq!(
        params().fit(x.as_ref(), &y).unwrap_err(),
        GpError::NonFinite {
            what: "x",
            index: 3
        }
    );
    x[(3, 0)] = 0.5;
    let gp = params().fit(x.as_ref(), &y).unwrap();
    let xs = Mat::from_fn(3, 1, |i, _| if i == 2 { f64::NAN } else { 0.0 });
    assert_eq!(
        gp.predict(xs.as_ref()).unwrap_err(),
        GpError::NonFinite {
            what: "test inputs",
            index: 2
        }
    );
    assert_matches!(
        GpParams::new(SquaredExponential::new(1.0).unwrap())
            .prior_mean(splice_gp::PriorMean::Constant(f64::NAN))
            .fit(x.as_ref(), &y),
        Err(GpError::NonFinite { .. })
    );
}

#[test]
fn mismatched_lengths() {
    let (x, y) = data();
    assert_eq!(
        params().fit(x.as_ref(), &y[..7]).unwrap_err(),
        GpError::DimensionMismatch {
            expected: 8,
            got: 7,
            what: "y length vs rows of x"
        }
    );
    let noisy = params().noise(Noise::Fixed(vec![0.1; 5]));
    assert_matches!(
        noisy.fit(x.as_ref(), &y),
        Err(GpError::DimensionMismatch {
            expected: 8,
            got: 5,
            ..
        })
    );
    let gp = params().fit(x.as_ref(), &y).unwrap();
    let xs = Mat::<f64>::zeros(2, 2);
    assert_matches!(
        gp.predict(xs.as_ref()),
        Err(GpError::DimensionMismatch {
            expected: 1,
            got: 2,
            ..
        })
    );
    assert_matches!(
        gp.predict_cov(xs.as_ref()),
        Err(GpError::DimensionMismatch { .. })
    );
    let ard = GpParams::new(SquaredExponential::ard(vec![1.0, 1.0]).unwrap());
    assert_matches!(
        ard.fit(x.as_ref(), &y),
        Err(GpError::DimensionMismatch {
            expected: 2,
            got: 1,
            ..
        })
    );
}

#[test]
fn non_positive_or_non_finite_noise() {
    let (x, y) = data();
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let mut v = vec![0.1; 8];
        v[6] = bad;
        match params().noise(Noise::Fixed(v)).fit(x.as_ref(), &y) {
            Err(GpError::InvalidNoise { index: 6, value }) => {
                assert!(value.to_bits() == bad.to_bits())
            }
            other => panic!("{bad}: {other:?}"),
        }
        assert_matches!(
            params()
                .noise(Noise::homoscedastic(bad))
                .fit(x.as_ref(), &y),
            Err(GpError::InvalidNoise { index: 0, .. })
        );
    }
    assert_matches!(
        GroupedData::from_inputs(x.as_ref(), &y, Some(&[-1.0; 8])),
        Err(GpError::InvalidNoise { index: 0, .. })
    );
}

#[test]
fn invalid_hyperparameter_values_and_bounds() {
    for bad in [0.0, -2.0, f64::NAN, f64::INFINITY] {
        assert_matches!(
            SquaredExponential::new(bad),
            Err(GpError::InvalidHyperparameter {
                name: "length_scale",
                ..
            })
        );
        assert_matches!(
            Constant::new(bad),
            Err(GpError::InvalidHyperparameter {
                name: "constant_value",
                ..
            })
        );
    }
    // empty or NaN intervals
    for b in [
        Bounds::interval(1.0, 1.0),
        Bounds::interval(2.0, 1.0),
        Bounds::interval(f64::NAN, 1.0),
        Bounds::interval(-1.0, 1.0),
        Bounds::interval(1.0, f64::NAN),
    ] {
        assert!(
            matches!(
                SquaredExponential::new(1.0).unwrap().with_bounds(b),
                Err(GpError::InvalidHyperparameter { .. })
            ),
            "{b:?}"
        );
        let (x, y) = data();
        let r = params()
            .noise(Noise::Homoscedastic {
                variance: 0.1,
                bounds: b,
            })
            .fit(x.as_ref(), &y);
        assert!(
            matches!(
                r,
                Err(GpError::InvalidHyperparameter {
                    name: "noise_variance",
                    ..
                })
            ),
            "{b:?}: {r:?}"
        );
    }
}

#[test]
fn wrong_number_of_hyperparameters() {
    let mut k = Constant::new(1.0).unwrap() * SquaredExponential::new(0.3).unwrap();
    assert_eq!(
        k.set_theta(&[0.0]).unwrap_err(),
        GpError::ThetaLength {
            expected: 2,
            got: 1
        }
    );
    let (x, y) = data();
    let gp = params().fit(x.as_ref(), &y).unwrap();
    assert_eq!(
        gp.log_marginal_likelihood_at(&[0.0, 0.0]).unwrap_err(),
        GpError::ThetaLength {
            expected: 3,
            got: 2
        }
    );
    assert_eq!(
        gp.log_marginal_likelihood_at(&[0.0, f64::NAN, 0.0])
            .unwrap_err(),
        GpError::NonFinite {
            what: "theta",
            index: 1
        }
    );
}

#[test]
fn infinite_bounds_with_restarts() {
    let (x, y) = data();
    let k = Constant::new(1.0).unwrap()
        * SquaredExponential::new(0.3)
            .unwrap()
            .with_bounds(Bounds::interval(0.0, f64::INFINITY))
            .unwrap();
    let p = GpParams::new(k);
    // fine without restarts (unbounded optimisation)...
    let unbounded = p.clone().fit(x.as_ref(), &y);
    assert!(unbounded.is_ok(), "{:?}", unbounded.err());
    // ...but restarts need somewhere to draw from
    match p.restarts(2).fit(x.as_ref(), &y) {
        Err(GpError::InfiniteBoundsWithRestarts { index: 1, lo, hi }) => {
            assert!(lo == f64::NEG_INFINITY && hi == f64::INFINITY)
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn errors_display_what_was_wrong() {
    let e = GpError::NonFinite {
        what: "y",
        index: 5,
    };
    assert_eq!(e.to_string(), "non-finite value in y at index 5");
    let c = GpError::Channel {
        channel: 3,
        source: Box::new(e),
    };
    assert!(c.to_string().contains("channel 3"));
}

#[test]
fn failed_choleskys_inside_the_objective_are_bad_values_not_aborts() {
    // duplicated inputs, a vanishing fixed noise and no reduction: every Gram matrix is
    // singular, so every evaluation fails; the optimiser must return, and the fit must say so
    let x = Mat::from_fn(6, 1, |i, _| (i / 2) as f64);
    let y = [0.0, 0.1, 1.0, 1.1, 2.0, 2.1];
    let p = params()
        .noise(Noise::Fixed(vec![1e-300; 6]))
        .reduction(splice_gp::Reduction::Off)
        .restarts(2);
    assert_matches!(p.fit(x.as_ref(), &y), Err(GpError::OptimizerFailed { .. }));
    // the same data reduced is well posed (the group means carry the noise), and fits
    let ok = params()
        .noise(Noise::Fixed(vec![1e-3; 6]))
        .restarts(2)
        .fit(x.as_ref(), &y)
        .unwrap();
    assert!(ok.log_marginal_likelihood().is_finite());
}

/// Issue 9, item 3: y values around 1e200 used to end in "optimisation failed after 0
/// iterations (last value -inf)"; they are named up front, with what to do.
#[test]
fn values_too_large_for_f64_are_named_before_the_fit() {
    let (x, y) = data();
    let mut big: Vec<f64> = y.iter().map(|v| v * 1e200).collect();
    big[0] = 1.0; // the first too-large value is at index 1
    for (name, r) in [
        (
            "paper",
            GpParams::<splice_gp::PaperKernel>::paper()
                .fit(x.as_ref(), &big)
                .map(|_| ()),
        ),
        ("fit", params().fit(x.as_ref(), &big).map(|_| ())),
        (
            "state space",
            GpParams::new(Constant::new(1.0).unwrap() * splice_gp::Matern32::new(0.3).unwrap())
                .fit(x.as_ref(), &big)
                .map(|_| ()),
        ),
    ] {
        match r {
            Err(
                ref e @ GpError::ValueTooLarge {
                    what: "y",
                    index: 1,
                    value,
                    max,
                },
            ) => {
                assert_eq!(value.to_bits(), big[1].to_bits(), "{name}");
                assert_eq!(
                    max.to_bits(),
                    splice_gp::defaults::MAX_ABS_VALUE.to_bits(),
                    "{name}"
                );
                let msg = e.to_string();
                assert!(msg.contains("rescale y"), "{name}: {msg}");
            }
            other => panic!("{name}: expected ValueTooLarge for y[1], got {other:?}"),
        }
    }
    let mut xb = x.clone();
    xb[(4, 0)] = -1e151;
    let r = params().fit(xb.as_ref(), &y);
    assert!(
        matches!(
            r,
            Err(GpError::ValueTooLarge {
                what: "x",
                index: 4,
                ..
            })
        ),
        "{r:?}"
    );
    for kernel_ss in [false, true] {
        let p = if kernel_ss {
            GpParams::new(Constant::new(1.0).unwrap() * splice_gp::Matern32::new(0.3).unwrap())
                .prior_mean(splice_gp::PriorMean::Constant(1e200))
                .fit(x.as_ref(), &y)
                .map(|_| ())
        } else {
            params()
                .prior_mean(splice_gp::PriorMean::Constant(1e200))
                .fit(x.as_ref(), &y)
                .map(|_| ())
        };
        assert!(
            matches!(
                p,
                Err(GpError::ValueTooLarge {
                    what: "prior mean",
                    ..
                })
            ),
            "state space {kernel_ss}: {p:?}"
        );
    }
    // test inputs: dense and state-space predictions
    let xs = Mat::from_fn(2, 1, |i, _| if i == 1 { 1e200 } else { 0.5 });
    let dense = params().fit(x.as_ref(), &y).unwrap();
    let ss = GpParams::new(Constant::new(1.0).unwrap() * splice_gp::Matern32::new(0.3).unwrap())
        .fit(x.as_ref(), &y)
        .unwrap();
    assert!(ss.is_state_space());
    for (name, r) in [
        ("dense", dense.predict(xs.as_ref())),
        ("state space", ss.predict(xs.as_ref())),
    ] {
        assert!(
            matches!(
                r,
                Err(GpError::ValueTooLarge {
                    what: "test inputs",
                    index: 1,
                    ..
                })
            ),
            "{name}: {r:?}"
        );
    }
}

/// Issue 9, item 3: the backstop behind the up-front check. Values allowed one by one
/// (|y| = 1e150) with a tiny fixed signal and noise variance (1e-10 each) make y'K⁻¹y overflow
/// (40 × 1e300 / 2e-10): the LML is −inf, and that is an error naming the LML, never a fitted
/// model with an LML of −inf.
#[test]
fn a_non_finite_lml_is_an_error_not_a_fit() {
    let x = Mat::from_fn(40, 1, |i, _| i as f64);
    let y: Vec<f64> = (0..40)
        .map(|i| if i % 2 == 0 { 1e150 } else { -1e150 })
        .collect();
    let fixed = |v| {
        Constant::new(v)
            .unwrap()
            .with_bounds(Bounds::Fixed)
            .unwrap()
    };
    let noise = Noise::Homoscedastic {
        variance: 1e-10,
        bounds: Bounds::Fixed,
    };
    let se = GpParams::new(
        fixed(1e-10)
            * SquaredExponential::new(0.1)
                .unwrap()
                .with_bounds(Bounds::Fixed)
                .unwrap(),
    )
    .noise(noise.clone())
    .fit(x.as_ref(), &y);
    let m32 = GpParams::new(
        fixed(1e-10)
            * splice_gp::Matern32::new(0.1)
                .unwrap()
                .with_bounds(Bounds::Fixed)
                .unwrap(),
    )
    .noise(noise)
    .fit(x.as_ref(), &y);
    for (name, r) in [("dense", se.map(|_| ())), ("state space", m32.map(|_| ()))] {
        match r {
            Err(
                ref e @ GpError::NonFiniteResult {
                    quantity: "log marginal likelihood",
                    value,
                    ..
                },
            ) => {
                assert!(value.is_infinite() || value.is_nan(), "{name}: {value}");
                assert!(e.to_string().contains("rescale"), "{name}: {e}");
            }
            other => panic!("{name}: expected NonFiniteResult for the LML, got {other:?}"),
        }
    }
}

/// Issue 9, item 4: 10¹² restarts used to allocate every start up front and run out of memory;
/// any count above the documented maximum is rejected before anything is drawn (10¹² starts
/// drawn first would exhaust the memory before any error could be returned).
#[test]
fn too_many_restarts_are_rejected_at_once() {
    let (x, y) = data();
    let huge = 1_000_000_000_000usize;
    for (name, r) in [
        (
            "dense",
            params().restarts(huge).fit(x.as_ref(), &y).map(|_| ()),
        ),
        (
            "state space",
            GpParams::new(Constant::new(1.0).unwrap() * splice_gp::Matern52::new(0.3).unwrap())
                .restarts(huge)
                .fit(x.as_ref(), &y)
                .map(|_| ()),
        ),
        (
            "one above the maximum",
            params()
                .restarts(splice_gp::defaults::MAX_RESTARTS + 1)
                .fit(x.as_ref(), &y)
                .map(|_| ()),
        ),
    ] {
        match r {
            Err(ref e @ GpError::TooManyRestarts { requested, max }) => {
                assert!(requested > max, "{name}");
                assert_eq!(max, splice_gp::defaults::MAX_RESTARTS, "{name}");
                assert!(e.to_string().contains("use fewer restarts"), "{name}: {e}");
            }
            other => panic!("{name}: expected TooManyRestarts, got {other:?}"),
        }
    }
}
