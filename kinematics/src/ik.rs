//! Inverse kinematics by damped least squares (Levenberg–Marquardt) with joint limits and seeded
//! random restarts.
//!
//! Each iteration solves `(J Jᵀ + λ I) y = e`, steps `dq = Jᵀ y`, clamps `q + dq` to the limits,
//! and accepts the step only if the weighted residual shrinks (then λ ← λ/10, else λ ← 10 λ).
//! The first attempt starts from the caller's seed; later attempts from uniformly random
//! configurations inside the limits (seeded: same seed, same result). The best attempt is
//! returned inside [`IkError::NotConverged`] when none reaches the tolerances.

use nalgebra::{Matrix6, Matrix6xX, Unit, Vector3, Vector6};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::Pose;
use crate::defaults;
pub use crate::error::IkError;
use crate::kinematics::Kinematics;

/// What the tool frame must achieve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum IkTarget {
    /// Tool-frame origin at this position (base frame); orientation free.
    Position(Vector3<f64>),
    /// Full pose of the tool frame.
    Pose(Pose),
    /// Position, plus the tool-frame direction `tool_up` pointing along world +z: pitch and roll
    /// fixed, yaw about the vertical free (carrying a cup upright).
    Upright {
        /// Tool-frame origin (base frame).
        position: Vector3<f64>,
        /// Direction, in tool coordinates, that must point to world +z.
        tool_up: Unit<Vector3<f64>>,
    },
}

impl IkTarget {
    /// The upright target with the position and the pitch/roll of `pose` (yaw left free).
    pub fn upright_like(pose: &Pose) -> Self {
        IkTarget::Upright {
            position: pose.translation.vector,
            tool_up: Unit::new_normalize(pose.rotation.inverse() * Vector3::z()),
        }
    }

    fn is_finite(&self) -> bool {
        match self {
            IkTarget::Position(p) => p.iter().all(|x| x.is_finite()),
            IkTarget::Pose(t) => {
                t.translation.vector.iter().all(|x| x.is_finite())
                    && t.rotation.coords.iter().all(|x| x.is_finite())
            }
            IkTarget::Upright { position, tool_up } => {
                position.iter().all(|x| x.is_finite()) && tool_up.iter().all(|x| x.is_finite())
            }
        }
    }
}

/// Tilt error of `pose` for the upright constraint: the rotation vector (axis · angle, base
/// frame) that would turn the tool direction `tool_up` onto world +z. Zero exactly when pitch
/// and roll match; yaw about the vertical does not change it. To first order its rate is
/// `P ω` with `P = I − u uᵀ`, `u = R · tool_up` and ω the angular rows of the Jacobian — the
/// pieces an orientation-constrained planner needs.
pub fn tilt_error(pose: &Pose, tool_up: &Unit<Vector3<f64>>) -> Vector3<f64> {
    let u = pose.rotation * tool_up.into_inner();
    let z = Vector3::z();
    let c = u.cross(&z);
    let s = c.norm();
    let angle = s.atan2(u.dot(&z));
    if s > 1e-300 {
        c * (angle / s)
    } else if angle > 1.0 {
        // u = −z: any horizontal axis works.
        Vector3::x() * angle
    } else {
        Vector3::zeros()
    }
}

/// Parameters of [`DlsIk`]; see [`crate::defaults`] for the defaults.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkParams {
    /// Iterations per attempt.
    pub max_iter: usize,
    /// Attempts: the seed first, then random restarts.
    pub attempts: usize,
    /// Position tolerance (m).
    pub pos_tol: f64,
    /// Rotation tolerance (rad).
    pub rot_tol: f64,
    /// Initial Levenberg–Marquardt damping λ.
    pub initial_damping: f64,
    /// Metres per radian weighing rotation residuals against position residuals.
    pub rot_weight: f64,
    /// Seed of the restart generator.
    pub seed: u64,
}

impl Default for IkParams {
    fn default() -> Self {
        Self {
            max_iter: defaults::IK_MAX_ITER,
            attempts: defaults::IK_ATTEMPTS,
            pos_tol: defaults::IK_POS_TOL,
            rot_tol: defaults::IK_ROT_TOL,
            initial_damping: defaults::IK_INITIAL_DAMPING,
            rot_weight: defaults::IK_ROT_WEIGHT,
            seed: defaults::IK_SEED,
        }
    }
}

