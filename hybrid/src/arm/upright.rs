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
//! [`upright_constraint`] projects explored states onto `f = 0` by Gauss–Newton steps (the
//! planner calls it on every explored state: OpenRAVE's constraint-callback semantics); states
//! tilted past the tolerance or turned upside down (`w · e < 0`) are rejected. With two outputs
//! the step `Jᵀ(JJᵀ + λI)⁻¹f` needs only a 2 × 2 solve in closed form, and nothing is cached
//! between calls, so the constraint is `Sync`: the racing planner shares it between its
//! workers (`rrt::Replanner` asks for `Sync` constraints).

use nalgebra::{Matrix6xX, Vector3};
use splice_kinematics::{Kinematics, SerialChain};
use splice_rrt::{Constraint, EqualityFunction};

use crate::defaults::{
    BASIS_SEED_MAX_COSINE, PROJECTION_DAMPING, PROJECTION_MAX_ITERATIONS,
    PROJECTION_TOLERANCE_FRACTION,
};
use crate::error::{HybridError, Result};

/// The tilt function `f(q)` of the module docs, for one chain and one reference orientation.
///
/// Holds no scratch state (each Jacobian is computed into a fresh 6 × n matrix, a few hundred
/// bytes), so one instance serves every planner thread.
#[derive(Debug, Clone)]
pub struct TiltFunction {
    chain: SerialChain,
    axis_in_tool: Vector3<f64>,
    up: Vector3<f64>,
    basis: [Vector3<f64>; 2],
}

impl TiltFunction {
    /// Keeps the orientation that the tool has at `q_ref`, up to yaw about world-up `up`.
    ///
    /// # Errors
    /// [`HybridError::Kinematics`] for a bad `q_ref`; [`HybridError::Upright`] when `up` is not a
    /// finite non-zero vector.
    pub fn new(chain: &SerialChain, q_ref: &[f64], up: [f64; 3]) -> Result<Self> {
        let up = unit(up, "the up direction must be a finite, non-zero vector")?;
        let pose = chain.forward(q_ref)?;
        Self::with_axis(chain, (pose.rotation.inverse() * up).into(), up.into())
    }

