//! Two real LASA handwriting demonstrations (`tests/data/README.md`): read, validate, resample,
//! align.

use splice_lfd::demo::{Alignment, DtwParams, prepare, read_set};

use crate::data;

fn mean_distance(a: &[Vec<f64>], b: &[Vec<f64>]) -> f64 {
    let n = a[0].len();
    (0..n)
        .map(|k| ((a[0][k] - b[0][k]).powi(2) + (a[1][k] - b[1][k]).powi(2)).sqrt())
        .sum::<f64>()
        / n as f64
}

#[test]
fn two_lasa_angle_demos() {
    let demos = read_set(&[data("lasa_angle_0.csv"), data("lasa_angle_1.csv")]).unwrap();
    for d in &demos {
        assert_eq!(d.len(), 201);
        assert_eq!(d.channel_names(), &["x".to_string(), "y".to_string()]);
        assert_eq!(d.object("goal").unwrap().position, vec![0.0, 0.0]);
    }
    assert!((demos[0].duration() - 2.451473).abs() < 1e-12);
    assert!((demos[1].duration() - 2.968538).abs() < 1e-12);

    let plain = prepare(&demos, 100, &Alignment::None).unwrap();
    for (r, d) in plain.demos.iter().zip(&demos) {
        let start = &d.object("start").unwrap().position;
        assert_eq!((r.channels[0][0], r.channels[1][0]), (start[0], start[1]));
        assert_eq!((r.channels[0][99], r.channels[1][99]), (0.0, 0.0)); // ends at the attractor
    }
    let dtw = prepare(&demos, 100, &Alignment::Dtw(DtwParams::default())).unwrap();
    assert!(dtw.warps[1].mean_shift > 0.0);
    let before = mean_distance(&plain.demos[1].channels, &plain.demos[0].channels);
    let after = mean_distance(&dtw.demos[1].channels, &dtw.demos[0].channels);
    // 2.89 mm unaligned, 1.83 mm after DTW (mean shift 0.022 of normalised time).
    assert!(after < before, "{before} -> {after}");
}
