//! Named constants of the crate (OMPL's `magic` idea): change them here, nowhere else.

/// Number of time steps every demonstration is resampled to before learning. The paper and the
/// LASA comparison protocol both use 100 steps on a normalised time axis s ∈ [0, 1].
pub const RESAMPLE_STEPS: usize = 100;

/// Most time steps a demonstration may be resampled to. Every step holds a fused estimate per
/// frame and the dense (squared-exponential) fit is cubic in the steps: 10 000 is a hundred
/// times the paper's T and still fits in memory, where T = 10⁸ was an out-of-memory kill.
pub const MAX_RESAMPLE_STEPS: usize = 10_000;

/// Relative asymmetry a covariance or precision matrix may have before it is rejected:
/// `|Aᵢⱼ − Aⱼᵢ| ≤ SYMMETRY_TOLERANCE · maxₖₗ |Aₖₗ|`. Round-off of products such as `J Σ Jᵀ` stays far
/// below it; a matrix typed in with a wrong entry does not. Accepted matrices are symmetrised.
pub const SYMMETRY_TOLERANCE: f64 = 1e-9;

/// Relative tolerance of the positive-semidefinite test of an information-form factor's precision:
/// the smallest eigenvalue must be ≥ `−PSD_TOLERANCE · max |λ|`. `Jᵀ Σ⁻¹ J` of a rank-deficient `J`
/// has exact zero eigenvalues that round-off turns into ±1e-16 · max |λ|.
pub const PSD_TOLERANCE: f64 = 1e-10;

/// Longest sequence dynamic time warping works on directly. Longer demonstrations are first
/// linearly resampled to this many samples, which bounds the O(N·M) direction table to
/// `DTW_MAX_SAMPLES²` bytes (4 MB) whatever the recording rate.
pub const DTW_MAX_SAMPLES: usize = 2000;

/// Per-channel standard deviation below which a channel counts as constant when z-scoring for
/// DTW; such a channel is only centred (divided by 1), so it adds nothing to the alignment cost.
pub const DTW_MIN_STD: f64 = 1e-12;

// ---- The synthetic demonstrator (`synth`) -------------------------------------------------

/// Synth: most demonstrations one call generates (each is a few hundred samples; a count of
/// 10¹¹ was a 21.6 TB allocation and an abort).
pub const SYNTH_MAX_COUNT: usize = 1000;
/// Synth: recording rate of the synthetic joint sensors (Hz).
pub const SYNTH_RATE_HZ: f64 = 50.0;
/// Synth: distance of the pre-grasp (and pre-place) point from the grasp point, along the
/// approach direction (m).
pub const SYNTH_APPROACH_DISTANCE: f64 = 0.08;
/// Synth: how far the object is lifted straight up after the grasp (m).
pub const SYNTH_LIFT_HEIGHT: f64 = 0.12;
/// Synth: the carry via-point lies this much above the midpoint of lift and pre-pour (m).
pub const SYNTH_CARRY_RAISE: f64 = 0.05;
/// Synth: how long the hand rests at the grasp (s), closing the gripper.
pub const SYNTH_GRASP_DWELL: f64 = 1.5;
/// Synth: how long the cup is held tilted over the trash (s), or the object at the target
/// while releasing (s).
pub const SYNTH_RELEASE_DWELL: f64 = 1.5;
/// Synth: tilt of the cup when emptying it (rad, about 105°).
pub const SYNTH_POUR_TILT: f64 = 1.83;
/// Synth: nominal duration of a reaching or carrying segment (s); short approach segments take
/// [`SYNTH_SHORT_SEGMENT`].
pub const SYNTH_SEGMENT: f64 = 1.6;
/// Synth: nominal duration of a short segment (approach, lift, tilt, retreat) (s).
pub const SYNTH_SHORT_SEGMENT: f64 = 1.0;
/// Synth: half-width of the uniform range of object positions about the nominal scene (m, per
/// axis x, y, z).
pub const SYNTH_OBJECT_RANGE: [f64; 3] = [0.05, 0.05, 0.0];
/// Synth: standard deviation of the start-pose jitter (rad, per joint).
pub const SYNTH_START_JITTER: f64 = 0.05;
/// Synth: via-point jitter (std, m) where the hand must be precise: grasp, pour, place.
pub const SYNTH_PRECISE_JITTER: f64 = 0.0002;
/// Synth: via-point jitter (std, m) near an object: pre-grasp, lift, pre-place, retreat.
pub const SYNTH_NEAR_JITTER: f64 = 0.004;
/// Synth: via-point jitter (std, m) in the free transfer (the carry via-point).
pub const SYNTH_TRANSFER_JITTER: f64 = 0.03;
/// Synth: relative standard deviation of each segment's duration.
pub const SYNTH_SEGMENT_TIME_STD: f64 = 0.12;
/// Synth: relative standard deviation of the whole demonstration's speed.
pub const SYNTH_TOTAL_TIME_STD: f64 = 0.1;
/// Synth: smallest factor a random time variation may scale a duration by.
pub const SYNTH_MIN_TIME_FACTOR: f64 = 0.5;
/// Synth: standard deviation of the joint sensors' noise (rad).
pub const SYNTH_SENSOR_NOISE: f64 = 0.0005;
/// Synth: how often a jittered via-point the arm cannot reach is redrawn before the nominal one
/// is used.
pub const SYNTH_JITTER_REDRAWS: usize = 8;
/// Synth: the Katana's start configuration (rad): arm raised, tool x (approach) horizontal,
/// tool z up (tilt coordinates e = q2 + q3 − q4 = 0, q5 = 0).
pub const SYNTH_KATANA_START: [f64; 5] = [0.0, 1.6, -1.2, 0.4, 0.0];
/// Synth: the Katana's nominal cup/object and trash/target positions (m, base frame), about 0.5 m
/// from its axis, inside the shell it reaches with the tool horizontal.
pub const SYNTH_KATANA_NOMINAL: [[f64; 3]; 2] = [[0.48, 0.18, 0.0], [0.48, -0.18, 0.0]];
/// Synth: half-width of the Katana's object box (m per axis): its reachable shell is narrow.
pub const SYNTH_KATANA_OBJECT_RANGE: [f64; 3] = [0.03, 0.03, 0.0];
/// Synth: the Panda's nominal cup/object and trash/target positions (m, base frame).
pub const SYNTH_PANDA_NOMINAL: [[f64; 3]; 2] = [[0.50, 0.20, 0.0], [0.45, -0.25, 0.0]];
/// Synth: side grasp (Katana-sized): tool origin relative to the object's base at the grasp (m).
pub const SYNTH_SIDE_GRASP_OFFSET: [f64; 3] = [0.0, 0.0, 0.10];
/// Synth: side grasp: tool origin relative to the trash's base while emptying (m).
pub const SYNTH_SIDE_EMPTY_OFFSET: [f64; 3] = [0.0, 0.0, 0.22];
/// Synth: top grasp with a flange tool frame (Panda-sized): flange relative to the object's base
/// at the grasp (m; the fingers reach down to it).
pub const SYNTH_TOP_GRASP_OFFSET: [f64; 3] = [0.0, 0.0, 0.15];
/// Synth: top grasp: flange relative to the trash's base while emptying (m).
pub const SYNTH_TOP_EMPTY_OFFSET: [f64; 3] = [0.0, 0.0, 0.32];

