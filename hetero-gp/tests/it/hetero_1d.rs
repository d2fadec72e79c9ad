//! Acceptance on the Yuan & Wahba benchmark (data set "Y" of Kersting et al. 2007).

use splice_gp::{GpParams, PaperKernel};
use splice_hetero_gp::{Estimator, HeteroGp, HeteroParams};

use crate::common::{column, hetero_test, hetero_train, nlpd, rmse};

/// The closed-form reference figure of our scikit-learn MLHGP (fixtures README).
const REFERENCE_NOISE_SD_RMSE: f64 = 0.204;

fn quality(model: &HeteroGp) -> (f64, f64) {
    let test = hetero_test();
    let p = model.predict(column(&test.x).as_ref()).unwrap();
    let noise_sd: Vec<f64> = p.noise_var.iter().map(|v| v.sqrt()).collect();
    (rmse(&noise_sd, &test.sd_true), nlpd(&test.y_sample, &p.mean, &p.total_var()))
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

#[test]
fn default_meets_the_reference_noise_rmse_and_beats_the_homoscedastic_nlpd() {
    let (x, y) = hetero_train();
    let model: HeteroGp = HeteroParams::default().fit(column(&x).as_ref(), &y).unwrap();
    let (noise_rmse, nlpd_h) = quality(&model);
    let nlpd_homo = homoscedastic_nlpd();
    eprintln!("closed form: noise-sd RMSE {noise_rmse:.4}, NLPD {nlpd_h:.4} (homoscedastic {nlpd_homo:.4}), em {:?}", model.em());
    assert!(noise_rmse <= REFERENCE_NOISE_SD_RMSE, "noise-sd RMSE {noise_rmse}");
    assert!(nlpd_h < nlpd_homo, "NLPD {nlpd_h} vs homoscedastic {nlpd_homo}");
}

#[test]
fn monte_carlo_estimator_is_seeded_and_beats_the_homoscedastic_nlpd() {
    let (x, y) = hetero_train();
    let x = column(&x);
    let params = HeteroParams::default().estimator(Estimator::monte_carlo(5));
    let a: HeteroGp = params.fit(x.as_ref(), &y).unwrap();
    let b: HeteroGp = params.fit(x.as_ref(), &y).unwrap();
    assert_eq!(a.em(), b.em());
    let (noise_rmse, nlpd_h) = quality(&a);
    eprintln!("monte carlo: noise-sd RMSE {noise_rmse:.4}, NLPD {nlpd_h:.4}");
    // the sampling reference reached 0.215; allow for a different seed's jitter
    assert!(noise_rmse < 0.3, "noise-sd RMSE {noise_rmse}");
    assert!(nlpd_h < homoscedastic_nlpd());
}
