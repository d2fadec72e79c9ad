//! OR-parallel RRT-Connect: independent searches race on a pool of parked threads.
//!
//! The solve time of RRT-Connect on hard problems has a long tail (on the narrow shared problems
//! the 90th percentile is several times the median), so the fastest of k independent searches
//! is much faster than one (Carpin and Pagello's "OR parallel" RRT, 2002). Easy problems must not
//! pay for the race: worker 0 searches alone on the caller's thread first, and the others join
//! only if that did not solve the problem.
//!
//! Two rules decide the winner ([`Race`]):
//! - [`Race::FirstToConnect`] ([`Race::first_to_connect`]): worker 0 searches alone for a *time*
//!   ([`defaults::PARALLEL_SOLO_TIME`]), so the stretch fits any iteration cost (tens of
//!   nanoseconds in C-space, microseconds for a robot arm); then the helpers join and the first
//!   worker to connect wins and stops the others. A race never waits for a slow worker to catch
//!   up, so on a shared, loaded machine it is not slower than one worker beyond noise. Which
//!   worker wins depends on the schedule; *given the winner*, the path is determined by the
//!   seed (it is worker i's own search of stream i, which nothing else touches). Deterministic
//!   whatever the schedule: one worker (exactly [`RrtConnect`]), and every solve that worker 0
//!   finishes within its solo stretch (exactly [`RrtConnect`]'s path; whether it finishes
//!   within the stretch is a matter of time).
//! - [`Race::FewestIterations`] (the default): the winner is the worker that connected earliest
//!   on the race's clock (ties: the lower index), and every worker searches until it connects or
//!   its clock reaches the best connection so far. The clock counts work (iterations, plus
//!   [`defaults::RACE_CLOCK_CHECK_WEIGHT`] per state check, plus the coordinates the
//!   nearest-neighbour queries compared over [`defaults::RACE_CLOCK_SCAN_COORDINATES`], which
//!   tracks wall time within a few percent), worker 0's from the start and a helper's from the
//!   end of worker 0's solo stretch, so no helper redoes the head start. The same seed and
//!   thread count give the same path for any thread schedule; the price is that a race waits
//!   for the slowest worker to reach the winning count (on a loaded machine, a worker that lost
//!   its core). The solo stretch is counted in iterations, so that it is deterministic too.
//!
//! Half-way through worker 0's solo stretch, helpers that are awake (spinning after their last
//! job) are handed their searches, so that they are searching when the race starts. What they
//! find before the stretch ends counts only from its end: the head start changes no winner,
//! only how soon the others reach the winner's count. A solve that worker 0 finishes in the
//! second half of its stretch calls the helpers off (they stop within an iteration) and is
//! still exactly [`RrtConnect`]'s. Sleeping helpers are woken only at the end of the stretch,
//! if it ends unsolved: a wake-up cost the caller 20–40 µs on the project's 2-core VM, and a
//! woken thread starts 7–150 µs later.
//!
//! The helper threads are started at the first race and parked between solves (a futex
//! wake instead of a thread start and join per race); dropping the planner joins them. After a
//! job a helper spins for a short while before it sleeps, since waking a sleeping thread cost the
//! caller 11–40 µs on the project's VM and solves come one after another; the caller spins while
//! it waits for the helpers at the end of a race.

use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use super::busy::CpuPressure;
use super::pool::{Pool, ScopedJob};
use super::rrt_connect::Search;
use super::{Replanner, RrtConnect, RrtConnectParams, Solution};
use crate::constraint::Constraint;
use crate::defaults;
use crate::error::{PlanError, Result};
use crate::motion::MotionValidator;
use crate::nn::{NearestNeighbors, SoaScan};
use crate::problem::Problem;
use crate::space::StateSpace;
use crate::termination::{Either, Termination};
use crate::validity::ValidityChecker;

