//! Acceptance proptests of the Gaussian product (issue 10): random SPD factors of dimension 1–6.

use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;
use splice_lfd::product::{Factor, Gaussian, Information, product, product_of, sum_of_factors};

/// Σ = A·Aᵀ + 0.1·I with entries of A in [−2, 2]: eigenvalues in [0.1, 4n² + 0.1], so condition
/// numbers stay below ~1.5e3 and round-off below ~1e-12 relative.
fn spd(n: usize) -> impl Strategy<Value = DMatrix<f64>> {
    proptest::collection::vec(-2.0..2.0f64, n * n).prop_map(move |a| {
        let a = DMatrix::from_vec(n, n, a);
        &a * a.transpose() + DMatrix::identity(n, n) * 0.1
    })
}

fn gaussian(n: usize) -> impl Strategy<Value = Gaussian> {
    (proptest::collection::vec(-10.0..10.0f64, n), spd(n))
        .prop_map(|(m, c)| Gaussian::new(DVector::from_vec(m), c))
}

/// `k` factors of one random dimension 1–6.
fn factors(k: std::ops::RangeInclusive<usize>) -> impl Strategy<Value = Vec<Gaussian>> {
    (1usize..=6, k).prop_flat_map(|(n, k)| proptest::collection::vec(gaussian(n), k))
}

/// max |a − b| ≤ tol · (1 + max |b|)
fn close_v(a: &DVector<f64>, b: &DVector<f64>, tol: f64) -> bool {
    (a - b).amax() <= tol * (1.0 + b.amax())
}
fn close_m(a: &DMatrix<f64>, b: &DMatrix<f64>, tol: f64) -> bool {
    (a - b).amax() <= tol * (1.0 + b.amax())
}
fn close(a: &Gaussian, b: &Gaussian, tol: f64) -> bool {
    close_v(&a.mean, &b.mean, tol) && close_m(&a.cov, &b.cov, tol)
}

const TOL: f64 = 1e-9;

