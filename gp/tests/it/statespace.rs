//! The state-space GP equals the dense GP with the same Matérn kernel: LML, gradient,
//! predictions and fits, on unsorted, repeated and heteroscedastic data.

use faer::MatRef;
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use splice_gp::{
    Bounds, Constant, ExactGp, FitSpec, GpError, GpParams, LengthScaleKernel, LengthScales,
    Matern32, Matern52, MaternOrder, Noise, PaperKernel, PriorMean, Reduction, Regressor, Solver,
    StateSpaceGp, StateSpaceParams,
};

use crate::common::{column, hetero_1d, lfd, rel};

const TOL: f64 = 1e-8;

/// A slice of 1-D inputs as the one-column matrix a fit takes (no copy).
fn series(t: &[f64]) -> MatRef<'_, f64> {
    MatRef::from_column_major_slice(t, t.len(), 1)
}

/// `n` unsorted inputs U[a, a + span], targets a smooth function plus noise, per-point noise.
fn random_data(n: usize, span: f64, seed: u64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let a = rng.random_range(-3.0..3.0);
    let x: Vec<f64> = (0..n).map(|_| a + span * rng.random::<f64>()).collect();
    let y = x
        .iter()
        .map(|&t| (4.0 * t / span).sin() + 0.3 * t + rng.random_range(-0.3..0.3))
        .collect();
    let r = (0..n).map(|_| rng.random_range(0.01..0.3)).collect();
    (x, y, r)
}

/// `t` distinct unsorted inputs, each repeated 1..=4 times (uneven), shuffled.
fn repeated_data(t: usize, seed: u64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let (xd, _, _) = random_data(t, 2.0, seed);
    let mut rng = ChaCha8Rng::seed_from_u64(seed + 1000);
    let mut x = Vec::new();
    for (j, &v) in xd.iter().enumerate() {
        for _ in 0..1 + (j * 5 + seed as usize) % 4 {
            x.push(v);
        }
    }
    for i in (1..x.len()).rev() {
        let k = rng.random_range(0..=i);
        x.swap(i, k);
    }
    let y = x
        .iter()
        .map(|&t| (2.0 * t).cos() + rng.random_range(-0.4..0.4))
        .collect();
    let r = (0..x.len()).map(|_| rng.random_range(0.02..0.2)).collect();
    (x, y, r)
}

fn dense<B: LengthScaleKernel>(
    sf2: f64,
    ell: f64,
    noise: &Noise,
    prior: PriorMean,
    x: &[f64],
    y: &[f64],
) -> ExactGp<PaperKernel<B>> {
    let k =
        Constant::new(sf2).unwrap() * B::from_length_scales(LengthScales::isotropic(ell).unwrap());
    GpParams::new(k)
        .solver(Solver::Dense)
        .noise(noise.clone())
        .prior_mean(prior)
        .reduction(Reduction::Off)
        .optimize(false)
        .fit(column(x).as_ref(), y)
        .unwrap()
}

fn statespace(
    order: MaternOrder,
    sf2: f64,
    ell: f64,
    noise: &Noise,
    prior: PriorMean,
    x: &[f64],
    y: &[f64],
) -> StateSpaceGp {
    StateSpaceParams::new(order)
        .signal_variance(sf2, Bounds::interval(1e-5, 1e5))
        .length_scale(ell, Bounds::interval(1e-5, 1e5))
        .noise(noise.clone())
        .prior_mean(prior)
        .optimize(false)
        .fit(series(x), y)
        .unwrap()
}

fn assert_grad_close(a: &[f64], b: &[f64], what: &str) {
    assert_eq!(a.len(), b.len(), "{what}");
    let scale = a.iter().chain(b).fold(1.0f64, |m, v| m.max(v.abs()));
    for (k, (p, q)) in a.iter().zip(b).enumerate() {
        assert!((p - q).abs() <= TOL * scale, "{what} [{k}]: {p} vs {q}");
    }
}

