//! Constraints on explored states, with OpenRAVE's semantics.
//!
//! OpenRAVE's `_constraintfn(prev, new)` is called on every state the planner explores; it may
//! reject the state or move it (project it onto the constraint manifold), and the planner goes on
//! from the moved state. [`Constraint::apply`] is that hook. [`Constraint::is_satisfied`] is what
//! motion checks and path checks test on the interpolated states of an edge, so an edge that
//! leaves the manifold between two projected states is refused.
//!
//! A *linear* equality constraint is better planned exactly in a lower-dimensional state space
//! mapped to the full one by the caller (the Katana's fixed pitch and roll is a 3-D subspace of
//! its 5-D joint space): straight edges then never leave it.

use std::cell::RefCell;

use crate::defaults;
use crate::error::{PlanError, Result};

/// A constraint on the states a planner explores (OpenRAVE semantics; see the module docs).
pub trait Constraint {
    /// `true` only for [`Unconstrained`]: lets the planner skip projection bookkeeping at
    /// compile time.
    const IS_UNCONSTRAINED: bool = false;

    /// Called on every explored state `q` (already within bounds), with `from` the tree state the
    /// planner is extending. May modify `q` in place (projection). `false` rejects `q`.
    fn apply(&self, from: &[f64], q: &mut [f64]) -> bool;

    /// Whether `q` satisfies the constraint (within its tolerance).
    fn is_satisfied(&self, q: &[f64]) -> bool;
}

/// No constraint: every state is accepted unchanged (the optimiser removes the calls).
#[derive(Debug, Clone, Copy, Default)]
pub struct Unconstrained;

impl Constraint for Unconstrained {
    const IS_UNCONSTRAINED: bool = true;

    #[inline(always)]
    fn apply(&self, _from: &[f64], _q: &mut [f64]) -> bool {
        true
    }

    #[inline(always)]
    fn is_satisfied(&self, _q: &[f64]) -> bool {
        true
    }
}

/// An equality constraint `f(q) = 0`, `f: ℝᵈ → ℝᵐ`, with its Jacobian.
pub trait EqualityFunction {
    /// The number of outputs m.
    fn outputs(&self) -> usize;
    /// Writes f(q) (m values) into `out`.
    fn value(&self, q: &[f64], out: &mut [f64]);
    /// Writes the m × d Jacobian ∂f/∂q, row-major, into `out`.
    fn jacobian(&self, q: &[f64], out: &mut [f64]);
}

/// Parameters of [`NewtonProjection`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProjectionParams {
    /// Accept when ‖f(q)‖ ≤ tolerance.
    pub tolerance: f64,
    /// Give up (reject the state) after this many Newton steps.
    pub max_iterations: usize,
    /// Damping λ in the step `Jᵀ (J Jᵀ + λ I)⁻¹ f`.
    pub damping: f64,
    /// [`Constraint::is_satisfied`] accepts ‖f(q)‖ ≤ this: the states *between* two projected
    /// states of a straight edge lie off a curved manifold by about (step length)²/8 · curvature,
    /// so edge states need a looser test than projected ones (OMPL walks a projected geodesic
    /// instead). Must be ≥ `tolerance`.
    pub edge_tolerance: f64,
}

impl Default for ProjectionParams {
    fn default() -> Self {
        Self {
            tolerance: defaults::PROJECTION_TOLERANCE,
            max_iterations: defaults::PROJECTION_MAX_ITERATIONS,
            damping: defaults::PROJECTION_DAMPING,
            edge_tolerance: defaults::PROJECTION_EDGE_TOLERANCE,
        }
    }
}

#[derive(Debug, Default)]
struct Scratch {
    f: Vec<f64>,
    j: Vec<f64>,
    a: Vec<f64>,
    y: Vec<f64>,
}

