//! Kernel conformance over a zoo (scikit-learn's kernel tests, GPy's checkgrad).

use proptest::prelude::*;
use splice_gp::{
    Bounds, Constant, GpError, Kernel, LengthScaleKernel, Matern32, Matern52, SquaredExponential,
    White, check,
};

use crate::common::random_points;

const TOL: f64 = 1e-6;

fn run<K: Kernel>(name: &str, k: &K, d: usize) {
    for (n, seed) in [(1, 1), (7, 2), (25, 3)] {
        let x = random_points(n, d, seed);
        if let Err(e) = check::kernel(k, x.as_ref(), TOL) {
            panic!("{name} (n = {n}, d = {d}): {e}");
        }
    }
}

#[test]
fn kernel_zoo_conforms() {
    let se = SquaredExponential::new(0.7).unwrap();
    run("se", &se, 1);
    run("se iso in 3-D", &se, 3);
    run(
        "se ard",
        &SquaredExponential::ard(vec![0.5, 1.3, 2.0]).unwrap(),
        3,
    );
    run(
        "se fixed",
        &SquaredExponential::new(0.4)
            .unwrap()
            .with_bounds(Bounds::Fixed)
            .unwrap(),
        2,
    );
    run("matern32", &Matern32::new(0.8).unwrap(), 1);
    run("matern32 ard", &Matern32::ard(vec![0.3, 0.9]).unwrap(), 2);
    run("matern52", &Matern52::new(0.6).unwrap(), 2);
    run(
        "matern52 ard",
        &Matern52::ard(vec![0.3, 0.9, 1.5]).unwrap(),
        3,
    );
    run("constant", &Constant::new(2.5).unwrap(), 2);
    run("white", &White::new(0.3).unwrap(), 2);
    run(
        "paper: c*se + white",
        &(Constant::new(1.5).unwrap() * se.clone() + White::new(0.1).unwrap()),
        1,
    );
    run(
        "c fixed * se",
        &(Constant::new(1.5)
            .unwrap()
            .with_bounds(Bounds::Fixed)
            .unwrap()
            * se.clone()),
        1,
    );
    run(
        "se * c (constant second)",
        &(se.clone() * Constant::new(0.7).unwrap()),
        2,
    );
    run(
        "c fixed * m32",
        &(Constant::new(0.7)
            .unwrap()
            .with_bounds(Bounds::Fixed)
            .unwrap()
            * Matern32::new(0.3).unwrap()),
        1,
    );
    run("m32 + se", &(Matern32::new(0.2).unwrap() + se.clone()), 2);
    run(
        "se ard * m52",
        &(SquaredExponential::ard(vec![0.5, 2.0]).unwrap() * Matern52::new(1.1).unwrap()),
        2,
    );
    run(
        "(c*m52 + c*se) * white + c",
        &((Constant::new(0.5).unwrap() * Matern52::new(0.4).unwrap()
            + Constant::new(2.0).unwrap() * se.clone())
            * White::new(0.2).unwrap()
            + Constant::new(0.1).unwrap()),
        2,
    );
}

#[test]
fn fixing_a_parameter_removes_its_theta_entry() {
    let free = Constant::new(1.5).unwrap() * SquaredExponential::new(0.3).unwrap();
    let fixed = Constant::new(1.5)
        .unwrap()
        .with_bounds(Bounds::Fixed)
        .unwrap()
        * SquaredExponential::new(0.3).unwrap();
    assert_eq!(free.n_free(), 2);
    assert_eq!(fixed.n_free(), 1);
    assert_eq!(fixed.theta(), vec![0.3f64.ln()]);
    assert_eq!(
        SquaredExponential::ard(vec![1.0, 2.0, 3.0])
            .unwrap()
            .n_free(),
        3
    );
}

#[test]
fn set_theta_is_all_or_nothing() {
    let mut k = Constant::new(1.5).unwrap() * SquaredExponential::new(0.3).unwrap()
        + White::new(0.1).unwrap();
    let before = k.theta();
    assert_eq!(
        k.set_theta(&[0.0, 0.0]),
        Err(GpError::ThetaLength {
            expected: 3,
            got: 2
        })
    );
    for (index, bad) in [(1, [0.0, f64::NAN, 0.0]), (2, [0.0, 0.0, f64::INFINITY])] {
        let r = k.set_theta(&bad);
        assert!(
            matches!(r, Err(GpError::NonFinite { what: "theta", index: i }) if i == index),
            "{bad:?}: {r:?}"
        );
    }
    assert_eq!(k.theta(), before);
}

#[test]
fn bounds_log_follow_theta_order() {
    let k = Constant::new(1.0)
        .unwrap()
        .with_bounds(Bounds::interval(1e-2, 1e2))
        .unwrap()
        * SquaredExponential::ard(vec![1.0, 2.0])
            .unwrap()
            .with_bounds(Bounds::interval(1e-3, 1e3))
            .unwrap();
    let b = k.bounds_log();
    assert_eq!(b.len(), 3);
    approx::assert_relative_eq!(b[0].0, 1e-2f64.ln());
    approx::assert_relative_eq!(b[2].1, 1e3f64.ln());
}

#[test]
fn ard_kernel_rejects_wrong_input_dimension() {
    let k = SquaredExponential::ard(vec![1.0, 2.0]).unwrap();
    let r = k.check_input_dim(3);
    assert!(
        matches!(
            r,
            Err(GpError::DimensionMismatch {
                expected: 2,
                got: 3,
                ..
            })
        ),
        "{r:?}"
    );
    assert_eq!(k.check_input_dim(2), Ok(()));
}

