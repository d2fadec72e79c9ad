//! `splice gp fit`: fit the paper's GP model to two columns of a CSV file, print the fitted
//! hyperparameters, the LML and the optimiser report, and optionally write predictions.

use std::path::{Path, PathBuf};

use crate::hetero_cmd::{EstimatorChoice, fit_hetero, print_hetero};
use crate::io::{read_columns, write_csv_atomic};
use anyhow::{Context, Result};
use clap::{Args, Subcommand, ValueEnum};
use faer::Mat;
use serde_json::{Value, json};
use splice_gp::{
    ExactGp, FitSpec, GpParams, LengthScaleKernel, Matern32, Matern52, PaperKernel, Prediction,
    Regressor, SquaredExponential, defaults,
};

/// `splice gp ...`
#[derive(Debug, Subcommand)]
pub(crate) enum GpCommand {
    /// Fit signal variance × kernel + homoscedastic noise by maximising the log marginal
    /// likelihood (data-scaled start and bounds, seeded restarts).
    Fit(FitArgs),
}

/// Arguments of `splice gp fit`.
#[derive(Debug, Args)]
pub(crate) struct FitArgs {
    /// CSV file with a header row.
    file: PathBuf,
    /// Name of the input column.
    #[arg(long)]
    x: String,
    /// Name of the output column.
    #[arg(long)]
    y: String,
    /// Covariance function.
    #[arg(long, value_enum, default_value_t = KernelChoice::Se)]
    kernel: KernelChoice,
    /// Random restarts of the optimiser besides the documented start (at most 10000,
    /// `splice_gp::defaults::MAX_RESTARTS`).
    #[arg(long, default_value_t = defaults::RESTARTS)]
    pub(crate) restarts: usize,
    /// Seed of the restart sampler.
    #[arg(long, default_value_t = defaults::SEED)]
    pub(crate) seed: u64,
    /// Print one JSON object instead of text.
    #[arg(long)]
    json: bool,
    /// CSV file whose `--x` column holds the inputs to predict at (needs `--out`).
    #[arg(long, requires = "out")]
    predict: Option<PathBuf>,
    /// Where to write the predictions: columns x,mean,sd,noise_sd,total_sd.
    #[arg(long, requires = "predict")]
    out: Option<PathBuf>,
    /// Fit the most-likely heteroscedastic GP (input-dependent noise, `splice-hetero-gp`).
    #[arg(long)]
    hetero: bool,
    /// E-step of `--hetero`.
    #[arg(long, value_enum, default_value_t = EstimatorChoice::Auto, requires = "hetero")]
    pub(crate) estimator: EstimatorChoice,
    /// `--hetero`, closed form: keep Kersting's estimator as published (no log-bias correction).
    #[arg(long, requires = "hetero")]
    pub(crate) no_bias_correction: bool,
    /// Iteration cap of `--hetero`.
    #[arg(long, default_value_t = splice_hetero_gp::defaults::MAX_ITER, requires = "hetero")]
    pub(crate) max_iter: usize,
}

/// The radial kernel multiplied by the signal variance.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum KernelChoice {
    /// Squared exponential (the paper's).
    Se,
    /// Matérn ν = 3/2.
    Matern32,
    /// Matérn ν = 5/2.
    Matern52,
}

/// Which noise model is fitted: the homoscedastic exact GP, or with `--hetero` the
/// heteroscedastic GP of `splice-hetero-gp` ([`crate::hetero_cmd`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum ModelKind {
    /// One noise variance, fitted with the kernel hyperparameters.
    Homoscedastic,
    /// Input-dependent noise from a second GP (`--hetero`).
    Heteroscedastic,
}

impl ModelKind {
    fn name(self) -> &'static str {
        match self {
            Self::Homoscedastic => "homoscedastic",
            Self::Heteroscedastic => "heteroscedastic",
        }
    }
}

