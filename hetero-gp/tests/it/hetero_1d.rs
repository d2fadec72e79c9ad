//! Acceptance on the Yuan & Wahba benchmark (data set "Y" of Kersting et al. 2007).

use splice_gp::FitSpec;
use splice_gp::{GpParams, LengthScaleKernel, Matern52, PaperKernel};
use splice_hetero_gp::{Estimator, HeteroGp, HeteroParams};

use crate::common::{column, hetero_test, hetero_train, nlpd, rmse};

/// The closed-form reference figure of our scikit-learn MLHGP (fixtures README of
/// `../shared/fixtures/gp`: "noise-sd RMSE 0.204; NLPD 1.392").
const REFERENCE_NOISE_SD_RMSE: f64 = 0.204;
/// Its NLPD on the test grid's noisy draws.
const REFERENCE_NLPD: f64 = 1.392;

/// What this code reaches on the fixture (measured with `cargo test -p splice-hetero-gp --test
/// it hetero_1d -- --nocapture`, commit of issue 9): the reference configuration, the default
/// (squared exponential), the default with Matérn-5/2, and the Monte-Carlo E-step (seed 5).
const MEASURED_REFERENCE_CONFIG: f64 = 0.2039;
const MEASURED_DEFAULT: f64 = 0.1526;
const MEASURED_MATERN52: f64 = 0.1480;
const MEASURED_MONTE_CARLO: f64 = 0.2170;
/// Allowed relative change of a measured noise-sd RMSE. Every figure is deterministic (fixed
/// data, seeds and iteration counts), so the margin only absorbs floating-point differences
/// across machines (SIMD width and summation order in faer, libm), which move an optimum by far
/// less; a real regression of 5 % or more fails. (Bounding by the reference's 0.204 instead let
/// a 33 % regression of the default pass.)
const MARGIN: f64 = 0.05;

/// `measured` within [`MARGIN`] of `expected`, on both sides: a much better figure means the
/// model or the fixture changed and the constant must be re-measured.
fn assert_near(what: &str, measured: f64, expected: f64) {
    assert!(
        (measured / expected - 1.0).abs() <= MARGIN,
        "{what}: noise-sd RMSE {measured:.5}, expected {expected} within {:.0} %",
        MARGIN * 100.0
    );
}

fn quality<B: LengthScaleKernel>(model: &HeteroGp<B>) -> (f64, f64) {
    let test = hetero_test();
    let p = model.predict(column(&test.x).as_ref()).unwrap();
    let noise_sd: Vec<f64> = p.noise_var.iter().map(|v| v.sqrt()).collect();
    (
        rmse(&noise_sd, &test.sd_true),
        nlpd(&test.y_sample, &p.mean, &p.total_var()),
    )
}

fn homoscedastic_nlpd() -> f64 {
    let (x, y) = hetero_train();
    let x = column(&x);
    let gp = GpParams::<PaperKernel>::paper()
        .fit(x.as_ref(), &y)
        .unwrap();
    let test = hetero_test();
    let p = gp.predict(column(&test.x).as_ref()).unwrap();
    nlpd(&test.y_sample, &p.mean, &p.total_var())
}

/// The reference's own configuration (Kersting's estimator without the log-bias correction,
/// 10 iterations, the last iterate kept) reproduces its closed-form figure (0.20394).
#[test]
fn reference_configuration_meets_the_reference_noise_rmse() {
    let (x, y) = hetero_train();
    let params = HeteroParams::default()
        .bias_correction(false)
        .max_iter(10)
        .keep_best(false);
    let model: HeteroGp = params.fit(column(&x).as_ref(), &y).unwrap();
    let (noise_rmse, nlpd_h) = quality(&model);
    eprintln!("reference configuration: noise-sd RMSE {noise_rmse:.5}, NLPD {nlpd_h:.5}");
    assert!(
        noise_rmse <= REFERENCE_NOISE_SD_RMSE,
        "noise-sd RMSE {noise_rmse}"
    );
    assert_near(
        "reference configuration",
        noise_rmse,
        MEASURED_REFERENCE_CONFIG,
    );
    assert!(nlpd_h < homoscedastic_nlpd());
}

