//! Resampling and DTW alignment.

use splice_lfd::DemoError;
use splice_lfd::demo::align::align_to;
use splice_lfd::demo::{Alignment, Demonstration, DtwParams, SceneObject, prepare};

use std::f64::consts::PI;

/// Two channels in very different units (mm and rad-like), so z-scoring matters.
fn shape(s: f64) -> [f64; 2] {
    [1000.0 * (2.0 * PI * s).sin(), 0.01 * (3.0 * PI * s).cos()]
}

/// A monotone time warp of [0, 1] onto itself (w' = 1 − 0.12·2π cos(2πs) > 0).
fn warp(s: f64) -> f64 {
    s - 0.12 * (2.0 * PI * s).sin()
}

fn inverse_warp(y: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if warp(mid) < y { lo = mid } else { hi = mid }
    }
    0.5 * (lo + hi)
}

fn sampled(name: &str, n: usize, duration: f64, w: &dyn Fn(f64) -> f64) -> Demonstration {
    let s: Vec<f64> = (0..n).map(|k| k as f64 / (n - 1) as f64).collect();
    let values: Vec<[f64; 2]> = s.iter().map(|&x| shape(w(x))).collect();
    Demonstration::new(
        name,
        s.iter().map(|x| 0.5 + x * duration).collect(),
        vec!["x_mm".into(), "angle".into()],
        vec![
            values.iter().map(|v| v[0]).collect(),
            values.iter().map(|v| v[1]).collect(),
        ],
        vec![SceneObject::at("cup", &[1.0, 2.0])],
    )
    .unwrap()
}

/// RMS over steps and channels of the error relative to each channel's range.
fn relative_rms(a: &[Vec<f64>], b: &[Vec<f64>]) -> f64 {
    let mut total = 0.0;
    for (ca, cb) in a.iter().zip(b) {
        let range = cb.iter().cloned().fold(f64::MIN, f64::max)
            - cb.iter().cloned().fold(f64::MAX, f64::min);
        total += ca
            .iter()
            .zip(cb)
            .map(|(x, y)| ((x - y) / range).powi(2))
            .sum::<f64>()
            / ca.len() as f64;
    }
    (total / a.len() as f64).sqrt()
}

#[test]
fn aligning_a_demo_to_itself_is_the_identity() {
    let d = sampled("d", 80, 2.0, &|s| s);
    let (aligned, w) = align_to(&d, &d, None).unwrap();
    assert_eq!(
        (w.mean_shift, w.max_shift, w.cost, w.path_len),
        (0.0, 0.0, 0.0, 80)
    );
    for (a, b) in aligned.times().iter().zip(d.times()) {
        assert!((a - b).abs() < 1e-12);
    }
    assert_eq!(aligned.channels(), d.channels());
    assert_eq!(aligned.objects(), d.objects());
}

#[test]
fn time_warped_copy_aligns_back() {
    let reference = sampled("ref", 120, 2.0, &|s| s);
    let copy = sampled("copy", 90, 3.5, &warp);
    let steps = 100;
    let target = reference.resample(steps).unwrap();
    let unaligned = copy.resample(steps).unwrap();
    let (aligned, w) = align_to(&reference, &copy, None).unwrap();
    let aligned = aligned.resample(steps).unwrap();
    let before = relative_rms(&unaligned.channels, &target.channels);
    let after = relative_rms(&aligned.channels, &target.channels);
    assert!(after < 0.02, "after {after}");
    assert!(after < 0.1 * before, "before {before}, after {after}");
    // The duration is the copy's own, so reproduction can be re-timed.
    assert!((aligned.duration - 3.5).abs() < 1e-12);
    // The reported warp matches the true one: τ(s) = w⁻¹(s).
    let expected: f64 = (0..120)
        .map(|i| {
            let s = i as f64 / 119.0;
            (inverse_warp(s) - s).abs()
        })
        .sum::<f64>()
        / 120.0;
    assert!(
        (w.mean_shift - expected).abs() < 0.15 * expected,
        "{} vs {expected}",
        w.mean_shift
    );
}