/// How the workers of a [`ParallelRrtConnect`] race (the rules and what each guarantees: the
/// [crate documentation](crate), "Parallel planning").
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Race {
    /// Worker 0 searches alone for `solo`; then the first worker to connect wins. Fastest; the
    /// path depends on which worker won.
    FirstToConnect {
        /// How long worker 0 searches alone before the others join (`Duration::MAX`: never).
        solo: Duration,
        /// Skip the race when the machine's cores are all taken (Linux CPU pressure at or
        /// above [`defaults::PARALLEL_BUSY_PRESSURE`]): worker 0 goes on alone, exactly the
        /// single-threaded planner. Racing then only splits the process's CPU time.
        skip_when_busy: bool,
    },
    /// Worker 0 searches alone for `solo_iterations`; then the worker that connects in the
    /// least work (iterations, state checks and nearest-neighbour work, a helper's counted from
    /// worker 0's at the end of the stretch) wins. Same seed, same thread count: same path,
    /// whatever the schedule.
    FewestIterations {
        /// Iterations worker 0 makes alone before the others start (up to 7 more: the search
        /// asks for the limit every 8 iterations).
        solo_iterations: u64,
    },
}

impl Default for Race {
    /// [`Race::FewestIterations`]: the same seed gives the same path (the team's determinism
    /// rule), at the price of waiting for the slowest worker on a loaded machine.
    fn default() -> Self {
        Self::FewestIterations {
            solo_iterations: defaults::PARALLEL_SOLO_ITERATIONS,
        }
    }
}

impl Race {
    /// [`Race::FirstToConnect`] with the default solo stretch, skipping the race while the
    /// machine is busy: the fastest rule, which the seed alone no longer decides.
    pub fn first_to_connect() -> Self {
        Self::FirstToConnect {
            solo: defaults::PARALLEL_SOLO_TIME,
            skip_when_busy: true,
        }
    }
}

/// Settings of [`ParallelRrtConnect`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParallelParams {
    /// Range and seed, shared by every worker (worker i draws from sampler stream i of the seed,
    /// so worker 0 is exactly the single-threaded [`RrtConnect`] with these settings).
    pub rrt: RrtConnectParams,
    /// Workers (threads); 0: one per available core (then the path depends on the machine).
    /// At most [`defaults::MAX_PARALLEL_WORKERS`]: more are capped to that (see
    /// [`ParallelRrtConnect::threads`]).
    pub threads: usize,
    /// How the workers race and how long worker 0 searches alone first.
    pub race: Race,
}

impl Default for ParallelParams {
    fn default() -> Self {
        Self {
            rrt: RrtConnectParams::default(),
            threads: defaults::PARALLEL_WORKERS,
            race: Race::default(),
        }
    }
}

/// RRT-Connect on several threads (see [`Race`], and "Parallel planning" in the
/// [crate documentation](crate)).
///
/// Not a [`Planner`](super::Planner): the problem is shared between threads, so its space,
/// checkers and constraint must be `Sync`, and each worker gets its own clone of the
/// termination rule (clones of a [`CancelFlag`](crate::CancelFlag) share the flag; a
/// [`TimeLimit`](crate::TimeLimit) counts from the common start). Both planners are
/// [`Replanner`]s, whose bounds are these.
///
/// Cloning gives a planner in the same state with no threads yet (they start at its first race).
///
/// # Examples
/// ```
/// use splice_rrt::{ParallelParams, ParallelRrtConnect, Problem, Race, RealVectorSpace, RrtConnectParams, IterationLimit};
/// let space = RealVectorSpace::new(vec![-1.0, -1.0], vec![1.0, 1.0]).unwrap();
/// let free = |q: &[f64]| q[0] * q[0] + q[1] * q[1] > 0.25;
/// let problem = Problem::new(space, free, vec![-0.9, -0.9], vec![0.9, 0.9]).unwrap();
/// // The deterministic race: same seed, same path, whatever the thread schedule.
/// let params = ParallelParams {
///     rrt: RrtConnectParams { seed: 7, ..Default::default() },
///     threads: 2,
///     race: Race::FewestIterations { solo_iterations: 0 },
/// };
/// let mut planner = ParallelRrtConnect::new(params);
/// let first = planner.solve(&problem, IterationLimit(10_000)).unwrap();
/// let again = ParallelRrtConnect::new(params).solve(&problem, IterationLimit(10_000)).unwrap();
/// assert!(first.is_exact());
/// assert_eq!(first.path, again.path);
/// ```
#[derive(Debug)]
pub struct ParallelRrtConnect<N = SoaScan> {
    params: ParallelParams,
    workers: Vec<Slot<RrtConnect<N>>>,
    /// Solves since the seed was set in which the helpers were handed searches: after the
    /// r-th, the helpers' streams (and, if it was raced, worker 0's) are moved to a place that
    /// depends on r only (see [`solve`](Self::solve)).
    epochs: u64,
    /// The helpers' threads (one per worker but the first), started at the first race.
    pool: Pool,
    /// Whether the machine has a core to spare ([`Race::FirstToConnect`]'s `skip_when_busy`).
    pressure: CpuPressure,
}

