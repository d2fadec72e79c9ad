//! RRT-Connect (Kuffner & LaValle, ICRA 2000), with OMPL's `RRTConnect` behaviour and VAMP's
//! tree balance.

use std::time::Instant;

use crate::rng::SampleRng;

use super::{PlanStats, Planner, Replanner, Solution, Status};
use crate::constraint::Constraint;
use crate::defaults;
use crate::error::{PlanError, Result};
use crate::motion::{CheckStats, FirstPass, MotionValidator};
use crate::nn::{NearestNeighbors, SoaScan};
use crate::path::Path;
use crate::problem::Problem;
use crate::space::StateSpace;
use crate::termination::{Termination, Watch};
use crate::validity::ValidityChecker;

/// Settings of [`RrtConnect`]. The default: the problem's range (OMPL's unless the problem
/// says otherwise), seed 0, VAMP's tree balance and dynamic domain.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RrtConnectParams {
    /// Longest extension step; `None`: the problem's
    /// [`range_fraction`](Problem::range_fraction) of the space's maximum extent (by default
    /// [`defaults::RANGE_AS_EXTENT_FRACTION`], OMPL's).
    pub range: Option<f64>,
    /// Seed of the sampler: same seed, same problem, same path.
    pub seed: u64,
    /// Grow the two trees strictly in turn, as OMPL's `RRTConnect` does. `false` (the
    /// default): balance them as VAMP does, letting a tree grow again while it has fewer than
    /// half the other's states (see [`RrtConnect`]).
    pub strict_alternation: bool,
    /// Dynamic-domain sampling (Yershova et al., ICRA 2005; on by default in VAMP's
    /// RRT-Connect): a tree state whose EXTEND failed gets a radius, and a sample farther than
    /// its radius from its nearest state is dropped instead of extended toward. See
    /// [`RrtConnect`]. `false` (with `strict_alternation`, and `lazy_edges` `false`) restores
    /// OMPL's `RRTConnect`.
    pub dynamic_domain: bool,
    /// Lazy edge checking: a new edge gets only its validator's first pass
    /// ([`MotionValidator::check_motion_first_pass`]: for the rake, 8 states spread along it),
    /// and the rest of its states are checked only when it lies on a path between the trees.
    /// An edge found invalid then is cut from its tree with the states beyond it, and the search
    /// goes on, checking whole edges from then on. Returned paths are checked exactly as
    /// without it. A validator without a first pass of its own (the discrete rule state by
    /// state, exact segment tests) checks every edge whole anyway. See [`RrtConnect`].
    pub lazy_edges: bool,
}

impl Default for RrtConnectParams {
    fn default() -> Self {
        Self {
            range: None,
            seed: 0,
            strict_alternation: false,
            dynamic_domain: true,
            lazy_edges: true,
        }
    }
}

/// Bidirectional RRT with greedy CONNECT (the EXT-CON variant).
///
/// Each iteration samples a state, EXTENDs the current tree one step toward it and, if that
/// added a state, CONNECTs the other tree to the new state (repeated steps until REACHED or
/// TRAPPED); then the trees swap roles, unless the tree just extended has fewer than half the
/// other's states: then it is extended again (VAMP's balance). Why: CONNECT grows the other
/// tree by many states at a time, so when one end lies in open space and the other in a
/// cluttered pocket (a goal inside a shelf), the open tree swells and the pocket's tree, which
/// must find the way out, got only every other sample; balancing gives it the samples. On the
/// MotionBenchMaker problems it halves the state checks (`strict_alternation` restores
/// OMPL's strict turns). As in OMPL otherwise: no goal bias, the start tree checks motions
/// `near → new`, the goal tree checks `new` and then `new → near` (the direction the path runs),
/// the edge that joins the trees is checked like every other, and on timeout the path to the
/// start-tree state closest to the goal is returned as an approximate solution (with lazy
/// edges, up to its first edge not checked whole).
///
/// Dynamic domain (Yershova, Jaillet, Siméon & LaValle, ICRA 2005), as VAMP's RRT-Connect has
/// it: a state from which an EXTEND failed lies near an obstacle, and samples far from it pull
/// its tree into the obstacle again and again (most of RRT's failed checks in a narrow passage).
/// So such a state gets a radius (2 ranges), and a sample whose nearest state is farther than
/// that state's radius is dropped before any check; the radius shrinks slowly with each further
/// failure (to half a range at least) and widens with each success. Only EXTEND toward a random
/// sample uses and updates the radii: CONNECT's target is a state of the other tree. On the
/// narrow C-space problems it cuts the median state checks 1.4–7.8× and the time up to 1.9×;
/// on the MotionBenchMaker problems the checks fall 7 % at the same time
/// (`dynamic_domain: false` turns it off).
///
/// Lazy edges (on by default; with VAMP's rake the first pass is one batch of 8 states spread
/// along the edge, the end among them): most edges a search adds are never on the path it
/// returns, and with the rake a collision is nearly always found in that first batch, so the
/// rest of an edge is checked only once it lies on a path between the trees. An edge that
/// fails then is cut with its subtree, and from then on edges are checked whole: the first
/// pass misses obstacles here (thin ones between its states), and every miss costs a CONNECT
/// and a cut. On the sphere cage this cuts the instructions per solve by a third, and it
/// leaves the MotionBenchMaker problems (thin shelves, bars) where they were (figures in
/// `docs/ARCHITECTURE.md`). At OMPL's range of 0.2 of the extent it cost the MBM cage family
/// 10 % more state checks: with longer edges the first batch's states lie further apart.
///
/// The termination rule is also asked inside each iteration, every
/// [`defaults::CHECKS_PER_STOP_QUERY`] state checks (a [`Watch`]), so one long motion check
/// cannot overrun the budget; an interrupted check counts as failed, so an interrupted solve is
/// never exact. When the start equals the goal the solution is the start alone, after no
/// iteration; when the goal is within one step of the start and the straight motion is valid,
/// it is exactly `[start, goal]`, after one iteration.
///
/// The default nearest-neighbour structure is [`SoaScan`], a linear scan vectorised across
/// states: RRT-Connect's trees on the shared problems stay small (a median of 7–70 states), and
/// the `nearest_neighbour` bench shows the scan ahead of the kd-tree in 7-D up to 4096 states;
/// [`KdTree`](crate::KdTree) is there for large trees in low dimensions.
///
/// Generic over the nearest-neighbour structure `N` and, per solve, over the problem's types,
/// so the inner loop is monomorphised: no virtual calls, and no allocation beyond the trees'
/// amortised growth (their buffers are kept between solves).
///
/// # Examples
/// ```
/// use splice_rrt::{Planner, Problem, RealVectorSpace, RrtConnect, RrtConnectParams, IterationLimit};
/// let space = RealVectorSpace::new(vec![-1.0, -1.0], vec![1.0, 1.0]).unwrap();
/// // A disc of radius 0.5 at the origin.
/// let free = |q: &[f64]| q[0] * q[0] + q[1] * q[1] > 0.25;
/// let problem = Problem::new(space, free, vec![-0.9, -0.9], vec![0.9, 0.9]).unwrap();
/// let mut rrt = RrtConnect::new(RrtConnectParams { seed: 7, ..Default::default() });
/// let sol = rrt.solve(&problem, IterationLimit(10_000)).unwrap();
/// assert!(sol.is_exact());
/// assert_eq!(sol.path.check(&problem), Ok(()));
/// ```
#[derive(Debug, Clone)]
pub struct RrtConnect<N = SoaScan> {
    params: RrtConnectParams,
    /// Stream of the sampler: 0 for a planner of its own, the worker's index in a
    /// [`ParallelRrtConnect`](super::ParallelRrtConnect), so workers draw independent samples.
    stream: u64,
    rng: SampleRng,
    trees: [Tree<N>; 2],
}

