//! Named constants of the hybrid layer, each with the reason for its value.

/// Upright constraint: the Newton projection stops when ‖f(q)‖ is below this fraction of the
/// tilt tolerance. ‖f‖ is the sine of the tilt, so a projected state sits well inside the
/// band that edges are checked against (`edge_tolerance` = the tolerance itself): interpolated
/// states between two projected ones drift off the constraint a little, and a tenth of the band
/// leaves them room without making the projection iterate towards machine precision.
pub const PROJECTION_TOLERANCE_FRACTION: f64 = 0.1;

/// Upright constraint: the world x axis seeds the basis orthogonal to "up" unless `|up · x|`
/// is at least this large (then y seeds it). Any value well below 1 keeps the cross product
/// `up × seed` far from zero, so the basis is accurate; 0.9 means the seed is at least 25°
/// from "up".
pub const BASIS_SEED_MAX_COSINE: f64 = 0.9;

/// Affine subspace: the least-squares residual below which a configuration counts as lying on
/// the subspace. Configurations that came from the subspace carry only rounding error (about
/// 1e-15 per joint); 1e-9 accepts those and refuses anything a person would call off it.
pub const ON_SUBSPACE_TOLERANCE: f64 = 1e-9;

/// Upright constraint: Gauss–Newton steps before a projection gives up and the state is
/// rejected. Near the manifold the iteration converges quadratically (two or three steps);
/// a state that needs 50 is far off it, and the planner does better sampling another. Same as
/// `rrt`'s Newton projection.
pub const PROJECTION_MAX_ITERATIONS: usize = 50;

/// Upright constraint: damping λ of the step `Jᵀ(JJᵀ + λI)⁻¹ f`. Only guards the 2 × 2 solve
/// at a singular configuration (the tool axis parallel to a joint axis); small enough not to
/// slow convergence anywhere else. Same as `rrt`'s Newton projection.
pub const PROJECTION_DAMPING: f64 = 1e-10;

// ---- Classification (`classify`) --------------------------------------------------------

/// A step is kept when the fused end-effector position's standard deviation is below this in
/// every coordinate (m). Grasps and releases must land within about a centimetre (the issue's
/// 1 cm), and the demonstrations' spread there is 0.1–0.5 mm; in free transfers it is 1–3 cm
/// (measured by the `classify_signal` example). 2 mm sits a decade from both.
pub const KEPT_STD_DEV: f64 = 0.002;

/// A kept run continues while every channel's variance stays below this multiple of the
/// threshold (2× in standard deviation): the variance wobbles at a run's edge, and without the
/// margin one step above the line would split a grasp into two kept runs.
pub const KEPT_HYSTERESIS: f64 = 4.0;

/// Kept runs shorter than this many steps are cut: at T = 100 three steps are 3 % of the task,
/// shorter than any phase a demonstration holds on purpose (a grasp dwell is ~15 %).
pub const MIN_KEPT_STEPS: usize = 3;

/// Cut runs shorter than this many steps are kept: a re-plan over one or two steps has no room
/// to go around anything, and a brief bump of the variance inside a held phase is not a new
/// phase.
pub const MIN_CUT_STEPS: usize = 3;

// ---- Splicing (`splice`) ----------------------------------------------------------------

/// The default cup's radius (m): an 8 cm mug. Scene objects have no shape in the scene format,
/// so a carried object, and a scene object the skill does not know, get this one.
pub const CUP_RADIUS: f64 = 0.04;

/// The default cup's half height (m): 11 cm modelled, from [`CUP_BASE_CLEARANCE`] above the
/// object's position (its base, as the synthetic demonstrator places objects) to 12 cm above it.
pub const CUP_HALF_HEIGHT: f64 = 0.055;

/// The default cup's lowest centimetre is not modelled (m), so a cup standing on the table does
/// not count as touching it at the grasp, before it is lifted.
pub const CUP_BASE_CLEARANCE: f64 = 0.01;

/// RRT-Connect's range on robot problems, as a fraction of the joint-space extent (OMPL's 0.2
/// stays for C-space). A robot edge under the discrete rule costs a state check (about 100× a
/// C-space one) per `max_step` of its length, so a shorter step that fails less often pays;
/// in C-space an exact segment test costs the same at any length, and longer steps pay there.
/// Measured (2026-12-25, callgrind instructions per solve, 0.2 → 0.125): MBM Panda 70 problems
/// −18 %, all 699 −21 %, sphere cage −20 %, VAMP's UR5 689 problems −27 %; Fetch (every fifth
/// problem, 123 valid) median 2.8 → 1.4 ms; `splice evaluate`'s hybrid mode −19 % (Katana) and −24 %
/// (Panda). 0.15 gained 2–11 %, 0.1 less than 0.125 on all but the cage.
pub const ROBOT_RANGE_AS_EXTENT_FRACTION: f64 = 0.125;

/// Largest joint-space step between two checked states of a planned motion (rad): at most 1 cm
/// of travel at 1 m from a joint axis, finer than any link or obstacle is thick.
pub const PLAN_MAX_STEP: f64 = 0.01;

/// RRT-Connect iterations per cut before the cut is reported infeasible. The arms' cuts are
/// solved in tens to hundreds of iterations; a fixed count (not a time limit) keeps a seed's
/// result the same on every machine.
pub const PLAN_ITERATIONS: u64 = 20_000;

/// A re-timed planned path is verified at this many times finer than [`PLAN_MAX_STEP`] before
/// it is returned (the acceptance re-checks at 10× finer): a discrete check can miss a
/// graze between two checked states, and the planner's own checks are at the coarse step.
pub const VERIFY_REFINEMENT: f64 = 10.0;

/// Planning attempts per cut (a new seed each) when a planned path cannot be re-timed without
/// a chord between two steps touching an obstacle or leaving the constraint.
pub const PLAN_ATTEMPTS: usize = 3;

/// The tool's pitch and roll count as held by the demonstrations where the tilt's standard
/// deviation (propagated from the fused joint covariance) is below this (rad, about 6°). The
/// synthetic demonstrations hold the cup upright; at the end of the grasp the propagated spread
/// is 0.01–0.04 rad on the Katana and 0.06–0.09 rad on the Panda, whose independent per-joint
/// GPs overstate it (they do not know that its seven joints vary together).
pub const TILT_HELD_STD_DEV: f64 = 0.1;

/// The tilt tolerance (rad, about 3°) a constrained cut keeps about the tilt at the end of the
/// preceding kept segment: a cup of water carried within 3° does not spill.
pub const TILT_TOLERANCE: f64 = 0.05;

/// A held cut's anchors may themselves be tilted (the GP's own orientation error): the
/// tolerance is widened to the larger anchor tilt plus this margin (rad), the room the edges
/// between projected states need, when that exceeds [`TILT_TOLERANCE`], and reported as
/// relaxed. An additive margin: a multiple of the anchor's tilt (1.5× before) let the planned
/// cup tilt a third further than the GP path ever did.
pub const TILT_EDGE_MARGIN: f64 = 0.01;

/// The widest tilt tolerance handed to the planner (rad, about 11°): a cut that ends tilted
/// further from the reference turns the tool on purpose, so no constraint is handed over.
pub const TILT_MAX_TOLERANCE: f64 = 0.2;

/// The carried object counts from the first step of its kept grasp segment where its frame's
/// precision reaches this fraction of the segment's peak: the frame tightens as the tool closes
/// on the object and stays tight until the lift, so half the peak marks the grasp's start.
pub const GRASP_PRECISION_FRACTION: f64 = 0.5;