impl<N: Clone> Clone for ParallelRrtConnect<N> {
    fn clone(&self) -> Self {
        Self {
            params: self.params,
            workers: self.workers.clone(),
            epochs: self.epochs,
            pool: Pool::default(),
            pressure: CpuPressure::default(),
        }
    }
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
            epochs: 0,
            pool: Pool::default(),
            pressure: CpuPressure::default(),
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
        self.epochs = 0;
        self.workers.iter_mut().for_each(|w| w.0.set_seed(seed));
    }

    /// Forgets all trees and rewinds every worker's random stream.
    pub fn clear(&mut self) {
        use super::Planner;
        self.epochs = 0;
        self.workers.iter_mut().for_each(|w| w.0.clear());
    }

    /// Plans from the problem's start to its goal until a worker connects or `stop` says so.
    /// The returned statistics are the winning worker's (worker 0's iterations include its
    /// solo stretch); `time` is the wall-clock time of the whole solve.
    ///
    /// Like [`RrtConnect`], a solve continues the random streams, so a sequence of solves after
    /// one seed repeats (the splicer's many segments). A solve decided by worker 0 alone leaves
    /// the streams as the single-threaded planner would; a race leaves each worker wherever the
    /// schedule stopped it, so after a race every worker moves to a fresh sampler stream
    /// numbered by the race count (disjoint from the workers' first streams). With
    /// [`Race::FewestIterations`] the sequence therefore repeats exactly; with
    /// [`Race::FirstToConnect`] it repeats given which solves raced and which worker won each.
    ///
    /// # Errors
    /// [`PlanError::InvalidParameter`] for a range that is not finite and > 0. Running out of
    /// budget is a result: the approximate solution of the worker that came closest to the goal.
    ///
    /// # Panics
    /// Only if the problem's checkers panic: the panic is passed on once every worker stopped.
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
        let race = self.params.race;
        // Worker 0 searches alone up to `share` of its solo stretch (in time or in iterations,
        // as the rule says; each rule's own termination type, so the loop stays monomorphic).
        let alone = |first: &mut RrtConnect<N>, lead: &mut Search, share: f64| {
            let done = match race {
                Race::FirstToConnect { solo, .. } => first.advance(
                    problem,
                    lead,
                    &Either(
                        stop.clone(),
                        Until(started.checked_add(part_of(solo, share))),
                    ),
                ),
                // The limit is asked by the search loop one worker runs too (see
                // `RrtConnect::advance_until`), so a solve that ends within the stretch runs
                // the same compiled code as one worker's.
                Race::FewestIterations { solo_iterations } => {
                    let limit = part_of_count(solo_iterations, share);
                    first.advance_until(problem, lead, &stop, &mut |iterations, _| {
                        iterations >= limit
                    })
                }
            };
            done || lead.was_interrupted() || stop.should_stop(started, lead.iterations())
        };
        if alone(first, &mut lead, HAND_OVER_AT) {
            return Ok(first.finish(problem, &lead));
        }
        let skip = matches!(
            race,
            Race::FirstToConnect {
                skip_when_busy: true,
                ..
            }
        ) && self.pressure.is_busy(defaults::PARALLEL_BUSY_PRESSURE);
        if skip {
            first.advance(problem, &mut lead, &stop);
            return Ok(first.finish(problem, &lead));
        }
        // Half-way through the stretch (`HAND_OVER_AT`) awake helpers get their searches: they
        // are searching when the race starts. Their clock still starts at the end of the
        // stretch, and a connection they make before it counts only from then, so the head
        // start changes no winner, only the wall time at which the race is decided. Sleeping
        // helpers (or none started yet) are woken only if the stretch ends unsolved: waking one
        // cost the caller 20–40 µs on the project's 2-core VM, which the 4-D narrow solves that
        // worker 0 finished in the second half of its stretch paid for nothing (up to 1.46× one
        // worker). Either way the helpers' streams move on after the stretch, so the sequence of
        // solves does not depend on whether they were awake.
        let early = self.pool.awake(others.len());
        if !early && alone(first, &mut lead, 1.0) {
            self.epochs += 1;
            let epoch = self.epochs;
            others.iter_mut().for_each(|w| w.0.reposition(epoch));
            return Ok(first.finish(problem, &lead));
        }
        // Helpers without a thread (the system refused to start one) sit this solve out.
        let helpers = self.pool.reserve(others.len()).min(others.len());
        let others = &mut others[..helpers];
        let mut searches: Vec<Slot<Option<Search>>> = (0..helpers).map(|_| Slot(None)).collect();
        let deterministic = matches!(race, Race::FewestIterations { .. });
        let board = Board::new();
        let board = &board;
        let jobs: Vec<ScopedJob<'_>> = others
            .iter_mut()
            .zip(searches.iter_mut())
            .enumerate()
            .map(|(i, (rrt, slot))| {
                let stop = stop.clone();
                Box::new(move || {
                    let _guard = StopAllOnPanic(board);
                    // The range was accepted for worker 0, and every worker has the same.
                    let Ok(mut search) = rrt.0.begin(problem, started) else {
                        return;
                    };
                    // Worker 0 tries (or has tried) the direct motion; the same check again is
                    // no race.
                    search.skip_direct();
                    board.run(&mut rrt.0, problem, &mut search, i + 1, deterministic, stop);
                    slot.0 = Some(search);
                }) as ScopedJob<'_>
            })
            .collect();
        // A solve that worker 0 finishes within its stretch does not wait for a helper that has
        // not started yet (its thread still waiting for a core), nor does the first to connect;
        // the deterministic race needs every worker's count.
        let raced = self.pool.scope(
            jobs,
            |raced: &bool| !raced || !deterministic,
            || {
                let _guard = StopAllOnPanic(board);
                if early && alone(first, &mut lead, 1.0) {
                    board.call_off();
                    return false;
                }
                board.start(lead.work());
                board.run(
                    &mut *first,
                    problem,
                    &mut lead,
                    0,
                    deterministic,
                    stop.clone(),
                );
                true
            },
        );
        self.epochs += 1;
        let epoch = self.epochs;
        if !raced {
            // The helpers' streams moved by as much as the schedule let them search: they move
            // on to fresh ones, and worker 0's stays where the single-threaded planner's is.
            others.iter_mut().for_each(|w| w.0.reposition(epoch));
            return Ok(first.finish(problem, &lead));
        }

        let mut results: Vec<(usize, &RrtConnect<N>, &Search)> = vec![(0, &*first, &lead)];
        results.extend(
            others
                .iter()
                .zip(&searches)
                .enumerate()
                .filter_map(|(i, (w, s))| s.0.as_ref().map(|s| (i + 1, &w.0, s))),
        );
        let head_start = board.head_start().unwrap_or(0);
        let winner = if deterministic {
            // The earliest connection on the race's clock (ties: the lower index, the order of
            // `results`).
            results
                .iter()
                .filter(|(_, _, s)| s.is_solved())
                .min_by_key(|(i, _, s)| Board::clock(*i, s.work(), head_start))
        } else {
            let w = board.winner.load(Ordering::Acquire);
            results.iter().find(|(i, _, _)| *i == w)
        };
        let mut solution = match winner {
            Some((_, rrt, search)) => rrt.finish(problem, search),
            // If none connected: the one closest to the goal.
            None => results
                .iter()
                .map(|(_, rrt, search)| rrt.finish(problem, search))
                .min_by(|a, b| a.stats.goal_distance.total_cmp(&b.stats.goal_distance))
                .unwrap_or_else(|| first.finish(problem, &lead)),
        };
        solution.stats.time = started.elapsed();
        self.workers.iter_mut().for_each(|w| w.0.reposition(epoch));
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