/// LML and gradient at the start and at other thetas, state-space vs dense.
fn compare_lml<B: LengthScaleKernel>(
    order: MaternOrder,
    noise: &Noise,
    x: &[f64],
    y: &[f64],
    thetas: &[Vec<f64>],
) {
    let prior = PriorMean::Constant(0.2);
    let d = dense::<B>(1.3, 0.4, noise, prior, x, y);
    let s = statespace(order, 1.3, 0.4, noise, prior, x, y);
    let (ld, ls) = (d.log_marginal_likelihood(), s.log_marginal_likelihood());
    assert!(rel(ld, ls) < TOL, "{order:?}: {ld} vs {ls}");
    assert_grad_close(
        d.log_marginal_likelihood_gradient(),
        s.log_marginal_likelihood_gradient(),
        "gradient at start",
    );
    assert_eq!(d.theta(), s.theta());
    for th in thetas {
        let (ld, gd) = d.log_marginal_likelihood_at(th).unwrap();
        let (ls, gs) = s.log_marginal_likelihood_at(th).unwrap();
        assert!(rel(ld, ls) < TOL, "{order:?} at {th:?}: {ld} vs {ls}");
        assert_grad_close(&gd, &gs, "gradient");
    }
}

fn both_orders(
    noise_of: impl Fn(&[f64]) -> Noise,
    data: impl Fn(u64) -> (Vec<f64>, Vec<f64>, Vec<f64>),
    fixed: bool,
) {
    let thetas: Vec<Vec<f64>> = if fixed {
        vec![vec![0.5, -2.0], vec![-1.0, 0.7], vec![2.0, -0.3]]
    } else {
        vec![
            vec![0.5, -2.0, -3.0],
            vec![-1.0, 0.7, -1.0],
            vec![2.0, -0.3, 0.4],
        ]
    };
    for seed in 0..3 {
        let (x, y, r) = data(seed);
        let noise = noise_of(&r);
        compare_lml::<Matern32>(MaternOrder::Nu32, &noise, &x, &y, &thetas);
        compare_lml::<Matern52>(MaternOrder::Nu52, &noise, &x, &y, &thetas);
    }
}

#[test]
fn lml_and_gradient_equal_dense_homoscedastic() {
    both_orders(
        |_| Noise::homoscedastic(0.05),
        |s| random_data(60, 3.0, s),
        false,
    );
}

#[test]
fn lml_and_gradient_equal_dense_per_point_noise() {
    both_orders(
        |r| Noise::Fixed(r.to_vec()),
        |s| random_data(60, 3.0, s + 7),
        true,
    );
}

#[test]
fn lml_and_gradient_equal_dense_repeated_inputs() {
    both_orders(
        |_| Noise::homoscedastic(0.08),
        |s| repeated_data(25, s),
        false,
    );
    both_orders(
        |r| Noise::Fixed(r.to_vec()),
        |s| repeated_data(25, s + 3),
        true,
    );
}

#[test]
fn gradient_matches_central_differences() {
    let (x, y, _) = repeated_data(30, 11);
    for order in [MaternOrder::Nu32, MaternOrder::Nu52] {
        let s = statespace(
            order,
            0.7,
            0.3,
            &Noise::homoscedastic(0.1),
            PriorMean::DataMean,
            &x,
            &y,
        );
        let th = vec![0.3, -1.1, -1.7];
        let (_, g) = s.log_marginal_likelihood_at(&th).unwrap();
        let h = 1e-5;
        for k in 0..3 {
            let (mut p, mut m) = (th.clone(), th.clone());
            p[k] += h;
            m[k] -= h;
            let fd = (s.log_marginal_likelihood_at(&p).unwrap().0
                - s.log_marginal_likelihood_at(&m).unwrap().0)
                / (2.0 * h);
            assert!(
                (fd - g[k]).abs() < 1e-6 * g[k].abs().max(1.0),
                "{order:?} [{k}]: {fd} vs {}",
                g[k]
            );
        }
    }
}