/// A fitted model, whatever its kind: what the command prints and predicts with.
pub(crate) struct Fitted {
    pub(crate) kind: ModelKind,
    pub(crate) kernel: &'static str,
    /// Hyperparameters in natural units, in print order.
    pub(crate) hyperparameters: Vec<(&'static str, f64)>,
    pub(crate) lml: f64,
    pub(crate) report: Value,
    /// `--hetero` only: the `"noise_gp"` and `"em"` JSON fields.
    pub(crate) hetero: Option<(Value, Value)>,
    pub(crate) model: Box<dyn Regressor>,
}

/// Runs `splice gp ...`.
pub(crate) fn run(cmd: &GpCommand) -> Result<()> {
    match cmd {
        GpCommand::Fit(args) if args.hetero => fit(args, ModelKind::Heteroscedastic),
        GpCommand::Fit(args) => fit(args, ModelKind::Homoscedastic),
    }
}

fn fit(args: &FitArgs, kind: ModelKind) -> Result<()> {
    let table = read_columns(&args.file, &[&args.x, &args.y])?;
    let (t, y) = (&table[0], &table[1]);
    // read the grid before fitting, so that a bad grid fails fast and nothing is written
    let grid = match &args.predict {
        Some(p) => Some(read_columns(p, &[&args.x])?.remove(0)),
        None => None,
    };
    let fitted = fit_model(kind, args, t, y).with_context(|| {
        format!(
            "fitting column '{}' against '{}' of {}",
            args.y,
            args.x,
            args.file.display()
        )
    })?;
    // the library never returns a non-finite prediction, and the file is written through a
    // temporary file and a rename: on any error an existing --out stays as it was
    if let (Some(g), Some(out)) = (&grid, &args.out) {
        let xs = Mat::from_fn(g.len(), 1, |i, _| g[i]);
        let p = fitted
            .model
            .predict(xs.as_ref())
            .with_context(|| format!("predicting column '{}'", args.y))?;
        write_predictions(out, g, &p)?;
    }
    if args.json {
        println!("{}", to_json(&fitted));
    } else {
        print_text(&fitted);
    }
    Ok(())
}

/// Fits the requested model kind with the requested kernel.
pub(crate) fn fit_model(kind: ModelKind, args: &FitArgs, t: &[f64], y: &[f64]) -> Result<Fitted> {
    match (kind, args.kernel) {
        (ModelKind::Homoscedastic, KernelChoice::Se) => fit_exact::<SquaredExponential>(args, t, y),
        (ModelKind::Homoscedastic, KernelChoice::Matern32) => fit_exact::<Matern32>(args, t, y),
        (ModelKind::Homoscedastic, KernelChoice::Matern52) => fit_exact::<Matern52>(args, t, y),
        (ModelKind::Heteroscedastic, KernelChoice::Se) => {
            fit_hetero::<SquaredExponential>(args, t, y)
        }
        (ModelKind::Heteroscedastic, KernelChoice::Matern32) => fit_hetero::<Matern32>(args, t, y),
        (ModelKind::Heteroscedastic, KernelChoice::Matern52) => fit_hetero::<Matern52>(args, t, y),
    }
}

fn fit_exact<B: LengthScaleKernel + 'static>(
    args: &FitArgs,
    t: &[f64],
    y: &[f64],
) -> Result<Fitted> {
    let x = Mat::from_fn(t.len(), 1, |i, _| t[i]);
    let gp: ExactGp<PaperKernel<B>> = GpParams::<PaperKernel<B>>::paper()
        .restarts(args.restarts)
        .seed(args.seed)
        .fit(x.as_ref(), y)?;
    let k = gp.kernel();
    let hyperparameters = vec![
        ("signal_variance", k.k1.value()),
        ("length_scale", k.k2.length_scales().values()[0]),
        ("noise_variance", gp.noise_variance().unwrap_or(f64::NAN)),
    ];
    Ok(Fitted {
        kind: ModelKind::Homoscedastic,
        kernel: B::short_name(),
        hyperparameters,
        lml: gp.log_marginal_likelihood(),
        report: report_json(&gp),
        hetero: None,
        model: Box::new(gp),
    })
}

