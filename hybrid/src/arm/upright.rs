//! "Keep the tool's pitch and roll": the cup-upright constraint for any chain.
//!
//! Pitch and roll of the tool are fixed exactly when the world direction of one tool-fixed axis
//! is fixed — the axis that points up in the reference configuration — while the rotation about
//! world-up (yaw) stays free. With `u` that axis in the tool frame, `w(q) = R(q) u` its world
//! direction and `b₁, b₂` an orthonormal basis of the plane orthogonal to world-up `e`,
//!
//! ```text
//! f(q) = [ b₁ · w(q),  b₂ · w(q) ]      (f = 0 ⇔ w ∥ e;  ‖f‖ = sin of the tilt)
//! ∂f_k/∂q_j = b_k · (ω_j × w)           (ω_j: angular column j of the geometric Jacobian)
//! ```
//!
//! [`upright_constraint`] wraps it in `rrt`'s Newton projection, which the planner calls on every
//! explored state (OpenRAVE's constraint-callback semantics); states tilted past the tolerance
//! or turned upside down (`w · e < 0`) are rejected.

use std::cell::RefCell;

use nalgebra::{Matrix6xX, Vector3};
use splice_kinematics::{Kinematics, SerialChain};
use splice_rrt::{Constraint, EqualityFunction, NewtonProjection, ProjectionParams};

use crate::defaults::{BASIS_SEED_MAX_COSINE, PROJECTION_TOLERANCE_FRACTION};
use crate::error::{HybridError, Result};

/// The tilt function `f(q)` of the module docs, for one chain and one reference orientation.
///
/// Holds a Jacobian scratch buffer in a `RefCell` (allocated once), so it is not `Sync`: one per
/// planner thread, like `rrt`'s projection.
#[derive(Debug, Clone)]
pub struct TiltFunction {
    chain: SerialChain,
    axis_in_tool: Vector3<f64>,
    up: Vector3<f64>,
    basis: [Vector3<f64>; 2],
    jacobian: RefCell<Matrix6xX<f64>>,
}

impl TiltFunction {
    /// Keeps the orientation that the tool has at `q_ref`, up to yaw about world-up `up`.
    ///
    /// # Errors
    /// [`HybridError::Kinematics`] for a bad `q_ref`; [`HybridError::Upright`] when `up` is not a
    /// finite non-zero vector.
    pub fn new(chain: &SerialChain, q_ref: &[f64], up: [f64; 3]) -> Result<Self> {
        let up = Vector3::from(up);
        let norm = up.norm();
        if !(norm.is_finite() && norm > 0.0) {
            return Err(HybridError::Upright {
                reason: "the up direction must be a finite, non-zero vector",
            });
        }
        let up = up / norm;
        let pose = chain.forward(q_ref)?;
        let axis_in_tool = pose.rotation.inverse() * up;
        // Any unit vector not parallel to `up` seeds the orthogonal basis.
        let seed = if up.x.abs() < BASIS_SEED_MAX_COSINE {
            Vector3::x()
        } else {
            Vector3::y()
        };
        let b1 = up.cross(&seed).normalize();
        let b2 = up.cross(&b1);
        Ok(Self {
            jacobian: RefCell::new(Matrix6xX::zeros(chain.dof())),
            chain: chain.clone(),
            axis_in_tool,
            up,
            basis: [b1, b2],
        })
    }

    /// World direction of the constrained tool axis at `q` (`None` for a configuration the
    /// chain refuses).
    pub fn axis_direction(&self, q: &[f64]) -> Option<Vector3<f64>> {
        let pose = self.chain.forward(q).ok()?;
        Some(pose.rotation * self.axis_in_tool)
    }

    /// The tilt of the constrained axis from world-up at `q`, in radians (π for a NaN `q`).
    pub fn tilt(&self, q: &[f64]) -> f64 {
        self.axis_direction(q).map_or(std::f64::consts::PI, |w| {
            // atan2 stays accurate near 0, where acos of the dot product loses half the digits.
            w.cross(&self.up).norm().atan2(w.dot(&self.up))
        })
    }
}

impl EqualityFunction for TiltFunction {
    fn outputs(&self) -> usize {
        2
    }

    fn value(&self, q: &[f64], out: &mut [f64]) {
        match self.axis_direction(q) {
            Some(w) => {
                out[0] = self.basis[0].dot(&w);
                out[1] = self.basis[1].dot(&w);
            }
            None => out.fill(f64::NAN),
        }
    }

    fn jacobian(&self, q: &[f64], out: &mut [f64]) {
        let d = self.chain.dof();
        let Ok(mut jac) = self.jacobian.try_borrow_mut() else {
            out.fill(f64::NAN);
            return;
        };
        let Ok(pose) = self.chain.jacobian_into(q, &mut jac) else {
            out.fill(f64::NAN);
            return;
        };
        let w = pose.rotation * self.axis_in_tool;
        for j in 0..d {
            let omega = Vector3::new(jac[(3, j)], jac[(4, j)], jac[(5, j)]);
            let dw = omega.cross(&w);
            out[j] = self.basis[0].dot(&dw);
            out[d + j] = self.basis[1].dot(&dw);
        }
    }
}

/// The upright constraint: projection onto `f = 0`, rejecting upside-down states.
#[derive(Debug)]
pub struct Upright {
    projection: NewtonProjection<TiltFunction>,
}

/// Keeps the tool's pitch and roll at those of `q_ref` (yaw about world `up` free) to within
/// `tolerance` radians of tilt, by Newton projection on every explored state.
///
/// # Errors
/// As [`TiltFunction::new`]; [`HybridError::Plan`] for a tolerance that is not finite and > 0.
///
/// # Examples
/// ```
/// use splice_hybrid::arm::upright_constraint;
/// use splice_kinematics::Robot;
/// use splice_rrt::Constraint;
/// let panda = Robot::panda();
/// let q_ref = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];
/// let c = upright_constraint(&panda.chain, &q_ref, [0.0, 0.0, 1.0], 1e-3).unwrap();
/// let mut q = [0.3, -0.6, 0.2, -2.0, 0.1, 1.4, 0.5]; // tilted
/// assert!(!c.is_satisfied(&q));
/// assert!(c.apply(&q_ref, &mut q));                  // projected back upright
/// assert!(c.is_satisfied(&q));
/// ```
pub fn upright_constraint(
    chain: &SerialChain,
    q_ref: &[f64],
    up: [f64; 3],
    tolerance: f64,
) -> Result<Upright> {
    let f = TiltFunction::new(chain, q_ref, up)?;
    let dof = chain.dof();
    // ‖f‖ = sin(tilt); a tilt tolerance in radians maps to the same bound to first order.
    let params = ProjectionParams {
        tolerance: tolerance * PROJECTION_TOLERANCE_FRACTION,
        edge_tolerance: tolerance,
        ..Default::default()
    };
    Ok(Upright {
        projection: NewtonProjection::new(f, dof, params)?,
    })
}

impl Upright {
    /// The tilt function.
    pub fn function(&self) -> &TiltFunction {
        self.projection.function()
    }

    fn upside_up(&self, q: &[f64]) -> bool {
        let f = self.projection.function();
        f.axis_direction(q).is_some_and(|w| w.dot(&f.up) > 0.0)
    }
}

impl Constraint for Upright {
    fn apply(&self, from: &[f64], q: &mut [f64]) -> bool {
        self.projection.apply(from, q) && self.upside_up(q)
    }

    fn is_satisfied(&self, q: &[f64]) -> bool {
        self.projection.is_satisfied(q) && self.upside_up(q)
    }
}
