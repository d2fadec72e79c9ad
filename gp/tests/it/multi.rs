//! Multi-output fits.

use faer::Mat;
use splice_gp::{GpError, GpParams, PaperKernel, fit_channels};

use crate::common::{column, lfd};

#[test]
fn parallel_channels_equal_one_by_one_fits() {
    let (t, ys) = lfd();
    let x = column(&t);
    let y = Mat::from_fn(t.len(), 4, |i, c| ys[c][i]);
    let many = fit_channels(x.as_ref(), y.as_ref(), |_, y| {
        GpParams::<PaperKernel>::paper(x.as_ref(), y)
    })
    .unwrap();
    assert_eq!(many.len(), 4);
    for (c, gp) in many.iter().enumerate() {
        let single = GpParams::<PaperKernel>::paper(x.as_ref(), &ys[c])
            .unwrap()
            .fit(x.as_ref(), &ys[c])
            .unwrap();
        assert_eq!(gp.theta(), single.theta(), "channel {c}");
        assert_eq!(
            gp.log_marginal_likelihood().to_bits(),
            single.log_marginal_likelihood().to_bits()
        );
    }
}

#[test]
fn fit_many_matches_sequential() {
    let (t, ys) = lfd();
    let x = column(&t);
    let y = Mat::from_fn(t.len(), 3, |i, c| ys[c][i]);
    let p = GpParams::<PaperKernel>::paper(x.as_ref(), &ys[0]).unwrap();
    let a = p.fit_many(x.as_ref(), y.as_ref()).unwrap();
    let b = p.fit_many_sequential(x.as_ref(), y.as_ref()).unwrap();
    for (ga, gb) in a.iter().zip(&b) {
        assert_eq!(ga.theta(), gb.theta());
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
    let p = GpParams::<PaperKernel>::paper(x.as_ref(), &ys[0]).unwrap();
    match p.fit_many(x.as_ref(), y.as_ref()) {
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
    let r = fit_channels(x.as_ref(), y.as_ref(), |_, yc| {
        GpParams::<PaperKernel>::paper(x.as_ref(), yc)
    });
    match r {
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
        p.fit_many(x.as_ref(), wrong.as_ref()),
        Err(GpError::DimensionMismatch { .. })
    ));
    let none = Mat::<f64>::zeros(t.len(), 0);
    assert!(matches!(
        p.fit_many(x.as_ref(), none.as_ref()),
        Err(GpError::EmptyData { .. })
    ));
}
