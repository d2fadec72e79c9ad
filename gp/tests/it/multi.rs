//! Multi-output fits through the one fit trait, and data-scaled specs built once.

use faer::Mat;
use splice_gp::{
    Bounds, Constant, FitSpec, GpError, GpParams, LengthScaleKernel, LengthScales, Matern52, Noise,
    PaperKernel, PriorMean, SquaredExponential, StateSpaceParams, Units, fit_channels,
};

use crate::common::{column, lfd};

/// The paper's parameters built the way `GpParams::paper(x, y)` built them before the spec
/// held no data: absolute starts and bounds computed from var(y) and span(x) by hand.
fn paper_by_hand<B: LengthScaleKernel>(t: &[f64], y: &[f64]) -> GpParams<PaperKernel<B>> {
    let n = y.len() as f64;
    let mean = y.iter().sum::<f64>() / n;
    let v = y.iter().map(|a| (a - mean).powi(2)).sum::<f64>() / n;
    let (lo, hi) = t
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &c| {
            (a.min(c), b.max(c))
        });
    let s = hi - lo;
    let signal = Constant::new(1.0 * v)
        .unwrap()
        .with_bounds(Bounds::interval(1e-5 * v, 1e5 * v))
        .unwrap();
    let ls = LengthScales::isotropic(0.1 * s)
        .unwrap()
        .with_bounds(Bounds::interval(1e-5 * s, 1e5 * s))
        .unwrap();
    GpParams::new(signal * B::from_length_scales(ls))
        .noise(Noise::Homoscedastic {
            variance: 0.1 * v,
            bounds: Bounds::interval(1e-5 * v, 1e5 * v),
        })
        .prior_mean(PriorMean::DataMean)
        .restarts(3)
}

/// The data-free spec resolves exactly the starts and bounds the data-taking constructor did:
/// the fits are equal bit for bit (dense SE and state-space Matérn-5/2 on the LfD fixture).
#[test]
fn data_scaled_spec_fits_the_numbers_of_before() {
    let (t, ys) = lfd();
    let x = column(&t);
    for c in [0, 3, 7] {
        let y = &ys[c];
        let by_hand = paper_by_hand::<SquaredExponential>(&t, y);
        assert_eq!(
            GpParams::<PaperKernel>::paper()
                .resolved(x.as_ref(), y)
                .unwrap()
                .into_owned(),
            by_hand.clone().units(Units::Absolute)
        );
        let a = GpParams::<PaperKernel>::paper().fit(x.as_ref(), y).unwrap();
        let b = by_hand.fit(x.as_ref(), y).unwrap();
        assert_eq!(a.theta(), b.theta(), "channel {c}");
        assert_eq!(
            a.log_marginal_likelihood().to_bits(),
            b.log_marginal_likelihood().to_bits()
        );
        let m = GpParams::<PaperKernel<Matern52>>::paper()
            .fit(x.as_ref(), y)
            .unwrap();
        let mb = paper_by_hand::<Matern52>(&t, y).fit(x.as_ref(), y).unwrap();
        assert!(m.is_state_space());
        assert_eq!(m.theta(), mb.theta(), "channel {c} (state space)");
        // the state-space spec's own defaults are the same model
        let s = StateSpaceParams::default().fit(x.as_ref(), y).unwrap();
        assert_eq!(s.theta(), m.theta(), "channel {c} (StateSpaceParams)");
    }
}

#[test]
fn parallel_channels_equal_one_by_one_fits() {
    let (t, ys) = lfd();
    let x = column(&t);
    let y = Mat::from_fn(t.len(), 4, |i, c| ys[c][i]);
    let spec = GpParams::<PaperKernel>::paper();
    let many = fit_channels(&spec, x.as_ref(), y.as_ref()).unwrap();
    assert_eq!(many.len(), 4);
    for (c, gp) in many.iter().enumerate() {
        let single = spec.fit(x.as_ref(), &ys[c]).unwrap();
        assert_eq!(gp.theta(), single.theta(), "channel {c}");
        assert_eq!(
            gp.log_marginal_likelihood().to_bits(),
            single.log_marginal_likelihood().to_bits()
        );
    }
    // the same for the state-space spec, and through a trait object
    let ss: Box<dyn FitSpec<Model = splice_gp::StateSpaceGp, Error = GpError>> =
        Box::new(StateSpaceParams::default());
    let many = fit_channels(ss.as_ref(), x.as_ref(), y.as_ref()).unwrap();
    for (c, gp) in many.iter().enumerate() {
        let single = StateSpaceParams::default().fit(x.as_ref(), &ys[c]).unwrap();
        assert_eq!(gp, &single, "channel {c}");
    }
}