/// What the workers share, each atomic alone on its cache lines: read by every worker on every
/// iteration, written a few times a solve.
struct Board {
    /// [`Race::FewestIterations`]: the earliest connection so far on the race's clock
    /// ([`Board::clock`]).
    best: Line<AtomicU64>,
    /// Worker 0's work at the end of its solo stretch ([`PENDING`] until then): the helpers'
    /// clock starts there, and its publication starts the race.
    head_start: Line<AtomicU64>,
    /// Worker 0 finished within its solo stretch (or a worker panicked): the helpers stop,
    /// and what they found is not used.
    called_off: Line<AtomicBool>,
    /// [`Race::FirstToConnect`]: the index of the first worker to connect ([`NONE`] until then).
    winner: Line<AtomicUsize>,
}

#[repr(align(128))]
struct Line<T>(T);

impl<T> std::ops::Deref for Line<T> {
    type Target = T;
    fn deref(&self) -> &T {
        &self.0
    }
}

/// No worker has connected yet.
const NONE: usize = usize::MAX;

/// The race has not started: worker 0 is still in its solo stretch.
const PENDING: u64 = u64::MAX;

/// The share of worker 0's solo stretch after which awake helpers get their searches.
/// Half-way: the solves that end alone after this point pay only the hand-over to a helper that
/// is spinning for its next job (half a microsecond) and the helpers' stop (one of their
/// iterations); sleeping helpers are woken only when the stretch ends unsolved (see
/// [`ParallelRrtConnect::solve`]).
const HAND_OVER_AT: f64 = 0.5;

