//! The exact repeated-input reduction equals the full N-point computation.

use faer::Mat;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use splice_gp::FitSpec;
use splice_gp::{
    Bounds, Constant, GpParams, GroupedData, Matern52, Noise, PriorMean, Reduction, Solver,
    SquaredExponential, White,
};

use crate::common::rel;

const TOL: f64 = 1e-9;

/// Random data on `t` distinct 2-D inputs, each repeated 1..=5 times (uneven), shuffled.
fn grouped_data(t: usize, seed: u64) -> (Mat<f64>, Vec<f64>, Vec<f64>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let distinct: Vec<[f64; 2]> = (0..t)
        .map(|_| [rng.random_range(0.0..1.0), rng.random_range(0.0..1.0)])
        .collect();
    let mut rows = Vec::new();
    for (j, p) in distinct.iter().enumerate() {
        let reps = 1 + (j * 7 + seed as usize) % 5;
        for _ in 0..reps {
            rows.push(*p);
        }
    }
    // shuffle so that groups are interleaved
    for i in (1..rows.len()).rev() {
        let k = rng.random_range(0..=i);
        rows.swap(i, k);
    }
    let n = rows.len();
    let x = Mat::from_fn(n, 2, |i, k| rows[i][k]);
    let y: Vec<f64> = rows
        .iter()
        .map(|p| (3.0 * p[0]).sin() + p[1] * p[1] + rng.random_range(-0.3..0.3))
        .collect();
    let noise: Vec<f64> = (0..n).map(|_| rng.random_range(0.01..0.2)).collect();
    (x, y, noise)
}

fn compare<K: splice_gp::Kernel>(
    params: GpParams<K>,
    x: &Mat<f64>,
    y: &[f64],
    thetas: &[Vec<f64>],
) {
    let full = params
        .clone()
        .reduction(Reduction::Off)
        .fit(x.as_ref(), y)
        .unwrap();
    let red = params.reduction(Reduction::On).fit(x.as_ref(), y).unwrap();
    assert!(red.report().reduced && !full.report().reduced);
    assert!(red.report().n_distinct < full.report().n_distinct);
    assert!(
        rel(
            full.log_marginal_likelihood(),
            red.log_marginal_likelihood()
        ) < TOL,
        "{} vs {}",
        full.log_marginal_likelihood(),
        red.log_marginal_likelihood()
    );
    let scale = |g: &[f64]| g.iter().fold(1.0f64, |m, v| m.max(v.abs()));
    let (gf, gr) = (
        full.log_marginal_likelihood_gradient(),
        red.log_marginal_likelihood_gradient(),
    );
    assert_eq!(gf.len(), gr.len());
    for (a, b) in gf.iter().zip(gr) {
        assert!((a - b).abs() < TOL * scale(gf), "gradient {a} vs {b}");
    }
    for th in thetas {
        let (lf, gf) = full.log_marginal_likelihood_at(th).unwrap();
        let (lr, gr) = red.log_marginal_likelihood_at(th).unwrap();
        assert!(rel(lf, lr) < TOL, "at {th:?}: {lf} vs {lr}");
        for (a, b) in gf.iter().zip(&gr) {
            assert!(
                (a - b).abs() < TOL * scale(&gf),
                "at {th:?}: gradient {a} vs {b}"
            );
        }
    }
    let xs = Mat::from_fn(15, 2, |i, k| (i as f64 * 0.07 + k as f64 * 0.31) % 1.0);
    let (pf, pr) = (
        full.predict(xs.as_ref()).unwrap(),
        red.predict(xs.as_ref()).unwrap(),
    );
    for i in 0..15 {
        assert!(
            rel(pf.mean[i], pr.mean[i]) < TOL || (pf.mean[i] - pr.mean[i]).abs() < 1e-12,
            "mean {i}"
        );
        assert!(
            (pf.latent_var[i] - pr.latent_var[i]).abs() < TOL * pf.latent_var[i].max(1e-3),
            "var {i}"
        );
        assert_eq!(pf.noise_var[i].to_bits(), pr.noise_var[i].to_bits());
    }
    let (cf, cr) = (
        full.predict_cov(xs.as_ref()).unwrap(),
        red.predict_cov(xs.as_ref()).unwrap(),
    );
    for i in 0..15 {
        for j in 0..15 {
            assert!((cf[(i, j)] - cr[(i, j)]).abs() < 1e-10, "cov ({i}, {j})");
        }
    }
}