impl IkParams {
    fn validate(&self) -> Result<(), IkError> {
        let pos = |name: &'static str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(IkError::InvalidParameter {
                    name,
                    value: v,
                    reason: "must be finite and positive",
                })
            }
        };
        pos("pos_tol", self.pos_tol)?;
        pos("rot_tol", self.rot_tol)?;
        pos("initial_damping", self.initial_damping)?;
        pos("rot_weight", self.rot_weight)?;
        if self.attempts == 0 {
            return Err(IkError::InvalidParameter {
                name: "attempts",
                value: 0.0,
                reason: "at least one attempt is needed",
            });
        }
        Ok(())
    }
}

/// A converged IK solution (inside the joint limits).
#[derive(Debug, Clone, PartialEq)]
pub struct IkSolution {
    /// Joint values.
    pub q: Vec<f64>,
    /// Iterations of all attempts together.
    pub iterations: usize,
    /// Attempts used (1 = converged from the seed).
    pub attempts: usize,
    /// Final position residual (m).
    pub pos_err: f64,
    /// Final rotation residual (rad; 0 for position-only targets).
    pub rot_err: f64,
}

/// An inverse-kinematics solver. It never mutates the chain; the answer is the returned `q`.
pub trait IkSolver<K: Kinematics + ?Sized> {
    /// Solves for `target` starting from `seed`.
    ///
    /// # Errors
    /// [`IkError::NotConverged`] with the best attempt; [`IkError::NonFiniteTarget`];
    /// [`IkError::Kin`] for a seed of the wrong length or with NaN;
    /// [`IkError::InvalidParameter`].
    fn solve(&self, chain: &K, target: &IkTarget, seed: &[f64]) -> Result<IkSolution, IkError>;
}

/// Damped-least-squares IK (see the module docs).
///
/// # Examples
/// ```
/// use splice_kinematics::ik::{DlsIk, IkSolver, IkTarget};
/// use splice_kinematics::{Kinematics, Robot};
/// let katana = Robot::katana();
/// let goal = katana.chain.forward(&[0.3, 0.8, -0.9, 0.4, 0.2]).unwrap();
/// let sol = DlsIk::default()
///     .solve(&katana.chain, &IkTarget::Pose(goal), &[0.2, 0.7, -0.8, 0.3, 0.1])
///     .unwrap();
/// assert!(sol.pos_err < 1e-6);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DlsIk {
    /// Parameters.
    pub params: IkParams,
}

/// Residual (weighted 6-vector), and its unweighted parts.
struct Residual {
    e: Vector6<f64>,
    pos: f64,
    rot: f64,
}

impl Residual {
    fn cost(&self) -> f64 {
        self.e.norm_squared()
    }
}

/// Residual at pose `t`; also projects the Jacobian's angular rows for the upright target.
fn residual(target: &IkTarget, t: &Pose, w: f64, jac: Option<&mut Matrix6xX<f64>>) -> Residual {
    let p = t.translation.vector;
    let mut e = Vector6::zeros();
    let (dp, rot) = match target {
        IkTarget::Position(pt) => {
            if let Some(j) = jac {
                j.fixed_rows_mut::<3>(3).fill(0.0);
            }
            (pt - p, 0.0)
        }
        IkTarget::Pose(tt) => {
            let w_err = (tt.rotation * t.rotation.inverse()).scaled_axis();
            e.fixed_rows_mut::<3>(3).copy_from(&(w_err * w));
            if let Some(j) = jac {
                j.fixed_rows_mut::<3>(3).scale_mut(w);
            }
            (tt.translation.vector - p, w_err.norm())
        }
        IkTarget::Upright { position, tool_up } => {
            let u = t.rotation * tool_up.into_inner();
            let w_err = tilt_error(t, tool_up);
            let angle = w_err.norm();
            e.fixed_rows_mut::<3>(3).copy_from(&(w_err * w));
            if let Some(j) = jac {
                // Rotation about u does not move u: project it out (P = I − u uᵀ).
                let proj = nalgebra::Matrix3::identity() - u * u.transpose();
                for mut col in j.column_iter_mut() {
                    let a = Vector3::new(col[3], col[4], col[5]);
                    let pa = proj * a * w;
                    col[3] = pa.x;
                    col[4] = pa.y;
                    col[5] = pa.z;
                }
            }
            (position - p, angle)
        }
    };
    e.fixed_rows_mut::<3>(0).copy_from(&dp);
    Residual {
        e,
        pos: dp.norm(),
        rot,
    }
}