/// Projects states onto `f(q) = 0` by damped Gauss–Newton steps
/// `q ← q − Jᵀ (J Jᵀ + λ I)⁻¹ f(q)` (the minimum-norm step; OMPL's `Constraint::project`,
/// OpenRAVE's `RetractionConstraint`), rejecting the state when it does not converge or leaves
/// the bounds given by the caller's checker later.
///
/// Scratch buffers live in a `RefCell`, sized once, so projecting allocates nothing after the
/// first call; the type is therefore not `Sync` (one per planner thread).
#[derive(Debug)]
pub struct NewtonProjection<F> {
    f: F,
    dim: usize,
    params: ProjectionParams,
    scratch: RefCell<Scratch>,
}

impl<F: EqualityFunction> NewtonProjection<F> {
    /// A projection for states of dimension `dim`.
    ///
    /// # Errors
    /// [`PlanError::InvalidParameter`] for a tolerance or damping that is not finite and ≥ 0
    /// (tolerance > 0), zero iterations, or a function with no outputs.
    pub fn new(f: F, dim: usize, params: ProjectionParams) -> Result<Self> {
        if !(params.tolerance.is_finite() && params.tolerance > 0.0) {
            return Err(PlanError::InvalidParameter {
                name: "tolerance",
                value: params.tolerance,
                reason: "must be finite and > 0",
            });
        }
        if !(params.damping.is_finite() && params.damping >= 0.0) {
            return Err(PlanError::InvalidParameter {
                name: "damping",
                value: params.damping,
                reason: "must be finite and >= 0",
            });
        }
        if !(params.edge_tolerance.is_finite() && params.edge_tolerance >= params.tolerance) {
            return Err(PlanError::InvalidParameter {
                name: "edge_tolerance",
                value: params.edge_tolerance,
                reason: "must be finite and >= tolerance",
            });
        }
        if params.max_iterations == 0 {
            return Err(PlanError::InvalidParameter {
                name: "max_iterations",
                value: 0.0,
                reason: "must be >= 1",
            });
        }
        let m = f.outputs();
        if m == 0 {
            return Err(PlanError::InvalidParameter {
                name: "outputs",
                value: 0.0,
                reason: "an equality constraint needs at least one output",
            });
        }
        let scratch = Scratch {
            f: vec![0.0; m],
            j: vec![0.0; m * dim],
            a: vec![0.0; m * m],
            y: vec![0.0; m],
        };
        Ok(Self {
            f,
            dim,
            params,
            scratch: RefCell::new(scratch),
        })
    }

    /// The constraint function.
    pub fn function(&self) -> &F {
        &self.f
    }

    /// Projects `q` in place; `true` when ‖f(q)‖ ≤ tolerance was reached.
    pub fn project(&self, q: &mut [f64]) -> bool {
        if q.len() != self.dim {
            return false;
        }
        let Ok(mut s) = self.scratch.try_borrow_mut() else {
            return false;
        };
        let Scratch { f, j, a, y } = &mut *s;
        let (m, d) = (f.len(), self.dim);
        for _ in 0..=self.params.max_iterations {
            self.f.value(q, f);
            let norm = f.iter().map(|v| v * v).sum::<f64>().sqrt();
            if !norm.is_finite() {
                return false;
            }
            if norm <= self.params.tolerance {
                return true;
            }
            self.f.jacobian(q, j);
            // A = J Jᵀ + λ I (m × m, SPD), solve A y = f by Cholesky.
            for r in 0..m {
                for c in 0..=r {
                    let v: f64 = (0..d).map(|k| j[r * d + k] * j[c * d + k]).sum();
                    a[r * m + c] = v + if r == c { self.params.damping } else { 0.0 };
                }
            }
            if !cholesky_solve(a, m, f, y) {
                return false;
            }
            for (k, qk) in q.iter_mut().enumerate() {
                let step: f64 = (0..m).map(|r| j[r * d + k] * y[r]).sum();
                *qk -= step;
            }
        }
        false
    }