/// One spec fits channels of very different scales, each from its own data-scaled start: a
/// channel scaled by 2⁵ (exact in floating point) gets σ_f² and σ_n² scaled by 2¹⁰, the same
/// length scale, and the LML shifted by −N ln 2⁵; a spec in absolute units does not adapt.
#[test]
fn a_spec_built_once_scales_its_defaults_per_channel() {
    let (t, ys) = lfd();
    let x = column(&t);
    let k = 32.0;
    let y = Mat::from_fn(
        t.len(),
        2,
        |i, c| if c == 0 { ys[2][i] } else { k * ys[2][i] },
    );
    let fits = fit_channels(&GpParams::<PaperKernel>::paper(), x.as_ref(), y.as_ref()).unwrap();
    let (a, b) = (&fits[0], &fits[1]);
    let ratio = |p: f64, q: f64| q / p;
    let tol = 1e-6;
    assert!((ratio(a.kernel().k1.value(), b.kernel().k1.value()) / (k * k) - 1.0).abs() < tol);
    assert!(
        (ratio(a.noise_variance().unwrap(), b.noise_variance().unwrap()) / (k * k) - 1.0).abs()
            < tol
    );
    let (la, lb) = (
        a.kernel().k2.length_scales().values()[0],
        b.kernel().k2.length_scales().values()[0],
    );
    assert!((lb / la - 1.0).abs() < tol, "{la} vs {lb}");
    let shift = -(t.len() as f64) * k.ln();
    let dl = b.log_marginal_likelihood() - a.log_marginal_likelihood();
    assert!((dl - shift).abs() < 1e-6 * shift.abs(), "{dl} vs {shift}");
    // the inputs scaled too: the length scale follows the span
    let t10: Vec<f64> = t.iter().map(|v| v * 8.0).collect();
    let c = GpParams::<PaperKernel>::paper()
        .fit(column(&t10).as_ref(), &ys[2])
        .unwrap();
    let lc = c.kernel().k2.length_scales().values()[0];
    assert!((lc / la / 8.0 - 1.0).abs() < tol, "{la} vs {lc}");
    // the starts each channel was fitted from: its own var(y); in absolute units, the given 1
    let spec = GpParams::<PaperKernel>::paper();
    let var = |y: &[f64]| {
        let m = y.iter().sum::<f64>() / y.len() as f64;
        y.iter().map(|v| (v - m).powi(2)).sum::<f64>() / y.len() as f64
    };
    for c in 0..2 {
        let yc: Vec<f64> = (0..t.len()).map(|i| y[(i, c)]).collect();
        let start = spec.resolved(x.as_ref(), &yc).unwrap().kernel().k1.value();
        assert_eq!(start.to_bits(), var(&yc).to_bits(), "channel {c}");
        let fixed = spec.clone().units(Units::Absolute);
        assert_eq!(
            fixed
                .resolved(x.as_ref(), &yc)
                .unwrap()
                .kernel()
                .k1
                .value()
                .to_bits(),
            1f64.to_bits()
        );
    }
}

#[test]
fn a_bad_channel_is_named() {
    let (t, ys) = lfd();
    let x = column(&t);
    let y = Mat::from_fn(t.len(), 3, |i, c| {
        if c == 2 && i == 17 {
            f64::NAN
        } else {
            ys[c][i]
        }
    });
    let p = GpParams::<PaperKernel>::paper();
    match fit_channels(&p, x.as_ref(), y.as_ref()) {
        Err(GpError::Channel { channel: 2, source }) => assert_eq!(
            *source,
            GpError::NonFinite {
                what: "y",
                index: 17
            }
        ),
        other => panic!("{other:?}"),
    }
    // issue 9, item 3: a channel too large for f64 is named, with the cause
    let y = Mat::from_fn(
        t.len(),
        3,
        |i, c| if c == 1 { ys[c][i] * 1e200 } else { ys[c][i] },
    );
    match fit_channels(&p, x.as_ref(), y.as_ref()) {
        Err(
            ref e @ GpError::Channel {
                channel: 1,
                ref source,
            },
        ) => {
            assert!(
                matches!(
                    **source,
                    GpError::ValueTooLarge {
                        what: "y",
                        index: 0,
                        ..
                    }
                ),
                "{source:?}"
            );
            assert!(e.to_string().starts_with("channel 1: y value"), "{e}");
        }
        other => panic!("expected channel 1 to be too large, got {:?}", other.err()),
    }
    let wrong = Mat::<f64>::zeros(5, 2);
    assert!(matches!(
        fit_channels(&p, x.as_ref(), wrong.as_ref()),
        Err(GpError::DimensionMismatch { .. })
    ));
    let none = Mat::<f64>::zeros(t.len(), 0);
    assert!(matches!(
        fit_channels(&p, x.as_ref(), none.as_ref()),
        Err(GpError::EmptyData { .. })
    ));
}

/// Specs of different model types, erased to one type, fit side by side.
#[test]
fn erased_specs_of_different_models_share_one_type() {
    type Spec =
        Box<dyn FitSpec<Model = Box<dyn splice_gp::Regressor + Send + Sync>, Error = GpError>>;
    let (t, ys) = lfd();
    let x = column(&t);
    let specs: Vec<Spec> = vec![
        Box::new(GpParams::<PaperKernel>::paper().erased()),
        Box::new(StateSpaceParams::default().erased()),
    ];
    let exact = GpParams::<PaperKernel>::paper()
        .fit(x.as_ref(), &ys[1])
        .unwrap();
    let ss = StateSpaceParams::default().fit(x.as_ref(), &ys[1]).unwrap();
    let fits: Vec<_> = specs
        .iter()
        .map(|s| s.fit(x.as_ref(), &ys[1]).unwrap())
        .collect();
    assert_eq!(
        fits[0].log_marginal_likelihood().to_bits(),
        exact.log_marginal_likelihood().to_bits()
    );
    assert_eq!(
        fits[1].log_marginal_likelihood().to_bits(),
        ss.log_marginal_likelihood().to_bits()
    );
    let p = fits[1].predict(x.as_ref()).unwrap();
    assert_eq!(p, splice_gp::Regressor::predict(&ss, x.as_ref()).unwrap());
    // a bad channel through the erased spec is still named
    let y = Mat::from_fn(t.len(), 2, |i, c| {
        if c == 1 && i == 3 { f64::NAN } else { ys[c][i] }
    });
    assert!(matches!(
        fit_channels(specs[1].as_ref(), x.as_ref(), y.as_ref()),
        Err(GpError::Channel { channel: 1, .. })
    ));
}
