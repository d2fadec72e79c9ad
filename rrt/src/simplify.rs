//! Path simplification after OMPL's `PathSimplifier`: vertex reduction, partial shortcutting,
//! and interpolation to a resolution.
//!
//! Every change is checked before it is made: new states against the validity checker and the
//! constraint (new states are first passed through [`Constraint::apply`]), new edges with the
//! problem's motion validator in the direction the path runs. A simplified path is therefore
//! valid whenever its input was, and never invalid because of the simplifier.
//!
//! [`Simplifier::simplify_within`] honours a [`Termination`] the way the planners do: asked
//! before every attempt (its "iterations" are the attempts made) and, inside long checks, every
//! [`defaults::CHECKS_PER_STOP_QUERY`] state checks. An interrupted check counts as failed, so
//! stopping early leaves a valid, less simplified path.

use std::time::{Duration, Instant};

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::constraint::Constraint;
use crate::defaults;
use crate::motion::{CheckStats, MotionValidator};
use crate::path::Path;
use crate::problem::Problem;
use crate::space::StateSpace;
use crate::termination::{IterationLimit, Termination, Watch};
use crate::validity::ValidityChecker;

/// Settings of [`Simplifier`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimplifyParams {
    /// Seed of the random shortcut choices.
    pub seed: u64,
    /// Rounds of shortcutting + vertex reduction (stops early when a round changes nothing).
    pub rounds: usize,
    /// Shortcut and reduction attempts per round, per path vertex.
    pub attempts_per_vertex: usize,
    /// Shortcut endpoints are at most this fraction of the vertices apart (OMPL's 0.33).
    pub range_ratio: f64,
    /// If set, [`Simplifier::simplify`] finally interpolates the path so that no edge is longer
    /// than this.
    pub interpolate_to: Option<f64>,
}

impl Default for SimplifyParams {
    fn default() -> Self {
        Self {
            seed: 0,
            rounds: defaults::SIMPLIFY_ROUNDS,
            attempts_per_vertex: defaults::SHORTCUT_ATTEMPTS_PER_VERTEX,
            range_ratio: defaults::SHORTCUT_RANGE_RATIO,
            interpolate_to: None,
        }
    }
}

/// What [`Simplifier::simplify`] did.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct SimplifyReport {
    /// Path length before.
    pub length_before: f64,
    /// Path length after.
    pub length_after: f64,
    /// States before.
    pub states_before: usize,
    /// States after.
    pub states_after: usize,
    /// Checks made.
    #[serde(flatten)]
    pub checks: CheckStats,
    /// The budget ran out before the simplifier finished (the path is valid, only less
    /// simplified).
    pub interrupted: bool,
    /// Wall-clock time.
    #[serde(serialize_with = "secs")]
    pub time: Duration,
}

fn secs<S: serde::Serializer>(d: &Duration, s: S) -> std::result::Result<S::Ok, S::Error> {
    s.serialize_f64(d.as_secs_f64())
}

/// Shortens and cleans paths (see the module docs for the validity guarantee).
///
/// # Examples
/// ```
/// use splice_rrt::{Path, Problem, RealVectorSpace, Simplifier, SimplifyParams};
/// let space = RealVectorSpace::new(vec![-1.0; 2], vec![1.0; 2]).unwrap();
/// let p = Problem::new(space, |_: &[f64]| true, vec![-0.5, 0.0], vec![0.5, 0.0]).unwrap();
/// let mut path = Path::from_states(2, [&[-0.5, 0.0][..], &[0.0, 0.7], &[0.5, 0.0]]);
/// Simplifier::new(SimplifyParams::default()).simplify(&p, &mut path);
/// assert_eq!(path.len(), 2); // free space: the straight line
/// assert_eq!(path.check(&p), Ok(()));
/// ```
#[derive(Debug, Clone)]
pub struct Simplifier {
    params: SimplifyParams,
    rng: ChaCha8Rng,
}

impl Simplifier {
    /// A simplifier with the given settings.
    pub fn new(params: SimplifyParams) -> Self {
        Self {
            params,
            rng: ChaCha8Rng::seed_from_u64(params.seed),
        }
    }

    /// Vertex reduction and shortcutting for a few rounds, duplicate removal, then the optional
    /// interpolation, with no budget (the work is bounded by the rounds and attempts).
    pub fn simplify<S, V, C, M>(
        &mut self,
        problem: &Problem<S, V, C, M>,
        path: &mut Path,
    ) -> SimplifyReport
    where
        S: StateSpace,
        V: ValidityChecker,
        C: Constraint,
        M: MotionValidator<S>,
    {
        self.simplify_within(problem, path, IterationLimit(u64::MAX))
    }

