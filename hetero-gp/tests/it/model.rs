//! Behaviour of the fitted model: predictions, the EM report, the Regressor trait.

use faer::Mat;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use splice_gp::{
    FitSpec, GpParams, Matern52, PaperKernel, Regressor, StateSpaceParams, fit_channels,
};
use splice_hetero_gp::{HeteroError, HeteroGp, HeteroParams};

use crate::common::column;

/// n demos on a T grid with noise sd 0.02 for t < 0.5 and 0.3 above.
fn step_noise(n: usize, t_len: usize, seed: u64) -> (Vec<f64>, Vec<f64>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut t = Vec::new();
    let mut y = Vec::new();
    for _ in 0..n {
        for k in 0..t_len {
            let tk = k as f64 / (t_len - 1) as f64;
            let sd = if tk < 0.5 { 0.02 } else { 0.3 };
            let e: f64 = (0..12).map(|_| rng.random::<f64>()).sum::<f64>() - 6.0;
            t.push(tk);
            y.push((3.0 * tk).sin() + sd * e);
        }
    }
    (t, y)
}

fn total_sd_at<R: Regressor>(model: &R, x: f64) -> f64 {
    model
        .predict(Mat::from_fn(1, 1, |_, _| x).as_ref())
        .unwrap()
        .total_var()[0]
        .sqrt()
}

#[test]
fn learns_input_dependent_noise_and_swaps_with_the_homoscedastic_gp() {
    let (t, y) = step_noise(5, 40, 1);
    let x = column(&t);
    let hetero: HeteroGp = HeteroParams::default().fit(x.as_ref(), &y).unwrap();
    let homo = GpParams::<PaperKernel>::paper()
        .fit(x.as_ref(), &y)
        .unwrap();
    // one line swaps the model: both are Regressors
    let (h_lo, h_hi) = (total_sd_at(&hetero, 0.2), total_sd_at(&hetero, 0.8));
    let (o_lo, o_hi) = (total_sd_at(&homo, 0.2), total_sd_at(&homo, 0.8));
    assert!(h_hi > 5.0 * h_lo, "hetero sd {h_lo} / {h_hi}");
    assert!(o_hi < 2.0 * o_lo, "homo sd {o_lo} / {o_hi}");
    assert!(
        (h_lo - 0.02).abs() < 0.015 && (h_hi - 0.3).abs() < 0.1,
        "{h_lo} {h_hi}"
    );
    assert_eq!(hetero.n_points(), 200);
    assert!(hetero.log_marginal_likelihood() > homo.log_marginal_likelihood());
    assert_eq!(hetero.mean_gp().report().n_distinct, 40);
}

#[test]
fn predictions_are_consistent() {
    let (t, y) = step_noise(3, 30, 2);
    let m: HeteroGp = HeteroParams::default()
        .fit(column(&t).as_ref(), &y)
        .unwrap();
    let xs = Mat::from_fn(7, 1, |i, _| i as f64 / 6.0 + 0.01);
    let p = m.predict(xs.as_ref()).unwrap();
    let cov = m.predict_cov(xs.as_ref()).unwrap();
    let nv = m.noise_variance(xs.as_ref()).unwrap();
    for i in 0..7 {
        assert!((cov[(i, i)] - p.latent_var[i]).abs() <= 1e-9 * p.latent_var[i].max(1e-12));
        assert!((p.total_var()[i] - p.latent_var[i] - p.noise_var[i]).abs() < 1e-15);
        assert_eq!(nv[i].to_bits(), p.noise_var[i].to_bits());
        assert!((cov[(i, 6 - i)] - cov[(6 - i, i)]).abs() < 1e-12);
    }
}

#[test]
fn em_report_keeps_the_best_iterate_and_is_deterministic() {
    let (t, y) = step_noise(4, 25, 3);
    let x = column(&t);
    // the closed form explicitly: on this replicated grid the default would pick the replicate
    // estimator, which needs no loop
    let params = HeteroParams::default()
        .estimator(splice_hetero_gp::Estimator::ClosedForm)
        .max_iter(6);
    let a: HeteroGp = params.fit(x.as_ref(), &y).unwrap();
    let b: HeteroGp = params.fit(x.as_ref(), &y).unwrap();
    assert_eq!(a.em(), b.em());
    let em = a.em();
    assert_eq!(em.history.len(), em.iterations);
    assert!(em.iterations >= 1 && em.iterations <= 6);
    let best = em.best().unwrap();
    assert!(em.history.iter().all(|h| h.lml <= best.lml));
    assert!((a.log_marginal_likelihood() - best.lml).abs() < 1e-9 * best.lml.abs());
    assert!(em.history[0].max_log_noise_change.is_none());
    if em.converged {
        let last = em.history.last().unwrap();
        assert!(last.max_log_noise_change.unwrap() < 0.05);
    } else {
        assert_eq!(em.iterations, 6);
    }
}