#[derive(Debug, Clone, Default)]
struct Tree<N> {
    data: Vec<f64>,
    parent: Vec<u32>,
    /// Dynamic domain of each state: infinite until an EXTEND from it fails.
    radius: Vec<f64>,
    /// Whether the motion from the state's parent has states still unchecked (lazy edges).
    pending: Vec<bool>,
    nn: N,
}

impl<N: NearestNeighbors> Tree<N> {
    fn reset(&mut self) {
        self.data.clear();
        self.parent.clear();
        self.radius.clear();
        self.pending.clear();
        self.nn.clear();
    }

    fn len(&self) -> usize {
        self.parent.len()
    }

    #[inline]
    fn add<S: StateSpace>(
        &mut self,
        space: &S,
        state: &[f64],
        parent: u32,
        pending: bool,
    ) -> usize {
        let id = self.parent.len();
        self.data.extend_from_slice(state);
        self.parent.push(parent);
        self.radius.push(f64::INFINITY);
        self.pending.push(pending);
        self.nn.insert(space, &self.data, id);
        id
    }

    /// Removes state `cut` and every state below it, keeping the others' order (a parent
    /// before its children), and rebuilds the nearest-neighbour structure.
    fn prune<S: StateSpace>(&mut self, space: &S, cut: usize) {
        let d = space.dimension();
        let mut new_id = vec![ROOT; self.len()];
        let mut kept = 0usize;
        for i in 0..self.len() {
            let parent = self.parent[i];
            let alive = i != cut && (parent == ROOT || new_id[parent as usize] != ROOT);
            if !alive {
                continue;
            }
            new_id[i] = kept as u32;
            self.data.copy_within(i * d..(i + 1) * d, kept * d);
            self.parent[kept] = if parent == ROOT {
                ROOT
            } else {
                new_id[parent as usize]
            };
            self.radius[kept] = self.radius[i];
            self.pending[kept] = self.pending[i];
            kept += 1;
        }
        self.data.truncate(kept * d);
        self.parent.truncate(kept);
        self.radius.truncate(kept);
        self.pending.truncate(kept);
        self.nn.clear();
        for id in 0..kept {
            self.nn.insert(space, &self.data, id);
        }
    }

    #[inline]
    fn state(&self, id: usize, d: usize) -> &[f64] {
        &self.data[id * d..(id + 1) * d]
    }
}

const ROOT: u32 = u32::MAX;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Grow {
    Trapped,
    Advanced,
    Reached,
}

/// Buffers of one solve, allocated once.
#[derive(Debug)]
struct Work {
    sample: Vec<f64>,
    target: Vec<f64>,
    new: Vec<f64>,
    scratch: Vec<f64>,
    stats: CheckStats,
    /// What the nearest-neighbour queries cost, in coordinates compared
    /// ([`NearestNeighbors::last_query_cost`]): part of the deterministic race's clock.
    scanned: u64,
}

impl RrtConnect<SoaScan> {
    /// A planner with the given settings and the default nearest-neighbour structure.
    pub fn new(params: RrtConnectParams) -> Self {
        Self::with_nn(params)
    }
}

