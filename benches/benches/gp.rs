//! Benchmarks of splice-gp (issue 2, item 10), shaped like the scikit-learn peer
//! (`../shared/peers/gp/bench_sklearn.py`): fit one LfD channel full vs reduced, all 11 channels
//! sequential vs parallel, predict 100 points, one LML + gradient, and fits at N = 400 .. 4000.
//! Data are compiled in (no file I/O in the timed loops).

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use faer::Mat;
use splice_gp::{
    FitSpec, GpParams, Matern52, PaperKernel, Reduction, Solver, StateSpaceParams, fit_channels,
};

const LFD: &str = include_str!("../../gp/tests/fixtures/lfd_grasp_empty.csv");
/// Yuan & Wahba's heteroscedastic benchmark: N = 200, x ~ U[0, 1] unsorted, no repeats.
const HETERO: &str = include_str!("../../gp/tests/fixtures/hetero_1d.csv");
const SCALING: [(usize, &str); 4] = [
    (
        400,
        include_str!("../../gp/tests/fixtures/scaling_N400.csv"),
    ),
    (
        1000,
        include_str!("../../gp/tests/fixtures/scaling_N1000.csv"),
    ),
    (
        2000,
        include_str!("../../gp/tests/fixtures/scaling_N2000.csv"),
    ),
    (
        4000,
        include_str!("../../gp/tests/fixtures/scaling_N4000.csv"),
    ),
];

/// Column `t` (second) and the value columns after it.
fn parse(csv_text: &str) -> (Mat<f64>, Vec<Vec<f64>>) {
    let mut rdr = csv::Reader::from_reader(csv_text.as_bytes());
    let mut t = Vec::new();
    let mut cols: Vec<Vec<f64>> = Vec::new();
    for rec in rdr.records() {
        let rec = rec.expect("fixture csv");
        t.push(rec[1].parse::<f64>().expect("number"));
        if cols.is_empty() {
            cols = vec![Vec::new(); rec.len() - 2];
        }
        for (c, col) in cols.iter_mut().enumerate() {
            col.push(rec[2 + c].parse::<f64>().expect("number"));
        }
    }
    (Mat::from_fn(t.len(), 1, |i, _| t[i]), cols)
}

fn paper() -> GpParams<PaperKernel> {
    GpParams::<PaperKernel>::paper()
}

fn bench_lfd(c: &mut Criterion) {
    let (x, ys) = parse(LFD);
    let all = Mat::from_fn(x.nrows(), ys.len(), |i, k| ys[k][i]);
    let mut g = c.benchmark_group("gp/lfd_channel");
    g.sample_size(10);
    for (name, red) in [("reduced", Reduction::Auto), ("full", Reduction::Off)] {
        for restarts in [0, 3] {
            let p = paper().reduction(red).restarts(restarts);
            g.bench_function(BenchmarkId::new(name, format!("restarts{restarts}")), |b| {
                b.iter(|| black_box(p.fit(x.as_ref(), &ys[0]).expect("fit")))
            });
        }
    }
    g.finish();

    let mut g = c.benchmark_group("gp/lml_grad_N400");
    for (name, red) in [("reduced", Reduction::Auto), ("full", Reduction::Off)] {
        let gp = paper().reduction(red).fit(x.as_ref(), &ys[0]).expect("fit");
        let theta = gp.theta();
        g.bench_function(name, |b| {
            b.iter(|| black_box(gp.log_marginal_likelihood_at(&theta).expect("lml")))
        });
    }
    g.finish();

    let mut g = c.benchmark_group("gp/fit11");
    g.sample_size(20);
    for restarts in [0, 3] {
        g.bench_function(
            BenchmarkId::new("sequential", format!("restarts{restarts}")),
            |b| {
                b.iter(|| {
                    let fits: Vec<_> = ys
                        .iter()
                        .map(|y| paper().restarts(restarts).fit(x.as_ref(), y).expect("fit"))
                        .collect();
                    black_box(fits)
                })
            },
        );
        g.bench_function(
            BenchmarkId::new("parallel", format!("restarts{restarts}")),
            |b| {
                b.iter(|| {
                    black_box(
                        fit_channels(&paper().restarts(restarts), x.as_ref(), all.as_ref())
                            .expect("fit"),
                    )
                })
            },
        );
    }
    g.finish();

    let gps = fit_channels(&paper(), x.as_ref(), all.as_ref()).expect("fit");
    let xs = Mat::from_fn(100, 1, |i, _| (i as f64 + 0.5) / 100.0);
    let mut g = c.benchmark_group("gp/predict100");
    g.bench_function("1ch", |b| {
        b.iter(|| black_box(gps[0].predict(xs.as_ref()).expect("predict")))
    });
    g.bench_function("11ch", |b| {
        b.iter(|| {
            black_box(
                gps.iter()
                    .map(|gp| gp.predict(xs.as_ref()).expect("predict"))
                    .collect::<Vec<_>>(),
            )
        })
    });
    g.finish();
}