#[test]
fn extreme_spacings_stay_finite_and_exact() {
    // clusters 1e-7 apart and a gap of 1e6 length scales: the filter must neither lose
    // positive definiteness nor produce NaN
    let x = vec![0.0, 1e-7, 2e-7, 0.5, 0.5 + 1e-9, 3e5, 3e5 + 0.2];
    let y = vec![0.1, 0.2, 0.15, -0.3, -0.31, 1.0, 0.9];
    let noise = Noise::homoscedastic(1e-3);
    for order in [MaternOrder::Nu32, MaternOrder::Nu52] {
        let s = statespace(order, 1.0, 0.3, &noise, PriorMean::Zero, &x, &y);
        let l = s.log_marginal_likelihood();
        assert!(
            l.is_finite()
                && s.log_marginal_likelihood_gradient()
                    .iter()
                    .all(|g| g.is_finite())
        );
        let d = match order {
            MaternOrder::Nu32 => dense::<Matern32>(1.0, 0.3, &noise, PriorMean::Zero, &x, &y)
                .log_marginal_likelihood(),
            _ => dense::<Matern52>(1.0, 0.3, &noise, PriorMean::Zero, &x, &y)
                .log_marginal_likelihood(),
        };
        assert!(rel(l, d) < 1e-7, "{order:?}: {l} vs {d}");
    }
}

/// Predictions of both models at the training inputs, between them, outside their range and
/// at repeated test inputs; `None` if they agree, else a description.
fn prediction_mismatch(
    order: MaternOrder,
    noise: &Noise,
    x: &[f64],
    y: &[f64],
    sf2: f64,
    ell: f64,
) -> Option<String> {
    let prior = PriorMean::DataMean;
    let s = statespace(order, sf2, ell, noise, prior, x, y);
    let (lo, hi) = x
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &c| {
            (a.min(c), b.max(c))
        });
    let mut xs: Vec<f64> = x.to_vec();
    xs.extend((0..40).map(|i| lo - 0.5 * ell + (hi - lo + ell) * i as f64 / 39.0));
    xs.extend([lo - 50.0 * ell, hi + 3.0 * ell, x[0], 0.5 * (lo + hi)]);
    let ps = s.predict(&xs).unwrap();
    let pd = match order {
        MaternOrder::Nu32 => {
            dense::<Matern32>(sf2, ell, noise, prior, x, y).predict(column(&xs).as_ref())
        }
        _ => dense::<Matern52>(sf2, ell, noise, prior, x, y).predict(column(&xs).as_ref()),
    }
    .unwrap();
    for (i, &xi) in xs.iter().enumerate() {
        let dm = (ps.mean[i] - pd.mean[i]).abs();
        let dv = (ps.latent_var[i] - pd.latent_var[i]).abs();
        if dm > TOL * pd.mean[i].abs().max(1.0) || dv > TOL * sf2 {
            return Some(format!(
                "{order:?} x = {xi}: mean {} vs {}, var {} vs {}",
                ps.mean[i], pd.mean[i], ps.latent_var[i], pd.latent_var[i]
            ));
        }
        if (ps.noise_var[i] - pd.noise_var[i]).abs() > 1e-14 * pd.noise_var[i] {
            return Some(format!(
                "noise_var {} vs {}",
                ps.noise_var[i], pd.noise_var[i]
            ));
        }
    }
    None
}

