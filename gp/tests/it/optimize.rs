//! Hyperparameter optimisation: improvement, bounds, restarts, both methods.

use splice_gp::{GpParams, Optimizer, PaperKernel};

use crate::common::{column, lfd};

#[test]
fn optimisation_improves_lml_and_stays_in_bounds() {
    let (t, ys) = lfd();
    let x = column(&t);
    for c in [0, 4, 8] {
        let p = GpParams::<PaperKernel>::paper(x.as_ref(), &ys[c]).unwrap();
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
            let gp = GpParams::<PaperKernel>::paper(x.as_ref(), &ys[c])
                .unwrap()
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
    // scikit-learn's start (0.1) ends in a poorer optimum on these channels (fixture README)
    let (t, ys) = lfd();
    let x = column(&t);
    for (c, better) in [(4, 257.8), (8, 505.6)] {
        let gp = GpParams::<PaperKernel>::paper(x.as_ref(), &ys[c])
            .unwrap()
            .fit(x.as_ref(), &ys[c])
            .unwrap();
        assert!(
            gp.log_marginal_likelihood() > better,
            "channel {c}: {}",
            gp.log_marginal_likelihood()
        );
    }
}

#[test]
fn same_seed_same_fit_other_seed_other_starts() {
    let (t, ys) = lfd();
    let x = column(&t);
    let p = GpParams::<PaperKernel>::paper(x.as_ref(), &ys[1])
        .unwrap()
        .restarts(3);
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
