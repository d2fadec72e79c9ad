//! Fixture loading shared by the tests.

use faer::Mat;

const HETERO_CSV: &str = include_str!("../fixtures/hetero_1d.csv");
const HETERO_TEST_CSV: &str = include_str!("../fixtures/hetero_1d_test.csv");
const LFD_CSV: &str = include_str!("../fixtures/lfd_grasp_empty.csv");
const LFD_JSON: &str = include_str!("../fixtures/lfd_channels.json");

fn rows(text: &str) -> Vec<Vec<f64>> {
    let mut rdr = csv::Reader::from_reader(text.as_bytes());
    rdr.records()
        .map(|r| {
            r.unwrap()
                .iter()
                .map(|v| v.parse::<f64>().unwrap())
                .collect()
        })
        .collect()
}

/// hetero_1d training data (x, y).
pub(crate) fn hetero_train() -> (Vec<f64>, Vec<f64>) {
    let r = rows(HETERO_CSV);
    (
        r.iter().map(|v| v[0]).collect(),
        r.iter().map(|v| v[1]).collect(),
    )
}

/// The test grid: x, mean_true, sd_true, y_sample.
pub(crate) struct HeteroTest {
    pub(crate) x: Vec<f64>,
    pub(crate) sd_true: Vec<f64>,
    pub(crate) y_sample: Vec<f64>,
}

pub(crate) fn hetero_test() -> HeteroTest {
    let r = rows(HETERO_TEST_CSV);
    HeteroTest {
        x: r.iter().map(|v| v[0]).collect(),
        sd_true: r.iter().map(|v| v[2]).collect(),
        y_sample: r.iter().map(|v| v[3]).collect(),
    }
}

/// The LfD fixture: t (N = 400) and the 11 channels.
pub(crate) fn lfd() -> (Vec<f64>, Vec<Vec<f64>>) {
    let r = rows(LFD_CSV);
    let t = r.iter().map(|v| v[1]).collect();
    let ch = (0..11)
        .map(|c| r.iter().map(|v| v[2 + c]).collect())
        .collect();
    (t, ch)
}

/// Window bounds (first, last) from lfd_channels.json: grasp and empty.
pub(crate) fn lfd_windows() -> ((usize, usize), (usize, usize)) {
    let j: serde_json::Value = serde_json::from_str(LFD_JSON).unwrap();
    let w = |k: &str| {
        let a = j[k].as_array().unwrap();
        (
            a[0].as_u64().unwrap() as usize,
            a[1].as_u64().unwrap() as usize,
        )
    };
    (w("grasp_window_samples"), w("empty_window_samples"))
}

pub(crate) fn column(v: &[f64]) -> Mat<f64> {
    Mat::from_fn(v.len(), 1, |i, _| v[i])
}

pub(crate) fn nlpd(y: &[f64], mean: &[f64], var: &[f64]) -> f64 {
    let ln2pi = (2.0 * std::f64::consts::PI).ln();
    y.iter()
        .zip(mean)
        .zip(var)
        .map(|((y, m), v)| 0.5 * (ln2pi + v.ln()) + 0.5 * (y - m).powi(2) / v)
        .sum::<f64>()
        / y.len() as f64
}

pub(crate) fn rmse(a: &[f64], b: &[f64]) -> f64 {
    (a.iter().zip(b).map(|(a, b)| (a - b).powi(2)).sum::<f64>() / a.len() as f64).sqrt()
}