impl<K: Kinematics + ?Sized> IkSolver<K> for DlsIk {
    fn solve(&self, chain: &K, target: &IkTarget, seed: &[f64]) -> Result<IkSolution, IkError> {
        let prm = &self.params;
        prm.validate()?;
        if !target.is_finite() {
            return Err(IkError::NonFiniteTarget);
        }
        chain.forward(seed)?; // length and finiteness of the seed
        let n = chain.dof();
        let limits = chain.limits();
        let mut rng = ChaCha8Rng::seed_from_u64(prm.seed);
        let mut jac = Matrix6xX::zeros(n);
        let mut q: Vec<f64> = Vec::with_capacity(n);
        let mut trial = vec![0.0; n];
        let mut best: Option<(f64, Vec<f64>, f64, f64)> = None;
        let mut iterations = 0;
        let w = prm.rot_weight;
        for attempt in 0..prm.attempts {
            q.clear();
            if attempt == 0 {
                q.extend(seed.iter().zip(limits).map(|(&x, l)| l.clamp(x)));
            } else {
                q.extend(seed.iter().zip(limits).map(|(&x, l)| {
                    if l.is_finite() && (l.hi - l.lo).is_finite() {
                        rng.random_range(l.lo..=l.hi)
                    } else if l.is_finite() {
                        // A width beyond f64::MAX (e.g. ±1.8e308) makes `random_range` panic;
                        // the convex combination cannot overflow.
                        let t: f64 = rng.random();
                        l.clamp(l.lo * (1.0 - t) + l.hi * t)
                    } else {
                        l.clamp(x + rng.random_range(-std::f64::consts::PI..std::f64::consts::PI))
                    }
                }));
            }
            let mut lambda = prm.initial_damping;
            let pose = chain.jacobian_into(&q, &mut jac)?;
            let mut res = residual(target, &pose, w, Some(&mut jac));
            for _ in 0..prm.max_iter {
                if res.pos <= prm.pos_tol && res.rot <= prm.rot_tol {
                    break;
                }
                iterations += 1;
                let jjt: Matrix6<f64> = &jac * jac.transpose() + Matrix6::identity() * lambda;
                let Some(chol) = jjt.cholesky() else {
                    lambda *= 10.0;
                    continue;
                };
                let y = chol.solve(&res.e);
                let dq = jac.transpose() * y;
                for i in 0..n {
                    trial[i] = limits[i].clamp(q[i] + dq[i]);
                }
                let tpose = chain.forward(&trial)?;
                let tres = residual(target, &tpose, w, None);
                if tres.cost() < res.cost() {
                    q.copy_from_slice(&trial);
                    let pose = chain.jacobian_into(&q, &mut jac)?;
                    res = residual(target, &pose, w, Some(&mut jac));
                    lambda = (lambda * 0.1).max(1e-12);
                } else {
                    lambda *= 10.0;
                    if lambda > 1e8 {
                        break;
                    }
                }
            }
            if res.pos <= prm.pos_tol && res.rot <= prm.rot_tol {
                return Ok(IkSolution {
                    q,
                    iterations,
                    attempts: attempt + 1,
                    pos_err: res.pos,
                    rot_err: res.rot,
                });
            }
            if best.as_ref().is_none_or(|b| res.cost() < b.0) {
                best = Some((res.cost(), q.clone(), res.pos, res.rot));
            }
        }
        let (_, best_q, pos_err, rot_err) =
            best.unwrap_or((f64::INFINITY, q, f64::INFINITY, f64::INFINITY));
        Err(IkError::NotConverged {
            iterations,
            pos_err,
            rot_err,
            best_q,
        })
    }
}
