//! OR-parallel RRT-Connect: independent searches race, the first to connect (in iterations) wins.
//!
//! The solve time of RRT-Connect on hard problems has a long tail (on the narrow shared problems
//! the 90th percentile is several times the median), so the fastest of k independent searches
//! is much faster than one: on two cores the median of the narrow shared problems falls by
//! 1.5–1.7× (Carpin and Pagello's "OR parallel" RRT, 2002). Easy problems never pay for threads: the
//! first worker searches alone for [`ParallelParams::solo_iterations`] and only then are the
//! others started.
//!
//! The winner is decided by iteration counts, not by the clock, so the result does not depend on
//! thread timing: the solution is that of the worker that connected after the fewest iterations
//! (ties: the lower worker index), and every worker searches until it connects or has done as
//! many iterations as the best connection so far. The same seed gives the same path, for any
//! thread schedule (but not for a different thread count, which changes the set of workers).

use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

use super::rrt_connect::Search;
use super::{Replanner, RrtConnect, RrtConnectParams, Solution};
use crate::constraint::Constraint;
use crate::defaults;
use crate::error::{PlanError, Result};
use crate::motion::MotionValidator;
use crate::nn::{NearestNeighbors, SoaScan};
use crate::problem::Problem;
use crate::space::StateSpace;
use crate::termination::{Either, IterationLimit, Termination};
use crate::validity::ValidityChecker;

/// Settings of [`ParallelRrtConnect`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParallelParams {
    /// Range and seed, shared by every worker (worker i draws from ChaCha stream i of the seed,
    /// so worker 0 is exactly the single-threaded [`RrtConnect`] with these settings).
    pub rrt: RrtConnectParams,
    /// Workers (threads); 0: one per available core (then the path depends on the machine).
    /// At most [`defaults::MAX_PARALLEL_WORKERS`]: more are capped to that (see
    /// [`ParallelRrtConnect::threads`]).
    pub threads: usize,
    /// Iterations worker 0 makes alone before the others start: problems solved within them
    /// cost no thread start and give exactly the single-threaded planner's path.
    pub solo_iterations: u64,
}

impl Default for ParallelParams {
    fn default() -> Self {
        Self {
            rrt: RrtConnectParams::default(),
            threads: defaults::PARALLEL_WORKERS,
            solo_iterations: defaults::PARALLEL_SOLO_ITERATIONS,
        }
    }
}

/// RRT-Connect on several threads (see the [module documentation](self)).
///
/// Not a [`Planner`](super::Planner): the problem is shared between threads, so its space,
/// checkers and constraint must be `Sync`, and each worker gets its own clone of the
/// termination rule (clones of a [`CancelFlag`](crate::CancelFlag) share the flag; a
/// [`TimeLimit`](crate::TimeLimit) counts from the common start). Both planners are
/// [`Replanner`]s, whose bounds are these.
///
/// # Examples
/// ```
/// use splice_rrt::{ParallelParams, ParallelRrtConnect, Problem, RealVectorSpace, RrtConnectParams, IterationLimit};
/// let space = RealVectorSpace::new(vec![-1.0, -1.0], vec![1.0, 1.0]).unwrap();
/// let free = |q: &[f64]| q[0] * q[0] + q[1] * q[1] > 0.25;
/// let problem = Problem::new(space, free, vec![-0.9, -0.9], vec![0.9, 0.9]).unwrap();
/// let params = ParallelParams { rrt: RrtConnectParams { seed: 7, ..Default::default() }, threads: 2, ..Default::default() };
/// let first = ParallelRrtConnect::new(params).solve(&problem, IterationLimit(10_000)).unwrap();
/// let again = ParallelRrtConnect::new(params).solve(&problem, IterationLimit(10_000)).unwrap();
/// assert!(first.is_exact());
/// assert_eq!(first.path, again.path);
/// ```
#[derive(Debug, Clone)]
pub struct ParallelRrtConnect<N = SoaScan> {
    params: ParallelParams,
    workers: Vec<Slot<RrtConnect<N>>>,
    /// Races run since the seed was set: after race r every worker's stream is moved to a
    /// place that depends on r only (see [`solve`](Self::solve)).
    races: u64,
}

impl ParallelRrtConnect<SoaScan> {
    /// A planner with the given settings and the default nearest-neighbour structure.
    pub fn new(params: ParallelParams) -> Self {
        Self::with_nn(params)
    }
}

impl<N: NearestNeighbors + Send> ParallelRrtConnect<N> {
    /// A planner with the given settings and nearest-neighbour structure `N`.
    pub fn with_nn(params: ParallelParams) -> Self {
        let threads = match params.threads {
            0 => std::thread::available_parallelism().map_or(1, usize::from),
            t => t,
        }
        .min(defaults::MAX_PARALLEL_WORKERS);
        let workers = (0..threads as u64)
            .map(|i| Slot(RrtConnect::with_stream(params.rrt, i)))
            .collect();
        Self {
            params,
            workers,
            races: 0,
        }
    }

    /// The settings.
    pub fn params(&self) -> &ParallelParams {
        &self.params
    }

    /// Number of workers: `params.threads` (or the core count for 0), capped to
    /// [`defaults::MAX_PARALLEL_WORKERS`].
    pub fn threads(&self) -> usize {
        self.workers.len()
    }

    /// Sets the seed of every worker and rewinds their random streams.
    pub fn set_seed(&mut self, seed: u64) {
        self.params.rrt.seed = seed;
        self.races = 0;
        self.workers.iter_mut().for_each(|w| w.0.set_seed(seed));
    }

    /// Forgets all trees and rewinds every worker's random stream.
    pub fn clear(&mut self) {
        use super::Planner;
        self.races = 0;
        self.workers.iter_mut().for_each(|w| w.0.clear());
    }