// ---- Reproduction (`reproduce`) ----------------------------------------------------------

/// Reproduction in task space only: variance (rad², per joint) of the joint prior N(0, σ²I) on
/// each step's increment that makes the summed precision invertible when the arm has more joints
/// than the task has dimensions. 100 rad² (σ = 10 rad) is so wide that it only picks the
/// minimal-motion step in the task's null space; its precision 0.01 stays far above the
/// product's singularity floor (n·ε·max Λₖₖ ≈ 1e-6 even for 0.1 mm task variances).
pub const JOINT_PRIOR_VARIANCE: f64 = 100.0;

// ---- Skill learning (`skill`) --------------------------------------------------------------

/// Skill: a frame counts as *tight* at a step when its total variance (summed over coordinates)
/// is below this fraction of the frame's largest total variance over the skill. One tenth picks
/// out the near-object phases of the synthetic grasp-and-empty task (cup: reach, grasp, lift,
/// steps 9–50 of 100 on the Katana; trash: pre-pour to the end, 71–99), whose variance is
/// ~1e-4 of the transfer's, and none of the transfer.
pub const SKILL_TIGHT_FRACTION: f64 = 0.1;
/// Skill: random restarts of each channel's hyperparameter optimisation (of the homoscedastic
/// start for the heteroscedastic model) besides the data-scaled start: none.
///
/// On every channel of the Katana and Panda grasp-and-empty sets and of the 21 LASA
/// leave-one-out skills, the GP crates' 3 restarts changed no learned number to the printed
/// precision (`cargo run --profile bench -p splice-lfd --example defaults_quality -- --lasa DIR
/// se_restarts3 se_restarts0 matern52_restarts3 matern52_restarts0`): each random start in the
/// 10-decade box either returned to the optimum of the data-scaled start (ℓ = 0.1 of the unit
/// time axis, σ_f² = var y, σ_n² = 0.1 var y) or fell into a worse all-noise optimum. They cost
/// 2–4× the learning time (`lfd/learn/katana_4x100` bench: `hetero_matern52_restarts` and
/// `hetero_se_restarts` against `default` and `hetero_se`), which would use up the margin of
/// the 50 ms goal and of the LASA comparison with ProMP. Skills always fit normalised time, so
/// the data-scaled start is always in the right region; `LearnConfig::restarts` turns them back on.
pub const SKILL_RESTARTS: usize = 0;
/// Skill: the seed of the hyperparameter restarts when the configuration gives none.
pub const SKILL_SEED: u64 = 0;
/// Skill: the `format` field of a skill file.
pub const SKILL_FORMAT: &str = "splice-skill";
/// Skill: the version of the skill file this crate writes (2: with the start coupling).
pub const SKILL_VERSION: u32 = 2;
/// Skill: the versions of the skill file this crate reads (1: without a start coupling).
pub const SKILL_VERSIONS_READ: [u64; 2] = [1, 2];
/// Skill: the robot name a robot-free skill records.
pub const SKILL_NO_ROBOT: &str = "none";

// ---- Start coupling (`coupling`) -----------------------------------------------------------

/// Coupling: whether [`crate::skill::Skill::learn`] learns the start coupling by default.
pub const COUPLING_ENABLED: bool = true;
/// Coupling: shrinkage of the demonstrations' cross-time covariance toward the per-step model.
pub const COUPLING_SHRINKAGE: crate::coupling::Shrinkage = crate::coupling::Shrinkage::Evidence;
/// Coupling: what each frame is conditioned on.
pub const COUPLING_CONTEXT: crate::coupling::Context = crate::coupling::Context::All;
/// Coupling: relative jitter added to the start block of the covariance before it is inverted,
/// `COUPLING_JITTER · (r₀ + v₀)`: the start is known exactly, but demonstrations that all start
/// at one point give a singular block.
pub const COUPLING_JITTER: f64 = 1e-9;
/// Coupling: whether the regression on the start is centred on the demonstrations' sample means.
pub const COUPLING_INTERCEPT: bool = true;
