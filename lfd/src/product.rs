//! The Gaussian product: fusing independent estimates of the same quantity (method notes §2.3).
//!
//! For factors N(μᵢ, Σᵢ), i = 1..K, the product is, up to a scale factor, the Gaussian
//!
//! ```text
//! Λ = ∑ᵢ Σᵢ⁻¹          (precisions add; ∑ is a sum, Σᵢ a covariance)
//! η = ∑ᵢ Σᵢ⁻¹ μᵢ       (information vectors add)
//! Σ = Λ⁻¹,  μ = Λ⁻¹ η
//! ```
//!
//! Reproduction fuses the per-object estimates this way, and fuses a joint-space estimate
//! N(Δθ̂^θ, Σ^θ) with a task-space estimate N(Δx, Σ^x) projected through the Jacobian J (§2.2).
//! That projection is naturally a factor in *information form*, precision `Jᵀ (Σ^x)⁻¹ J` and
//! information vector `Jᵀ (Σ^x)⁻¹ Δx`, which for a redundant arm (J is m×n with m < n) has rank m:
//! only positive *semi*-definite, with no covariance. [`Factor::Information`] takes such factors;
//! the product exists as long as the *sum* Λ is positive definite, and then equals the method
//! notes' information form `Λ = (Σ^θ)⁻¹ + Jᵀ(Σ^x)⁻¹J`, `Δθ = Λ⁻¹[(Σ^θ)⁻¹Δθ̂^θ + Jᵀ(Σ^x)⁻¹Δx]`.
//! Both forms are one code path here: every factor is turned into (Λᵢ, ηᵢ), summed, solved once.
//!
//! Numerics: every matrix is checked for symmetry (relative tolerance
//! [`crate::defaults::SYMMETRY_TOLERANCE`]) and then symmetrised, so round-off asymmetry never
//! leaks into a factorisation; each covariance is factorised by Cholesky, ηᵢ = Σᵢ⁻¹μᵢ is a
//! Cholesky solve, and μ = Λ⁻¹η is a Cholesky solve. Only the precisions Σᵢ⁻¹ (which must be
//! summed) and the result's Σ = Λ⁻¹ (which is the answer) are formed as matrices, both from
//! Cholesky factors. A sum Λ whose Cholesky pivots fall below `n·ε·max Λₖₖ` counts as not
//! positive definite, so an unconstrained direction that round-off made barely positive is
//! reported instead of producing a covariance of 10¹⁶.
//!
//! # Examples
//! Two 1-D estimates: the product's mean is the precision-weighted mean
//! (σ₂²μ₁ + σ₁²μ₂)/(σ₁² + σ₂²) and its variance σ₁²σ₂²/(σ₁² + σ₂²).
//! ```
//! use nalgebra::{dmatrix, dvector};
//! use splice_lfd::product::{product, Gaussian};
//!
//! let near_cup = Gaussian::new(dvector![0.0], dmatrix![1.0]); // σ₁² = 1
//! let near_bowl = Gaussian::new(dvector![3.0], dmatrix![2.0]); // σ₂² = 2
//! let fused = product(&[near_cup, near_bowl])?;
//! assert!((fused.mean[0] - (2.0 * 0.0 + 1.0 * 3.0) / 3.0).abs() < 1e-12);
//! assert!((fused.cov[(0, 0)] - 2.0 / 3.0).abs() < 1e-12);
//! # Ok::<(), splice_lfd::ProductError>(())
//! ```
//!
//! # References
//! Calinon & Billard, IROS 2008 (book code `gaussProduct`); method notes §2.2–2.3.

use nalgebra::{Cholesky, DMatrix, DVector, Dyn};

use crate::defaults::{PSD_TOLERANCE, SYMMETRY_TOLERANCE};
use crate::error::{Part, ProductError};

type Result<T> = std::result::Result<T, ProductError>;

/// A Gaussian N(mean, cov) in moment form. Construction does not validate; the product does, and
/// names the factor that fails.
#[derive(Debug, Clone, PartialEq)]
pub struct Gaussian {
    /// Mean μ (n).
    pub mean: DVector<f64>,
    /// Covariance Σ (n × n, symmetric positive definite).
    pub cov: DMatrix<f64>,
}

