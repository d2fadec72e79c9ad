//! `Replanner`: both planners through one generic call, as the splicer will use it (re-plan
//! cut segments, splice the plans in); and the direct start → goal motion.

use splice_rrt::{
    CancelFlag, IterationLimit, ParallelParams, ParallelRrtConnect, Planner, Problem, ProblemFile,
    Race, RealVectorSpace, Replanner, RrtConnect, RrtConnectParams, Solution, SphereWorld,
    StateSpace, Termination, TerminationExt, Unconstrained,
};

use std::time::Duration;

use crate::common::cspace_files;

type Exact = Problem<RealVectorSpace, SphereWorld, Unconstrained, SphereWorld>;

fn rrt(seed: u64) -> RrtConnect {
    RrtConnect::new(RrtConnectParams {
        seed,
        ..Default::default()
    })
}

fn race(seed: u64, threads: usize, solo_iterations: u64) -> ParallelRrtConnect {
    ParallelRrtConnect::new(ParallelParams {
        rrt: RrtConnectParams {
            seed,
            ..Default::default()
        },
        threads,
        race: Race::FewestIterations { solo_iterations },
    })
}

/// The file's problem with other ends.
fn with_ends(f: &ProblemFile, start: &[f64], goal: &[f64]) -> Exact {
    let mut f = f.clone();
    f.start = start.to_vec();
    f.goal = goal.to_vec();
    f.cspace_problem_exact().unwrap()
}

/// What the splicer will do, generic over the planner: cut states `a + 1..b` of `path` for
/// each `(a, b)` in `cuts` (ascending, disjoint), re-plan from state `a` to state `b`, splice
/// the plan in. Returns the spliced path and the solutions.
fn replan_cuts<P: Replanner>(
    planner: &mut P,
    file: &ProblemFile,
    path: &splice_rrt::Path,
    cuts: &[(usize, usize)],
    stop: &(impl Termination + Clone + Send),
) -> (splice_rrt::Path, Vec<Solution>) {
    let mut out = path.clone();
    let mut sols = Vec::new();
    // Back to front, so the indices of the cuts still to do do not move.
    for &(a, b) in cuts.iter().rev() {
        let p = with_ends(file, path.state(a), path.state(b));
        let sol = planner.replan(&p, stop).unwrap();
        assert!(sol.is_exact(), "{} cut {a}..={b}", file.name);
        out = out.splice(a..=b, &sol.path).unwrap();
        sols.push(sol);
    }
    (out, sols)
}

#[test]
fn both_planners_replan_and_splice_through_one_generic_call() {
    for f in cspace_files()
        .into_iter()
        .filter(|f| f.level.as_deref() != Some("narrow"))
    {
        let p = f.cspace_problem_exact().unwrap();
        // A path to cut: the single planner's, refined so that it has states to cut out.
        let base = rrt(0).solve(&p, IterationLimit(1_000_000)).unwrap();
        assert!(base.is_exact());
        let n = base.path.len();
        let cuts: Vec<(usize, usize)> = if n >= 4 {
            vec![(0, n / 2), (n / 2, n - 1)]
        } else {
            vec![(0, n - 1)]
        };
        let stop = IterationLimit(1_000_000).or(CancelFlag::new());
        for seed in 0..3 {
            let mut single = rrt(seed);
            let (a, sols_a) = replan_cuts(&mut single, &f, &base.path, &cuts, &stop);
            // The splice keeps the ends and is a valid path of the whole problem.
            assert_eq!(a.check(&p), Ok(()), "{} seed {seed}", f.name);
            // Same seed, same paths: after set_seed, and with a new planner.
            single.set_seed(seed);
            let (again, _) = replan_cuts(&mut single, &f, &base.path, &cuts, &stop);
            assert_eq!(again, a, "{} seed {seed}", f.name);
            // The trait call is the plain solve.
            let mut plain = rrt(seed);
            for (&(i, j), sol) in cuts.iter().rev().zip(&sols_a) {
                let q = with_ends(&f, base.path.state(i), base.path.state(j));
                assert_eq!(plain.solve(&q, &stop).unwrap().path, sol.path);
            }
            for (threads, solo) in [(1, 0), (2, 0), (3, 1000)] {
                let mut par = race(seed, threads, solo);
                let (b, sols_b) = replan_cuts(&mut par, &f, &base.path, &cuts, &stop);
                assert_eq!(b.check(&p), Ok(()), "{} seed {seed} x{threads}", f.name);
                let (b2, _) =
                    replan_cuts(&mut race(seed, threads, solo), &f, &base.path, &cuts, &stop);
                assert_eq!(b2, b, "{} seed {seed} x{threads}", f.name);
                par.set_seed(seed);
                let (b3, _) = replan_cuts(&mut par, &f, &base.path, &cuts, &stop);
                assert_eq!(b3, b, "{} seed {seed} x{threads}", f.name);
                // One worker, or a worker 0 that connects alone: the single planner's paths.
                if threads == 1 {
                    assert_eq!(b, a, "{} seed {seed}", f.name);
                    let iters =
                        |s: &[Solution]| s.iter().map(|s| s.stats.iterations).collect::<Vec<_>>();
                    assert_eq!(iters(&sols_b), iters(&sols_a));
                }
            }
        }
    }
}