#[test]
fn fit_channels_equals_per_channel_fits_and_names_the_failing_channel() {
    let (t, y) = step_noise(3, 20, 4);
    let (_, y2) = step_noise(3, 20, 5);
    let x = column(&t);
    let ys = Mat::from_fn(t.len(), 2, |i, c| if c == 0 { y[i] } else { y2[i] });
    let params = HeteroParams::default().max_iter(4);
    let many: Vec<HeteroGp> = fit_channels(&params, x.as_ref(), ys.as_ref()).unwrap();
    for (c, yc) in [&y, &y2].into_iter().enumerate() {
        let one: HeteroGp = params.fit(x.as_ref(), yc).unwrap();
        assert_eq!(many[c].em(), one.em(), "channel {c}");
        assert_eq!(
            many[c].log_marginal_likelihood().to_bits(),
            one.log_marginal_likelihood().to_bits(),
            "channel {c}"
        );
        let (pm, po) = (
            many[c].predict(x.as_ref()).unwrap(),
            one.predict(x.as_ref()).unwrap(),
        );
        assert_eq!(pm, po, "channel {c}");
    }
    let mut bad = ys.clone();
    bad[(3, 1)] = f64::NAN;
    let e = fit_channels(&params, x.as_ref(), bad.as_ref()).unwrap_err();
    assert!(
        matches!(e, splice_hetero_gp::HeteroError::Channel { channel: 1, .. }),
        "{e:?}"
    );
}

/// Standardisation makes the fit equivariant: y → a·y + b maps the mean by the same affine map
/// and the noise variance by a².
#[test]
fn affine_change_of_units_is_equivariant() {
    let (t, y) = step_noise(3, 25, 6);
    let x = column(&t);
    let y2: Vec<f64> = y.iter().map(|v| 1000.0 * v - 40.0).collect();
    let params = HeteroParams::default().max_iter(5);
    let a: HeteroGp = params.fit(x.as_ref(), &y).unwrap();
    let b: HeteroGp = params.fit(x.as_ref(), &y2).unwrap();
    let xs = Mat::from_fn(4, 1, |i, _| 0.1 + 0.25 * i as f64);
    let (pa, pb) = (
        a.predict(xs.as_ref()).unwrap(),
        b.predict(xs.as_ref()).unwrap(),
    );
    for i in 0..4 {
        assert!(
            (pb.mean[i] - (1000.0 * pa.mean[i] - 40.0)).abs() < 1e-4 * 1000.0,
            "{i}"
        );
        let ratio = pb.noise_var[i] / (1e6 * pa.noise_var[i]);
        assert!((ratio - 1.0).abs() < 1e-3, "{i}: {ratio}");
    }
    assert_eq!(a.em().iterations, b.em().iterations);
}

/// What `lfd` needs: exact, state-space and heteroscedastic specs as one type (erased, errors
/// as `HeteroError`), chosen per channel at run time, with the numbers of the typed fits.
#[test]
fn erased_specs_mix_exact_state_space_and_heteroscedastic() {
    type Spec = Box<dyn FitSpec<Model = Box<dyn Regressor + Send + Sync>, Error = HeteroError>>;
    let (t, y) = step_noise(3, 20, 8);
    let x = column(&t);
    let hetero = HeteroParams::<Matern52>::default().max_iter(3);
    let specs: Vec<Spec> = vec![
        Box::new(GpParams::<PaperKernel>::paper().erased()),
        Box::new(StateSpaceParams::default().erased()),
        Box::new(hetero.clone().erased()),
    ];
    let lml: Vec<f64> = specs
        .iter()
        .map(|s| s.fit(x.as_ref(), &y).unwrap().log_marginal_likelihood())
        .collect();
    let typed = [
        GpParams::<PaperKernel>::paper()
            .fit(x.as_ref(), &y)
            .unwrap()
            .log_marginal_likelihood(),
        StateSpaceParams::default()
            .fit(x.as_ref(), &y)
            .unwrap()
            .log_marginal_likelihood(),
        hetero
            .fit(x.as_ref(), &y)
            .unwrap()
            .log_marginal_likelihood(),
    ];
    for (a, b) in lml.iter().zip(typed) {
        assert_eq!(a.to_bits(), b.to_bits());
    }
    // an exact GP's data error arrives as HeteroError::Gp, inside the channel that failed
    let mut ys = Mat::from_fn(t.len(), 2, |i, _| y[i]);
    ys[(0, 1)] = f64::INFINITY;
    let Err(e) = fit_channels(specs[0].as_ref(), x.as_ref(), ys.as_ref()) else {
        panic!("a non-finite channel fitted");
    };
    assert!(
        matches!(&e, HeteroError::Channel { channel: 1, source } if matches!(**source, HeteroError::Gp(_))),
        "{e:?}"
    );
}