/// `share` (in [0, 1]) of a solo stretch in time; all of it (even `Duration::MAX`) for 1.
fn part_of(solo: Duration, share: f64) -> Duration {
    if share >= 1.0 {
        solo
    } else {
        Duration::try_from_secs_f64(solo.as_secs_f64() * share).unwrap_or(solo)
    }
}

/// `share` (in [0, 1]) of a solo stretch in iterations; all of it for 1.
fn part_of_count(solo: u64, share: f64) -> u64 {
    if share >= 1.0 {
        solo
    } else {
        (solo as f64 * share) as u64
    }
}

impl Board {
    fn new() -> Self {
        Self {
            best: Line(AtomicU64::new(u64::MAX)),
            head_start: Line(AtomicU64::new(PENDING)),
            called_off: Line(AtomicBool::new(false)),
            winner: Line(AtomicUsize::new(NONE)),
        }
    }

    /// Ends worker 0's solo stretch, `work` into its search: the race starts.
    fn start(&self, work: u64) {
        self.head_start
            .store(work.min(PENDING - 1), Ordering::Release);
    }

    /// Worker 0 decided the solve alone: the helpers stop.
    fn call_off(&self) {
        self.called_off.store(true, Ordering::Release);
    }

    /// Worker 0's work at the end of its solo stretch, once it has ended.
    fn head_start(&self) -> Option<u64> {
        let h = self.head_start.load(Ordering::Acquire);
        (h != PENDING).then_some(h)
    }

    /// Whether the race has started (`true`) or been called off (`false`), waiting for one
    /// or the other: a helper that connects within worker 0's solo stretch waits for its end,
    /// when its connection starts to count. The wait yields now and then, in case worker 0
    /// shares the helper's core.
    fn wait_for_start(&self) -> bool {
        let mut spins = 0u32;
        loop {
            if self.called_off.load(Ordering::Acquire) {
                return false;
            }
            if self.head_start().is_some() {
                return true;
            }
            spins = spins.wrapping_add(1);
            if spins.is_multiple_of(64) {
                std::thread::yield_now();
            } else {
                std::hint::spin_loop();
            }
        }
    }

    /// Worker `index`'s time on the race's clock, given its work so far (`head_start`: worker
    /// 0's at the end of its solo stretch). A helper's count starts from worker 0's at the end
    /// of the stretch, whenever the helper really started: comparing raw counts made every
    /// helper redo that head start before it could win or stop (1.2–1.4× one worker on the 4–5-D
    /// narrow problems). The clock counts work rather than iterations because a fresh search's
    /// iterations are not a long one's (a clock in iterations, before the dynamic domain, left
    /// worker 0 waiting 116 µs a race on the 5-D narrow problem), and rather than state checks
    /// alone because those mis-timed the dynamic domain's cheap rejected iterations (see
    /// [`defaults::RACE_CLOCK_CHECK_WEIGHT`] and [`defaults::RACE_CLOCK_SCAN_COORDINATES`]).
    ///
    fn clock(index: usize, work: u64, head_start: u64) -> u64 {
        if index == 0 {
            work
        } else {
            work.saturating_add(head_start)
        }
    }

