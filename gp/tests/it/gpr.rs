//! GP behaviour: interpolation, variances, prediction consistency, jitter reporting.

use faer::Mat;
use splice_gp::FitSpec;
use splice_gp::{
    Bounds, Constant, GpParams, Jitter, Matern32, Noise, PaperKernel, PriorMean, Regressor,
    SquaredExponential, check,
};

use crate::common::{column, lfd, random_points};

fn toy(n: usize) -> (Mat<f64>, Vec<f64>) {
    let x = random_points(n, 1, 42);
    let y = (0..n)
        .map(|i| (3.0 * x[(i, 0)]).sin() + 0.5 * x[(i, 0)])
        .collect();
    (x, y)
}

fn fixed(sf2: f64, ell: f64, noise: f64) -> GpParams<PaperKernel> {
    GpParams::new(Constant::new(sf2).unwrap() * SquaredExponential::new(ell).unwrap())
        .noise(Noise::Homoscedastic {
            variance: noise,
            bounds: Bounds::Fixed,
        })
        .optimize(false)
}

#[test]
fn interpolates_training_points_with_tiny_noise() {
    let (x, y) = toy(12);
    let gp = fixed(1.0, 0.4, 1e-10).fit(x.as_ref(), &y).unwrap();
    let p = gp.predict(x.as_ref()).unwrap();
    for (i, yi) in y.iter().enumerate() {
        assert!(
            (p.mean[i] - yi).abs() < 1e-5,
            "point {i}: {} vs {yi}",
            p.mean[i]
        );
        assert!(p.latent_var[i] < 1e-6);
    }
}

#[test]
fn posterior_variance_never_exceeds_prior() {
    let (x, y) = toy(20);
    let gp = fixed(2.0, 0.3, 0.01).fit(x.as_ref(), &y).unwrap();
    let xs = Mat::from_fn(50, 1, |i, _| -2.0 + 4.0 * i as f64 / 49.0);
    let p = gp.predict(xs.as_ref()).unwrap();
    for (i, v) in p.latent_var.iter().enumerate() {
        assert!(*v >= 0.0 && *v <= 2.0 + 1e-12, "point {i}: {v}");
    }
    // far away, back to the prior
    let far = Mat::from_fn(1, 1, |_, _| 100.0);
    let pf = gp.predict(far.as_ref()).unwrap();
    assert!((pf.latent_var[0] - 2.0).abs() < 1e-9 && pf.mean[0].abs() < 1e-9);
}

#[test]
fn predict_cov_diagonal_equals_predict_variance_and_is_symmetric() {
    let (x, y) = toy(15);
    let gp = GpParams::new(Constant::new(1.0).unwrap() * Matern32::new(0.5).unwrap())
        .fit(x.as_ref(), &y)
        .unwrap();
    let xs = random_points(9, 1, 5);
    let p = gp.predict(xs.as_ref()).unwrap();
    let c = gp.predict_cov(xs.as_ref()).unwrap();
    for i in 0..9 {
        assert!((c[(i, i)] - p.latent_var[i]).abs() < 1e-10);
        for j in 0..9 {
            assert!((c[(i, j)] - c[(j, i)]).abs() < 1e-12);
        }
    }
}

#[test]
fn total_variance_adds_noise() {
    let (x, y) = toy(10);
    let gp = fixed(1.0, 0.5, 0.04).fit(x.as_ref(), &y).unwrap();
    let p = gp.predict(x.as_ref()).unwrap();
    for (i, t) in p.total_var().iter().enumerate() {
        assert!((t - p.latent_var[i] - 0.04).abs() < 1e-15);
    }
    assert_eq!(gp.noise_variance(), Some(0.04));
}

