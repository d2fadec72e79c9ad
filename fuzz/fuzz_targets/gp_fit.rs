//! Exact GP fit and predict (`splice_gp::GpParams`, both solvers) on small arbitrary data.
//!
//! Input: up to 12 training points (1-D input, output, optional per-point noise), up to 6 test
//! inputs, a kernel (SE, Matérn-3/2, Matérn-5/2) with its hyperparameters, the noise model, and
//! whether to optimise. Values include NaN, ±∞, duplicates, huge and tiny numbers.
//!
//! Invariants:
//! - every call is `Ok` or an error with a message;
//! - a fit that is `Ok` predicts, at every finite test input and at the training inputs, finite
//!   means and finite variances ≥ 0 (latent and noise), and its log marginal likelihood is not
//!   NaN;
//! - a non-finite test input is an error, not a NaN prediction;
//! - for a Matérn kernel with fixed hyperparameters the state-space solver (`Solver::Auto`) and
//!   the dense one (`Solver::Dense`) agree where both fit, on well-posed data (below).
//!
//! The tolerance of the agreement: on data with |x|, |y| ≤ 10³, every noise variance at least
//! 10⁻⁴ σ_f² and ℓ in [10⁻², 10²], the dense system K + R has condition number at most
//! 1 + n σ_f² / min R ≤ 1.2·10⁵ (n ≤ 12), so a backward-stable Cholesky solve and the Kalman
//! recursion both carry a relative error of order κ ε ≈ 3·10⁻¹¹, summed over ≤ 12 terms. The
//! check allows 10⁻⁶ of the data's scale (1 + max|y| for means, σ_f² + max R for variances):
//! four orders of magnitude above rounding, and still far below what a real modelling
//! difference (a dropped noise term, a wrong prior mean, a wrong grouping of repeated inputs)
//! changes, which is at least of order min R / σ_f² ≥ 10⁻⁴ of the scale.
#![no_main]

use arbitrary::Arbitrary;
use faer::Mat;
use libfuzzer_sys::fuzz_target;
use splice_fuzz::{Num, check_message};
use splice_gp::kernel::{
    Constant, LengthScaleKernel, LengthScales, Matern32, Matern52, SquaredExponential,
};
use splice_gp::{
    ExactGp, FitSpec, GpParams, Noise, PaperKernel, Prediction, PriorMean, Reduction, Solver,
};

#[derive(Debug, Arbitrary)]
enum KernelKind {
    Se,
    M32,
    M52,
}

#[derive(Debug, Arbitrary)]
struct Input {
    kernel: KernelKind,
    signal_variance: Num,
    length_scale: Num,
    noise: Num,
    per_point_noise: bool,
    data_mean: bool,
    optimize: bool,
    reduction: u8,
    points: Vec<(Num, Num, Num)>,
    test: Vec<Num>,
}

fn column(x: &[f64]) -> Mat<f64> {
    Mat::from_fn(x.len(), 1, |i, _| x[i])
}

fn check_prediction(p: &Prediction, n: usize) {
    assert_eq!(p.mean.len(), n);
    assert_eq!(p.latent_var.len(), n);
    assert_eq!(p.noise_var.len(), n);
    for i in 0..n {
        assert!(p.mean[i].is_finite(), "mean {} at {i}", p.mean[i]);
        let (v, r) = (p.latent_var[i], p.noise_var[i]);
        assert!(v.is_finite() && v >= 0.0, "latent variance {v} at {i}");
        assert!(r.is_finite() && r >= 0.0, "noise variance {r} at {i}");
    }
}