impl<N: NearestNeighbors> RrtConnect<N> {
    /// A planner with the given settings and nearest-neighbour structure `N`
    /// (`RrtConnect::<LinearScan>::with_nn(params)`).
    pub fn with_nn(params: RrtConnectParams) -> Self {
        Self::with_stream(params, 0)
    }

    /// A planner drawing from stream `stream` of its seed.
    pub(crate) fn with_stream(params: RrtConnectParams, stream: u64) -> Self {
        let mut rrt = Self {
            params,
            stream,
            rng: SampleRng::new(params.seed, stream),
            trees: Default::default(),
        };
        rrt.rng = rrt.fresh_rng();
        rrt
    }

    /// Moves the random stream to stream `stream + epoch · MAX_PARALLEL_WORKERS` of the
    /// seed, a place that depends on nothing but the seed, the stream and `epoch`: after a race,
    /// how far each worker got depends on the thread schedule, and the next solve must not.
    pub(crate) fn reposition(&mut self, epoch: u64) {
        self.rng = SampleRng::new(
            self.params.seed,
            self.stream
                .wrapping_add(epoch.wrapping_mul(defaults::MAX_PARALLEL_WORKERS as u64)),
        );
    }

    fn fresh_rng(&self) -> SampleRng {
        SampleRng::new(self.params.seed, self.stream)
    }

    /// The settings.
    pub fn params(&self) -> &RrtConnectParams {
        &self.params
    }

    /// Sets the seed and rewinds the random stream.
    pub fn set_seed(&mut self, seed: u64) {
        self.params.seed = seed;
        self.rng = self.fresh_rng();
    }

    /// The range a solve of this problem uses.
    ///
    /// # Errors
    /// [`PlanError::InvalidParameter`] for a given range that is not finite and > 0, or below
    /// [`defaults::MIN_RANGE_AS_EXTENT_FRACTION`] of the space's maximum extent.
    pub fn range_for<S, V, C, M>(&self, problem: &Problem<S, V, C, M>) -> Result<f64>
    where
        S: StateSpace,
        V: ValidityChecker,
        C: Constraint,
        M: MotionValidator<S>,
    {
        let space = problem.space();
        match self.params.range {
            Some(r) if r.is_finite() && r > 0.0 => {
                if r < defaults::MIN_RANGE_AS_EXTENT_FRACTION * space.maximum_extent() {
                    return Err(PlanError::InvalidParameter {
                        name: "range",
                        value: r,
                        reason: "must be at least 1e-6 of the space's extent (one CONNECT \
                                 takes up to extent / range steps)",
                    });
                }
                Ok(r)
            }
            Some(r) => Err(PlanError::InvalidParameter {
                name: "range",
                value: r,
                reason: "must be finite and > 0",
            }),
            None => Ok(problem.range_fraction() * space.maximum_extent()),
        }
    }
}

impl<N: NearestNeighbors> Default for RrtConnect<N> {
    fn default() -> Self {
        Self::with_nn(RrtConnectParams::default())
    }
}

/// Dynamic-domain radii of one solve, from its range (VAMP's 4 and 1 rad beside its 2 rad
/// range): an EXTEND that fails from a state gives it `initial`, each later failure shrinks it
/// by [`defaults::DYNAMIC_DOMAIN_ALPHA`] down to `min`, each success widens it by as much.
#[derive(Debug, Clone, Copy)]
struct Domain {
    initial: f64,
    min: f64,
}

impl Domain {
    fn for_range(range: f64) -> Self {
        Self {
            initial: defaults::DYNAMIC_DOMAIN_RADIUS_IN_RANGES * range,
            min: defaults::DYNAMIC_DOMAIN_MIN_RADIUS_IN_RANGES * range,
        }
    }

    fn update(&self, radius: &mut f64, extended: bool) {
        let alpha = defaults::DYNAMIC_DOMAIN_ALPHA;
        if extended {
            if radius.is_finite() {
                *radius *= 1.0 + alpha;
            }
        } else if radius.is_infinite() {
            *radius = self.initial;
        } else {
            *radius = (*radius * (1.0 - alpha)).max(self.min);
        }
    }
}