#[test]
fn band_limits_the_warp() {
    let reference = sampled("ref", 120, 2.0, &|s| s);
    let copy = sampled("copy", 90, 3.5, &warp);
    let (_, free) = align_to(&reference, &copy, None).unwrap();
    let (_, wide) = align_to(&reference, &copy, Some(0.3)).unwrap();
    let (_, narrow) = align_to(&reference, &copy, Some(0.01)).unwrap();
    // The true warp stays within 0.12 of the diagonal, so a 0.3 band finds the same path.
    assert_eq!(wide, free);
    // A one-cell band: |τ − s| ≤ 2 / (M − 1) (the band is rounded outwards to whole cells).
    assert!(
        narrow.max_shift <= 2.0 / 89.0 + 1e-12,
        "{}",
        narrow.max_shift
    );
    assert!(narrow.cost > free.cost);
}

#[test]
fn long_demonstrations_are_capped_for_dtw() {
    let a = sampled("a", 2600, 1.0, &|s| s);
    let b = sampled("b", 2300, 1.2, &warp);
    let (aligned, w) = align_to(&a, &b, Some(0.2)).unwrap();
    assert_eq!(aligned.len(), splice_lfd::defaults::DTW_MAX_SAMPLES);
    assert!(w.mean_shift > 0.05);
    let after = relative_rms(
        &aligned.resample(100).unwrap().channels,
        &a.resample(100).unwrap().channels,
    );
    assert!(after < 0.01, "{after}");
}

#[test]
fn prepare_with_dtw_keeps_reference_and_durations() {
    let demos = [
        sampled("a", 60, 1.0, &warp),
        sampled("b", 120, 2.0, &|s| s),
        sampled("c", 70, 3.0, &|s| s * s),
    ];
    let set = prepare(
        &demos,
        50,
        &Alignment::Dtw(DtwParams {
            reference: 1,
            band: None,
        }),
    )
    .unwrap();
    assert_eq!(set.warps.len(), 3);
    assert_eq!(set.warps[1].mean_shift.to_bits(), 0);
    assert!(set.warps[0].mean_shift > 0.01 && set.warps[2].mean_shift > 0.01);
    assert_eq!(set.demos[1], demos[1].resample(50).unwrap());
    for (r, d) in set.demos.iter().zip(&demos) {
        assert_eq!(r.steps(), 50);
        assert!((r.duration - d.duration()).abs() < 1e-12);
        assert_eq!(r.source, d.source());
    }
    let plain = prepare(&demos, 50, &Alignment::None).unwrap();
    assert!(plain.warps.is_empty());
}

#[test]
fn resampling_keeps_end_points_and_lines() {
    let d = Demonstration::new(
        "d",
        vec![0.0, 0.1, 1.0, 4.0],
        vec!["x".into()],
        vec![vec![2.0, 2.1, 3.0, 6.0]],
        vec![],
    )
    .unwrap();
    let r = d.resample(7).unwrap();
    assert_eq!(r.s.first(), Some(&0.0));
    assert_eq!(r.s.last(), Some(&1.0));
    for k in 0..7 {
        assert!((r.channels[0][k] - (2.0 + r.time(k))).abs() < 1e-12);
    }
    assert_eq!(
        d.resample_default().steps(),
        splice_lfd::defaults::RESAMPLE_STEPS
    );
    assert!(matches!(
        d.resample(1),
        Err(DemoError::TooFewSteps { steps: 1 })
    ));
}

#[test]
fn alignment_errors() {
    let demos = [sampled("a", 20, 1.0, &|s| s), sampled("b", 20, 1.0, &|s| s)];
    let dtw = |reference, band| Alignment::Dtw(DtwParams { reference, band });
    assert!(matches!(
        prepare(&demos, 10, &dtw(2, None)),
        Err(DemoError::BadReference {
            reference: 2,
            count: 2
        })
    ));
    for band in [0.0, -0.1, 1.5, f64::NAN] {
        assert!(
            matches!(
                prepare(&demos, 10, &dtw(0, Some(band))),
                Err(DemoError::BadBand { .. })
            ),
            "{band}"
        );
    }
    assert!(matches!(
        prepare(&demos, 1, &Alignment::None),
        Err(DemoError::TooFewSteps { steps: 1 })
    ));
    assert!(matches!(
        prepare(&[], 10, &Alignment::None),
        Err(DemoError::NoDemonstrations)
    ));
    let other = Demonstration::new(
        "o",
        vec![0.0, 1.0],
        vec!["y".into()],
        vec![vec![0.0, 1.0]],
        vec![],
    )
    .unwrap();
    assert!(matches!(
        align_to(&demos[0], &other, None),
        Err(DemoError::ChannelsDiffer { .. })
    ));
}