/// A free square with a wall `x ∈ [-0.05, 0.05], y ≤ 0.5`, the default range is 0.2 · 2√2.
fn square(wall: bool) -> impl Fn(&[f64]) -> bool + Clone + Sync {
    move |q: &[f64]| !(wall && q[0].abs() <= 0.05 && q[1] <= 0.5)
}

fn assert_direct(sol: &Solution, start: &[f64], goal: &[f64], what: &str) {
    assert!(sol.is_exact(), "{what}");
    assert_eq!(
        sol.path.to_vecs(),
        vec![start.to_vec(), goal.to_vec()],
        "{what}"
    );
    assert!(
        sol.stats.iterations <= 1,
        "{what}: {}",
        sol.stats.iterations
    );
    assert_eq!(sol.stats.checks.motion_checks, 1, "{what}");
}

fn direct_with<P: Replanner>(planner: &mut P, what: &str) {
    let space = RealVectorSpace::new(vec![-1.0; 2], vec![1.0; 2]).unwrap();
    let (start, goal) = (vec![-0.2, 0.0], vec![0.2, 0.1]);
    assert!(space.distance(&start, &goal) < 0.2 * space.maximum_extent());
    let free = Problem::new(space.clone(), square(false), start.clone(), goal.clone()).unwrap();
    for _ in 0..3 {
        let sol = planner.replan(&free, &IterationLimit(1000)).unwrap();
        assert_direct(&sol, &start, &goal, what);
        assert_eq!(sol.path.check(&free), Ok(()));
    }
    // Blocked by the wall: a detour over it, never through it.
    let walled = Problem::new(space, square(true), start.clone(), goal.clone()).unwrap();
    let sol = planner.replan(&walled, &IterationLimit(100_000)).unwrap();
    assert!(sol.is_exact(), "{what}");
    assert!(sol.path.len() > 2, "{what}");
    assert!(sol.stats.iterations > 1, "{what}");
    assert_eq!(sol.path.check(&walled), Ok(()), "{what}");
    // No budget, no try: nothing is checked.
    let none = planner.replan(&walled, &IterationLimit(0)).unwrap();
    assert!(!none.is_exact());
    assert_eq!(none.stats.iterations, 0);
    assert_eq!(none.stats.checks.state_checks, 0);
}

#[test]
fn a_valid_direct_motion_within_one_step_is_the_whole_plan() {
    direct_with(&mut rrt(5), "single");
    for (threads, solo) in [(1, 0), (2, 0), (3, 1000), (4, 0)] {
        direct_with(
            &mut race(5, threads, solo),
            &format!("parallel x{threads} solo {solo}"),
        );
    }
    // The first to connect: worker 0 always makes the first iteration (the direct try) alone.
    for (threads, solo) in [(2, Duration::ZERO), (4, Duration::ZERO), (2, Duration::MAX)] {
        let mut planner = ParallelRrtConnect::new(ParallelParams {
            threads,
            race: Race::FirstToConnect {
                solo,
                skip_when_busy: false,
            },
            ..Default::default()
        });
        direct_with(
            &mut planner,
            &format!("first to connect x{threads} {solo:?}"),
        );
    }
}

#[test]
fn short_segments_of_the_shared_problems_are_planned_directly() {
    // Each edge of a planned path is a valid motion of at most one step: re-planning it must
    // give that edge back, [a, b], whatever the seed or the planner.
    for f in cspace_files() {
        let p = f.cspace_problem_exact().unwrap();
        let base = rrt(1).solve(&p, IterationLimit(3_000_000)).unwrap();
        assert!(base.is_exact(), "{}", f.name);
        let range = rrt(1).range_for(&p).unwrap();
        let mut tried = 0;
        for i in 0..base.path.len() - 1 {
            let (a, b) = (base.path.state(i), base.path.state(i + 1));
            // A full step may come out a rounding error longer than the range: not "within".
            if p.space().distance(a, b) > range {
                continue;
            }
            tried += 1;
            let seg = with_ends(&f, a, b);
            for seed in 0..2 {
                let what = format!("{} edge {i} seed {seed}", f.name);
                assert_direct(
                    &rrt(seed).replan(&seg, &IterationLimit(10)).unwrap(),
                    a,
                    b,
                    &what,
                );
                assert_direct(
                    &race(seed, 2, 0).replan(&seg, &IterationLimit(10)).unwrap(),
                    a,
                    b,
                    &what,
                );
                let mut first = ParallelRrtConnect::new(ParallelParams {
                    race: Race::FirstToConnect {
                        solo: Duration::ZERO,
                        skip_when_busy: false,
                    },
                    ..Default::default()
                });
                first.set_seed(seed);
                assert_direct(
                    &first.replan(&seg, &IterationLimit(10)).unwrap(),
                    a,
                    b,
                    &what,
                );
            }
        }
        assert!(tried >= 1, "{}", f.name);
    }
}
