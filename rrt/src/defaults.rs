//! Named constants (OMPL keeps its equivalents in `ompl::magic`).

/// RRT-Connect's range (longest extension step) as a fraction of the space's maximum extent:
/// OMPL's `MAX_MOTION_LENGTH_AS_SPACE_EXTENT_FRACTION`.
pub const RANGE_AS_EXTENT_FRACTION: f64 = 0.2;

/// RRT-Connect's dynamic domain: the radius a state gets when an EXTEND from it first fails, in
/// ranges. VAMP's 4 rad beside its 2 rad range; Yershova et al. (2005) find radii of a few
/// steps best.
pub const DYNAMIC_DOMAIN_RADIUS_IN_RANGES: f64 = 2.0;

/// RRT-Connect's dynamic domain: the smallest radius, in ranges (VAMP's 1 rad beside 2 rad).
pub const DYNAMIC_DOMAIN_MIN_RADIUS_IN_RANGES: f64 = 0.5;

/// RRT-Connect's dynamic domain: the fraction by which a radius shrinks after a failed EXTEND
/// and grows after a successful one (VAMP's `alpha`).
pub const DYNAMIC_DOMAIN_ALPHA: f64 = 1e-4;

/// The smallest range a solve accepts, as a fraction of the space's maximum extent. One CONNECT
/// takes up to extent / range steps inside a single iteration, each adding a state and asking
/// the nearest neighbour, so an iteration budget bounds the work only through this ratio: at
/// 10⁻⁶ a CONNECT across the space is at most a million states. A range of 10⁻¹⁶ of the extent
/// made one iteration of a 10-iteration solve add states until memory ran out (found by the
/// `rrt_connect` fuzz target). Small ranges are still slow (the scan per step grows with the
/// tree): a time limit, not an iteration budget, bounds such a solve in seconds.
pub const MIN_RANGE_AS_EXTENT_FRACTION: f64 = 1e-6;

/// Parallel RRT-Connect, deterministic race ([`Race::FewestIterations`]): iterations the first
/// worker makes alone before the others start (they are handed their searches half-way).
/// Handing over costs the caller up to 11 µs, and on the project's 2-core VM a busy second core
/// slowed the first by up to 50 % at times, so the race must start where it pays: with 1000,
/// the 4-D narrow problem (median solve about 1000 iterations, 40 µs) took 1.27–1.34× one
/// worker's time in two runs of three; with 2000, the 3–4-D problems were within 0.96–1.04× of
/// one worker and the 5–7-D ones faster (0.63–0.92×) in 29 of 30 measurements (7d_s2 took
/// 1.16× in one run, while the timed race also lost most of its gain there), and 4000 gave
/// away the 5-D gain (`race_stats 60 3`, 2026-12-24).
///
/// [`Race::FewestIterations`]: crate::Race::FewestIterations
pub const PARALLEL_SOLO_ITERATIONS: u64 = 2000;

/// Parallel RRT-Connect, deterministic race ([`Race::FewestIterations`]): a state check's
/// weight, in iterations, on the race's clock of work (iterations plus this many per state
/// check). The clock must track wall time: a worker that connects first on it waits for the
/// others to reach its count, so a worker whose work runs slower in wall time holds the race up.
/// Fitted over 40 single-threaded solves of each generated narrow problem (3–7-D), time is
/// about a + b·checks per iteration with b/a of 0.9–3.3 (10 on the 7-D `s1` file): a clock of
/// iterations + 2·checks predicted each solve's time within 2–7 % (mean relative error), state
/// checks alone within 8–16 % (the race lost 1.2–1.4× to one worker on it).
///
/// [`Race::FewestIterations`]: crate::Race::FewestIterations
pub const RACE_CLOCK_CHECK_WEIGHT: u64 = 2;

/// Parallel RRT-Connect, deterministic race ([`Race::FewestIterations`]): coordinates compared
/// by nearest-neighbour queries ([`NearestNeighbors::last_query_cost`]) per unit of the race's clock.
/// The linear scan over a grown tree is most of an iteration's time on the 6–7-D narrow
/// problems, and a search that has grown large trees runs slower per iteration than a young
/// one, so a clock of iterations and state checks alone ran slow for the loser: the race waited
/// milliseconds for it to reach the winner's count (the 6-D `s4` narrow problem, 1.3–1.4× one
/// worker). Fitted like [`RACE_CLOCK_CHECK_WEIGHT`] (30 single-threaded solves of each of 20
/// generated narrow problems, minimum of 3 runs per seed): the best coefficient per file was 1
/// per 214–395 coordinates on the 5–7-D files, and with 256 the clock predicts a solve's time
/// within 1–3 % there (mean relative error), against 3–23 % without the term.
///
/// [`Race::FewestIterations`]: crate::Race::FewestIterations
/// [`NearestNeighbors::last_query_cost`]: crate::NearestNeighbors::last_query_cost
pub const RACE_CLOCK_SCAN_COORDINATES: u64 = 256;