impl Gaussian {
    /// A Gaussian with the given mean and covariance.
    pub fn new(mean: DVector<f64>, cov: DMatrix<f64>) -> Self {
        Self { mean, cov }
    }

    /// Its dimension n (the mean's length).
    pub fn dim(&self) -> usize {
        self.mean.len()
    }

    /// The same Gaussian in information form: Λ = Σ⁻¹, η = Σ⁻¹μ.
    ///
    /// # Errors
    /// As for a factor of [`product`] (reported as factor 0).
    pub fn to_information(&self) -> Result<Information> {
        moments_to_information(0, self, self.dim())
    }
}

/// A Gaussian in information (canonical) form: precision Λ and information vector η = Λμ.
/// Λ may be only positive semidefinite, as for a task-space estimate seen in joint space; η should
/// then lie in Λ's range (as `Jᵀ(Σ^x)⁻¹Δx` does), which is not checked: a component outside it
/// would pull along a direction the factor claims to know nothing about.
#[derive(Debug, Clone, PartialEq)]
pub struct Information {
    /// Precision Λ (n × n, symmetric positive semidefinite).
    pub precision: DMatrix<f64>,
    /// Information vector η (n).
    pub info: DVector<f64>,
}

impl Information {
    /// An information-form factor with the given precision and information vector.
    pub fn new(precision: DMatrix<f64>, info: DVector<f64>) -> Self {
        Self { precision, info }
    }

    /// Its dimension n (the information vector's length).
    pub fn dim(&self) -> usize {
        self.info.len()
    }

    /// A task-space estimate N(Δx, Σ^x) (m-dimensional) seen in joint space through the task
    /// Jacobian J (m × n): precision `Jᵀ (Σ^x)⁻¹ J`, information vector `Jᵀ (Σ^x)⁻¹ Δx`
    /// (method notes §2.2). `(Σ^x)⁻¹ J` is one Cholesky solve with n right-hand sides; no
    /// pseudoinverse is formed. The result has rank ≤ m.
    ///
    /// # Errors
    /// The task estimate's problems as for a factor of [`product`] (reported as factor 0), and
    /// [`ProductError::DimensionMismatch`] with [`Part::Jacobian`] if J does not have m rows, or
    /// [`ProductError::NonFinite`] for a non-finite Jacobian entry.
    ///
    /// # Examples
    /// A 2-joint arm whose task is x = θ₀ + θ₁, pulled toward θ = 0 by a joint-space estimate:
    /// the task fixes θ₀ + θ₁ and the joint estimate splits it evenly.
    /// ```
    /// use nalgebra::{dmatrix, dvector, DMatrix, DVector};
    /// use splice_lfd::product::{product_of, Factor, Gaussian, Information};
    ///
    /// let task = Gaussian::new(dvector![1.0], dmatrix![1e-8]);
    /// let j = dmatrix![1.0, 1.0];
    /// let projected = Information::through_jacobian(&j, &task)?; // rank 1 of 2
    /// let joint = Gaussian::new(DVector::zeros(2), DMatrix::identity(2, 2));
    /// let step = product_of(&[Factor::from(joint), Factor::from(projected)])?;
    /// assert!((step.mean[0] - 0.5).abs() < 1e-6 && (step.mean[1] - 0.5).abs() < 1e-6);
    /// # Ok::<(), splice_lfd::ProductError>(())
    /// ```
    pub fn through_jacobian(jacobian: &DMatrix<f64>, task: &Gaussian) -> Result<Self> {
        let m = task.dim();
        if m == 0 {
            return Err(ProductError::ZeroDimension { factor: 0 });
        }
        check_vector(0, Part::Mean, &task.mean, m)?;
        let cov = symmetric(0, Part::Covariance, &task.cov, m)?;
        if jacobian.nrows() != m || jacobian.ncols() == 0 {
            return Err(ProductError::DimensionMismatch {
                factor: 0,
                part: Part::Jacobian,
                expected: m,
                rows: jacobian.nrows(),
                cols: jacobian.ncols(),
            });
        }
        check_finite(0, Part::Jacobian, jacobian.as_slice(), m)?;
        let chol = Cholesky::new(cov).ok_or(ProductError::NotPositiveDefinite { factor: 0 })?;
        let weighted = chol.solve(jacobian); // (Σ^x)⁻¹ J, m × n
        let precision = symmetrise(jacobian.transpose() * &weighted);
        let info = weighted.transpose() * &task.mean; // Jᵀ (Σ^x)⁻¹ Δx
        if !all_finite(&precision, &info) {
            return Err(ProductError::Overflow { factor: 0 });
        }
        Ok(Self { precision, info })
    }