    /// [`simplify`](Self::simplify) within a budget: `stop` is asked before every attempt and
    /// inside long checks (see the module docs), with `started` the call of this function and
    /// `iterations` the attempts made. Returns within the budget plus
    /// [`defaults::TIME_LIMIT_MARGIN`]; [`SimplifyReport::interrupted`] says whether it ran out.
    pub fn simplify_within<S, V, C, M, T>(
        &mut self,
        problem: &Problem<S, V, C, M>,
        path: &mut Path,
        stop: T,
    ) -> SimplifyReport
    where
        S: StateSpace,
        V: ValidityChecker,
        C: Constraint,
        M: MotionValidator<S>,
        T: Termination,
    {
        let started = Instant::now();
        let mut rep = SimplifyReport {
            length_before: path.length(problem.space()),
            states_before: path.len(),
            ..Default::default()
        };
        let mut run = Run::new(&stop, started);
        self.reduce_vertices_in(problem, path, &mut run);
        for _ in 0..self.params.rounds {
            let a = self.shortcut_in(problem, path, &mut run);
            let b = self.reduce_vertices_in(problem, path, &mut run);
            if !a && !b {
                break;
            }
        }
        remove_duplicates(path);
        if let Some(step) = self.params.interpolate_to {
            interpolate_in(problem, path, step, &mut run);
        }
        rep.length_after = path.length(problem.space());
        rep.states_after = path.len();
        rep.checks = run.stats;
        rep.interrupted = run.interrupted;
        rep.time = started.elapsed();
        rep
    }

    /// OMPL's `reduceVertices`: tries the direct start → goal edge, then random pairs of
    /// vertices at most `range_ratio` of the path apart, removing the vertices between them when
    /// the direct edge is valid. Returns whether the path changed.
    pub fn reduce_vertices<S, V, C, M>(
        &mut self,
        problem: &Problem<S, V, C, M>,
        path: &mut Path,
        stats: &mut CheckStats,
    ) -> bool
    where
        S: StateSpace,
        V: ValidityChecker,
        C: Constraint,
        M: MotionValidator<S>,
    {
        let never = IterationLimit(u64::MAX);
        let mut run = Run::new(&never, Instant::now());
        let changed = self.reduce_vertices_in(problem, path, &mut run);
        add_stats(stats, run.stats);
        changed
    }

    fn reduce_vertices_in<S, V, C, M, T>(
        &mut self,
        problem: &Problem<S, V, C, M>,
        path: &mut Path,
        run: &mut Run<'_, T>,
    ) -> bool
    where
        S: StateSpace,
        V: ValidityChecker,
        C: Constraint,
        M: MotionValidator<S>,
        T: Termination + ?Sized,
    {
        let d = path.dimension();
        let mut scratch = vec![0.0; d];
        if path.len() < 3 {
            return false;
        }
        let last = path.len() - 1;
        let Some(watch) = run.next() else {
            return false;
        };
        let direct = problem.check_motion_watched(
            path.state(0),
            path.state(last),
            &mut scratch,
            &mut run.stats,
            &watch,
        );
        run.done(&watch);
        if direct {
            path.data_mut().drain(d..last * d);
            return true;
        }
        let mut changed = false;
        let max_steps = self.params.attempts_per_vertex * path.len();
        let max_empty = path.len().max(2);
        let mut empty = 0;
        for _ in 0..max_steps {
            let n = path.len();
            if n < 3 || empty >= max_empty {
                break;
            }
            let Some(watch) = run.next() else {
                break;
            };
            let range = 1 + (n as f64 * self.params.range_ratio) as usize;
            let p1 = self.rng.random_range(0..n);
            let p2 = self
                .rng
                .random_range(p1.saturating_sub(range)..(p1 + range + 1).min(n));
            let (p1, p2) = (p1.min(p2), p1.max(p2));
            if p2 - p1 < 2 {
                empty += 1;
                continue;
            }
            let valid = problem.check_motion_watched(
                path.state(p1),
                path.state(p2),
                &mut scratch,
                &mut run.stats,
                &watch,
            );
            run.done(&watch);
            if valid {
                path.data_mut().drain((p1 + 1) * d..p2 * d);
                changed = true;
                empty = 0;
            } else {
                empty += 1;
            }
        }
        changed
    }