/// One EXTEND step of `tree` toward `target`. `forward`: the tree grows from the start (motions
/// are checked tree → new), else from the goal (new → tree). `target_is_state`: the target is a
/// state of the other tree, already valid and on the constraint, so it is not projected. Every
/// state check counts on `watch`; once it fires the step is TRAPPED. With a `domain`, a target
/// outside its nearest state's domain is TRAPPED unchecked, and the step's outcome updates that
/// domain.
#[allow(clippy::too_many_arguments)]
#[inline]
fn grow<N, S, V, C, M, T>(
    tree: &mut Tree<N>,
    problem: &Problem<S, V, C, M>,
    range: f64,
    domain: Option<Domain>,
    lazy: bool,
    forward: bool,
    target: &[f64],
    target_is_state: bool,
    new: &mut [f64],
    scratch: &mut [f64],
    stats: &mut CheckStats,
    scanned: &mut u64,
    watch: &Watch<'_, T>,
) -> Grow
where
    N: NearestNeighbors,
    S: StateSpace,
    V: ValidityChecker,
    C: Constraint,
    M: MotionValidator<S>,
    T: Termination + ?Sized,
{
    let space = problem.space();
    let (near_id, dist2) = tree.nn.nearest_with_distance(space, &tree.data, target);
    *scanned = scanned.saturating_add(tree.nn.last_query_cost(tree.len(), space.dimension()));
    if domain.is_some() {
        let radius = tree.radius[near_id];
        if dist2 > radius * radius {
            return Grow::Trapped;
        }
    }
    let outcome = 'step: {
        let d = space.dimension();
        let near = &tree.data[near_id * d..(near_id + 1) * d];
        let mut reach = true;
        if dist2 > range * range {
            space.interpolate(near, target, range / dist2.sqrt(), new);
            reach = false;
            // A step that rounding swallowed (coordinates too large for the range to move them)
            // makes no progress: a CONNECT would add the same state forever.
            if C::IS_UNCONSTRAINED
                && new
                    .iter()
                    .zip(near)
                    .all(|(a, b)| a.to_bits() == b.to_bits())
            {
                break 'step Grow::Trapped;
            }
        } else {
            new.copy_from_slice(target);
        }
        if !(C::IS_UNCONSTRAINED || target_is_state && reach) {
            if !problem.constraint().apply(near, new) || !space.satisfies_bounds(new) {
                break 'step Grow::Trapped;
            }
            if space.distance(near, new) < defaults::MIN_PROGRESS_FRACTION * range {
                break 'step Grow::Trapped;
            }
            // A projected state is not the target any more.
            reach = reach
                && new
                    .iter()
                    .zip(target)
                    .all(|(a, b)| a.to_bits() == b.to_bits());
        }
        let pending = if lazy {
            let (a, b) = if forward {
                (near, &*new)
            } else {
                (&*new, near)
            };
            match problem.first_pass_watched(a, b, !forward, scratch, stats, watch) {
                FirstPass::Invalid => break 'step Grow::Trapped,
                FirstPass::Valid => false,
                FirstPass::Pending => true,
            }
        } else {
            let valid = if forward {
                problem.check_motion_watched(near, new, scratch, stats, watch)
            } else {
                problem.check_motion_to_valid_watched(new, near, scratch, stats, watch)
            };
            if !valid {
                break 'step Grow::Trapped;
            }
            false
        };
        tree.add(space, new, near_id as u32, pending);
        if reach { Grow::Reached } else { Grow::Advanced }
    };
    if let Some(domain) = domain {
        domain.update(&mut tree.radius[near_id], outcome != Grow::Trapped);
    }
    outcome
}

/// One solve in progress: what [`RrtConnect`] must remember to pause a search and resume it
/// (the parallel planner runs a first stretch on one thread and spreads out only if needed).
#[derive(Debug)]
pub(crate) struct Search {
    started: Instant,
    range: f64,
    domain: Option<Domain>,
    iterations: u64,
    start_turn: bool,
    joined: Option<(usize, usize)>,
    /// The termination rule stopped a check inside an iteration.
    interrupted: bool,
    /// The goal is within one step of the start and the direct motion is still to be tried.
    direct: bool,
    /// Edges are still checked lazily: [`RrtConnectParams::lazy_edges`], until the first path
    /// between the trees that fails its check.
    lazy: bool,
    w: Work,
}

impl Search {
    /// Completed iterations.
    pub(crate) fn iterations(&self) -> u64 {
        self.iterations
    }

    /// The work done so far, on the deterministic race's clock ([`work`]).
    pub(crate) fn work(&self) -> u64 {
        work(self.iterations, &self.w)
    }

    /// Whether the trees have been joined.
    pub(crate) fn is_solved(&self) -> bool {
        self.joined.is_some()
    }

    /// Whether the termination rule stopped the search inside an iteration.
    pub(crate) fn was_interrupted(&self) -> bool {
        self.interrupted
    }

    /// Leaves the direct start → goal motion untried: a parallel worker other than the first,
    /// whose try would repeat the first worker's check exactly.
    pub(crate) fn skip_direct(&mut self) {
        self.direct = false;
    }
}

impl<N: NearestNeighbors> RrtConnect<N> {
    /// Starts new trees at the problem's start and goal; if they are the same state, the search
    /// is solved already (the path is the start alone: no detour). If the goal is within one
    /// step (`range`) of the start, the first iteration tries the direct motion (see
    /// [`advance`](Self::advance)).
    pub(crate) fn begin<S, V, C, M>(
        &mut self,
        problem: &Problem<S, V, C, M>,
        started: Instant,
    ) -> Result<Search>
    where
        S: StateSpace,
        V: ValidityChecker,
        C: Constraint,
        M: MotionValidator<S>,
    {
        let space = problem.space();
        let d = space.dimension();
        let range = self.range_for(problem)?;
        let [ts, tg] = &mut self.trees;
        ts.reset();
        tg.reset();
        ts.add(space, problem.start(), ROOT, false);
        tg.add(space, problem.goal(), ROOT, false);
        // Bit for bit, as `Path::check` compares ends: a start of -0.0 and a goal of 0.0 are
        // equal numbers but different states, joined by a (zero-length) motion.
        let same = problem.start().len() == problem.goal().len()
            && problem
                .start()
                .iter()
                .zip(problem.goal())
                .all(|(a, b)| a.to_bits() == b.to_bits());
        Ok(Search {
            started,
            range,
            domain: self.params.dynamic_domain.then(|| Domain::for_range(range)),
            iterations: 0,
            start_turn: true,
            joined: same.then_some((0, 0)),
            interrupted: false,
            direct: !same && space.distance(problem.start(), problem.goal()) <= range,
            lazy: self.params.lazy_edges,
            w: Work {
                sample: vec![0.0; d],
                target: vec![0.0; d],
                new: vec![0.0; d],
                scratch: vec![0.0; d],
                stats: CheckStats::default(),
                scanned: 0,
            },
        })
    }