/// Found by the proptest below: a gradient entry 10⁻⁶ of the Gram matrix's scale, where the
/// central differences' own rounding (ε · max |K| / step) exceeded `TOL` relative to it.
#[test]
fn a_gradient_far_below_the_gram_scale_conforms() {
    let x = random_points(9, 2, 640);
    let base = Constant::new(0.05).unwrap() * SquaredExponential::new(0.05).unwrap();
    let k = base * Matern52::ard(vec![3.982693609963231, 0.05]).unwrap();
    assert_eq!(check::kernel(&k, x.as_ref(), TOL), Ok(()));
}

proptest! {
    #[test]
    fn composed_kernels_conform_for_random_hyperparameters(
        c in 0.05f64..20.0, ell in 0.05f64..5.0, ell2 in 0.05f64..5.0, which in 0usize..4, seed in 0u64..1000,
    ) {
        let x = random_points(9, 2, seed);
        let base = Constant::new(c).unwrap() * SquaredExponential::new(ell).unwrap();
        let r = match which {
            0 => check::kernel(&base, x.as_ref(), TOL),
            1 => check::kernel(&(base + Matern32::new(ell2).unwrap()), x.as_ref(), TOL),
            2 => check::kernel(&(base * Matern52::ard(vec![ell2, ell]).unwrap()), x.as_ref(), TOL),
            _ => check::kernel(&(base + White::new(ell2).unwrap()), x.as_ref(), TOL),
        };
        prop_assert!(r.is_ok(), "{:?}", r);
    }

    #[test]
    fn sum_and_product_are_commutative_on_grams(ell in 0.05f64..5.0, ell2 in 0.05f64..5.0, seed in 0u64..1000) {
        let x = random_points(6, 1, seed);
        let a = SquaredExponential::new(ell).unwrap();
        let b = Matern52::new(ell2).unwrap();
        let (s1, s2) = ((a.clone() + b.clone()).gram(x.as_ref()), (b.clone() + a.clone()).gram(x.as_ref()));
        let (p1, p2) = ((a.clone() * b.clone()).gram(x.as_ref()), (b * a).gram(x.as_ref()));
        for i in 0..6 {
            for j in 0..6 {
                prop_assert!((s1[(i, j)] - s2[(i, j)]).abs() < 1e-14);
                prop_assert!((p1[(i, j)] - p2[(i, j)]).abs() < 1e-14);
            }
        }
    }
}

/// A kernel with a gradient off by a factor of two: the checker must catch it.
#[derive(Debug, Clone)]
struct BrokenGradient(SquaredExponential);

impl Kernel for BrokenGradient {
    fn hyperparameters(&self) -> Vec<splice_gp::Hyperparameter> {
        self.0.hyperparameters()
    }
    fn set_theta(&mut self, theta: &[f64]) -> splice_gp::Result<()> {
        self.0.set_theta(theta)
    }
    fn scaled(&self, variance: f64, length: f64) -> splice_gp::Result<Self> {
        Ok(Self(self.0.scaled(variance, length)?))
    }
    fn eval(&self, a: &[f64], b: &[f64]) -> f64 {
        self.0.eval(a, b)
    }
    fn gram_with_grad_points(
        &self,
        x: &splice_gp::Points,
    ) -> (faer::Mat<f64>, Vec<faer::Mat<f64>>) {
        let (k, g) = self.0.gram_with_grad_points(x);
        (k, g.into_iter().map(|m| faer::Scale(2.0) * m).collect())
    }
}

#[test]
fn checker_catches_a_wrong_gradient() {
    let x = random_points(5, 1, 9);
    let r = check::kernel(
        &BrokenGradient(SquaredExponential::new(0.5).unwrap()),
        x.as_ref(),
        TOL,
    );
    assert!(
        matches!(r, Err(check::CheckFailure::Gradient { index: 0, .. })),
        "{r:?}"
    );
}

/// `scaled` multiplies variances (value and bounds) by the first factor and length scales by
/// the second, through sums and products; a fixed bound stays fixed; an overflow is an error.
#[test]
fn scaled_multiplies_variances_and_length_scales() {
    let k = Constant::new(2.0).unwrap() * SquaredExponential::ard(vec![0.5, 1.5]).unwrap()
        + White::new(0.1).unwrap().with_bounds(Bounds::Fixed).unwrap();
    let s = k.scaled(4.0, 8.0).unwrap();
    assert_eq!(s.k1.k1.value().to_bits(), 8f64.to_bits());
    assert_eq!(s.k1.k2.length_scales().values(), &[4.0, 12.0]);
    assert_eq!(
        s.k1.k2.length_scales().bounds(),
        Bounds::interval(8e-5, 8e5)
    );
    assert_eq!(s.k2.noise_level().to_bits(), 0.4f64.to_bits());
    // in log space a shift: ln 4 for the variance, ln 8 for each length scale (the fixed white
    // level has no entry)
    let shift: Vec<f64> = k
        .theta()
        .iter()
        .zip(s.theta())
        .map(|(a, b)| b - a)
        .collect();
    let want = [4f64.ln(), 8f64.ln(), 8f64.ln()];
    assert_eq!(shift.len(), 3);
    for (d, w) in shift.iter().zip(want) {
        assert!((d - w).abs() < 1e-12, "{shift:?}");
    }
    assert!(matches!(
        k.scaled(f64::MAX, 1.0),
        Err(GpError::InvalidHyperparameter { .. })
    ));
}