    /// The Gaussian this information form describes: Σ = Λ⁻¹, μ = Λ⁻¹η.
    ///
    /// # Errors
    /// As for a factor of [`product_of`] (reported as factor 0), and
    /// [`ProductError::SumNotPositiveDefinite`] if Λ is not positive definite.
    pub fn to_gaussian(&self) -> Result<Gaussian> {
        let sum = information_sum(std::slice::from_ref(&FactorRef::Information(self)))?;
        solve(sum, 1)
    }
}

/// One factor of a product: a Gaussian in moment form, or in information form.
#[derive(Debug, Clone, PartialEq)]
pub enum Factor {
    /// N(μ, Σ) with Σ positive definite.
    Moments(Gaussian),
    /// Precision Λ (positive semidefinite) and information vector η.
    Information(Information),
}

impl From<Gaussian> for Factor {
    fn from(g: Gaussian) -> Self {
        Factor::Moments(g)
    }
}

impl From<Information> for Factor {
    fn from(i: Information) -> Self {
        Factor::Information(i)
    }
}

/// A borrowed factor, so [`product`] needs no copies of its inputs.
#[derive(Debug, Clone, Copy)]
enum FactorRef<'a> {
    Moments(&'a Gaussian),
    Information(&'a Information),
}

impl FactorRef<'_> {
    fn dim(&self) -> usize {
        match self {
            FactorRef::Moments(g) => g.dim(),
            FactorRef::Information(i) => i.dim(),
        }
    }
}

/// The product of Gaussians given in moment form (see the module docs).
///
/// # Errors
/// - [`ProductError::NoFactors`] for an empty slice;
/// - [`ProductError::ZeroDimension`], [`ProductError::DimensionMismatch`] (dimensions are
///   compared with factor 0's mean);
/// - [`ProductError::NonFinite`] naming the factor, mean or covariance, and the entry;
/// - [`ProductError::NotSymmetric`], [`ProductError::NotPositiveDefinite`] for a covariance;
/// - [`ProductError::Overflow`] if a factor's inverse is not representable;
/// - [`ProductError::SumNotPositiveDefinite`] if the summed precision is numerically singular,
///   [`ProductError::ProductOverflow`] if the sum or its solution overflows.
///
/// # Examples
/// ```
/// use nalgebra::{dmatrix, dvector};
/// use splice_lfd::product::{product, Gaussian};
/// use splice_lfd::{Part, ProductError};
///
/// let ok = Gaussian::new(dvector![1.0, 2.0], dmatrix![1.0, 0.0; 0.0, 1.0]);
/// let bad = Gaussian::new(dvector![1.0, f64::NAN], dmatrix![1.0, 0.0; 0.0, 1.0]);
/// match product(&[ok, bad]) {
///     Err(ProductError::NonFinite { factor: 1, part: Part::Mean, row: 1, .. }) => {}
///     other => panic!("unexpected {other:?}"),
/// }
/// ```
pub fn product(factors: &[Gaussian]) -> Result<Gaussian> {
    let refs: Vec<FactorRef<'_>> = factors.iter().map(FactorRef::Moments).collect();
    let sum = information_sum(&refs)?;
    solve(sum, factors.len())
}