pub(crate) fn report_json<K: splice_gp::Kernel>(gp: &ExactGp<K>) -> Value {
    let r = gp.report();
    let mut v = json!({
        "optimizer": "lbfgs",
        "solver": if gp.is_state_space() { "state-space" } else { "dense" },
        "jitter": r.jitter,
        "reduced": r.reduced,
        "n_points": r.n_points,
        "n_distinct": r.n_distinct,
        "prior_mean": gp.prior_mean(),
    });
    if let Some(o) = &r.optimization {
        let best = o.best();
        v["iterations"] = json!(best.iterations);
        v["evaluations"] = json!(o.total_evaluations());
        v["grad_norm"] = json!(best.grad_norm);
        v["converged"] = json!(best.converged);
        v["best_restart"] = json!(o.best);
        v["restarts"] = json!(o.restarts.len() - 1);
        v["per_restart"] = o
            .restarts
            .iter()
            .map(|s| {
                json!({
                    "log_marginal_likelihood": if s.lml.is_finite() { json!(s.lml) } else { Value::Null },
                    "iterations": s.iterations,
                    "evaluations": s.evaluations,
                    "grad_norm": s.grad_norm,
                    "converged": s.converged,
                })
            })
            .collect();
    }
    v
}

fn to_json(f: &Fitted) -> Value {
    let hyper: serde_json::Map<String, Value> = f
        .hyperparameters
        .iter()
        .map(|(k, v)| ((*k).to_owned(), json!(v)))
        .collect();
    let mut v = json!({
        "kernel": f.kernel,
        "model": f.kind.name(),
        "hyperparameters": hyper,
        "log_marginal_likelihood": f.lml,
        "n_points": f.model.n_points(),
        "report": f.report,
    });
    if let Some((noise_gp, em)) = &f.hetero {
        v["noise_gp"] = noise_gp.clone();
        v["em"] = em.clone();
    }
    v
}

fn print_text(f: &Fitted) {
    let r = &f.report;
    println!(
        "exact GP, {} noise: signal_variance * {} (N = {}, {} distinct inputs{})",
        f.kind.name(),
        f.kernel,
        f.model.n_points(),
        r["n_distinct"],
        if r["reduced"] == json!(true) {
            ", reduced"
        } else {
            ""
        }
    );
    for (name, v) in &f.hyperparameters {
        println!("  {name:<16} {v:.6e}");
    }
    println!("log marginal likelihood: {:.6}", f.lml);
    if let Some((noise_gp, em)) = &f.hetero {
        print_hetero(noise_gp, em);
    }
    if r.get("evaluations").is_some() {
        println!(
            "optimiser: L-BFGS, {} restarts (best: start {}), {} iterations, {} evaluations, |grad| {:.2e}, {}",
            r["restarts"],
            r["best_restart"],
            r["iterations"],
            r["evaluations"],
            r["grad_norm"].as_f64().unwrap_or(f64::NAN),
            if r["converged"] == json!(true) {
                "converged"
            } else {
                "NOT converged"
            }
        );
    }
    if r["jitter"].as_f64().is_some_and(|j| j > 0.0) {
        println!(
            "jitter added to the diagonal: {:e}",
            r["jitter"].as_f64().unwrap_or(0.0)
        );
    }
}

/// Writes the predictions through a temporary file in the same folder and a rename, so that a
/// failure never leaves a partial file.
fn write_predictions(out: &Path, x: &[f64], p: &Prediction) -> Result<()> {
    let header = ["x", "mean", "sd", "noise_sd", "total_sd"].map(String::from);
    let total = p.total_var();
    let rows = (0..x.len()).map(|i| {
        vec![
            x[i].to_string(),
            p.mean[i].to_string(),
            p.latent_var[i].sqrt().to_string(),
            p.noise_var[i].sqrt().to_string(),
            total[i].sqrt().to_string(),
        ]
    });
    write_csv_atomic(out, &header, rows)
}
