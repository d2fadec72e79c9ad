//! Acceptance on the Yuan & Wahba benchmark (data set "Y" of Kersting et al. 2007).

use splice_gp::{GpParams, LengthScaleKernel, Matern52, PaperKernel};
use splice_hetero_gp::{Estimator, HeteroGp, HeteroParams};

use crate::common::{column, hetero_test, hetero_train, nlpd, rmse};

/// The closed-form reference figure of our scikit-learn MLHGP (fixtures README).
const REFERENCE_NOISE_SD_RMSE: f64 = 0.204;
/// Its NLPD on the test grid's noisy draws.
const REFERENCE_NLPD: f64 = 1.392;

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
    let gp = GpParams::<PaperKernel>::paper(x.as_ref(), &y)
        .unwrap()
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
    eprintln!("reference configuration: noise-sd RMSE {noise_rmse:.4}, NLPD {nlpd_h:.4}");
    assert!(
        noise_rmse <= REFERENCE_NOISE_SD_RMSE,
        "noise-sd RMSE {noise_rmse}"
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
        "default: noise-sd RMSE {noise_rmse:.4}, NLPD {nlpd_h:.4} (homoscedastic {nlpd_homo:.4}), best iteration {} of {}",
        model.em().best_iteration,
        model.em().iterations
    );
    assert!(
        noise_rmse <= REFERENCE_NOISE_SD_RMSE,
        "noise-sd RMSE {noise_rmse}"
    );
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
    eprintln!("monte carlo: noise-sd RMSE {noise_rmse:.4}, NLPD {nlpd_h:.4}");
    // the sampling reference reached 0.215; allow for a different seed's jitter
    assert!(noise_rmse < 0.3, "noise-sd RMSE {noise_rmse}");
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
    eprintln!("matern52: noise-sd RMSE {noise_rmse:.4}, NLPD {nlpd_h:.4}");
    assert!(
        noise_rmse <= REFERENCE_NOISE_SD_RMSE,
        "noise-sd RMSE {noise_rmse}"
    );
    assert!(nlpd_h < REFERENCE_NLPD && nlpd_h < homoscedastic_nlpd());
}