/// The product of factors in moment or information form (see the module docs). Information-form
/// factors may have a positive *semi*-definite precision; the sum must be positive definite.
///
/// # Errors
/// As [`product`], plus for an information-form factor: [`ProductError::NotSymmetric`] and
/// [`ProductError::NotPositiveSemidefinite`] for its precision, and
/// [`ProductError::SumNotPositiveDefinite`] when the factors leave a direction unconstrained.
pub fn product_of(factors: &[Factor]) -> Result<Gaussian> {
    let sum = sum_of_factors(factors)?;
    solve(sum, factors.len())
}

/// The summed information form (Λ = ∑ᵢ Λᵢ, η = ∑ᵢ ηᵢ) of the factors, before solving; Λ is only
/// guaranteed positive semidefinite. [`Information::to_gaussian`] turns it into moments.
///
/// # Errors
/// As [`product_of`], except [`ProductError::SumNotPositiveDefinite`].
pub fn sum_of_factors(factors: &[Factor]) -> Result<Information> {
    let refs: Vec<FactorRef<'_>> = factors
        .iter()
        .map(|f| match f {
            Factor::Moments(g) => FactorRef::Moments(g),
            Factor::Information(i) => FactorRef::Information(i),
        })
        .collect();
    information_sum(&refs)
}

fn information_sum(factors: &[FactorRef<'_>]) -> Result<Information> {
    let first = factors.first().ok_or(ProductError::NoFactors)?;
    let n = first.dim();
    let mut precision = DMatrix::zeros(n, n);
    let mut info = DVector::zeros(n);
    for (index, factor) in factors.iter().enumerate() {
        let part = match factor {
            FactorRef::Moments(g) => moments_to_information(index, g, n)?,
            FactorRef::Information(i) => checked_information(index, i, n)?,
        };
        if !all_finite(&part.precision, &part.info) {
            return Err(ProductError::Overflow { factor: index });
        }
        precision += part.precision;
        info += part.info;
    }
    if !all_finite(&precision, &info) {
        return Err(ProductError::ProductOverflow {
            factors: factors.len(),
        });
    }
    Ok(Information {
        precision: symmetrise(precision),
        info,
    })
}

/// Solves the summed information form for the moments, rejecting a numerically singular Λ.
fn solve(sum: Information, factors: usize) -> Result<Gaussian> {
    let n = sum.dim();
    let max_diag = sum.precision.diagonal().max();
    let chol =
        Cholesky::new(sum.precision).ok_or(ProductError::SumNotPositiveDefinite { factors })?;
    let floor = n as f64 * f64::EPSILON * max_diag;
    let l = chol.l_dirty();
    if (0..n).any(|k| l[(k, k)] * l[(k, k)] <= floor) {
        return Err(ProductError::SumNotPositiveDefinite { factors });
    }
    let mean = chol.solve(&sum.info);
    let cov = symmetrise(chol.inverse());
    if !all_finite(&cov, &mean) {
        return Err(ProductError::ProductOverflow { factors });
    }
    // Pivots above the floor still allow κ(Λ) up to ~1/(n ε): the computed inverse then carries
    // a relative error of order one and need not be positive definite (a 4 × 4 Λ = A Aᵀ found by
    // the `gaussian_product` fuzz target). Such a sum is numerically singular: no covariance.
    if Cholesky::new(cov.clone()).is_none() {
        return Err(ProductError::SumNotPositiveDefinite { factors });
    }
    Ok(Gaussian { mean, cov })
}

fn all_finite(m: &DMatrix<f64>, v: &DVector<f64>) -> bool {
    m.iter().chain(v.iter()).all(|x| x.is_finite())
}

fn moments_to_information(factor: usize, g: &Gaussian, n: usize) -> Result<Information> {
    check_dim(factor, n)?;
    check_vector(factor, Part::Mean, &g.mean, n)?;
    let cov = symmetric(factor, Part::Covariance, &g.cov, n)?;
    let chol: Cholesky<f64, Dyn> =
        Cholesky::new(cov).ok_or(ProductError::NotPositiveDefinite { factor })?;
    let info = chol.solve(&g.mean);
    let precision = symmetrise(chol.inverse());
    Ok(Information { precision, info })
}

fn checked_information(factor: usize, i: &Information, n: usize) -> Result<Information> {
    check_dim(factor, n)?;
    check_vector(factor, Part::Information, &i.info, n)?;
    let precision = symmetric(factor, Part::Precision, &i.precision, n)?;
    let eig = precision.clone().symmetric_eigen();
    let scale = eig.eigenvalues.amax();
    let min = eig.eigenvalues.min();
    if min < -PSD_TOLERANCE * scale {
        return Err(ProductError::NotPositiveSemidefinite {
            factor,
            min_eigenvalue: min,
        });
    }
    // A negative eigenvalue inside the tolerance is round-off of a zero one: it is taken as
    // zero (the matrix projected onto the semidefinite cone), else the factor would *remove*
    // precision along that direction and the product could be less certain than another factor.
    let precision = if min < 0.0 {
        let mut eig = eig;
        eig.eigenvalues.apply(|l| *l = l.max(0.0));
        symmetrise(eig.recompose())
    } else {
        precision
    };
    Ok(Information {
        precision,
        info: i.info.clone(),
    })
}

fn check_dim(factor: usize, n: usize) -> Result<()> {
    if n == 0 {
        Err(ProductError::ZeroDimension { factor })
    } else {
        Ok(())
    }
}

fn check_vector(factor: usize, part: Part, v: &DVector<f64>, n: usize) -> Result<()> {
    if v.len() != n {
        return Err(ProductError::DimensionMismatch {
            factor,
            part,
            expected: n,
            rows: v.len(),
            cols: 1,
        });
    }
    check_finite(factor, part, v.as_slice(), n)
}

/// Checks every entry of a column-major buffer with `nrows` rows (a vector has one column).
fn check_finite(factor: usize, part: Part, entries: &[f64], nrows: usize) -> Result<()> {
    match entries.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(k) => Err(ProductError::NonFinite {
            factor,
            part,
            row: k % nrows.max(1),
            col: k / nrows.max(1),
            value: entries[k],
        }),
    }
}