/// Parallel RRT-Connect, the timed race ([`Race::FirstToConnect`]): how long the first worker
/// searches alone before the others join. A time rather than an iteration count, so that it
/// fits C-space iterations (tens of nanoseconds) and robot ones (microseconds) alike: problems
/// solved within it cost no wake-up and no core, and give exactly the single-threaded path.
///
/// [`Race::FirstToConnect`]: crate::Race::FirstToConnect
pub const PARALLEL_SOLO_TIME: std::time::Duration = std::time::Duration::from_micros(100);

/// Parallel RRT-Connect: the most workers a planner starts (more are capped to this; `splice
/// plan` refuses more). Each worker is a thread with its own trees; far more workers than cores
/// only share the cores, and starting 100 000 of them took seconds, longer than a time limit.
pub const MAX_PARALLEL_WORKERS: usize = 64;

/// Parallel RRT-Connect: workers by default. A fixed number rather than one per core, so that
/// the same seed gives the same path on every machine (the winner depends on the worker set).
pub const PARALLEL_WORKERS: usize = 2;

/// The motion-check resolution as a fraction of the space's maximum extent: OMPL's default
/// `longestValidSegmentFraction`.
pub const SEGMENT_FRACTION: f64 = 0.01;

/// An extension whose (projected) new state is closer to its tree node than this fraction of the
/// range made no progress and is TRAPPED (OpenRAVE's BiRRT uses 1 % of the step).
pub const MIN_PROGRESS_FRACTION: f64 = 0.01;

/// Newton projection: largest ‖f(q)‖ (Euclidean norm over the constraint's outputs) accepted as
/// "on the constraint" (OMPL's `ProjectedStateSpace` uses 1e-4).
pub const PROJECTION_TOLERANCE: f64 = 1e-4;

/// Newton projection: largest ‖f(q)‖ accepted for states between projected states (on edges).
pub const PROJECTION_EDGE_TOLERANCE: f64 = 1e-2;

/// Newton projection: iteration cap (OMPL: 50).
pub const PROJECTION_MAX_ITERATIONS: usize = 50;

/// Newton projection: Tikhonov damping added to J Jᵀ so that singular Jacobians stay solvable.
pub const PROJECTION_DAMPING: f64 = 1e-10;

/// Trees with fewer nodes than this are searched linearly even by the kd-tree (a scan over a few
/// dozen contiguous states beats any pointer chasing).
pub const KD_LEAF_SCAN: usize = 32;

/// Path simplification: rounds of shortcutting (OMPL runs up to 5 per simplification loop).
pub const SIMPLIFY_ROUNDS: usize = 5;

/// Path simplification: random shortcut attempts per round, per path vertex.
pub const SHORTCUT_ATTEMPTS_PER_VERTEX: usize = 3;

/// Path simplification: shortcut endpoints are at most this fraction of the path's vertices
/// apart (OMPL's `rangeRatio` = 0.33).
pub const SHORTCUT_RANGE_RATIO: f64 = 0.33;

/// State checks between two questions to the planner's [`Termination`](crate::Termination)
/// inside one iteration (a [`Watch`](crate::termination::Watch)): a motion check at a tiny
/// resolution visits billions of states, and must still stop on time. A [`TimeLimit`] reads the
/// clock on each such question (about 25 ns, under 1 ns a state check): every 0.1 ms of work
/// for a robot arm, so even 64 workers sharing 2 cores notice the limit within milliseconds.
///
/// [`TimeLimit`]: crate::TimeLimit
pub const CHECKS_PER_STOP_QUERY: u32 = 32;

/// How far past its budget a planner (and `splice plan`, file reading included) may return: a
/// documented bound for callers and tests. The planner itself overshoots by one stride of state
/// checks plus ending its workers and building the answer, a few milliseconds when one state
/// check takes microseconds; the rest is slack for a loaded machine (the tests assert it on a
/// 0.2 s limit on a shared 2-core machine). A state check that itself takes longer than this is
/// not interrupted.
pub const TIME_LIMIT_MARGIN: std::time::Duration = std::time::Duration::from_millis(300);

/// Parallel RRT-Connect, default race: the CPU pressure (percent of the last 10 s in which a
/// runnable task waited for a core, Linux's `/proc/pressure/cpu` `some avg10`) from which the
/// helpers are not woken and worker 0 goes on alone. On an idle machine a race of two keeps it
/// near 0; at 20 % cores are already short, and the helpers would only split the CPU time the
/// process gets.
pub const PARALLEL_BUSY_PRESSURE: f64 = 20.0;