    /// Iterates until the trees join or `stop` says so (between iterations, or inside one through
    /// a [`Watch`]); returns whether they joined.
    ///
    /// When the goal is within one step of the start, the first iteration is a CONNECT of the
    /// start tree to the goal instead of a random sample: the splicer re-plans many short
    /// segments whose ends are often in plain sight of each other, and a valid direct motion
    /// then gives exactly `[start, goal]` after one iteration, where a random first sample would
    /// add a detour of up to two steps. It costs one motion check of at most one step (what an
    /// EXTEND costs) and only on problems whose ends are that close; it stays outside the loop.
    pub(crate) fn advance<S, V, C, M, T>(
        &mut self,
        problem: &Problem<S, V, C, M>,
        search: &mut Search,
        stop: &T,
    ) -> bool
    where
        S: StateSpace,
        V: ValidityChecker,
        C: Constraint,
        M: MotionValidator<S>,
        T: Termination + ?Sized,
    {
        self.advance_until(problem, search, stop, &mut |_, _| false)
    }

    /// [`advance`](Self::advance), also stopping between iterations once `past(iterations,
    /// work)` says so (`work`: [`Search::work`] so far), asked every [`PAST_STRIDE`] iterations.
    /// The deterministic race stops a worker once its clock of work reaches the best
    /// connection, and worker 0's solo stretch ends at an iteration count. Asking inside the
    /// loop replaced a call of `advance` per iteration, which on problems whose iterations cost
    /// 40–60 ns (the dynamic domain rejecting most samples) was 10 % of a race's instructions.
    ///
    /// `past` is a trait object so that one worker, the solo stretch and the race all run one
    /// compiled copy of the search loop: with the stretch's limit in the termination type
    /// instead (`Either<T, IterationLimit>`, a copy of its own), the race took 1.07–1.10× one
    /// worker's time on the 3-D narrow problems, whose 5-µs solves never leave the stretch,
    /// and 0.99–1.01× with one worker running that same copy (`race_stats 20 6`, each seed's
    /// fastest solve).
    pub(crate) fn advance_until<S, V, C, M, T>(
        &mut self,
        problem: &Problem<S, V, C, M>,
        search: &mut Search,
        stop: &T,
        past: &mut dyn FnMut(u64, u64) -> bool,
    ) -> bool
    where
        S: StateSpace,
        V: ValidityChecker,
        C: Constraint,
        M: MotionValidator<S>,
        T: Termination + ?Sized,
    {
        let space = problem.space();
        let d = space.dimension();
        let Search {
            started,
            range,
            domain,
            iterations,
            start_turn,
            joined,
            interrupted,
            direct,
            lazy,
            w,
        } = search;
        let [ts, tg] = &mut self.trees;
        // Only a started iteration uses the try up: a zero-iteration solo stretch leaves it.
        if *direct
            && joined.is_none()
            && !stop.should_stop(*started, *iterations)
            && !past(*iterations, work(*iterations, w))
        {
            *direct = false;
            let watch = Watch::new(stop, *started, *iterations);
            *iterations += 1;
            // The goal is valid and on the constraint already: only the motion is checked, in
            // the start tree's direction, as CONNECT checks a reached state of the other tree.
            let (start, goal) = (problem.start(), problem.goal());
            if problem.check_motion_watched(start, goal, &mut w.scratch, &mut w.stats, &watch) {
                *joined = Some((ts.add(space, goal, 0, false), 0));
            }
            *interrupted = watch.fired();
        }
        // `past` is asked every `PAST_STRIDE` iterations only (see there).
        let mut ask_at = *iterations;
        let mut past_now = |iterations: u64, w: &Work| {
            if iterations < ask_at {
                return false;
            }
            ask_at = iterations.saturating_add(PAST_STRIDE);
            past(iterations, work(iterations, w))
        };
        while joined.is_none()
            && !*interrupted
            && !stop.should_stop(*started, *iterations)
            && !past_now(*iterations, w)
        {
            let watch = Watch::new(stop, *started, *iterations);
            *iterations += 1;
            let (tree, other) = if *start_turn {
                (&mut *ts, &mut *tg)
            } else {
                (&mut *tg, &mut *ts)
            };
            space.sample_uniform(&mut self.rng, &mut w.sample);
            let gs = grow(
                tree,
                problem,
                *range,
                *domain,
                *lazy,
                *start_turn,
                &w.sample,
                false,
                &mut w.new,
                &mut w.scratch,
                &mut w.stats,
                &mut w.scanned,
                &watch,
            );
            if gs != Grow::Trapped {
                let added = tree.len() - 1;
                w.target.copy_from_slice(tree.state(added, d));
                let mut gc = Grow::Advanced;
                while gc == Grow::Advanced {
                    gc = grow(
                        other,
                        problem,
                        *range,
                        None,
                        *lazy,
                        !*start_turn,
                        &w.target,
                        true,
                        &mut w.new,
                        &mut w.scratch,
                        &mut w.stats,
                        &mut w.scanned,
                        &watch,
                    );
                }
                if gc == Grow::Reached {
                    let other_last = other.len() - 1;
                    let (s_id, g_id) = if *start_turn {
                        (added, other_last)
                    } else {
                        (other_last, added)
                    };
                    // Edges a lazy stretch left pending stay so after it ends.
                    if finish_chain(
                        ts,
                        problem,
                        true,
                        s_id,
                        &mut w.scratch,
                        &mut w.stats,
                        &watch,
                    ) && finish_chain(
                        tg,
                        problem,
                        false,
                        g_id,
                        &mut w.scratch,
                        &mut w.stats,
                        &watch,
                    ) {
                        *joined = Some((s_id, g_id));
                        break;
                    }
                    // The first pass misses obstacles here (thin ones, between its states), and
                    // each miss costs a CONNECT and a cut subtree: check whole edges from now on.
                    *lazy = false;
                }
            }
            *interrupted = watch.fired();
            *start_turn = next_turn(
                *start_turn,
                ts.len(),
                tg.len(),
                self.params.strict_alternation,
            );
        }
        joined.is_some()
    }

