//! Against scikit-learn's GaussianProcessRegressor (fixture `sklearn_lfd.json`).

use splice_gp::FitSpec;
use splice_gp::{Bounds, Constant, GpParams, Noise, PriorMean, SquaredExponential};

use crate::common::{column, lfd, rel, sklearn, standardise};

fn fixed_model(sf2: f64, ell: f64, sn2: f64) -> GpParams<splice_gp::PaperKernel> {
    let k = Constant::new(sf2).unwrap() * SquaredExponential::new(ell).unwrap();
    GpParams::new(k)
        .noise(Noise::Homoscedastic {
            variance: sn2,
            bounds: Bounds::interval(1e-5, 1e5),
        })
        .optimize(false)
}

#[test]
fn lml_at_sklearn_hyperparameters_matches_to_1e6() {
    let (t, ys) = lfd();
    let x = column(&t);
    let refs = sklearn();
    for (c, y) in ys.iter().enumerate() {
        let ch = &refs["channels"][c];
        // original units: zero-mean GP on y - mean(y)
        let o = &ch["orig"];
        let gp = fixed_model(
            o["sf2"].as_f64().unwrap(),
            o["ell"].as_f64().unwrap(),
            o["sn2"].as_f64().unwrap(),
        )
        .prior_mean(PriorMean::DataMean)
        .fit(x.as_ref(), y)
        .unwrap();
        let want = o["lml"].as_f64().unwrap();
        assert!(
            rel(gp.log_marginal_likelihood(), want) < 1e-6,
            "channel {c} orig: {} vs {want}",
            gp.log_marginal_likelihood()
        );
        // standardised units
        let (ys, _, _) = standardise(y);
        let nm = &ch["norm"];
        let gp = fixed_model(
            nm["sf2"].as_f64().unwrap(),
            nm["ell"].as_f64().unwrap(),
            nm["sn2"].as_f64().unwrap(),
        )
        .fit(x.as_ref(), &ys)
        .unwrap();
        let want = nm["lml"].as_f64().unwrap();
        assert!(
            rel(gp.log_marginal_likelihood(), want) < 1e-6,
            "channel {c} norm: {} vs {want}",
            gp.log_marginal_likelihood()
        );
    }
}

#[test]
fn lml_and_gradient_at_sklearn_start_match() {
    let (t, ys) = lfd();
    let x = column(&t);
    let refs = sklearn();
    for (c, y) in ys.iter().enumerate() {
        let a = &refs["channels"][c]["at_init_norm"];
        let (ys, _, _) = standardise(y);
        let gp = fixed_model(1.0, 0.1, 0.1).fit(x.as_ref(), &ys).unwrap();
        let want = a["lml"].as_f64().unwrap();
        assert!(
            rel(gp.log_marginal_likelihood(), want) < 1e-6,
            "channel {c}: {} vs {want}",
            gp.log_marginal_likelihood()
        );
        let g = gp.log_marginal_likelihood_gradient();
        for (k, w) in a["grad_dlog"].as_array().unwrap().iter().enumerate() {
            let w = w.as_f64().unwrap();
            assert!(
                (g[k] - w).abs() <= 1e-6 * (1.0 + w.abs()),
                "channel {c} grad {k}: {} vs {w}",
                g[k]
            );
        }
    }
}

#[test]
fn predictions_at_sklearn_hyperparameters_match() {
    let (t, ys) = lfd();
    let x = column(&t);
    let refs = sklearn();
    let ts: Vec<f64> = refs["t_test"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let xt = column(&ts);
    for (c, y) in ys.iter().enumerate() {
        let o = &refs["channels"][c]["orig"];
        let gp = fixed_model(
            o["sf2"].as_f64().unwrap(),
            o["ell"].as_f64().unwrap(),
            o["sn2"].as_f64().unwrap(),
        )
        .prior_mean(PriorMean::DataMean)
        .fit(x.as_ref(), y)
        .unwrap();
        let p = gp.predict(xt.as_ref()).unwrap();
        let mean = refs["channels"][c]["pred_mean"].as_array().unwrap();
        let sd = refs["channels"][c]["pred_std"].as_array().unwrap();
        let tv = p.total_var();
        for k in 0..ts.len() {
            let (m, s) = (mean[k].as_f64().unwrap(), sd[k].as_f64().unwrap());
            assert!(
                (p.mean[k] - m).abs() < 1e-6 * (1.0 + m.abs()),
                "channel {c} mean {k}"
            );
            assert!(
                rel(tv[k].sqrt(), s) < 1e-5,
                "channel {c} sd {k}: {} vs {s}",
                tv[k].sqrt()
            );
        }
    }
}

#[test]
fn optimised_lml_at_least_sklearns_on_every_channel() {
    let (t, ys) = lfd();
    let x = column(&t);
    let refs = sklearn();
    for (c, y) in ys.iter().enumerate() {
        let gp = GpParams::<splice_gp::PaperKernel>::paper()
            .fit(x.as_ref(), y)
            .unwrap();
        let want = refs["channels"][c]["orig"]["lml"].as_f64().unwrap();
        let got = gp.log_marginal_likelihood();
        assert!(
            got >= want - 1e-3,
            "channel {c}: ours {got} < sklearn {want}"
        );
    }
}