    /// ‖f(q)‖ ≤ edge tolerance.
    pub fn satisfied(&self, q: &[f64]) -> bool {
        if q.len() != self.dim {
            return false;
        }
        let Ok(mut s) = self.scratch.try_borrow_mut() else {
            return false;
        };
        self.f.value(q, &mut s.f);
        s.f.iter().map(|v| v * v).sum::<f64>().sqrt() <= self.params.edge_tolerance
    }
}

impl<F: EqualityFunction> Constraint for NewtonProjection<F> {
    fn apply(&self, _from: &[f64], q: &mut [f64]) -> bool {
        self.project(q)
    }

    fn is_satisfied(&self, q: &[f64]) -> bool {
        self.satisfied(q)
    }
}

/// Solves `A y = b` for the SPD `A` (lower triangle used, overwritten by its Cholesky factor).
fn cholesky_solve(a: &mut [f64], m: usize, b: &[f64], y: &mut [f64]) -> bool {
    for c in 0..m {
        let mut diag = a[c * m + c];
        for k in 0..c {
            diag -= a[c * m + k] * a[c * m + k];
        }
        if !(diag > 0.0 && diag.is_finite()) {
            return false;
        }
        let l = diag.sqrt();
        a[c * m + c] = l;
        for r in c + 1..m {
            let mut v = a[r * m + c];
            for k in 0..c {
                v -= a[r * m + k] * a[c * m + k];
            }
            a[r * m + c] = v / l;
        }
    }
    for r in 0..m {
        let mut v = b[r];
        for k in 0..r {
            v -= a[r * m + k] * y[k];
        }
        y[r] = v / a[r * m + r];
    }
    for r in (0..m).rev() {
        let mut v = y[r];
        for k in r + 1..m {
            v -= a[k * m + r] * y[k];
        }
        y[r] = v / a[r * m + r];
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The unit circle in the plane: f(q) = |q|² − 1.
    #[derive(Debug)]
    struct Circle;
    impl EqualityFunction for Circle {
        fn outputs(&self) -> usize {
            1
        }
        fn value(&self, q: &[f64], out: &mut [f64]) {
            out[0] = q[0] * q[0] + q[1] * q[1] - 1.0;
        }
        fn jacobian(&self, q: &[f64], out: &mut [f64]) {
            out[0] = 2.0 * q[0];
            out[1] = 2.0 * q[1];
        }
    }

    #[test]
    fn projects_onto_circle() {
        let p = NewtonProjection::new(Circle, 2, ProjectionParams::default()).unwrap();
        let mut q = [0.3, 1.7];
        assert!(p.apply(&[1.0, 0.0], &mut q));
        assert!(((q[0] * q[0] + q[1] * q[1]).sqrt() - 1.0).abs() < 1e-4);
        assert!(p.is_satisfied(&q));
        // The origin is a singular point: J = 0, the damped step is 0, no progress: rejected.
        let mut z = [0.0, 0.0];
        assert!(!p.apply(&[1.0, 0.0], &mut z));
        assert!(!p.is_satisfied(&[0.5, 0.5]));
        assert!(p.is_satisfied(&[1.004, 0.0]));
    }

    #[test]
    fn rejects_bad_params() {
        let bad = ProjectionParams {
            tolerance: f64::NAN,
            ..Default::default()
        };
        assert!(NewtonProjection::new(Circle, 2, bad).is_err());
        let bad = ProjectionParams {
            max_iterations: 0,
            ..Default::default()
        };
        assert!(NewtonProjection::new(Circle, 2, bad).is_err());
    }

    #[test]
    fn cholesky_solves_2x2() {
        let mut a = [4.0, 0.0, 2.0, 3.0];
        let mut y = [0.0; 2];
        assert!(cholesky_solve(&mut a, 2, &[2.0, 5.0], &mut y));
        // [[4,2],[2,3]] y = [2,5] -> y = [-0.5, 2]
        assert!((y[0] + 0.5).abs() < 1e-12 && (y[1] - 2.0).abs() < 1e-12);
    }
}
