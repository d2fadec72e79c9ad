//! Fixture loading and random data shared by the tests.

use faer::Mat;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

pub(crate) const LFD_CSV: &str = include_str!("../fixtures/lfd_grasp_empty.csv");
pub(crate) const HETERO_CSV: &str = include_str!("../fixtures/hetero_1d.csv");
pub(crate) const SKLEARN_JSON: &str = include_str!("../fixtures/sklearn_lfd.json");

/// The LfD fixture: t (N) and the 11 channels (N each).
pub(crate) fn lfd() -> (Vec<f64>, Vec<Vec<f64>>) {
    let mut rdr = csv::Reader::from_reader(LFD_CSV.as_bytes());
    let mut t = Vec::new();
    let mut ch = vec![Vec::new(); 11];
    for rec in rdr.records() {
        let rec = rec.unwrap();
        t.push(rec[1].parse::<f64>().unwrap());
        for (c, col) in ch.iter_mut().enumerate() {
            col.push(rec[2 + c].parse::<f64>().unwrap());
        }
    }
    (t, ch)
}

pub(crate) fn column(v: &[f64]) -> Mat<f64> {
    Mat::from_fn(v.len(), 1, |i, _| v[i])
}

pub(crate) fn sklearn() -> serde_json::Value {
    serde_json::from_str(SKLEARN_JSON).unwrap()
}

pub(crate) fn standardise(y: &[f64]) -> (Vec<f64>, f64, f64) {
    let n = y.len() as f64;
    let m = y.iter().sum::<f64>() / n;
    let s = (y.iter().map(|v| (v - m).powi(2)).sum::<f64>() / n).sqrt();
    (y.iter().map(|v| (v - m) / s).collect(), m, s)
}

pub(crate) fn random_points(n: usize, d: usize, seed: u64) -> Mat<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    Mat::from_fn(n, d, |_, _| rng.random_range(-1.0..1.0))
}

pub(crate) fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs()).max(1e-300)
}

/// Yuan & Wahba's heteroscedastic benchmark (N = 200, x ~ U[0, 1] unsorted): x and y.
pub(crate) fn hetero_1d() -> (Vec<f64>, Vec<f64>) {
    let mut rdr = csv::Reader::from_reader(HETERO_CSV.as_bytes());
    let (mut x, mut y) = (Vec::new(), Vec::new());
    for rec in rdr.records() {
        let rec = rec.unwrap();
        x.push(rec[0].parse::<f64>().unwrap());
        y.push(rec[1].parse::<f64>().unwrap());
    }
    (x, y)
}