#[test]
fn prior_mean_is_added_back() {
    let (x, y) = toy(10);
    let shifted: Vec<f64> = y.iter().map(|v| v + 100.0).collect();
    let a = fixed(1.0, 0.5, 0.01).fit(x.as_ref(), &y).unwrap();
    let b = fixed(1.0, 0.5, 0.01)
        .prior_mean(PriorMean::Constant(100.0))
        .fit(x.as_ref(), &shifted)
        .unwrap();
    let xs = random_points(5, 1, 8);
    let (pa, pb) = (
        a.predict(xs.as_ref()).unwrap(),
        b.predict(xs.as_ref()).unwrap(),
    );
    for i in 0..5 {
        assert!((pa.mean[i] + 100.0 - pb.mean[i]).abs() < 1e-9);
    }
    assert!((a.log_marginal_likelihood() - b.log_marginal_likelihood()).abs() < 1e-9);
    let c = fixed(1.0, 0.5, 0.01)
        .prior_mean(PriorMean::DataMean)
        .fit(x.as_ref(), &shifted)
        .unwrap();
    assert!((c.prior_mean() - shifted.iter().sum::<f64>() / 10.0).abs() < 1e-12);
}

#[test]
fn jitter_is_reported_when_needed() {
    // duplicated inputs, no noise, no reduction: singular Gram matrix
    let x = Mat::from_fn(6, 1, |i, _| (i / 2) as f64);
    let y = [0.0, 0.0, 1.0, 1.0, 2.0, 2.0];
    let gp = fixed(1.0, 1.0, 1e-300)
        .reduction(splice_gp::Reduction::Off)
        .fit(x.as_ref(), &y)
        .unwrap();
    assert!(gp.report().jitter > 0.0);
    let none = fixed(1.0, 1.0, 1e-300)
        .reduction(splice_gp::Reduction::Off)
        .jitter(Jitter {
            initial: 0.0,
            max: 0.0,
            factor: 10.0,
        })
        .fit(x.as_ref(), &y);
    assert!(
        matches!(none, Err(splice_gp::GpError::NotPositiveDefinite { .. })),
        "{none:?}"
    );
    let well = fixed(1.0, 1.0, 0.1).fit(x.as_ref(), &y).unwrap();
    assert_eq!(well.report().jitter.to_bits(), 0.0f64.to_bits());
}

#[test]
fn lml_gradient_matches_finite_differences() {
    let (t, ys) = lfd();
    let x = column(&t);
    let gp = GpParams::<PaperKernel>::paper()
        .optimize(false)
        .fit(x.as_ref(), &ys[3])
        .unwrap();
    for th in [gp.theta(), vec![-3.0, -1.0, -5.0], vec![-1.0, -2.5, -3.0]] {
        check::lml_gradient(&gp, &th, 1e-6).unwrap();
    }
    let (x2, y2) = toy(25);
    let m = GpParams::new(
        Constant::new(1.0).unwrap() * SquaredExponential::ard(vec![0.5]).unwrap()
            + Matern32::new(2.0).unwrap(),
    )
    .optimize(false)
    .fit(x2.as_ref(), &y2)
    .unwrap();
    check::lml_gradient(&m, &[0.3, -0.7, 0.1, -2.0], 1e-6).unwrap();
}

#[test]
fn regressor_trait_exposes_the_model() {
    let (x, y) = toy(10);
    let gp = fixed(1.0, 0.5, 0.01).fit(x.as_ref(), &y).unwrap();
    let r: &dyn Regressor = &gp;
    assert_eq!(r.n_points(), 10);
    assert_eq!(
        r.log_marginal_likelihood().to_bits(),
        gp.log_marginal_likelihood().to_bits()
    );
    assert_eq!(
        r.predict(x.as_ref()).unwrap(),
        gp.predict(x.as_ref()).unwrap()
    );
}

#[test]
fn empty_test_set_gives_empty_prediction() {
    let (x, y) = toy(10);
    let gp = fixed(1.0, 0.5, 0.01).fit(x.as_ref(), &y).unwrap();
    let p = gp.predict(Mat::<f64>::zeros(0, 1).as_ref()).unwrap();
    assert!(p.mean.is_empty() && p.latent_var.is_empty());
}