    /// Runs worker `index`'s search under the race's rule and records a connection. A helper
    /// starts before the race does (half-way through worker 0's solo stretch); until then it
    /// searches without looking at the clock, and it stops when the solve is called off.
    fn run<N, S, V, C, M, T>(
        &self,
        rrt: &mut RrtConnect<N>,
        problem: &Problem<S, V, C, M>,
        search: &mut Search,
        index: usize,
        deterministic: bool,
        stop: T,
    ) where
        N: NearestNeighbors,
        S: StateSpace,
        V: ValidityChecker,
        C: Constraint,
        M: MotionValidator<S>,
        T: Termination,
    {
        if deterministic {
            // The clock is the work done, which only the search knows: it asks between
            // iterations. A worker whose clock has reached the best connection can no longer
            // win (a connection comes after at least one more check), so stopping it then
            // changes no winner; a connection's clock is exact, as the search stops the moment
            // its trees join. Before the race starts (a helper's head start) the clock is not
            // looked at.
            //
            // The head start is read until the race starts and then kept, so that a question
            // costs one load (the best connection) and a comparison (the search asks every
            // few iterations, see `PAST_STRIDE`). Once the race has started only a panic calls
            // it off, and that also sets the best connection to 0.
            let mut head = None;
            let mut past_best = move |_iterations: u64, work: u64| {
                let h = match head {
                    Some(h) => h,
                    None => {
                        if self.called_off.load(Ordering::Relaxed) {
                            return true;
                        }
                        let Some(h) = self.head_start() else {
                            return false;
                        };
                        head = Some(h);
                        h
                    }
                };
                Self::clock(index, work, h) >= self.best.load(Ordering::Relaxed)
            };
            if rrt.advance_until(problem, search, &stop, &mut past_best) && self.wait_for_start() {
                let head = self.head_start().unwrap_or(0);
                let at = Self::clock(index, search.work(), head);
                self.best.fetch_min(at, Ordering::Relaxed);
            }
        } else if rrt.advance(problem, search, &Either(Decided(self), stop))
            && self.wait_for_start()
        {
            // Two workers connecting at once: the first to get here wins, the other is ignored.
            let _ = self
                .winner
                .compare_exchange(NONE, index, Ordering::AcqRel, Ordering::Acquire);
        }
    }
}

/// Stops every worker if the one holding it panics (a checker that panics), so that the race
/// ends and the panic is passed on instead of waiting for the others' budgets.
struct StopAllOnPanic<'a>(&'a Board);

impl Drop for StopAllOnPanic<'_> {
    fn drop(&mut self) {
        if std::thread::panicking() {
            self.0.best.store(0, Ordering::Relaxed);
            self.0.call_off();
            let _ =
                self.0
                    .winner
                    .compare_exchange(NONE, NONE - 1, Ordering::AcqRel, Ordering::Acquire);
        }
    }
}

/// [`Race::FirstToConnect`]: stops a worker once another has connected or the solve was called
/// off (also inside an iteration: a loser's interrupted check only ends a search that is thrown
/// away).
#[derive(Clone, Copy)]
struct Decided<'a>(&'a Board);

impl Termination for Decided<'_> {
    #[inline]
    fn should_stop(&self, _started: Instant, _iterations: u64) -> bool {
        self.0.winner.load(Ordering::Relaxed) != NONE || self.0.called_off.load(Ordering::Relaxed)
    }
}

/// The end of worker 0's solo stretch in time (`None`: never). Asked between iterations only
/// (never interrupting one, which would end the solve), and reading the clock every
/// [`Until::STRIDE`] iterations: a read costs about as much as a cheap C-space iteration.
/// Never before the first iteration: worker 0 always makes one alone, so a goal in plain sight
/// (the direct motion, tried first) is always the single-threaded `[start, goal]`.
#[derive(Debug, Clone, Copy)]
struct Until(Option<Instant>);

impl Until {
    const STRIDE: u64 = 32;
}

impl Termination for Until {
    #[inline]
    fn should_stop(&self, _started: Instant, iterations: u64) -> bool {
        // Cheapest test first: it is false on 31 iterations of 32.
        iterations.is_multiple_of(Self::STRIDE)
            && iterations > 0
            && self.0.is_some_and(|t| Instant::now() >= t)
    }