#[test]
fn predictions_equal_dense_for_every_noise_model() {
    for order in [MaternOrder::Nu32, MaternOrder::Nu52] {
        let (x, y, r) = random_data(50, 2.0, 5);
        assert_eq!(
            prediction_mismatch(order, &Noise::homoscedastic(0.05), &x, &y, 1.2, 0.3),
            None
        );
        assert_eq!(
            prediction_mismatch(order, &Noise::Fixed(r), &x, &y, 0.8, 0.5),
            None
        );
        let (x, y, r) = repeated_data(30, 8);
        assert_eq!(
            prediction_mismatch(order, &Noise::homoscedastic(0.1), &x, &y, 1.0, 0.2),
            None
        );
        assert_eq!(
            prediction_mismatch(order, &Noise::Fixed(r), &x, &y, 2.0, 0.4),
            None
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]
    #[test]
    fn predictions_equal_dense_for_random_models(
        seed in 0u64..10_000, n in 1usize..40, sf2 in 0.1f64..5.0, ell in 0.05f64..3.0,
        sn2 in 1e-3f64..0.5, nu52 in any::<bool>(), repeats in any::<bool>(),
    ) {
        let (x, y, _) = if repeats { repeated_data(n, seed) } else { random_data(n, 2.0, seed) };
        let order = if nu52 { MaternOrder::Nu52 } else { MaternOrder::Nu32 };
        let m = prediction_mismatch(order, &Noise::homoscedastic(sn2), &x, &y, sf2, ell);
        prop_assert!(m.is_none(), "{:?}", m);
    }
}

#[test]
fn regressor_trait_predicts_the_same_and_checks_columns() {
    let (x, y, _) = random_data(20, 1.0, 3);
    let s = StateSpaceParams::default().fit(series(&x), &y).unwrap();
    let xs = [0.1, -0.5, 2.0];
    let a = s.predict(&xs).unwrap();
    let b = Regressor::predict(&s, column(&xs).as_ref()).unwrap();
    assert_eq!(a, b);
    assert_eq!(s.n_points(), 20);
    assert!(
        Regressor::log_marginal_likelihood(&s).to_bits() == s.log_marginal_likelihood().to_bits()
    );
    let two = faer::Mat::<f64>::zeros(3, 2);
    assert!(matches!(
        Regressor::predict(&s, two.as_ref()),
        Err(GpError::DimensionMismatch {
            expected: 1,
            got: 2,
            ..
        })
    ));
    assert!(s.predict(&[]).unwrap().mean.is_empty());
}

/// The default fit is the paper's data-scaled model with Matérn-5/2: it must reach at least
/// the dense fit's optimum.
#[test]
fn default_fit_reaches_the_dense_optimum() {
    let (t, ch) = lfd();
    let y = &ch[5];
    let x = column(&t);
    let dense = GpParams::<PaperKernel<Matern52>>::paper()
        .solver(Solver::Dense)
        .fit(x.as_ref(), y)
        .unwrap();
    let s = StateSpaceParams::default().fit(series(&t), y).unwrap();
    assert!(
        s.log_marginal_likelihood() >= dense.log_marginal_likelihood() - 1e-6,
        "{} vs {}",
        s.log_marginal_likelihood(),
        dense.log_marginal_likelihood()
    );
    assert!(s.report().reduced && s.report().n_distinct == 100 && s.report().n_points == 400);
    assert!(s.iterations() > 0 && s.evaluations() >= s.iterations());
    // the fitted LML is the LML at the fitted theta
    let (l, g) = s.log_marginal_likelihood_at(&s.theta()).unwrap();
    assert!((l - s.log_marginal_likelihood()).abs() < 1e-12);
    assert_eq!(g.as_slice(), s.log_marginal_likelihood_gradient());
    assert!(s.noise_variance().is_some_and(|v| v > 0.0));
    // hetero-like random inputs, Matérn-3/2, per-point noise: only σ_f² and ℓ are fitted
    let (x, y, r) = random_data(120, 1.0, 21);
    let s = StateSpaceParams::new(MaternOrder::Nu32)
        .noise(Noise::Fixed(r.clone()))
        .fit(series(&x), &y)
        .unwrap();
    let dense = GpParams::<PaperKernel<Matern32>>::paper()
        .solver(Solver::Dense)
        .noise(Noise::Fixed(r))
        .fit(column(&x).as_ref(), &y)
        .unwrap();
    assert_eq!(s.theta().len(), 2);
    assert!(s.log_marginal_likelihood() >= dense.log_marginal_likelihood() - 1e-6);
    assert!(s.noise_variance().is_none());
}

#[test]
fn fixed_hyperparameters_are_kept_and_seeded_fits_repeat() {
    let (x, y, _) = random_data(30, 1.0, 4);
    let p = StateSpaceParams::default()
        .fixed_kernel(0.5, 0.2)
        .noise(Noise::Homoscedastic {
            variance: 0.01,
            bounds: Bounds::Fixed,
        });
    let s = p.fit(series(&x), &y).unwrap();
    assert!(s.theta().is_empty() && s.report().optimization.is_none());
    assert!((s.signal_variance() - 0.5).abs() < 1e-300 && (s.length_scale() - 0.2).abs() < 1e-300);
    let q = StateSpaceParams::new(MaternOrder::Nu32).restarts(2).seed(9);
    assert_eq!(
        q.fit(series(&x), &y).unwrap(),
        q.fit(series(&x), &y).unwrap()
    );
}

#[test]
fn bad_input_gets_typed_errors() {
    let p = StateSpaceParams::default();
    let x = [0.0, 0.5, 1.0];
    let y = [1.0, 0.0, 2.0];
    assert!(matches!(
        p.fit(faer::Mat::<f64>::zeros(3, 2).as_ref(), &y),
        Err(GpError::DimensionMismatch {
            expected: 1,
            got: 2,
            ..
        })
    ));
    assert!(matches!(
        p.fit(series(&[]), &[]),
        Err(GpError::EmptyData { .. })
    ));
    assert!(matches!(
        p.fit(series(&x), &y[..2]),
        Err(GpError::DimensionMismatch {
            expected: 3,
            got: 2,
            ..
        })
    ));
    assert!(matches!(
        p.fit(series(&[0.0, f64::NAN, 1.0]), &y),
        Err(GpError::NonFinite {
            what: "x",
            index: 1
        })
    ));
    assert!(matches!(
        p.fit(series(&x), &[1.0, 2.0, f64::INFINITY]),
        Err(GpError::NonFinite {
            what: "y",
            index: 2
        })
    ));
    let fixed = |r: Vec<f64>| p.clone().noise(Noise::Fixed(r)).fit(series(&x), &y);
    assert!(matches!(
        fixed(vec![0.1, 0.1]),
        Err(GpError::DimensionMismatch {
            expected: 3,
            got: 2,
            ..
        })
    ));
    assert!(matches!(
        fixed(vec![0.1, 0.0, 0.1]),
        Err(GpError::InvalidNoise { index: 1, .. })
    ));
    assert!(matches!(
        fixed(vec![0.1, 0.1, f64::NAN]),
        Err(GpError::InvalidNoise { index: 2, .. })
    ));
    assert!(matches!(
        p.clone()
            .noise(Noise::homoscedastic(-1.0))
            .fit(series(&x), &y),
        Err(GpError::InvalidNoise { index: 0, .. })
    ));
    assert!(matches!(
        p.clone()
            .length_scale(0.0, Bounds::Fixed)
            .fit(series(&x), &y),
        Err(GpError::InvalidHyperparameter {
            name: "length_scale",
            ..
        })
    ));
    assert!(matches!(
        p.clone()
            .signal_variance(1.0, Bounds::interval(2.0, 1.0))
            .fit(series(&x), &y),
        Err(GpError::InvalidHyperparameter {
            name: "signal_variance",
            ..
        })
    ));
    assert!(matches!(
        p.clone()
            .prior_mean(PriorMean::Constant(f64::NAN))
            .fit(series(&x), &y),
        Err(GpError::NonFinite {
            what: "prior mean",
            ..
        })
    ));
    let s = p.clone().optimize(false).fit(series(&x), &y).unwrap();
    assert!(matches!(
        s.predict(&[0.2, f64::NAN]),
        Err(GpError::NonFinite {
            what: "test inputs",
            index: 1
        })
    ));
    assert!(matches!(
        s.log_marginal_likelihood_at(&[0.0]),
        Err(GpError::ThetaLength {
            expected: 3,
            got: 1
        })
    ));
    // one point and all-identical inputs are valid data
    assert!(
        p.fit(series(&[0.3]), &[1.0])
            .unwrap()
            .log_marginal_likelihood()
            .is_finite()
    );
    assert!(
        p.fit(series(&[0.3; 4]), &[1.0, 1.2, 0.9, 1.1])
            .unwrap()
            .log_marginal_likelihood()
            .is_finite()
    );
}

#[test]
fn default_fit_on_hetero_1d_reaches_the_dense_optimum() {
    let (x, y) = hetero_1d();
    let xm = column(&x);
    let dense = GpParams::<PaperKernel<Matern52>>::paper()
        .solver(Solver::Dense)
        .fit(xm.as_ref(), &y)
        .unwrap();
    let s = StateSpaceParams::default().fit(series(&x), &y).unwrap();
    assert!(!s.report().reduced && s.report().n_distinct == 200);
    assert!(
        s.log_marginal_likelihood() >= dense.log_marginal_likelihood() - 1e-6,
        "{} vs {}",
        s.log_marginal_likelihood(),
        dense.log_marginal_likelihood()
    );
}

/// Every corner of the default bound box (what the optimiser and the restarts can reach):
/// the filter stays positive definite and the LML and gradient finite.
#[test]
fn corners_of_the_bound_box_are_finite() {
    let (t, ch) = lfd();
    let (x, y, _) = random_data(80, 1.0, 2);
    for (x, y) in [(&t, &ch[5]), (&x, &y)] {
        for order in [MaternOrder::Nu32, MaternOrder::Nu52] {
            let s = StateSpaceParams::new(order)
                .optimize(false)
                .fit(series(x), y)
                .unwrap();
            let th = s.theta();
            let f = 1e5f64.ln();
            for corner in 0..27 {
                let off = [corner % 3, corner / 3 % 3, corner / 9].map(|k| (k as f64 - 1.0) * f);
                let at: Vec<f64> = th.iter().zip(off).map(|(a, b)| a + b).collect();
                let (l, g) = s.log_marginal_likelihood_at(&at).unwrap();
                assert!(
                    l.is_finite() && g.iter().all(|v| v.is_finite()),
                    "{order:?} at {at:?}"
                );
            }
        }
    }
}

/// Fitting `GpParams` picks the state-space solver by itself for σ_f² · Matérn on one column, and
/// the fitted model is the dense one: same optimum, predictions, covariance and LML at other θ.
#[test]
fn automatic_solver_is_the_dense_fit_in_state_space_form() {
    let (x, y) = hetero_1d();
    let xm = column(&x);
    let params = GpParams::<PaperKernel<Matern52>>::paper();
    let auto = params.fit(xm.as_ref(), &y).unwrap();
    let dense = params
        .clone()
        .solver(Solver::Dense)
        .fit(xm.as_ref(), &y)
        .unwrap();
    assert!(auto.is_state_space() && !dense.is_state_space());
    let (a, d) = (
        auto.log_marginal_likelihood(),
        dense.log_marginal_likelihood(),
    );
    assert!((a - d).abs() < 1e-6 * d.abs(), "{a} vs {d}");
    let (ta, td) = (auto.theta(), dense.theta());
    assert!(
        ta.iter().zip(&td).all(|(p, q)| (p - q).abs() < 1e-4),
        "{ta:?} {td:?}"
    );
    let xs = column(&[-0.1, 0.0, 0.31, 0.5, 1.2]);
    let (pa, pd) = (
        auto.predict(xs.as_ref()).unwrap(),
        dense.predict(xs.as_ref()).unwrap(),
    );
    for i in 0..5 {
        assert!((pa.mean[i] - pd.mean[i]).abs() < 1e-5, "{i}");
        assert!((pa.latent_var[i] - pd.latent_var[i]).abs() < 1e-5 * pd.latent_var[i].max(1e-3));
        assert_eq!(
            pa.noise_var[i].to_bits(),
            auto.noise_variance().unwrap().to_bits()
        );
    }
    let c = auto.predict_cov(xs.as_ref()).unwrap();
    for i in 0..5 {
        assert!((c[(i, i)] - pa.latent_var[i]).abs() < 1e-9 * pa.latent_var[i].max(1e-3));
    }
    let (la, ga) = auto.log_marginal_likelihood_at(&td).unwrap();
    let (ld, gd) = dense.log_marginal_likelihood_at(&td).unwrap();
    assert!((la - ld).abs() < 1e-9 * ld.abs());
    assert!(
        ga.iter()
            .zip(&gd)
            .all(|(p, q)| (p - q).abs() < 1e-6 * q.abs().max(1.0))
    );
    // a squared exponential stays dense
    let se = GpParams::<PaperKernel>::paper();
    assert!(!se.fit(xm.as_ref(), &y).unwrap().is_state_space());
}