    /// Plans from the problem's start to its goal until a worker connects or `stop` says so.
    /// The returned statistics are the winning worker's (its iterations include the solo
    /// stretch); `time` is the wall-clock time of the whole solve.
    ///
    /// Like [`RrtConnect`], a solve continues the random streams, so a sequence of solves after
    /// one seed repeats exactly (the splicer's many segments). A solve decided by worker 0
    /// alone leaves the streams as the single-threaded planner would; a race leaves each
    /// worker wherever the schedule stopped it, so after a race every worker moves to a fresh
    /// ChaCha stream numbered by the race count (disjoint from the workers' first streams).
    ///
    /// # Errors
    /// [`PlanError::InvalidParameter`] for a range that is not finite and > 0. Running out of
    /// budget is a result: the approximate solution of the worker that came closest to the goal.
    pub fn solve<S, V, C, M, T>(
        &mut self,
        problem: &Problem<S, V, C, M>,
        stop: T,
    ) -> Result<Solution>
    where
        S: StateSpace + Sync,
        V: ValidityChecker + Sync,
        C: Constraint + Sync,
        M: MotionValidator<S> + Sync,
        T: Termination + Clone + Send,
    {
        let started = Instant::now();
        let (Slot(first), others) =
            self.workers
                .split_first_mut()
                .ok_or(PlanError::InvalidParameter {
                    name: "threads",
                    value: 0.0,
                    reason: "at least one worker is needed",
                })?;
        let mut lead = first.begin(problem, started)?;
        if others.is_empty() {
            first.advance(problem, &mut lead, &stop);
            return Ok(first.finish(problem, &lead));
        }
        let solo = Either(stop.clone(), IterationLimit(self.params.solo_iterations));
        if first.advance(problem, &mut lead, &solo)
            || lead.was_interrupted()
            || stop.should_stop(started, lead.iterations())
        {
            return Ok(first.finish(problem, &lead));
        }

        let best = Best(AtomicU64::new(u64::MAX));
        let race = |rrt: &mut RrtConnect<N>, search: &mut Search, stop: T| {
            let rule = Either(Race(&best.0), stop);
            if rrt.advance(problem, search, &rule) {
                best.0.fetch_min(search.iterations(), Ordering::Relaxed);
            }
        };
        let mut searches: Vec<Slot<Search>> = Vec::with_capacity(others.len());
        for rrt in others.iter_mut() {
            let mut search = rrt.0.begin(problem, started)?;
            // Worker 0 tries (or has tried) the direct motion; the same check again is no race.
            search.skip_direct();
            searches.push(Slot(search));
        }
        let race = &race;
        std::thread::scope(|scope| {
            for (rrt, search) in others.iter_mut().zip(searches.iter_mut()) {
                let stop = stop.clone();
                scope.spawn(move || race(&mut rrt.0, &mut search.0, stop));
            }
            race(first, &mut lead, stop.clone());
        });

        let mut results: Vec<(&RrtConnect<N>, &Search)> = vec![(&*first, &lead)];
        results.extend(
            others
                .iter()
                .map(|w| &w.0)
                .zip(searches.iter().map(|s| &s.0)),
        );
        // Winner: fewest iterations to connect; if none connected, closest to the goal.
        let winner = results
            .iter()
            .filter(|(_, s)| s.is_solved())
            .min_by_key(|(_, s)| s.iterations());
        let mut solution = match winner {
            Some((rrt, search)) => rrt.finish(problem, search),
            None => results
                .iter()
                .map(|(rrt, search)| rrt.finish(problem, search))
                .min_by(|a, b| a.stats.goal_distance.total_cmp(&b.stats.goal_distance))
                .unwrap_or_else(|| first.finish(problem, &lead)),
        };
        solution.stats.time = started.elapsed();
        self.races += 1;
        let races = self.races;
        self.workers.iter_mut().for_each(|w| w.0.reposition(races));
        Ok(solution)
    }
}

impl<N: NearestNeighbors + Send> Replanner for ParallelRrtConnect<N> {
    /// [`solve`](ParallelRrtConnect::solve) with `stop` by reference (cloned per worker).
    fn replan<S, V, C, M, T>(&mut self, problem: &Problem<S, V, C, M>, stop: &T) -> Result<Solution>
    where
        S: StateSpace + Sync,
        V: ValidityChecker + Sync,
        C: Constraint + Sync,
        M: MotionValidator<S> + Sync,
        T: Termination + Clone + Send,
    {
        self.solve(problem, stop.clone())
    }

    fn set_seed(&mut self, seed: u64) {
        ParallelRrtConnect::set_seed(self, seed);
    }
}

/// A worker's state on cache lines of its own: each is written on every iteration by its own
/// thread only, and sharing a line with a neighbour would bounce it between cores.
#[repr(align(128))]
#[derive(Debug, Clone)]
struct Slot<T>(T);

/// The best connection so far, read by every worker on every iteration: alone on its cache
/// lines, so that the writes of whatever shares its stack neighbourhood (the first worker's
/// counters) do not bounce the line between cores.
#[repr(align(128))]
struct Best(AtomicU64);

/// Stops a worker once it has made as many iterations as the best connection so far: it can
/// no longer win.
/// Asked inside iterations too (a [`Watch`](crate::termination::Watch) passes the completed
/// count): a worker interrupted in iteration k + 1 with k ≥ best would have needed more
/// iterations than the best, so interrupting it changes no winner.
#[derive(Debug, Clone, Copy)]
struct Race<'a>(&'a AtomicU64);

impl Termination for Race<'_> {
    #[inline]
    fn should_stop(&self, _started: Instant, iterations: u64) -> bool {
        iterations >= self.0.load(Ordering::Relaxed)
    }
}