    /// The path of a search: start to goal if the trees joined, else to the start-tree state
    /// closest to the goal.
    pub(crate) fn finish<S, V, C, M>(
        &self,
        problem: &Problem<S, V, C, M>,
        search: &Search,
    ) -> Solution
    where
        S: StateSpace,
        V: ValidityChecker,
        C: Constraint,
        M: MotionValidator<S>,
    {
        let space = problem.space();
        let d = space.dimension();
        let [ts, tg] = &self.trees;
        let mut path = Path::new(d);
        let mut best = (0usize, 0.0);
        let status = match search.joined {
            Some((s_id, g_id)) => {
                chain(ts, s_id, d, &mut path);
                path.reverse();
                // The goal-tree state g_id equals the start-tree state s_id: skip it.
                let mut id = tg.parent[g_id];
                while id != ROOT {
                    path.push(tg.state(id as usize, d));
                    id = tg.parent[id as usize];
                }
                Status::Exact
            }
            None => {
                // The start-tree state closest to the goal (one scan, after the search).
                best = ts
                    .data
                    .chunks_exact(d)
                    .map(|s| space.distance(s, problem.goal()))
                    .enumerate()
                    .fold(
                        (0, f64::INFINITY),
                        |b, (i, x)| if x < b.1 { (i, x) } else { b },
                    );
                // Lazy edges: the path ends before its first motion not checked whole.
                let reached = checked_prefix_end(ts, best.0);
                if reached != best.0 {
                    best = (
                        reached,
                        space.distance(ts.state(reached, d), problem.goal()),
                    );
                }
                chain(ts, best.0, d, &mut path);
                path.reverse();
                Status::Approximate
            }
        };
        let stats = PlanStats {
            iterations: search.iterations,
            start_tree_size: ts.len(),
            goal_tree_size: tg.len(),
            checks: search.w.stats,
            goal_distance: best.1,
            time: search.started.elapsed(),
        };
        Solution {
            status,
            path,
            stats,
        }
    }
}

impl<N: NearestNeighbors> Replanner for RrtConnect<N> {
    /// [`Planner::solve`] with `stop` by reference; the `Sync` and `Send` bounds are the
    /// trait's, not needed here.
    fn replan<S, V, C, M, T>(&mut self, problem: &Problem<S, V, C, M>, stop: &T) -> Result<Solution>
    where
        S: StateSpace + Sync,
        V: ValidityChecker + Sync,
        C: Constraint + Sync,
        M: MotionValidator<S> + Sync,
        T: Termination + Clone + Send,
    {
        self.solve(problem, stop)
    }

    fn set_seed(&mut self, seed: u64) {
        RrtConnect::set_seed(self, seed);
    }
}

impl<N: NearestNeighbors> Planner for RrtConnect<N> {
    fn solve<S, V, C, M, T>(&mut self, problem: &Problem<S, V, C, M>, stop: T) -> Result<Solution>
    where
        S: StateSpace,
        V: ValidityChecker,
        C: Constraint,
        M: MotionValidator<S>,
        T: Termination,
    {
        let mut search = self.begin(problem, Instant::now())?;
        self.advance(problem, &mut search, &stop);
        Ok(self.finish(problem, &search))
    }

    fn clear(&mut self) {
        self.rng = self.fresh_rng();
        self.trees = Default::default();
    }
}

/// How many iterations [`RrtConnect::advance_until`] makes between two questions to `past`. The
/// deterministic race asks whether a worker's clock has reached the best connection: asked
/// between every two iterations, the question (three atomic loads then) was 4.7 % of worker 0's
/// instructions on the 7-D narrow problems (callgrind, seeds 1–5), and worker 0 ran about that
/// much slower than one worker on the seeds it won; one load every 8 iterations is 0.8 %. A
/// worker past the best connection can no longer win (a connection it makes later has a later
/// clock), so the few more iterations it makes change no winner; they delay the race's end by at
/// most as many iterations of one worker.
const PAST_STRIDE: u64 = 8;

/// The deterministic race's clock after `iterations` with this work: iterations, plus
/// [`defaults::RACE_CLOCK_CHECK_WEIGHT`] per state check, plus one per
/// [`defaults::RACE_CLOCK_SCAN_COORDINATES`] coordinates the nearest-neighbour queries compared.
#[inline]
fn work(iterations: u64, w: &Work) -> u64 {
    iterations
        .saturating_add(
            w.stats
                .state_checks
                .saturating_mul(defaults::RACE_CLOCK_CHECK_WEIGHT),
        )
        .saturating_add(w.scanned / defaults::RACE_CLOCK_SCAN_COORDINATES)
}

/// Whether the start tree grows in the next iteration, after one that grew the start tree
/// (`start_turn`) or the goal tree: the other one, unless balancing and the tree just grown has
/// fewer than half the other's states (VAMP's rule: swap while `|a − b| / a < 1`).
fn next_turn(start_turn: bool, start_len: usize, goal_len: usize, strict: bool) -> bool {
    let (grown, other) = if start_turn {
        (start_len, goal_len)
    } else {
        (goal_len, start_len)
    };
    if !strict && other >= 2 * grown {
        start_turn
    } else {
        !start_turn
    }
}