proptest! {
    #[test]
    fn commutative(fs in factors(2..=5), rot in 0usize..5) {
        let p = product(&fs).unwrap();
        let mut rotated = fs.clone();
        rotated.rotate_left(rot % fs.len());
        rotated.reverse();
        let q = product(&rotated).unwrap();
        prop_assert!(close(&p, &q, TOL), "{p:?} vs {q:?}");
    }

    #[test]
    fn associative(fs in factors(3..=3)) {
        let ab = product(&fs[..2]).unwrap();
        let bc = product(&fs[1..]).unwrap();
        let left = product(&[ab, fs[2].clone()]).unwrap();
        let right = product(&[fs[0].clone(), bc]).unwrap();
        let flat = product(&fs).unwrap();
        prop_assert!(close(&left, &right, TOL), "{left:?} vs {right:?}");
        prop_assert!(close(&left, &flat, TOL), "{left:?} vs {flat:?}");
    }

    #[test]
    fn precision_of_product_is_sum_of_precisions(fs in factors(1..=5)) {
        let p = product(&fs).unwrap();
        let lambda = p.cov.clone().try_inverse().unwrap();
        let sum = fs
            .iter()
            .map(|f| f.cov.clone().try_inverse().unwrap())
            .fold(DMatrix::zeros(p.dim(), p.dim()), |acc, x| acc + x);
        prop_assert!(close_m(&lambda, &sum, 1e-8), "{lambda} vs {sum}");
        // and the summed information form says the same
        let info = sum_of_factors(&fs.iter().cloned().map(Factor::from).collect::<Vec<_>>()).unwrap();
        prop_assert!(close_m(&info.precision, &sum, 1e-8));
    }

    /// Loewner order: Σᵢ − Σ is positive semidefinite for every factor i (fusing never loses
    /// certainty in any direction).
    #[test]
    fn product_variance_below_each_factor_loewner(fs in factors(1..=5)) {
        let p = product(&fs).unwrap();
        for (i, f) in fs.iter().enumerate() {
            let diff = &f.cov - &p.cov;
            let min = diff.symmetric_eigenvalues().min();
            prop_assert!(min >= -1e-10 * f.cov.amax(), "factor {i}: min eigenvalue {min}");
        }
    }

    /// A factor N(μ_h, 1e12·I) adds ε = 1e-12 to the precision. Exactly,
    /// Δμ = (Λ + εI)⁻¹ ε (μ_h − μ), so |Δμ| ≤ ε λ_max(Σ) |μ_h − μ|, and 0 ≤ Σ − Σ' ≤ ε Σ², so
    /// ‖ΔΣ‖ ≤ ε λ_max(Σ)². The test allows exactly that plus 1e-10 relative round-off
    /// (condition numbers here are ≤ ~1.5e3).
    #[test]
    fn huge_variance_factor_changes_nothing(
        fs in factors(1..=4),
        far in proptest::collection::vec(-1e3..1e3f64, 6),
    ) {
        let n = fs[0].dim();
        let eps = 1e-12;
        let huge = Gaussian::new(
            DVector::from_iterator(n, far.into_iter().take(n)),
            DMatrix::identity(n, n) / eps,
        );
        let p = product(&fs).unwrap();
        let mut with = fs.clone();
        with.push(huge.clone());
        let q = product(&with).unwrap();
        let lmax = p.cov.symmetric_eigenvalues().max();
        let mean_bound = eps * lmax * (&huge.mean - &p.mean).norm() + 1e-10 * (1.0 + p.mean.amax());
        let cov_bound = eps * lmax * lmax + 1e-10 * p.cov.amax();
        prop_assert!((&q.mean - &p.mean).norm() <= mean_bound);
        prop_assert!((&q.cov - &p.cov).norm() <= cov_bound);
    }

    /// The same factors given in information form give the same product, also when mixed.
    #[test]
    fn information_form_equals_covariance_form(fs in factors(1..=5)) {
        let p = product(&fs).unwrap();
        let all_info: Vec<Factor> = fs.iter().map(|f| f.to_information().unwrap().into()).collect();
        let mixed: Vec<Factor> = fs
            .iter()
            .enumerate()
            .map(|(i, f)| if i % 2 == 0 { f.clone().into() } else { f.to_information().unwrap().into() })
            .collect();
        prop_assert!(close(&product_of(&all_info).unwrap(), &p, TOL));
        prop_assert!(close(&product_of(&mixed).unwrap(), &p, TOL));
        // information → moments → information round trip of one factor
        let back = fs[0].to_information().unwrap().to_gaussian().unwrap();
        prop_assert!(close(&back, &fs[0], TOL));
    }

    #[test]
    fn one_dimensional_closed_form(
        m1 in -10.0..10.0f64, m2 in -10.0..10.0f64,
        s1 in 0.01..100.0f64, s2 in 0.01..100.0f64,
    ) {
        let a = Gaussian::new(DVector::from_element(1, m1), DMatrix::from_element(1, 1, s1));
        let b = Gaussian::new(DVector::from_element(1, m2), DMatrix::from_element(1, 1, s2));
        let p = product(&[a.clone(), b.clone()]).unwrap();
        let mean = (s2 * m1 + s1 * m2) / (s1 + s2);
        let var = s1 * s2 / (s1 + s2);
        prop_assert!((p.mean[0] - mean).abs() <= 1e-12 * (1.0 + mean.abs()));
        prop_assert!((p.cov[(0, 0)] - var).abs() <= 1e-12 * var);
        let q = product_of(&[a.to_information().unwrap().into(), b.into()]).unwrap();
        prop_assert!((q.mean[0] - mean).abs() <= 1e-12 * (1.0 + mean.abs()));
    }

    /// A task estimate projected through a wide Jacobian (m < n: rank-deficient precision) fused
    /// with a joint estimate equals the Kalman-update form of the same posterior,
    /// μ = μθ + Σθ Jᵀ (J Σθ Jᵀ + Σx)⁻¹ (Δx − J μθ), Σ = Σθ − Σθ Jᵀ (J Σθ Jᵀ + Σx)⁻¹ J Σθ,
    /// which never inverts a singular matrix either (method notes §2.2).
    #[test]
    fn projected_task_factor_matches_kalman_form(
        (joint, task, j) in (2usize..=6).prop_flat_map(|n| (1..n).prop_flat_map(move |m| (
            gaussian(n),
            gaussian(m),
            proptest::collection::vec(-1.0..1.0f64, m * n).prop_map(move |v| DMatrix::from_vec(m, n, v)),
        )))
    ) {
        let projected = Information::through_jacobian(&j, &task).unwrap();
        let rank = projected.precision.rank(1e-9 * projected.precision.amax().max(1e-300));
        prop_assert!(rank <= task.dim());
        let fused = product_of(&[joint.clone().into(), projected.into()]);
        let s = &j * &joint.cov * j.transpose() + &task.cov;
        let gain = &joint.cov * j.transpose() * s.try_inverse().unwrap();
        let mean = &joint.mean + &gain * (&task.mean - &j * &joint.mean);
        let cov = &joint.cov - &gain * &j * &joint.cov;
        let fused = fused.unwrap();
        prop_assert!(close_v(&fused.mean, &mean, 1e-7), "{} vs {}", fused.mean, mean);
        prop_assert!(close_m(&fused.cov, &cov, 1e-7), "{} vs {}", fused.cov, cov);
    }
}
