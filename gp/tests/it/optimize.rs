//! Hyperparameter optimisation: improvement, bounds, restarts, both methods.

use splice_gp::FitSpec;
use splice_gp::{GpParams, Optimizer, PaperKernel};

use crate::common::{column, lfd, sklearn};

#[test]
fn optimisation_improves_lml_and_stays_in_bounds() {
    let (t, ys) = lfd();
    let x = column(&t);
    for c in [0, 4, 8] {
        let p = GpParams::<PaperKernel>::paper();
        let start = p.clone().optimize(false).fit(x.as_ref(), &ys[c]).unwrap();
        for opt in [Optimizer::lbfgs(), Optimizer::conjugate_gradient()] {
            let gp = p.clone().optimizer(opt).fit(x.as_ref(), &ys[c]).unwrap();
            assert!(gp.log_marginal_likelihood() > start.log_marginal_likelihood());
            let rep = gp.report().optimization.as_ref().unwrap();
            assert!(rep.converged(), "channel {c} {opt:?}: {rep:?}");
            assert!((rep.best_lml() - gp.log_marginal_likelihood()).abs() < 1e-9);
            let mut b = splice_gp::Kernel::bounds_log(gp.kernel());
            if let splice_gp::Noise::Homoscedastic { bounds: nb, .. } = gp.noise() {
                b.push(nb.log().unwrap());
            }
            for (th, (lo, hi)) in gp.theta().iter().zip(&b) {
                assert!(th >= lo && th <= hi);
            }
            // converged: small gradient (or at a bound)
            assert!(rep.best().grad_norm < 1e-3, "{rep:?}");
        }
    }
}

#[test]
fn more_restarts_never_lower_the_best_lml() {
    let (t, ys) = lfd();
    let x = column(&t);
    for c in [2, 4] {
        let mut last = f64::NEG_INFINITY;
        for r in 0..6 {
            let gp = GpParams::<PaperKernel>::paper()
                .restarts(r)
                .fit(x.as_ref(), &ys[c])
                .unwrap();
            let rep = gp.report().optimization.as_ref().unwrap();
            assert_eq!(rep.restarts.len(), r + 1);
            assert!(
                gp.log_marginal_likelihood() >= last,
                "channel {c}, {r} restarts"
            );
            last = gp.log_marginal_likelihood();
        }
    }
}

#[test]
fn restarts_escape_the_poorer_optimum_on_joint4_and_trash_x() {
    // scikit-learn from its start (ell = 0.1) stops in a poorer optimum on these channels; its
    // probe runs from ell = 1 and 10 (`init_probe_norm`, standardised y) find the better one
    // (`../shared/fixtures/gp/README.md`: joint4 -270.50 vs -271.93, trash_x -218.63 vs -219.89;
    // the figures are read from the in-repo copy `tests/fixtures/sklearn_lfd.json`). In original
    // units (LML_orig = LML_norm - N ln sd(y), the fixture's `orig` convention) that is
    // 257.8 vs 256.4 and 505.7 vs 504.4; the default fit (3 seeded restarts) must reach it.
    let (t, ys) = lfd();
    let x = column(&t);
    let reference = sklearn();
    for c in [4, 8] {
        let ch = &reference["channels"][c];
        let shift = ch["N"].as_f64().unwrap() * ch["y_std"].as_f64().unwrap().ln();
        let best_probe = ch["init_probe_norm"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| p["lml"].as_f64().unwrap())
            .fold(f64::NEG_INFINITY, f64::max)
            - shift;
        let sklearn_own = ch["orig"]["lml"].as_f64().unwrap();
        // the fixture's claim, so that this test cannot pass on a channel without two optima
        assert!(
            best_probe > sklearn_own + 1.0,
            "channel {c}: {best_probe} vs {sklearn_own}"
        );
        let gp = GpParams::<PaperKernel>::paper()
            .fit(x.as_ref(), &ys[c])
            .unwrap();
        // 1e-3 nats: the optimisers' stopping tolerances (ftol 2.2e-9 relative, gtol 1e-5),
        // far below the 1.3-1.4 nats between the two optima
        assert!(
            gp.log_marginal_likelihood() > best_probe - 1e-3,
            "channel {c}: {} vs the better optimum {best_probe}",
            gp.log_marginal_likelihood()
        );
    }
}

#[test]
fn same_seed_same_fit_other_seed_other_starts() {
    let (t, ys) = lfd();
    let x = column(&t);
    let p = GpParams::<PaperKernel>::paper().restarts(3);
    let a = p.clone().seed(7).fit(x.as_ref(), &ys[1]).unwrap();
    let b = p.clone().seed(7).fit(x.as_ref(), &ys[1]).unwrap();
    let c = p.seed(8).fit(x.as_ref(), &ys[1]).unwrap();
    assert_eq!(a.theta(), b.theta());
    let (ra, rc) = (
        a.report().optimization.as_ref().unwrap(),
        c.report().optimization.as_ref().unwrap(),
    );
    assert_eq!(ra.restarts[0].start, rc.restarts[0].start);
    assert_ne!(ra.restarts[1].start, rc.restarts[1].start);
}

#[test]
fn nothing_free_means_no_optimisation() {
    use splice_gp::{Bounds, Constant, Noise, SquaredExponential};
    let (t, ys) = lfd();
    let x = column(&t);
    let k = Constant::new(0.1)
        .unwrap()
        .with_bounds(Bounds::Fixed)
        .unwrap()
        * SquaredExponential::new(0.2)
            .unwrap()
            .with_bounds(Bounds::Fixed)
            .unwrap();
    let gp = GpParams::new(k)
        .noise(Noise::Homoscedastic {
            variance: 0.01,
            bounds: Bounds::Fixed,
        })
        .fit(x.as_ref(), &ys[0])
        .unwrap();
    assert!(gp.report().optimization.is_none());
    assert!(gp.theta().is_empty());
}