    #[inline]
    fn should_interrupt(&self, _started: Instant, _iterations: u64) -> bool {
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::termination::IterationLimit;
    use crate::{Planner, ProblemFile};

    fn params(seed: u64, threads: usize, race: Race) -> ParallelParams {
        ParallelParams {
            rrt: RrtConnectParams {
                seed,
                ..Default::default()
            },
            threads,
            race,
        }
    }

    /// The shared 6-D narrow problem with exact segment checks: milliseconds a solve.
    fn narrow_6d()
    -> Problem<crate::RealVectorSpace, crate::SphereWorld, crate::Unconstrained, crate::SphereWorld>
    {
        let text = include_str!("../../tests/problems/cspace_6d_narrow.json");
        ProblemFile::from_json_str(text)
            .unwrap()
            .cspace_problem_exact()
            .unwrap()
    }

    /// Worker i's search alone on its own stream, for each of the `n` workers.
    fn own_solves<V: ValidityChecker, M: MotionValidator<crate::RealVectorSpace>>(
        p: &Problem<crate::RealVectorSpace, V, crate::Unconstrained, M>,
        seed: u64,
        race: Race,
        n: usize,
    ) -> Vec<Solution> {
        (0..n as u64)
            .map(|i| {
                RrtConnect::<SoaScan>::with_stream(params(seed, n, race).rrt, i)
                    .solve(p, IterationLimit(10_000_000))
                    .unwrap()
            })
            .collect()
    }

    #[test]
    fn the_first_to_connect_returns_one_workers_own_search() {
        // Milliseconds a solve: long enough for the helpers to get a core on a loaded machine.
        let p = narrow_6d();
        // Forced: this test is about the rule, whatever else runs on the machine.
        let race = Race::FirstToConnect {
            solo: Duration::ZERO,
            skip_when_busy: false,
        };
        // One planner for every seed: its threads are started once.
        let mut planner = ParallelRrtConnect::new(params(0, 3, race));
        let mut won_by_helper = 0;
        for seed in 0..12 {
            planner.set_seed(seed);
            let sol = planner.solve(&p, IterationLimit(10_000_000)).unwrap();
            assert!(sol.is_exact());
            // Worker i alone, on its own stream: the race's path is one of these, with the
            // same iteration count.
            let own = own_solves(&p, seed, race, 3);
            let i = own
                .iter()
                .position(|o| o.path == sol.path)
                .unwrap_or_else(|| panic!("seed {seed}: no worker's own path"));
            assert_eq!(own[i].stats.iterations, sol.stats.iterations);
            won_by_helper += usize::from(i > 0);
        }
        // The helpers do race (on a busy core too: the OS shares it out).
        assert!(won_by_helper >= 1, "{won_by_helper}/12");
    }

    /// Worker i's search alone for up to `limit` iterations, as the race runs it (a helper skips
    /// the direct motion), and its work on the race's clock.
    fn own_search<V: ValidityChecker, M: MotionValidator<crate::RealVectorSpace>>(
        p: &Problem<crate::RealVectorSpace, V, crate::Unconstrained, M>,
        seed: u64,
        race: Race,
        (n, i): (usize, usize),
        limit: u64,
    ) -> (Solution, u64) {
        let mut rrt = RrtConnect::<SoaScan>::with_stream(params(seed, n, race).rrt, i as u64);
        let mut search = rrt.begin(p, Instant::now()).unwrap();
        if i > 0 {
            search.skip_direct();
        }
        rrt.advance(p, &mut search, &IterationLimit(limit));
        (rrt.finish(p, &search), search.work())
    }

    #[test]
    fn the_race_by_iteration_count_is_decided_on_the_race_clock() {
        // The helpers' clock starts after worker 0's solo stretch of k iterations, in which it
        // did work w_k (iterations, weighted state checks and nearest-neighbour coordinates),
        // whenever they really started (half-way through it); so the winner is the smallest of
        // w_0 and w_k + w_i (ties: the lower index), whatever the schedule.
        let p = narrow_6d();
        // About a third of a typical solve here (10^4–10^5 iterations), so that the rule
        // matters: comparing raw counts gives some of these seeds to another worker.
        let k = 40_000;
        let race = Race::FewestIterations { solo_iterations: k };
        let mut planner = ParallelRrtConnect::new(params(0, 3, race));
        let (mut raced, mut won_by_helper) = (0, 0);
        for seed in 0..10 {
            planner.set_seed(seed);
            let sol = planner.solve(&p, IterationLimit(10_000_000)).unwrap();
            let own: Vec<(Solution, u64)> = (0..3)
                .map(|i| own_search(&p, seed, race, (3, i), 10_000_000))
                .collect();
            let n0 = own[0].0.stats.iterations;
            // Worker 0's work in its solo stretch: its first k iterations alone.
            let head = own_search(&p, seed, race, (3, 0), k).1;
            let clock = |i: usize| {
                let w = own[i].1;
                if i == 0 { w } else { head + w }
            };
            let winner = if n0 <= k {
                0
            } else {
                raced += 1;
                (0..3).min_by_key(|&i| clock(i)).unwrap()
            };
            assert_eq!(
                sol.path, own[winner].0.path,
                "seed {seed}: worker {winner} should win"
            );
            won_by_helper += usize::from(winner > 0);
        }
        // The test means something: races happened, and helpers won some of them.
        assert!(
            raced >= 5 && won_by_helper >= 1,
            "{raced} races, {won_by_helper} won by helpers"
        );
    }

    #[test]
    fn a_long_solo_stretch_is_the_single_threaded_planner() {
        let text = include_str!("../../tests/problems/cspace_2d_cluttered.json");
        let p = ProblemFile::from_json_str(text)
            .unwrap()
            .cspace_problem()
            .unwrap();
        let race = Race::FirstToConnect {
            solo: Duration::MAX,
            skip_when_busy: false,
        };
        for seed in 0..5 {
            let mut par = ParallelRrtConnect::new(params(seed, 2, race));
            let mut single = RrtConnect::new(params(seed, 2, race).rrt);
            for _ in 0..3 {
                let a = par.solve(&p, IterationLimit(1_000_000)).unwrap();
                let b = single.solve(&p, IterationLimit(1_000_000)).unwrap();
                assert_eq!(a.path, b.path);
                assert_eq!(a.stats.iterations, b.stats.iterations);
            }
            assert_eq!(par.epochs, 0);
        }
    }

    #[test]
    fn on_a_busy_machine_worker_0_goes_on_alone() {
        let text = include_str!("../../tests/problems/cspace_2d_narrow.json");
        let p = ProblemFile::from_json_str(text)
            .unwrap()
            .cspace_problem_exact()
            .unwrap();
        let race = Race::FirstToConnect {
            solo: Duration::ZERO,
            skip_when_busy: true,
        };
        for seed in 0..5 {
            let mut par = ParallelRrtConnect::new(params(seed, 2, race));
            let mut single = RrtConnect::new(params(seed, 2, race).rrt);
            for _ in 0..3 {
                // As if /proc/pressure/cpu had just said that every core is taken.
                par.pressure = CpuPressure::busy_now();
                let a = par.solve(&p, IterationLimit(1_000_000)).unwrap();
                let b = single.solve(&p, IterationLimit(1_000_000)).unwrap();
                assert_eq!(a.path, b.path);
                assert_eq!(a.stats.iterations, b.stats.iterations);
            }
            assert_eq!(par.epochs, 0);
            assert_eq!(par.pool.started(), 0);
        }
    }

    #[test]
    fn a_panicking_checker_is_passed_on_and_stops_every_worker() {
        let space = crate::RealVectorSpace::new(vec![-1.0; 2], vec![1.0; 2]).unwrap();
        // A wall with a gap at the top, and a checker that panics in the upper half: every
        // path passes there, so some worker panics before any connects.
        let checker = |q: &[f64]| {
            assert!(q[1] <= 0.5, "checker panicked");
            q[0].abs() > 0.1 || q[1] > 0.99
        };
        let p = Problem::new(space, checker, vec![-0.5, -0.5], vec![0.5, -0.5]).unwrap();
        for race in [
            Race::FirstToConnect {
                solo: Duration::ZERO,
                skip_when_busy: false,
            },
            Race::FewestIterations { solo_iterations: 0 },
        ] {
            let mut planner = ParallelRrtConnect::new(params(1, 2, race));
            let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                planner.solve(&p, IterationLimit(u64::MAX))
            }));
            assert!(r.is_err(), "{race:?}");
        }
    }
}