/// Checks the pending motions on the way from state `id` up to the root of `tree` (lazy edges),
/// in the direction the tree checked them (`forward`: parent → child, as the start tree does).
/// Returns whether all are valid; the first found invalid is cut from the tree with the states
/// below it, unless the watch fired (an interrupted check proves nothing, and the search stops).
#[allow(clippy::too_many_arguments)]
fn finish_chain<N, S, V, C, M, T>(
    tree: &mut Tree<N>,
    problem: &Problem<S, V, C, M>,
    forward: bool,
    id: usize,
    scratch: &mut [f64],
    stats: &mut CheckStats,
    watch: &Watch<'_, T>,
) -> bool
where
    N: NearestNeighbors,
    S: StateSpace,
    V: ValidityChecker,
    C: Constraint,
    M: MotionValidator<S>,
    T: Termination + ?Sized,
{
    let space = problem.space();
    let d = space.dimension();
    let mut id = id as u32;
    while id != ROOT {
        let child = id as usize;
        let parent = tree.parent[child];
        if tree.pending[child] {
            let (c, p) = (tree.state(child, d), tree.state(parent as usize, d));
            let (a, b) = if forward { (p, c) } else { (c, p) };
            if !problem.finish_motion_watched(a, b, scratch, stats, watch) {
                if !watch.fired() {
                    tree.prune(space, child);
                }
                return false;
            }
            tree.pending[child] = false;
        }
        id = parent;
    }
    true
}

/// The last state on the start tree's path from its root to state `id` before its first
/// pending motion (lazy edges): every motion up to it is checked whole. The rest is not checked
/// here: a solve that ran out of time has no time for it (at a resolution of 1e-9 one motion
/// holds a billion states).
fn checked_prefix_end<N>(tree: &Tree<N>, id: usize) -> usize {
    let mut end = id;
    let mut id = id as u32;
    while id != ROOT {
        if tree.pending[id as usize] {
            end = tree.parent[id as usize] as usize;
        }
        id = tree.parent[id as usize];
    }
    end
}

/// Appends the states from `id` up to the root of `tree` to `path`.
fn chain<N>(tree: &Tree<N>, id: usize, d: usize, path: &mut Path) {
    let mut id = id as u32;
    while id != ROOT {
        path.push(&tree.data[id as usize * d..(id as usize + 1) * d]);
        id = tree.parent[id as usize];
    }
}

#[cfg(test)]
mod tests {
    use super::{Domain, ROOT, RrtConnect, RrtConnectParams, Tree, next_turn};
    use crate::defaults::DYNAMIC_DOMAIN_ALPHA as ALPHA;
    use crate::nn::{KdTree, NearestNeighbors, SoaScan};
    use crate::{
        IterationLimit, PlanError, Problem, RakeMotionValidator, RealVectorSpace, StateSpace,
        Status, defaults,
    };
    use std::time::Instant;

    #[test]
    #[allow(clippy::float_cmp, reason = "one product, repeated exactly")]
    fn the_range_is_the_planners_if_set_else_the_problems_fraction_of_the_extent() {
        let space = RealVectorSpace::new(vec![0.0; 2], vec![3.0, 4.0]).unwrap();
        let extent = space.maximum_extent();
        let free = |_: &[f64]| true;
        let p = Problem::new(space, free, vec![0.0; 2], vec![1.0; 2]).unwrap();
        let planner = |range| {
            RrtConnect::new(RrtConnectParams {
                range,
                ..Default::default()
            })
        };
        assert_eq!(p.range_fraction(), defaults::RANGE_AS_EXTENT_FRACTION);
        assert_eq!(
            planner(None).range_for(&p).unwrap(),
            defaults::RANGE_AS_EXTENT_FRACTION * extent
        );
        let p = p.with_range_fraction(0.125).unwrap();
        assert_eq!(planner(None).range_for(&p).unwrap(), 0.125 * extent);
        assert_eq!(planner(Some(0.3)).range_for(&p).unwrap(), 0.3);
        for bad in [0.0, -0.1, 1.5, 1e-9, f64::NAN, f64::INFINITY] {
            let Err(e) = p.clone().with_range_fraction(bad) else {
                panic!("{bad} accepted as a range fraction");
            };
            assert!(
                matches!(
                    e,
                    PlanError::InvalidParameter {
                        name: "range_fraction",
                        ..
                    }
                ),
                "{bad}"
            );
        }
    }

    fn pruned<N: NearestNeighbors + Default>() {
        let space = RealVectorSpace::new(vec![0.0; 2], vec![10.0; 2]).unwrap();
        let mut tree = Tree::<N>::default();
        // 0 ← 1 ← 2 ← 4, 0 ← 3 ← 5; state i at (i, i).
        for (i, parent) in [ROOT, 0, 1, 0, 2, 3].into_iter().enumerate() {
            tree.add(&space, &[i as f64; 2], parent, i % 2 == 1);
        }
        tree.prune(&space, 1);
        assert_eq!(tree.data, vec![0.0, 0.0, 3.0, 3.0, 5.0, 5.0]);
        assert_eq!(tree.parent, vec![ROOT, 0, 1]);
        assert_eq!(tree.pending, vec![false, true, true]);
        assert_eq!(tree.radius.len(), 3);
        // The nearest-neighbour structure holds the new ids.
        assert_eq!(tree.nn.nearest(&space, &tree.data, &[4.9, 4.9]), 2);
        assert_eq!(tree.nn.nearest(&space, &tree.data, &[1.1, 1.1]), 0);
    }