    /// OMPL's `partialShortcutPath`: picks two random points on two edges, and replaces the path
    /// between them by a straight edge when that is valid and shorter. Returns whether the path
    /// changed.
    pub fn shortcut<S, V, C, M>(
        &mut self,
        problem: &Problem<S, V, C, M>,
        path: &mut Path,
        stats: &mut CheckStats,
    ) -> bool
    where
        S: StateSpace,
        V: ValidityChecker,
        C: Constraint,
        M: MotionValidator<S>,
    {
        let never = IterationLimit(u64::MAX);
        let mut run = Run::new(&never, Instant::now());
        let changed = self.shortcut_in(problem, path, &mut run);
        add_stats(stats, run.stats);
        changed
    }

    fn shortcut_in<S, V, C, M, T>(
        &mut self,
        problem: &Problem<S, V, C, M>,
        path: &mut Path,
        run: &mut Run<'_, T>,
    ) -> bool
    where
        S: StateSpace,
        V: ValidityChecker,
        C: Constraint,
        M: MotionValidator<S>,
        T: Termination + ?Sized,
    {
        let space = problem.space();
        let d = path.dimension();
        let (mut pa, mut pb, mut scratch) = (vec![0.0; d], vec![0.0; d], vec![0.0; d]);
        let mut changed = false;
        let max_steps = self.params.attempts_per_vertex * path.len();
        let max_empty = path.len().max(2);
        let mut empty = 0;
        for _ in 0..max_steps {
            let n = path.len();
            if n < 3 || empty >= max_empty {
                break;
            }
            let Some(watch) = run.next() else {
                break;
            };
            let edges = n - 1;
            let range = 1 + (edges as f64 * self.params.range_ratio) as usize;
            let e1 = self.rng.random_range(0..edges);
            let e2 = self
                .rng
                .random_range(e1.saturating_sub(range)..(e1 + range + 1).min(edges));
            let (e1, e2) = (e1.min(e2), e1.max(e2));
            if e1 == e2 {
                empty += 1;
                continue;
            }
            let (t1, t2): (f64, f64) = (self.rng.random(), self.rng.random());
            space.interpolate(path.state(e1), path.state(e1 + 1), t1, &mut pa);
            space.interpolate(path.state(e2), path.state(e2 + 1), t2, &mut pb);
            if !problem.constraint().apply(path.state(e1), &mut pa)
                || !problem.constraint().apply(path.state(e2), &mut pb)
            {
                empty += 1;
                continue;
            }
            let old: f64 = space.distance(&pa, path.state(e1 + 1))
                + (e1 + 1..e2)
                    .map(|k| space.distance(path.state(k), path.state(k + 1)))
                    .sum::<f64>()
                + space.distance(path.state(e2), &pb);
            let new = space.distance(&pa, &pb);
            if new.partial_cmp(&(old * (1.0 - 1e-9))) != Some(std::cmp::Ordering::Less) {
                empty += 1;
                continue;
            }
            let stats = &mut run.stats;
            let ok = problem.is_valid_watched(&pa, stats, &watch)
                && problem.is_valid_watched(&pb, stats, &watch)
                && problem.check_motion_watched(path.state(e1), &pa, &mut scratch, stats, &watch)
                && problem.check_motion_watched(&pa, &pb, &mut scratch, stats, &watch)
                && problem.check_motion_watched(
                    &pb,
                    path.state(e2 + 1),
                    &mut scratch,
                    stats,
                    &watch,
                );
            run.done(&watch);
            if !ok {
                empty += 1;
                continue;
            }
            let data = path.data_mut();
            let mut repl = Vec::with_capacity(2 * d);
            repl.extend_from_slice(&pa);
            repl.extend_from_slice(&pb);
            data.splice((e1 + 1) * d..(e2 + 1) * d, repl);
            changed = true;
            empty = 0;
        }
        changed
    }
}

/// Removes states identical to their predecessor (removing one changes no edge).
pub fn remove_duplicates(path: &mut Path) -> bool {
    let d = path.dimension();
    let before = path.len();
    let mut out: Vec<f64> = Vec::with_capacity(path.as_flat().len());
    for s in path.states() {
        let dup = out.len() >= d
            && out[out.len() - d..]
                .iter()
                .zip(s)
                .all(|(a, b)| a.to_bits() == b.to_bits());
        if !dup {
            out.extend_from_slice(s);
        }
    }
    *path.data_mut() = out;
    path.len() != before
}