/// Fits, predicts and checks; returns the model and its predictions at `at` (finite inputs).
fn fit_and_check<B: LengthScaleKernel>(
    params: &GpParams<PaperKernel<B>>,
    x: &[f64],
    y: &[f64],
    at: &[f64],
    bad: &[f64],
) -> Option<(ExactGp<PaperKernel<B>>, Prediction)> {
    let gp = match params.fit(column(x).as_ref(), y) {
        Ok(gp) => gp,
        Err(e) => {
            check_message(&e);
            return None;
        }
    };
    assert!(!gp.log_marginal_likelihood().is_nan(), "NaN LML");
    let prediction = match gp.predict(column(at).as_ref()) {
        Ok(p) => p,
        Err(e) => {
            // Only a result that overflows may fail at finite inputs.
            check_message(&e);
            return None;
        }
    };
    check_prediction(&prediction, at.len());
    for &b in bad {
        match gp.predict(column(&[b]).as_ref()) {
            Ok(p) => panic!("prediction at {b} gave {p:?}"),
            Err(e) => check_message(&e),
        }
    }
    Some((gp, prediction))
}

fn run<B: LengthScaleKernel>(input: &Input, matern: bool) {
    let (sf2, ell, noise) = (input.signal_variance.0, input.length_scale.0, input.noise.0);
    let (Ok(signal), Ok(ls)) = (Constant::new(sf2), LengthScales::isotropic(ell)) else {
        return;
    };
    let kernel = signal * B::from_length_scales(ls);
    let x: Vec<f64> = input.points.iter().map(|p| p.0.0).collect();
    let y: Vec<f64> = input.points.iter().map(|p| p.1.0).collect();
    let r: Vec<f64> = input.points.iter().map(|p| p.2.0).collect();
    let noise_model = if input.per_point_noise {
        Noise::Fixed(r.clone())
    } else {
        Noise::homoscedastic(noise)
    };
    let reduction = match input.reduction % 3 {
        0 => Reduction::Auto,
        1 => Reduction::On,
        _ => Reduction::Off,
    };
    let prior = if input.data_mean {
        PriorMean::DataMean
    } else {
        PriorMean::Zero
    };
    let optimize = input.optimize && x.len() <= 8;
    let params = GpParams::new(kernel)
        .noise(noise_model)
        .prior_mean(prior)
        .reduction(reduction)
        .optimize(optimize);
    let (mut at, bad): (Vec<f64>, Vec<f64>) =
        input.test.iter().map(|t| t.0).partition(|t| t.is_finite());
    at.extend(x.iter().copied().filter(|v| v.is_finite()));

    let auto = fit_and_check(&params.clone().solver(Solver::Auto), &x, &y, &at, &bad);
    if !matern {
        return;
    }
    let dense = fit_and_check(&params.clone().solver(Solver::Dense), &x, &y, &at, &bad);
    let (Some((gp_a, pa)), Some((_, pd))) = (auto, dense) else {
        return;
    };
    let noises: Vec<f64> = if input.per_point_noise {
        r
    } else {
        vec![noise]
    };
    let min_noise = noises.iter().copied().fold(f64::INFINITY, f64::min);
    let max_noise = noises.iter().copied().fold(0.0, f64::max);
    let well_posed = !optimize
        && gp_a.is_state_space()
        && x.iter().chain(&y).all(|v| v.abs() <= 1e3)
        && min_noise >= 1e-4 * sf2
        && (1e-2..=1e2).contains(&ell)
        && (1e-6..=1e6).contains(&sf2);
    if !well_posed {
        return;
    }
    let y_scale = 1.0 + y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let var_scale = sf2 + max_noise;
    for (i, t) in at.iter().enumerate() {
        let (ma, md) = (pa.mean[i], pd.mean[i]);
        assert!(
            (ma - md).abs() <= 1e-6 * y_scale,
            "mean at {t}: state space {ma}, dense {md}"
        );
        let (va, vd) = (pa.latent_var[i], pd.latent_var[i]);
        assert!(
            (va - vd).abs() <= 1e-6 * var_scale,
            "variance at {t}: state space {va}, dense {vd}"
        );
    }
}

fuzz_target!(|input: Input| {
    if input.points.len() > 12 || input.test.len() > 6 {
        return;
    }
    match input.kernel {
        KernelKind::Se => run::<SquaredExponential>(&input, false),
        KernelKind::M32 => run::<Matern32>(&input, true),
        KernelKind::M52 => run::<Matern52>(&input, true),
    }
});