fn bench_scaling(c: &mut Criterion) {
    let mut g = c.benchmark_group("gp/fit_scaling");
    g.sample_size(10);
    for (n, text) in SCALING {
        let (x, ys) = parse(text);
        let p = paper().restarts(0);
        g.bench_with_input(BenchmarkId::new("reduced_restarts0", n), &n, |b, _| {
            b.iter(|| black_box(p.fit(x.as_ref(), &ys[0]).expect("fit")))
        });
    }
    g.finish();
}

/// The two columns of `hetero_1d.csv`.
fn parse_xy(csv_text: &str) -> (Vec<f64>, Vec<f64>) {
    let mut rdr = csv::Reader::from_reader(csv_text.as_bytes());
    let (mut x, mut y) = (Vec::new(), Vec::new());
    for rec in rdr.records() {
        let rec = rec.expect("fixture csv");
        x.push(rec[0].parse::<f64>().expect("number"));
        y.push(rec[1].parse::<f64>().expect("number"));
    }
    (x, y)
}

/// State-space (Kalman, O(T)) vs dense (Cholesky, O(T³)) Matérn-5/2 GP: one LML + gradient at
/// the fitted theta, and one default fit (the paper's start, 3 restarts) at N = 200.
fn bench_statespace(c: &mut Criterion) {
    let (xh, yh) = parse_xy(HETERO);
    let (xl, ys) = parse(LFD);
    let tl: Vec<f64> = (0..xl.nrows()).map(|i| xl[(i, 0)]).collect();
    let yl = &ys[5];
    let mut g = c.benchmark_group("gp/statespace");
    for (name, x, y) in [("N200_random", &xh, &yh), ("N400_grid4x100", &tl, yl)] {
        let xm = Mat::from_fn(x.len(), 1, |i, _| x[i]);
        let ss = StateSpaceParams::default()
            .fit(xm.as_ref(), y)
            .expect("fit");
        let theta = ss.theta();
        g.bench_function(BenchmarkId::new("lml_grad_statespace", name), |b| {
            b.iter(|| black_box(ss.log_marginal_likelihood_at(&theta).expect("lml")))
        });
        for (kind, red) in [("reduced", Reduction::Auto), ("full", Reduction::Off)] {
            if kind == "reduced" && name == "N200_random" {
                continue; // no repeated inputs: reduced is full
            }
            let dense = GpParams::<PaperKernel<Matern52>>::paper()
                .solver(Solver::Dense)
                .reduction(red)
                .optimize(false)
                .fit(xm.as_ref(), y)
                .expect("fit");
            g.bench_function(
                BenchmarkId::new(format!("lml_grad_dense_{kind}"), name),
                |b| b.iter(|| black_box(dense.log_marginal_likelihood_at(&theta).expect("lml"))),
            );
        }
    }
    let xm = Mat::from_fn(xh.len(), 1, |i, _| xh[i]);
    let ssp = StateSpaceParams::default();
    g.bench_function("fit_statespace/N200_random", |b| {
        b.iter(|| black_box(ssp.fit(xm.as_ref(), &yh).expect("fit")))
    });
    let dp = GpParams::<PaperKernel<Matern52>>::paper().solver(Solver::Dense);
    // what a user gets from fitting `GpParams` with this kernel: the automatic state-space solver
    let auto = GpParams::<PaperKernel<Matern52>>::paper();
    g.bench_function("fit_auto/N200_random", |b| {
        b.iter(|| black_box(auto.fit(xm.as_ref(), &yh).expect("fit")))
    });
    g.sample_size(10);
    g.bench_function("fit_dense/N200_random", |b| {
        b.iter(|| black_box(dp.fit(xm.as_ref(), &yh).expect("fit")))
    });
    g.finish();
}

criterion_group!(benches, bench_lfd, bench_scaling, bench_statespace);
criterion_main!(benches);