/// Subdivides every edge longer than `max_step` into equal pieces no longer than `max_step`,
/// projecting the new states with the constraint; an edge whose new states or pieces are not all
/// valid is left as it was. Returns the number of edges left unsubdivided for that reason.
pub fn interpolate<S, V, C, M>(
    problem: &Problem<S, V, C, M>,
    path: &mut Path,
    max_step: f64,
    stats: &mut CheckStats,
) -> usize
where
    S: StateSpace,
    V: ValidityChecker,
    C: Constraint,
    M: MotionValidator<S>,
{
    let never = IterationLimit(u64::MAX);
    let mut run = Run::new(&never, Instant::now());
    let kept = interpolate_in(problem, path, max_step, &mut run);
    add_stats(stats, run.stats);
    kept
}

/// [`interpolate`] within a budget: one attempt per edge; once the budget runs out the remaining
/// edges are left as they are (and counted as left unsubdivided).
fn interpolate_in<S, V, C, M, T>(
    problem: &Problem<S, V, C, M>,
    path: &mut Path,
    max_step: f64,
    run: &mut Run<'_, T>,
) -> usize
where
    S: StateSpace,
    V: ValidityChecker,
    C: Constraint,
    M: MotionValidator<S>,
    T: Termination + ?Sized,
{
    if !(max_step.is_finite() && max_step > 0.0) || path.len() < 2 {
        return 0;
    }
    let space = problem.space();
    let d = path.dimension();
    let mut out: Vec<f64> = Vec::with_capacity(path.as_flat().len());
    let mut piece: Vec<f64> = Vec::new();
    let (mut q, mut scratch) = (vec![0.0; d], vec![0.0; d]);
    let mut kept = 0;
    out.extend_from_slice(path.state(0));
    for e in 0..path.len() - 1 {
        let (a, b) = (path.state(e), path.state(e + 1));
        let k = (space.distance(a, b) / max_step).ceil() as usize;
        piece.clear();
        let Some(watch) = run.next() else {
            kept += 1;
            out.extend_from_slice(b);
            continue;
        };
        let stats = &mut run.stats;
        let mut ok = true;
        let mut prev = a.to_vec();
        for j in 1..k {
            space.interpolate(a, b, j as f64 / k as f64, &mut q);
            if !problem.constraint().apply(&prev, &mut q)
                || !problem.is_valid_watched(&q, stats, &watch)
                || !problem.check_motion_watched(&prev, &q, &mut scratch, stats, &watch)
            {
                ok = false;
                break;
            }
            piece.extend_from_slice(&q);
            prev.copy_from_slice(&q);
        }
        if ok && k > 1 && !problem.check_motion_watched(&prev, b, &mut scratch, stats, &watch) {
            ok = false;
        }
        run.done(&watch);
        if ok {
            out.extend_from_slice(&piece);
        } else {
            kept += 1;
        }
        out.extend_from_slice(b);
    }
    *path.data_mut() = out;
    kept
}

/// The budget of one simplification: the rule, when it began, the attempts made (the rule's
/// "iterations"), the checks made, and whether the budget ran out.
struct Run<'a, T: ?Sized> {
    stop: &'a T,
    started: Instant,
    attempts: u64,
    stats: CheckStats,
    interrupted: bool,
}

impl<'a, T: Termination + ?Sized> Run<'a, T> {
    fn new(stop: &'a T, started: Instant) -> Self {
        Self {
            stop,
            started,
            attempts: 0,
            stats: CheckStats::default(),
            interrupted: false,
        }
    }

    /// The watch of the next attempt, or `None` once the budget has run out.
    fn next(&mut self) -> Option<Watch<'a, T>> {
        if !self.interrupted && self.stop.should_stop(self.started, self.attempts) {
            self.interrupted = true;
        }
        if self.interrupted {
            return None;
        }
        let watch = Watch::new(self.stop, self.started, self.attempts);
        self.attempts += 1;
        Some(watch)
    }

    /// Records whether the attempt's checks were interrupted.
    fn done(&mut self, watch: &Watch<'_, T>) {
        self.interrupted |= watch.fired();
    }
}

fn add_stats(total: &mut CheckStats, more: CheckStats) {
    total.state_checks += more.state_checks;
    total.motion_checks += more.motion_checks;
}