    #[test]
    fn a_cut_removes_the_subtree_and_renumbers_the_rest_in_order() {
        pruned::<SoaScan>();
        pruned::<KdTree>();
    }

    /// A wall 0.01 thick across x = 0.5 with a gap: the rake's first pass over an edge (8
    /// states about 0.03 apart on a full step) often steps over it, so lazy solves cut edges.
    fn thin_wall() -> impl Fn(&[f64]) -> bool {
        |q: &[f64]| !(0.495..=0.505).contains(&q[0]) || (0.45..=0.55).contains(&q[1])
    }

    #[test]
    fn lazy_solves_cut_the_edges_that_cross_a_thin_wall_and_return_valid_paths() {
        let space = RealVectorSpace::new(vec![0.0; 2], vec![1.0; 2]).unwrap();
        let problem = Problem::new(space, thin_wall(), vec![0.1, 0.1], vec![0.9, 0.9])
            .unwrap()
            .with_motion_validator(RakeMotionValidator::with_max_step(0.004).unwrap());
        let mut cut = 0;
        for seed in 0..40 {
            let params = RrtConnectParams {
                seed,
                ..Default::default()
            };
            assert!(params.lazy_edges, "lazy by default");
            let mut rrt = RrtConnect::new(params);
            let mut search = rrt.begin(&problem, Instant::now()).unwrap();
            rrt.advance(&problem, &mut search, &IterationLimit(100_000));
            cut += usize::from(!search.lazy);
            let sol = rrt.finish(&problem, &search);
            assert_eq!(sol.status, Status::Exact, "seed {seed}");
            assert_eq!(sol.path.check(&problem), Ok(()), "seed {seed}");
        }
        assert!(
            cut >= 5,
            "only {cut} of 40 solves cut an edge: the test misses its point"
        );
    }

    #[test]
    fn an_approximate_lazy_path_ends_before_its_first_edge_not_checked_whole() {
        let space = RealVectorSpace::new(vec![0.0; 2], vec![1.0; 2]).unwrap();
        // A thin wall with no gap, and the goal walled in: the trees never join, so no path
        // between them checks the start tree's lazy edges, some of which cross the wall.
        let wall = |q: &[f64]| {
            let ring = (q[0] - 0.9).abs().max((q[1] - 0.5).abs());
            !(0.495..=0.505).contains(&q[0]) && !(0.05..=0.08).contains(&ring)
        };
        let problem = Problem::new(space, wall, vec![0.1, 0.5], vec![0.9, 0.5])
            .unwrap()
            .with_motion_validator(RakeMotionValidator::with_max_step(0.004).unwrap());
        let mut beyond = 0;
        for seed in 0..40 {
            let mut rrt = RrtConnect::new(RrtConnectParams {
                seed,
                ..Default::default()
            });
            let mut search = rrt.begin(&problem, Instant::now()).unwrap();
            rrt.advance(&problem, &mut search, &IterationLimit(300));
            beyond += usize::from(rrt.trees[0].data.chunks_exact(2).any(|q| q[0] > 0.5));
            let sol = rrt.finish(&problem, &search);
            assert_eq!(sol.status, Status::Approximate, "seed {seed}");
            let end = sol.path.state(sol.path.len() - 1);
            assert!(
                end[0] < 0.5,
                "seed {seed}: the path ends at {end:?}, beyond the wall"
            );
            let checked = sol
                .path
                .check_states_and_edges(&problem, problem.motion_validator());
            assert_eq!(checked, Ok(()), "seed {seed}");
        }
        assert!(
            beyond >= 4,
            "only {beyond} of 40 start trees crossed the wall unchecked"
        );
    }

    #[test]
    #[allow(
        clippy::float_cmp,
        reason = "the rule's own arithmetic, repeated exactly"
    )]
    fn a_domain_opens_at_two_ranges_shrinks_to_half_a_range_and_widens_on_success() {
        let domain = Domain::for_range(0.5);
        let mut r = f64::INFINITY;
        domain.update(&mut r, true);
        assert_eq!(
            r,
            f64::INFINITY,
            "a state never trapped keeps the whole space"
        );
        domain.update(&mut r, false);
        assert_eq!(r, 1.0);
        domain.update(&mut r, false);
        assert_eq!(r, 1.0 * (1.0 - ALPHA));
        domain.update(&mut r, true);
        assert_eq!(r, 1.0 * (1.0 - ALPHA) * (1.0 + ALPHA));
        for _ in 0..100_000 {
            domain.update(&mut r, false);
        }
        assert_eq!(r, 0.25, "the radius never falls below half a range");
    }

    #[test]
    fn strict_turns_alternate_and_balanced_ones_feed_the_smaller_tree() {
        for (start, goal) in [(1, 1), (1, 50), (50, 1), (7, 13)] {
            assert!(!next_turn(true, start, goal, true));
            assert!(next_turn(false, start, goal, true));
        }
        // The start tree just grew: it grows again while it has fewer than half the goal
        // tree's states (VAMP: swap while |a − b| / a < 1).
        assert!(next_turn(true, 5, 10, false));
        assert!(!next_turn(true, 5, 9, false));
        assert!(!next_turn(true, 10, 5, false));
        // The goal tree just grew.
        assert!(!next_turn(false, 10, 5, false));
        assert!(next_turn(false, 9, 5, false));
        assert!(next_turn(false, 1, 1, false));
    }
}
