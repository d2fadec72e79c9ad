//! The evaluation's named numbers, each with the reason for its value.

/// Demonstrations synthesised and learned from: the paper's four.
pub const DEMONSTRATIONS: usize = 4;

/// Every this-many-th scene (index ≡ `IMPOSSIBLE_EVERY − 1`) is made impossible by
/// construction: a fixed fraction of 1/10, so a 200-scene run has 20 impossible scenes (about
/// 7 of each kind) and the success rates are over the other 180.
pub const IMPOSSIBLE_EVERY: usize = 10;

/// Success check: the end effector must be this close to the grasp pose at the grasp time (m,
/// issue 12).
pub const GRASP_TOLERANCE: f64 = 0.01;

/// Success check: the end effector must end this close to the target pose (m, issue 12).
pub const TARGET_TOLERANCE: f64 = 0.02;

/// Success check: the carried cup may tilt this much more than the demonstrations ever did
/// while carrying it (rad, about 3°). The demonstrations keep it upright to their sensor noise
/// (a few mrad), so their own maximum alone would fail any reproduction by rounding; 0.05 rad
/// spills nothing from a cup a few centimetres deep.
pub const TILT_MARGIN: f64 = 0.05;

/// Success check: sub-samples per trajectory interval for the collision re-check (10× the
/// trajectory's own resolution, issue 12). Longer intervals get more (see [`FINE_MAX_STEP`]).
pub const FINE_SUBSTEPS: usize = 10;

/// Success check: the longest joint-space step (rad, Euclidean over the joints) between two
/// re-checked configurations: a tenth of the splicer's planning step
/// (`hybrid::defaults::PLAN_MAX_STEP`, 0.01 rad) and of `rrt`'s default motion resolution on
/// these arms (1 % of a joint-space extent of about 10 rad), so every motion is checked 10×
/// finer than any planner here checked it.
pub const FINE_MAX_STEP: f64 = 0.001;

/// Reproduction: Gauss–Newton iterations per step (the lfd tests' setting, which keeps the
/// grasp within 1 cm on the Katana and the Panda).
pub const REPRODUCE_ITERATIONS: usize = 3;

/// The carried cup, as a collision shape: a cylinder of this radius (m)… (the scene format
/// gives objects no shape; these are the dimensions of the mug the splicer carries, an 8 cm
/// mug 11 cm high, written here again so that the check does not share the splicer's code)
pub const CUP_RADIUS: f64 = 0.04;
/// … this half height (m) …
pub const CUP_HALF_HEIGHT: f64 = 0.055;
/// … standing this far (m) above the object's position (its lowest centimetre is not
/// modelled, so a cup on the table does not touch it).
pub const CUP_BASE_CLEARANCE: f64 = 0.01;

/// Scene generation: unknown obstacles' sizes (sphere and cylinder radius, box half extent,
/// cylinder half height) are drawn uniformly in this range (m): big enough to block a hand
/// (the Katana's gripper is about 4 cm wide), small enough that a detour exists within the
/// Katana's narrow reachable shell.
pub const OBSTACLE_SIZE: (f64, f64) = (0.025, 0.06);

/// Scene generation: an obstacle's centre is moved off the GP path by up to this fraction of
/// its size, so it blocks the path without always sitting centred on it.
pub const OBSTACLE_OFFSET_FRACTION: f64 = 0.5;

/// Scene generation: an unknown obstacle's bounding sphere keeps at least this distance (m)
/// from the objects, the grasp point and the target point ("clear of the objects"): a
/// feasible scene must leave the task's constrained poses free.
pub const OBJECT_CLEARANCE: f64 = 0.06;

/// Scene generation: obstacles are centred on GP steps in the transfer less this fraction of
/// it at each end: its ends are next to the lift and the release, where an obstacle would
/// touch the constrained steps or come too near the objects and be redrawn.
pub const TRANSFER_MARGIN: f64 = 0.15;

/// Scene generation: draws per obstacle before it is left out (the scene then has fewer;
/// the count is recorded).
pub const OBSTACLE_TRIES: usize = 100;

/// Impossible scenes: the blocking obstacle's radius exceeds the check's tolerance plus the
/// hand's reach from the tool point by this much (m), so every configuration that passes
/// the tolerance puts the hand inside it.
pub const IMPOSSIBLE_MARGIN: f64 = 0.01;

/// Impossible scenes: an out-of-reach object is put this far (m) beyond the sum of the
/// chain's link lengths from its first joint, which no configuration can bridge.
pub const OUT_OF_REACH_MARGIN: f64 = 0.2;

/// Plan-only mode: RRT-Connect iterations per scene. An iteration budget rather than a time
/// limit, so the result does not depend on the machine's load or the thread count; the
/// obstacle-free paths of these tasks take tens of iterations.
pub const PLAN_ONLY_ITERATIONS: u64 = 20_000;

/// Out-of-reach self-report (hybrid mode): a frame is tight at a step when the square root of
/// the largest diagonal entry of its covariance is below this (m); the demonstrations' grasp
/// and pour spread is a fraction of a millimetre.
pub const TIGHT_FRAME_SD: f64 = 0.005;

/// Out-of-reach self-report: the reproduction failed to reach a tight frame when its end
/// effector is farther than this from the frame's estimate (m). Reproductions in reachable
/// scenes are within a few millimetres there.
pub const REACH_TOLERANCE: f64 = 0.03;
