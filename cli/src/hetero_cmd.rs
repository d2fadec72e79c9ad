//! `splice gp fit … --hetero`: the most-likely heteroscedastic GP of `splice-hetero-gp`, printed
//! and predicted through the same [`Fitted`] as the homoscedastic fit, plus the noise GP and the
//! EM report.

use anyhow::Result;
use clap::ValueEnum;
use faer::Mat;
use serde_json::{Value, json};
use splice_gp::{FitSpec, LengthScaleKernel};
use splice_hetero_gp::{Estimator, HeteroGp, HeteroParams};

use crate::gp_cmd::{FitArgs, Fitted, ModelKind, report_json};

/// The E-step of `--hetero`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum EstimatorChoice {
    /// `replicates` when every distinct input has ≥ 3 observations, else `closed-form`.
    Auto,
    /// ½[(y − μ)² + v] in closed form, its log bias subtracted (deterministic).
    ClosedForm,
    /// Kersting's sampling estimator, 100 draws, seeded with `--seed`.
    MonteCarlo,
    /// Bias-corrected log sample variance per distinct input (needs repeated inputs).
    Replicates,
}

/// Fits the heteroscedastic GP with kernel `B`; hyperparameters in original units.
pub(crate) fn fit_hetero<B: LengthScaleKernel + 'static>(
    args: &FitArgs,
    t: &[f64],
    y: &[f64],
) -> Result<Fitted> {
    let x = Mat::from_fn(t.len(), 1, |i, _| t[i]);
    let estimator = match args.estimator {
        EstimatorChoice::Auto => Estimator::Auto,
        EstimatorChoice::ClosedForm => Estimator::ClosedForm,
        EstimatorChoice::MonteCarlo => Estimator::monte_carlo(args.seed),
        EstimatorChoice::Replicates => Estimator::Replicates,
    };
    let model: HeteroGp<B> = HeteroParams::<B>::default()
        .estimator(estimator)
        .bias_correction(!args.no_bias_correction)
        .max_iter(args.max_iter)
        .mean_restarts(args.restarts)
        .seed(args.seed)
        .fit(x.as_ref(), y)?;
    let s2 = model.y_scale().powi(2);
    let g3 = model.mean_gp().kernel();
    let hyperparameters = vec![
        ("signal_variance", g3.k1.value() * s2),
        ("length_scale", g3.k2.length_scales().values()[0]),
    ];
    let g2 = model.noise_gp();
    let k2 = g2.kernel();
    // z = ln r with r in original units: the standardised log-noise plus ln s²
    let noise_gp = json!({
        "target": "ln noise variance (original units)",
        "signal_variance": k2.k1.value(),
        "length_scale": k2.k2.length_scales().values()[0],
        "noise_variance": g2.noise_variance().map_or(Value::Null, |v| json!(v)),
        "prior_mean": g2.prior_mean() + s2.ln(),
        "log_marginal_likelihood": g2.log_marginal_likelihood(),
    });
    let em = model.em();
    let em_json = json!({
        "estimator": em.estimator.name(),
        "iterations": em.iterations,
        "converged": em.converged,
        "best_iteration": em.best_iteration,
        "homoscedastic_log_marginal_likelihood": em.homoscedastic_lml,
        "log_marginal_likelihood_history": em.history.iter().map(|h| h.lml).collect::<Vec<_>>(),
        "max_log_noise_change_history": em.history.iter().map(|h| h.max_log_noise_change).collect::<Vec<_>>(),
    });
    Ok(Fitted {
        kind: ModelKind::Heteroscedastic,
        kernel: B::short_name(),
        hyperparameters,
        lml: model.log_marginal_likelihood(),
        report: report_json(model.mean_gp()),
        hetero: Some((noise_gp, em_json)),
        model: Box::new(model),
    })
}

/// The text lines `--hetero` adds after the mean GP's.
pub(crate) fn print_hetero(noise_gp: &Value, em: &Value) {
    println!("noise GP on z = ln r(x):");
    for k in [
        "signal_variance",
        "length_scale",
        "noise_variance",
        "prior_mean",
    ] {
        if let Some(v) = noise_gp[k].as_f64() {
            println!("  {k:<16} {v:.6e}");
        }
    }
    println!(
        "EM ({} E-step): {} iterations, kept iteration {}, {}; homoscedastic start LML {:.6}",
        em["estimator"].as_str().unwrap_or("?"),
        em["iterations"],
        em["best_iteration"],
        if em["converged"] == json!(true) {
            "converged"
        } else {
            "NOT converged"
        },
        em["homoscedastic_log_marginal_likelihood"]
            .as_f64()
            .unwrap_or(f64::NAN)
    );
    if let Some(h) = em["log_marginal_likelihood_history"].as_array() {
        let s: Vec<String> = h
            .iter()
            .map(|v| format!("{:.3}", v.as_f64().unwrap_or(f64::NAN)))
            .collect();
        println!("  LML per iteration: {}", s.join(" "));
    }
}
