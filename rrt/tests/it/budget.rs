//! Budgets hold inside long motion checks: a tiny resolution makes one check visit ~10^11
//! states, and every `Termination` must still stop the planner (and the simplifier) within its
//! limit plus `defaults::TIME_LIMIT_MARGIN`. The old code ran one such check for minutes.
//!
//! The bounds are generous (limit 0.2 s, margin 0.3 s) so that a loaded 2-core machine passes;
//! the old code exceeded them by two orders of magnitude.

use std::time::{Duration, Instant};

use splice_rrt::{
    CancelFlag, DiscreteMotionValidator, IterationLimit, ParallelParams, ParallelRrtConnect, Path,
    Planner, Problem, ProblemFile, Race, RealVectorSpace, RrtConnect, RrtConnectParams, Simplifier,
    SimplifyParams, SphereWorld, TerminationExt, TimeLimit, defaults,
};

const LIMIT: Duration = Duration::from_millis(200);

/// `cspace_7d_open` (the copy under `tests/problems/`, from `../shared/problems/`) at
/// resolution 1e-12: the longest valid segment is 1e-12 × its extent 5.29, and the range is 0.2 ×
/// the extent, so a full-range motion check has 2·10^11 states.
fn tiny_resolution() -> Problem<RealVectorSpace, SphereWorld> {
    let mut f =
        ProblemFile::from_json_str(include_str!("../problems/cspace_7d_open.json")).unwrap();
    f.resolution = 1e-12;
    f.cspace_problem().unwrap()
}

fn within_budget(t: Instant, budget: Duration, what: &str) {
    let took = t.elapsed();
    assert!(
        took < budget + defaults::TIME_LIMIT_MARGIN,
        "{what}: {took:?} on a {budget:?} budget"
    );
}

#[test]
fn a_time_limit_stops_a_long_motion_check() {
    let p = tiny_resolution();
    let t = Instant::now();
    let sol = RrtConnect::new(RrtConnectParams::default())
        .solve(&p, TimeLimit::new(LIMIT))
        .unwrap();
    within_budget(t, LIMIT, "single");
    // The interrupted check did not pass: no success, and only the start was kept.
    assert!(!sol.is_exact());
    assert_eq!(sol.path.len(), 1);
    let deterministic = |solo_iterations| Race::FewestIterations { solo_iterations };
    let first = |solo| Race::FirstToConnect {
        solo,
        skip_when_busy: false,
    };
    for (threads, race) in [
        (2, deterministic(0)),
        (2, deterministic(defaults::PARALLEL_SOLO_ITERATIONS)),
        (16, deterministic(0)),
        (2, first(Duration::ZERO)),
        (2, Race::first_to_connect()),
        (16, first(Duration::ZERO)),
    ] {
        let t = Instant::now();
        let sol = ParallelRrtConnect::new(ParallelParams {
            threads,
            race,
            ..Default::default()
        })
        .solve(&p, TimeLimit::new(LIMIT))
        .unwrap();
        within_budget(t, LIMIT, &format!("{threads} threads, {race:?}"));
        assert!(!sol.is_exact());
    }
}

#[test]
fn a_cancel_flag_stops_a_long_motion_check() {
    let p = tiny_resolution();
    let flag = CancelFlag::new();
    let canceller = {
        let flag = flag.clone();
        std::thread::spawn(move || {
            std::thread::sleep(LIMIT);
            flag.cancel();
        })
    };
    let t = Instant::now();
    let sol = RrtConnect::new(RrtConnectParams::default())
        .solve(&p, IterationLimit(u64::MAX).or(flag))
        .unwrap();
    within_budget(t, LIMIT, "cancelled");
    assert!(!sol.is_exact());
    canceller.join().unwrap();
}

#[test]
fn an_iteration_limit_is_not_interrupted_mid_iteration() {
    // An iteration limit answers the same inside an iteration as before it, so a solve that
    // may finish its iterations does (deterministic budgets stay deterministic).
    let f =
        ProblemFile::from_json_str(include_str!("../problems/cspace_2d_cluttered.json")).unwrap();
    let p = f.cspace_problem().unwrap();
    let params = RrtConnectParams {
        seed: 3,
        ..Default::default()
    };
    let free = RrtConnect::new(params)
        .solve(&p, IterationLimit(1_000_000))
        .unwrap();
    assert!(free.is_exact());
    let n = free.stats.iterations;
    let exact = RrtConnect::new(params)
        .solve(&p, IterationLimit(n))
        .unwrap();
    assert!(exact.is_exact());
    assert_eq!(exact.path, free.path);
    assert!(
        !RrtConnect::new(params)
            .solve(&p, IterationLimit(n - 1))
            .unwrap()
            .is_exact()
    );
}

#[test]
fn the_simplifier_honours_its_budget() {
    // Free space, so every check runs its full length: the direct start → goal edge alone has
    // ~10^12 states.
    let space = RealVectorSpace::new(vec![-1.0; 7], vec![1.0; 7]).unwrap();
    let fine = DiscreteMotionValidator::with_resolution(&space, 1e-12).unwrap();
    let (s, g) = (vec![-0.5; 7], vec![0.5; 7]);
    let p = Problem::new(space, |_: &[f64]| true, s.clone(), g.clone())
        .unwrap()
        .with_motion_validator(fine);
    let mut path = Path::from_states(7, [s.as_slice(), &[0.3; 7], &g]);
    let before = path.clone();
    let t = Instant::now();
    let rep = Simplifier::new(SimplifyParams::default()).simplify_within(
        &p,
        &mut path,
        TimeLimit::new(LIMIT),
    );
    within_budget(t, LIMIT, "simplify");
    assert!(rep.interrupted);
    // An interrupted check changes nothing.
    assert_eq!(path, before);
    // Without a budget the same simplifier would straighten the path (a coarse resolution).
    let coarse = Problem::new(p.space().clone(), |_: &[f64]| true, s, g).unwrap();
    let rep = Simplifier::new(SimplifyParams::default()).simplify_within(
        &coarse,
        &mut path,
        TimeLimit::new(LIMIT),
    );
    assert!(!rep.interrupted);
    assert_eq!(path.len(), 2);
}