/// Checks shape, finiteness and symmetry of a covariance or precision and returns it symmetrised.
fn symmetric(factor: usize, part: Part, m: &DMatrix<f64>, n: usize) -> Result<DMatrix<f64>> {
    if m.nrows() != n || m.ncols() != n {
        return Err(ProductError::DimensionMismatch {
            factor,
            part,
            expected: n,
            rows: m.nrows(),
            cols: m.ncols(),
        });
    }
    check_finite(factor, part, m.as_slice(), n)?;
    let tol = SYMMETRY_TOLERANCE * m.amax();
    let mut worst = (0, 0, 0.0);
    for col in 0..n {
        for row in (col + 1)..n {
            let d = (m[(row, col)] - m[(col, row)]).abs();
            if d > worst.2 {
                worst = (row, col, d);
            }
        }
    }
    if worst.2 > tol {
        return Err(ProductError::NotSymmetric {
            factor,
            part,
            row: worst.0,
            col: worst.1,
            difference: worst.2,
        });
    }
    Ok(symmetrise(m.clone()))
}

fn symmetrise(m: DMatrix<f64>) -> DMatrix<f64> {
    (&m + m.transpose()) * 0.5
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{dmatrix, dvector};

    #[test]
    fn singular_sum_is_reported_even_if_round_off_makes_it_positive() {
        // Two rank-1 projections along the same direction leave the other one free.
        let task = Gaussian::new(dvector![1.0], dmatrix![0.1]);
        let j = dmatrix![0.3, 0.7];
        let a = Information::through_jacobian(&j, &task).unwrap();
        let b = Information::through_jacobian(&(j * 2.0), &task).unwrap();
        let err = product_of(&[a.into(), b.into()]).unwrap_err();
        assert_eq!(err, ProductError::SumNotPositiveDefinite { factors: 2 });
    }

    #[test]
    fn asymmetric_covariance_names_the_worst_pair() {
        let g = Gaussian::new(dvector![0.0, 0.0], dmatrix![1.0, 0.5; 0.4, 1.0]);
        let err = product(&[g.clone(), g]).unwrap_err();
        assert!(matches!(
            err,
            ProductError::NotSymmetric {
                factor: 0,
                part: Part::Covariance,
                row: 1,
                col: 0,
                ..
            }
        ));
    }
}
