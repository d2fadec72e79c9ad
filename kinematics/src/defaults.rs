//! Named constants used across the crate (OMPL's `magic` idea): change them here, nowhere else.

/// Most actuated joints a chain may have. The allocation-free paths (collision, Jacobian) keep
/// per-joint data in stack arrays of this size.
pub const MAX_DOF: usize = 16;

/// Most collision shapes one robot model may carry (links plus attached objects). The spherized
/// Panda alone carries 59.
pub const MAX_SHAPES: usize = 128;

/// Finite-difference step used by [`crate::check`] when the caller has no better choice.
pub const FD_STEP: f64 = 1e-6;

/// Smallest singular value below which the damped pseudoinverse starts damping (Maciejewski &
/// Klein style: λ² = (1 − (σ_min/ε)²) λ_max² for σ_min < ε).
pub const PINV_SINGULAR_REGION: f64 = 0.04;

/// Largest damping λ of the damped pseudoinverse, reached at an exact singularity.
pub const PINV_MAX_DAMPING: f64 = 0.04;

/// Singular values below this (relative to the largest) count as zero for the null-space projector.
pub const RANK_TOLERANCE: f64 = 1e-10;

/// IK: maximum iterations of one attempt.
pub const IK_MAX_ITER: usize = 100;
/// IK: number of attempts (the seed, then random restarts inside the limits).
pub const IK_ATTEMPTS: usize = 20;
/// IK: position tolerance (m).
pub const IK_POS_TOL: f64 = 1e-9;
/// IK: rotation tolerance (rad).
pub const IK_ROT_TOL: f64 = 1e-9;
/// IK: initial Levenberg–Marquardt damping λ².
pub const IK_INITIAL_DAMPING: f64 = 1e-3;
/// IK: length (m) that weighs rotation errors against position errors (1 rad ≙ this many metres).
pub const IK_ROT_WEIGHT: f64 = 0.2;
/// IK: seed of the restart generator.
pub const IK_SEED: u64 = 0x005e_ed1c;

/// Scenes: a quaternion's norm may differ from 1 by this much (files round to about 6 digits).
pub const QUATERNION_NORM_TOLERANCE: f64 = 1e-4;
/// Scenes: the table's half size in x and y about the robot base (m): larger than any arm's reach.
pub const TABLE_HALF_SIZE: f64 = 5.0;
/// Scenes: the table's half thickness (m), below its top.
pub const TABLE_HALF_THICKNESS: f64 = 0.05;

/// Vectorised sphere checker: the band (m) around every contact distance within which its `f32`
/// answer is not trusted and the `f64` checker decides. The `f32` sphere centres of the Panda
/// stay within about 2e-6 m of the `f64` ones (tested), so a pair this far inside or outside
/// contact is decided the same way in both; only the rare pairs within the band cost a scalar
/// check.
pub const SPHERE_F32_MARGIN: f64 = 2e-5;
