//! Public conformance checkers (OMPL's `sanityChecks` / `PlannerTest`).

use rand::Rng;

use crate::space::StateSpace;

/// What a [`state_space`] check found wrong.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SpaceDefect {
    /// `d(a, a) != 0`.
    SelfDistance,
    /// `d(a, b) != d(b, a)`.
    Asymmetric,
    /// `d(a, c) > d(a, b) + d(b, c)`.
    Triangle,
    /// `interpolate(a, b, 0) != a` or `interpolate(a, b, 1) != b`.
    InterpolationEnds,
    /// The midpoint is not halfway (`d(a, m) != d(a, b) / 2`).
    InterpolationMidpoint,
    /// A sample is outside the bounds.
    SampleOutOfBounds,
    /// `enforce_bounds` changed a state within bounds.
    EnforceBoundsMoved,
    /// A distance exceeds the maximum extent.
    ExceedsExtent,
    /// A distance is negative or not finite.
    BadDistance,
}

/// Checks the [`StateSpace`] contract on `n` random triples of states.
///
/// # Errors
/// The first [`SpaceDefect`] found.
pub fn state_space<S: StateSpace, R: Rng + ?Sized>(
    space: &S,
    rng: &mut R,
    n: usize,
) -> Result<(), SpaceDefect> {
    let d = space.dimension();
    let (mut a, mut b, mut c, mut m) = (vec![0.0; d], vec![0.0; d], vec![0.0; d], vec![0.0; d]);
    let ext = space.maximum_extent();
    let tol = 1e-9 * ext.max(1.0);
    for _ in 0..n {
        space.sample_uniform(rng, &mut a);
        space.sample_uniform(rng, &mut b);
        space.sample_uniform(rng, &mut c);
        for s in [&a, &b, &c] {
            if !space.satisfies_bounds(s) {
                return Err(SpaceDefect::SampleOutOfBounds);
            }
            let mut e = s.clone();
            space.enforce_bounds(&mut e);
            if e != *s {
                return Err(SpaceDefect::EnforceBoundsMoved);
            }
        }
        if space.distance(&a, &a).abs() > tol {
            return Err(SpaceDefect::SelfDistance);
        }
        let (ab, ba, bc, ac) = (
            space.distance(&a, &b),
            space.distance(&b, &a),
            space.distance(&b, &c),
            space.distance(&a, &c),
        );
        if [ab, bc, ac].iter().any(|x| !x.is_finite() || *x < 0.0) {
            return Err(SpaceDefect::BadDistance);
        }
        if (ab - ba).abs() > tol {
            return Err(SpaceDefect::Asymmetric);
        }
        if ac > ab + bc + tol {
            return Err(SpaceDefect::Triangle);
        }
        if ab > ext + tol {
            return Err(SpaceDefect::ExceedsExtent);
        }
        space.interpolate(&a, &b, 0.0, &mut m);
        if space.distance(&m, &a) > tol {
            return Err(SpaceDefect::InterpolationEnds);
        }
        space.interpolate(&a, &b, 1.0, &mut m);
        if space.distance(&m, &b) > tol {
            return Err(SpaceDefect::InterpolationEnds);
        }
        space.interpolate(&a, &b, 0.5, &mut m);
        if (space.distance(&a, &m) - ab / 2.0).abs() > tol {
            return Err(SpaceDefect::InterpolationMidpoint);
        }
    }
    Ok(())
}
