//! Heteroscedastic EM (`splice_hetero_gp::HeteroParams`) on tiny arbitrary data with an
//! iteration cap of 1–4.
//!
//! Invariants: `Ok` or an error with a message (the call terminates: libFuzzer's timeout turns a
//! hang into a crash). An `Ok` model ran at most the cap of iterations, has one finite history
//! record per iteration (likelihoods finite, changes finite where present), a best iteration
//! inside the history, a finite homoscedastic likelihood, and predicts finite means with finite
//! variances ≥ 0 (noise variances > 0) at finite inputs.
#![no_main]

use arbitrary::Arbitrary;
use faer::Mat;
use libfuzzer_sys::fuzz_target;
use splice_fuzz::{Num, check_message};
use splice_gp::FitSpec;
use splice_gp::kernel::{LengthScaleKernel, Matern52, SquaredExponential};
use splice_hetero_gp::{Estimator, HeteroParams};

#[derive(Debug, Arbitrary)]
struct Input {
    matern: bool,
    estimator: u8,
    max_iter: u8,
    bias_correction: bool,
    keep_best: bool,
    warm_start: bool,
    noise_floor: Option<Num>,
    points: Vec<(Num, Num)>,
    test: Vec<Num>,
}

fn run<B: LengthScaleKernel>(input: &Input) {
    let cap = 1 + usize::from(input.max_iter % 4);
    let estimator = match input.estimator % 4 {
        0 => Estimator::ClosedForm,
        1 => Estimator::MonteCarlo {
            samples: 1 + usize::from(input.estimator / 4 % 8),
            seed: 1,
        },
        2 => Estimator::Replicates,
        _ => Estimator::Auto,
    };
    let mut params = HeteroParams::<B>::new()
        .estimator(estimator)
        .max_iter(cap)
        .mean_restarts(0)
        .noise_restarts(0)
        .bias_correction(input.bias_correction)
        .keep_best(input.keep_best)
        .warm_start(input.warm_start);
    if let Some(f) = input.noise_floor {
        params = params.noise_floor(f.0);
    }
    let x: Vec<f64> = input.points.iter().map(|p| p.0.0).collect();
    let y: Vec<f64> = input.points.iter().map(|p| p.1.0).collect();
    let xm = Mat::from_fn(x.len(), 1, |i, _| x[i]);
    let gp = match params.fit(xm.as_ref(), &y) {
        Ok(gp) => gp,
        Err(e) => return check_message(&e),
    };
    let em = gp.em();
    assert!(
        em.iterations <= cap,
        "{} iterations, cap {cap}",
        em.iterations
    );
    assert_eq!(em.history.len(), em.iterations, "one record per iteration");
    for r in &em.history {
        assert!(r.lml.is_finite() && r.noise_lml.is_finite(), "record {r:?}");
        assert!(r.lml_change.is_none_or(f64::is_finite), "record {r:?}");
        assert!(
            r.max_log_noise_change.is_none_or(f64::is_finite),
            "record {r:?}"
        );
    }
    assert!(
        em.best().is_some(),
        "best iteration {} of {}",
        em.best_iteration,
        em.history.len()
    );
    assert!(em.homoscedastic_lml.is_finite());
    let mut at: Vec<f64> = input
        .test
        .iter()
        .map(|t| t.0)
        .filter(|t| t.is_finite())
        .collect();
    at.extend(x.iter().copied().filter(|v| v.is_finite()));
    let am = Mat::from_fn(at.len(), 1, |i, _| at[i]);
    match gp.predict(am.as_ref()) {
        Ok(p) => {
            for (i, t) in at.iter().enumerate() {
                assert!(p.mean[i].is_finite(), "mean {} at {t}", p.mean[i]);
                assert!(
                    p.latent_var[i].is_finite() && p.latent_var[i] >= 0.0,
                    "latent variance {} at {t}",
                    p.latent_var[i]
                );
                assert!(
                    p.noise_var[i].is_finite() && p.noise_var[i] > 0.0,
                    "noise variance {} at {t}",
                    p.noise_var[i]
                );
            }
        }
        Err(e) => check_message(&e),
    }
}

fuzz_target!(|input: Input| {
    if input.points.len() > 10 || input.test.len() > 4 {
        return;
    }
    if input.matern {
        run::<Matern52>(&input);
    } else {
        run::<SquaredExponential>(&input);
    }
});