/// The default subtracts the log bias of the closed-form estimate, so the loop settles on the
/// noise level rather than below it: noise-sd RMSE 0.153 against the reference's 0.204, at a
/// higher G3 likelihood, and an NLPD below the reference's 1.392.
#[test]
fn default_beats_the_reference_noise_rmse_and_the_homoscedastic_nlpd() {
    let (x, y) = hetero_train();
    let model: HeteroGp = HeteroParams::default()
        .fit(column(&x).as_ref(), &y)
        .unwrap();
    let (noise_rmse, nlpd_h) = quality(&model);
    let nlpd_homo = homoscedastic_nlpd();
    eprintln!(
        "default: noise-sd RMSE {noise_rmse:.5}, NLPD {nlpd_h:.5} (homoscedastic {nlpd_homo:.5}), best iteration {} of {}",
        model.em().best_iteration,
        model.em().iterations
    );
    assert_near("default", noise_rmse, MEASURED_DEFAULT);
    assert!(noise_rmse < REFERENCE_NOISE_SD_RMSE, "{noise_rmse}");
    assert_eq!(model.em().estimator, Estimator::ClosedForm);
    assert!(
        nlpd_h < nlpd_homo,
        "NLPD {nlpd_h} vs homoscedastic {nlpd_homo}"
    );
    assert!(nlpd_h < REFERENCE_NLPD, "NLPD {nlpd_h}");
}

#[test]
fn monte_carlo_estimator_is_seeded_and_beats_the_homoscedastic_nlpd() {
    let (x, y) = hetero_train();
    let x = column(&x);
    let params = HeteroParams::default()
        .max_iter(10)
        .estimator(Estimator::monte_carlo(5));
    let a: HeteroGp = params.fit(x.as_ref(), &y).unwrap();
    let b: HeteroGp = params.fit(x.as_ref(), &y).unwrap();
    assert_eq!(a.em(), b.em());
    let (noise_rmse, nlpd_h) = quality(&a);
    eprintln!("monte carlo: noise-sd RMSE {noise_rmse:.5}, NLPD {nlpd_h:.5}");
    // seeded, so deterministic: the sampling reference reached 0.215 with its own seed
    assert_near("monte carlo", noise_rmse, MEASURED_MONTE_CARLO);
    assert!(nlpd_h < homoscedastic_nlpd());
}

/// The Matérn-5/2 model, fitted in state-space form throughout, is as good as the squared
/// exponential one on this benchmark (noise-sd RMSE 0.148, NLPD 1.389).
#[test]
fn matern52_state_space_model_beats_the_reference_too() {
    let (x, y) = hetero_train();
    let model: HeteroGp<Matern52> = HeteroParams::default()
        .fit(column(&x).as_ref(), &y)
        .unwrap();
    assert!(model.mean_gp().is_state_space() && model.noise_gp().is_state_space());
    let (noise_rmse, nlpd_h) = quality(&model);
    eprintln!("matern52: noise-sd RMSE {noise_rmse:.5}, NLPD {nlpd_h:.5}");
    assert_near("matern52", noise_rmse, MEASURED_MATERN52);
    assert!(noise_rmse < REFERENCE_NOISE_SD_RMSE, "{noise_rmse}");
    assert!(nlpd_h < REFERENCE_NLPD && nlpd_h < homoscedastic_nlpd());
}

/// Warm starts (the default: each iteration's mean GP G3 starts from the previous iterate's
/// kernel) reach the optimum that cold starts from G1's data-scaled start reach, for the squared
/// exponential and Matérn-5/2 alike, in fewer likelihood evaluations: the loop's speed-up
/// does not change the model.
#[test]
fn warm_started_mean_gp_reaches_the_cold_starts_optimum() {
    fn both<B: LengthScaleKernel>(name: &str) {
        let (x, y) = hetero_train();
        let x = column(&x);
        let warm: HeteroGp<B> = HeteroParams::default().fit(x.as_ref(), &y).unwrap();
        let cold: HeteroGp<B> = HeteroParams::default()
            .warm_start(false)
            .fit(x.as_ref(), &y)
            .unwrap();
        let evals = |m: &HeteroGp<B>| {
            m.mean_gp()
                .report()
                .optimization
                .as_ref()
                .map_or(0, |o| o.total_evaluations())
        };
        let (rw, _) = quality(&warm);
        let (rc, _) = quality(&cold);
        eprintln!(
            "{name}: LML warm {:.4} cold {:.4}; noise-sd RMSE warm {rw:.5} cold {rc:.5}; G3 evaluations (kept iteration) warm {} cold {}",
            warm.log_marginal_likelihood(),
            cold.log_marginal_likelihood(),
            evals(&warm),
            evals(&cold)
        );
        assert!(
            (warm.log_marginal_likelihood() - cold.log_marginal_likelihood()).abs() < 0.05,
            "{name}: LML warm {} cold {}",
            warm.log_marginal_likelihood(),
            cold.log_marginal_likelihood()
        );
        assert!((rw / rc - 1.0).abs() < 0.01, "{name}: {rw} vs {rc}");
        assert!(evals(&warm) <= evals(&cold), "{name}");
    }
    both::<splice_gp::SquaredExponential>("squared exponential");
    both::<Matern52>("matern52");
}
