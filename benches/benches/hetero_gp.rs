//! Benchmarks of splice-hetero-gp (issue 3), shaped like the scikit-learn MLHGP peer
//! (`../shared/peers/gp/mlhgp_sklearn.py --estimator analytic`): the heteroscedastic fit of
//! hetero_1d (N = 200, no repeated inputs) and of all 11 LfD channels (4 demos × T = 100, reduced
//! to T points), sequential (like the peer) and in parallel. On LfD the default picks the
//! replicate estimator (no EM loop); `closed_form` is the EM loop the peer runs; `matern52`
//! is the same loop with Matérn-5/2 kernels, which `splice-gp` fits in state-space form.
//! Data are compiled in (no file I/O in the timed loops).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use faer::Mat;
use splice_gp::{FitSpec, Matern52, SquaredExponential, fit_channels};
use splice_hetero_gp::{Estimator, HeteroGp, HeteroParams};

const LFD: &str = include_str!("../../hetero-gp/tests/fixtures/lfd_grasp_empty.csv");
const HETERO: &str = include_str!("../../hetero-gp/tests/fixtures/hetero_1d.csv");

/// Column `x_col` as the input and the columns after it as outputs.
fn parse(text: &str, x_col: usize) -> (Mat<f64>, Vec<Vec<f64>>) {
    let mut rdr = csv::Reader::from_reader(text.as_bytes());
    let mut x = Vec::new();
    let mut cols: Vec<Vec<f64>> = Vec::new();
    for rec in rdr.records() {
        let rec = rec.expect("fixture csv");
        x.push(rec[x_col].parse::<f64>().expect("number"));
        if cols.is_empty() {
            cols = vec![Vec::new(); rec.len() - x_col - 1];
        }
        for (c, col) in cols.iter_mut().enumerate() {
            col.push(rec[x_col + 1 + c].parse::<f64>().expect("number"));
        }
    }
    (Mat::from_fn(x.len(), 1, |i, _| x[i]), cols)
}

fn benches(c: &mut Criterion) {
    let params = HeteroParams::<SquaredExponential>::default();
    let params52 = HeteroParams::<Matern52>::default();
    let (hx, hy) = parse(HETERO, 0);
    c.bench_function("hetero_gp/fit_hetero_1d", |b| {
        b.iter(|| {
            let m: HeteroGp = params.fit(hx.as_ref(), &hy[0]).expect("fit");
            black_box(m)
        })
    });
    // Matérn-5/2: every GP of the loop in exact state-space form (O(N) per evaluation)
    c.bench_function("hetero_gp/fit_hetero_1d_matern52", |b| {
        b.iter(|| {
            let m: HeteroGp<Matern52> = params52.fit(hx.as_ref(), &hy[0]).expect("fit");
            black_box(m)
        })
    });
    let (t, chans) = parse(LFD, 1);
    let ys = Mat::from_fn(t.nrows(), chans.len(), |i, c| chans[c][i]);
    c.bench_function("hetero_gp/fit_lfd_11_channels_sequential", |b| {
        b.iter(|| {
            let ms: Vec<HeteroGp> = chans
                .iter()
                .map(|y| params.fit(t.as_ref(), y).expect("fit"))
                .collect();
            black_box(ms)
        })
    });
    c.bench_function("hetero_gp/fit_lfd_11_channels_parallel", |b| {
        b.iter(|| {
            let ms: Vec<HeteroGp> = fit_channels(&params, t.as_ref(), ys.as_ref()).expect("fit");
            black_box(ms)
        })
    });
    let em = HeteroParams::<SquaredExponential>::default().estimator(Estimator::ClosedForm);
    c.bench_function(
        "hetero_gp/fit_lfd_11_channels_closed_form_sequential",
        |b| {
            b.iter(|| {
                let ms: Vec<HeteroGp> = chans
                    .iter()
                    .map(|y| em.fit(t.as_ref(), y).expect("fit"))
                    .collect();
                black_box(ms)
            })
        },
    );
    c.bench_function("hetero_gp/fit_lfd_11_channels_matern52_sequential", |b| {
        b.iter(|| {
            let ms: Vec<HeteroGp<Matern52>> = chans
                .iter()
                .map(|y| params52.fit(t.as_ref(), y).expect("fit"))
                .collect();
            black_box(ms)
        })
    });
    c.bench_function("hetero_gp/fit_lfd_11_channels_closed_form_parallel", |b| {
        b.iter(|| {
            let ms: Vec<HeteroGp> = fit_channels(&em, t.as_ref(), ys.as_ref()).expect("fit");
            black_box(ms)
        })
    });
}

criterion_group! {
    name = hetero;
    config = Criterion::default().sample_size(10);
    targets = benches
}
criterion_main!(hetero);