#[test]
fn homoscedastic_noise_hyperparameter_reduces_exactly() {
    for seed in 0..4 {
        let (x, y, _) = grouped_data(30, seed);
        let k = Constant::new(1.3).unwrap() * SquaredExponential::ard(vec![0.3, 0.6]).unwrap();
        let p = GpParams::new(k)
            .noise(Noise::homoscedastic(0.05))
            .prior_mean(PriorMean::DataMean)
            .optimize(false);
        let thetas = vec![
            vec![0.1, -1.0, -0.2, -3.0],
            vec![-0.5, 0.3, -1.5, -1.0],
            vec![1.0, -2.0, 0.5, 0.5],
        ];
        compare(p, &x, &y, &thetas);
    }
}

#[test]
fn per_point_noise_varying_within_groups_reduces_exactly() {
    for seed in 0..4 {
        let (x, y, noise) = grouped_data(25, seed + 10);
        let k = Constant::new(0.8).unwrap() * Matern52::new(0.4).unwrap();
        // dense: the reduction of the dense system is what is tested here
        let p = GpParams::new(k)
            .solver(Solver::Dense)
            .noise(Noise::Fixed(noise))
            .prior_mean(PriorMean::Constant(0.3))
            .optimize(false);
        compare(p, &x, &y, &[vec![0.2, -0.5], vec![-1.0, -2.0]]);
    }
}

#[test]
fn optimised_fits_agree_with_and_without_reduction() {
    let (x, y, _) = grouped_data(20, 99);
    let p = GpParams::new(Constant::new(1.0).unwrap() * SquaredExponential::new(0.5).unwrap())
        .prior_mean(PriorMean::DataMean);
    let full = p
        .clone()
        .reduction(Reduction::Off)
        .fit(x.as_ref(), &y)
        .unwrap();
    let red = p.fit(x.as_ref(), &y).unwrap();
    assert!(red.report().reduced, "Auto must reduce repeated inputs");
    assert!((full.log_marginal_likelihood() - red.log_marginal_likelihood()).abs() < 1e-6);
}

#[test]
fn auto_does_not_reduce_distinct_inputs_or_white_kernels() {
    let x = Mat::from_fn(10, 1, |i, _| i as f64);
    let y: Vec<f64> = (0..10).map(|i| (i as f64).sin()).collect();
    let p = GpParams::new(SquaredExponential::new(1.0).unwrap()).optimize(false);
    assert!(!p.fit(x.as_ref(), &y).unwrap().report().reduced);
    let (xg, yg, _) = grouped_data(5, 1);
    let w = GpParams::new(SquaredExponential::new(1.0).unwrap() + White::new(0.1).unwrap())
        .noise(Noise::Homoscedastic {
            variance: 1e-6,
            bounds: Bounds::Fixed,
        })
        .optimize(false);
    assert!(!w.fit(xg.as_ref(), &yg).unwrap().report().reduced);
    assert!(matches!(
        w.reduction(Reduction::On).fit(xg.as_ref(), &yg),
        Err(splice_gp::GpError::ReductionUnsupported { .. })
    ));
}

#[test]
fn grouped_statistics_are_weighted_means_and_sums_of_squares() {
    // inputs 0, 1, 0, 0, 1, 2 -> groups {0: [0,2,3], 1: [1,4], 2: [5]}
    let x = Mat::from_fn(6, 1, |i, _| [0.0, 1.0, 0.0, -0.0, 1.0, 2.0][i]);
    let y = [1.0, 2.0, 3.0, 5.0, 4.0, 7.0];
    let g = GroupedData::from_inputs(x.as_ref(), &y, None).unwrap();
    assert_eq!(g.counts(), &[3, 2, 1]);
    assert_eq!(g.group_of(), &[0, 1, 0, 0, 1, 2]);
    approx::assert_relative_eq!(g.means()[0], 3.0);
    approx::assert_relative_eq!(g.sums_of_squares()[0], 8.0);
    assert_eq!(g.sample_variances()[2], None);
    approx::assert_relative_eq!(g.sample_variances()[1].unwrap(), 2.0);
    let noise = [1.0, 1.0, 0.5, 0.25, 1.0, 1.0];
    let gw = GroupedData::from_inputs(x.as_ref(), &y, Some(&noise)).unwrap();
    // weights 1, 2, 4 -> mean (1 + 6 + 20)/7
    approx::assert_relative_eq!(gw.means()[0], 27.0 / 7.0);
    approx::assert_relative_eq!(gw.weights()[0], 7.0);
    approx::assert_relative_eq!(gw.group_noise()[0], 1.0 / 7.0);
}