    /// Keeps the tool-frame axis `axis_in_tool` (the carried object's up axis, as the
    /// demonstrations held it) parallel to world-up `up`, whatever the orientation at any one
    /// configuration: the tilt is then measured from world-up, as a cup's is.
    ///
    /// # Errors
    /// [`HybridError::Upright`] when `axis_in_tool` or `up` is not a finite non-zero vector.
    pub fn with_axis(chain: &SerialChain, axis_in_tool: [f64; 3], up: [f64; 3]) -> Result<Self> {
        let up = unit(up, "the up direction must be a finite, non-zero vector")?;
        let axis_in_tool = unit(
            axis_in_tool,
            "the tool's up axis must be a finite, non-zero vector",
        )?;
        // Any unit vector not parallel to `up` seeds the orthogonal basis.
        let seed = if up.x.abs() < BASIS_SEED_MAX_COSINE {
            Vector3::x()
        } else {
            Vector3::y()
        };
        let b1 = up.cross(&seed).normalize();
        let b2 = up.cross(&b1);
        Ok(Self {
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
        let mut jac = Matrix6xX::zeros(d);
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

/// `v` normalised, or [`HybridError::Upright`] with `reason` when it has no direction.
fn unit(v: [f64; 3], reason: &'static str) -> Result<Vector3<f64>> {
    let v = Vector3::from(v);
    let norm = v.norm();
    if norm.is_finite() && norm > 0.0 {
        Ok(v / norm)
    } else {
        Err(HybridError::Upright { reason })
    }
}

/// The upright constraint: projection onto `f = 0`, rejecting upside-down states.
#[derive(Debug, Clone)]
pub struct Upright {
    /// Explored states are projected onto `function = 0`.
    function: TiltFunction,
    /// States are accepted by this function's tilt (the same one unless
    /// [`Upright::accepting`] set another).
    accept: TiltFunction,
    /// Projection stops when ‖f‖ is below this.
    tolerance: f64,
    /// [`Constraint::is_satisfied`] accepts ‖f‖ up to this (states between projected ones).
    edge_tolerance: f64,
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
    Upright::new(TiltFunction::new(chain, q_ref, up)?, tolerance)
}

impl Upright {
    /// The constraint that projects onto `function = 0` and accepts states within `tolerance`
    /// radians of tilt (the general form of [`upright_constraint`], for a function built with
    /// [`TiltFunction::with_axis`]).
    ///
    /// # Errors
    /// [`HybridError::Plan`] for a tolerance that is not finite and > 0.
    pub fn new(function: TiltFunction, tolerance: f64) -> Result<Self> {
        if !(tolerance.is_finite() && tolerance > 0.0) {
            return Err(splice_rrt::PlanError::InvalidParameter {
                name: "tolerance",
                value: tolerance,
                reason: "the tilt tolerance must be finite and > 0",
            }
            .into());
        }
        // ‖f‖ = sin(tilt); a tilt tolerance in radians maps to the same bound to first order.
        Ok(Upright {
            accept: function.clone(),
            function,
            tolerance: tolerance * PROJECTION_TOLERANCE_FRACTION,
            edge_tolerance: tolerance,
        })
    }

    /// The same projection, but states are accepted by the tilt of `accept` (a function of the
    /// same chain, e.g. [`TiltFunction::with_axis`] of the carried cup's axis): the planner
    /// keeps the orientation of a reference configuration, and the tolerance is measured the
    /// way the task measures it (from world up), not from that reference, which may itself be
    /// tilted.
    pub fn accepting(self, accept: TiltFunction) -> Self {
        Self { accept, ..self }
    }

    /// The tilt function states are projected with.
    pub fn function(&self) -> &TiltFunction {
        &self.function
    }

    /// The tilt function states are accepted by.
    pub fn acceptance(&self) -> &TiltFunction {
        &self.accept
    }

    /// The tilt tolerance (rad) edges and [`Constraint::is_satisfied`] accept.
    pub fn edge_tolerance(&self) -> f64 {
        self.edge_tolerance
    }

    fn upside_up(&self, q: &[f64]) -> bool {
        let f = &self.accept;
        f.axis_direction(q).is_some_and(|w| w.dot(&f.up) > 0.0)
    }

    fn residual(&self, q: &[f64]) -> Option<[f64; 2]> {
        residual(&self.function, q)
    }

    /// Damped Gauss–Newton projection onto `f = 0`: `q ← q − Jᵀ(JJᵀ + λI)⁻¹ f` with the 2 × 2
    /// system solved in closed form. `false` when it does not converge.
    fn project(&self, q: &mut [f64]) -> bool {
        let d = self.function.chain.dof();
        if q.len() != d {
            return false;
        }
        let mut jac = vec![0.0; 2 * d];
        for _ in 0..=PROJECTION_MAX_ITERATIONS {
            let Some(f) = self.residual(q) else {
                return false;
            };
            if f[0].hypot(f[1]) <= self.tolerance {
                return true;
            }
            self.function.jacobian(q, &mut jac);
            let (j0, j1) = jac.split_at(d);
            let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
            let (a, b, c) = (
                dot(j0, j0) + PROJECTION_DAMPING,
                dot(j0, j1),
                dot(j1, j1) + PROJECTION_DAMPING,
            );
            let det = a * c - b * b;
            if !(det.is_finite() && det > 0.0) {
                return false;
            }
            let y0 = (c * f[0] - b * f[1]) / det;
            let y1 = (a * f[1] - b * f[0]) / det;
            for (k, qk) in q.iter_mut().enumerate() {
                *qk -= j0[k] * y0 + j1[k] * y1;
            }
        }
        false
    }
}

impl Constraint for Upright {
    fn apply(&self, _from: &[f64], q: &mut [f64]) -> bool {
        self.project(q) && self.is_satisfied(q)
    }

    fn is_satisfied(&self, q: &[f64]) -> bool {
        q.len() == self.accept.chain.dof()
            && residual(&self.accept, q).is_some_and(|f| f[0].hypot(f[1]) <= self.edge_tolerance)
            && self.upside_up(q)
    }
}

/// `f(q)`, or `None` where it is not finite.
fn residual(function: &TiltFunction, q: &[f64]) -> Option<[f64; 2]> {
    let mut f = [0.0; 2];
    function.value(q, &mut f);
    f.iter().all(|x| x.is_finite()).then_some(f)
}
