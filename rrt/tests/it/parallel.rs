//! The OR-parallel RRT-Connect: deterministic whatever the thread schedule, worker 0 is the
//! single-threaded planner, every path is valid, and budgets hold.

use splice_rrt::{
    CancelFlag, IterationLimit, ParallelParams, ParallelRrtConnect, Planner, Problem, Race,
    RealVectorSpace, RrtConnect, RrtConnectParams, StateSpace, TerminationExt,
};

use crate::common::cspace_files;

fn params(seed: u64, threads: usize, solo_iterations: u64) -> ParallelParams {
    ParallelParams {
        rrt: RrtConnectParams {
            seed,
            ..Default::default()
        },
        threads,
        race: Race::FewestIterations { solo_iterations },
    }
}

/// The shared 2-D narrow passage with exact segment checks: hard enough to race, fast to solve.
fn narrow_2d() -> Problem<
    RealVectorSpace,
    splice_rrt::SphereWorld,
    splice_rrt::Unconstrained,
    splice_rrt::SphereWorld,
> {
    cspace_files()
        .into_iter()
        .find(|f| f.name == "cspace_2d_narrow")
        .unwrap()
        .cspace_problem_exact()
        .unwrap()
}

#[test]
fn same_seed_same_path_whatever_the_schedule() {
    // solo 0: the workers race from the first iteration, so thread timing would show.
    for f in cspace_files() {
        let p = f.cspace_problem_exact().unwrap();
        let seeds = if f.level.as_deref() == Some("narrow") && f.dimension > 2 {
            2
        } else {
            10
        };
        for seed in 0..seeds {
            let first = ParallelRrtConnect::new(params(seed, 3, 0))
                .solve(&p, IterationLimit(3_000_000))
                .unwrap();
            assert!(first.is_exact(), "{} seed {seed}", f.name);
            assert_eq!(first.path.check(&p), Ok(()), "{} seed {seed}", f.name);
            let fine = f.motion_validator().unwrap().max_step() / 10.0;
            assert_eq!(first.path.check_at_resolution(&p, fine), Ok(()));
            assert_eq!(first.path.state(0), p.start());
            assert_eq!(first.path.state(first.path.len() - 1), p.goal());
            for _ in 0..3 {
                let again = ParallelRrtConnect::new(params(seed, 3, 0))
                    .solve(&p, IterationLimit(3_000_000))
                    .unwrap();
                assert_eq!(again.path, first.path, "{} seed {seed}", f.name);
                assert_eq!(again.stats.iterations, first.stats.iterations);
            }
        }
    }
}

#[test]
fn solved_alone_is_the_single_threaded_path() {
    for f in cspace_files()
        .into_iter()
        .filter(|f| f.level.as_deref() != Some("narrow"))
    {
        let p = f.cspace_problem().unwrap();
        for seed in 0..5 {
            let single = RrtConnect::new(RrtConnectParams {
                seed,
                ..Default::default()
            })
            .solve(&p, IterationLimit(1_000_000))
            .unwrap();
            let parallel = ParallelRrtConnect::new(params(seed, 2, u64::MAX))
                .solve(&p, IterationLimit(1_000_000))
                .unwrap();
            assert_eq!(parallel.path, single.path, "{} seed {seed}", f.name);
            // One worker is the single-threaded planner, however long it searches.
            let one = ParallelRrtConnect::new(params(seed, 1, 10))
                .solve(&p, IterationLimit(1_000_000))
                .unwrap();
            assert_eq!(one.path, single.path, "{} seed {seed}", f.name);
        }
    }
}

#[test]
fn racing_workers_need_less_work() {
    // The winner is the earliest connection of k independent searches on the race's clock,
    // work (with no solo stretch, each worker's own): never more than worker 0's own, and on a
    // hard problem usually less.
    let p = narrow_2d();
    let mut fewer = 0;
    for seed in 0..20 {
        let single = RrtConnect::new(RrtConnectParams {
            seed,
            ..Default::default()
        })
        .solve(&p, IterationLimit(1_000_000))
        .unwrap();
        let race = ParallelRrtConnect::new(params(seed, 4, 0))
            .solve(&p, IterationLimit(1_000_000))
            .unwrap();
        let work = |s: &splice_rrt::Solution| {
            s.stats.iterations
                + splice_rrt::defaults::RACE_CLOCK_CHECK_WEIGHT * s.stats.checks.state_checks
        };
        assert!(work(&race) <= work(&single), "seed {seed}");
        fewer += usize::from(work(&race) < work(&single));
    }
    assert!(fewer >= 10, "{fewer}/20");
}

#[test]
fn impossible_problem_returns_within_its_budget() {
    let space = RealVectorSpace::new(vec![-1.0; 3], vec![1.0; 3]).unwrap();
    let shell = |q: &[f64]| {
        let r = q.iter().map(|x| x * x).sum::<f64>().sqrt();
        !(0.3..=0.5).contains(&r)
    };
    let p = Problem::new(space.clone(), shell, vec![0.9; 3], vec![0.0; 3]).unwrap();
    let mut rrt = ParallelRrtConnect::new(params(1, 2, 100));
    let sol = rrt.solve(&p, IterationLimit(3_000)).unwrap();
    assert!(!sol.is_exact());
    assert!(sol.stats.iterations <= 3_000);
    assert!(sol.stats.goal_distance > 0.5 - 1e-9);
    let tail = sol.path.state(sol.path.len() - 1);
    assert!((space.distance(tail, p.goal()) - sol.stats.goal_distance).abs() < 1e-12);
    // A cancelled flag stops every worker at once.
    let flag = CancelFlag::new();
    flag.cancel();
    let sol = rrt.solve(&p, flag.or(IterationLimit(1_000_000))).unwrap();
    assert!(!sol.is_exact());
    assert_eq!(sol.stats.iterations, 0);
}

#[test]
fn clear_rewinds_every_worker() {
    let p = narrow_2d();
    let mut rrt = ParallelRrtConnect::new(params(3, 2, 0));
    let a = rrt.solve(&p, IterationLimit(1_000_000)).unwrap();
    let b = rrt.solve(&p, IterationLimit(1_000_000)).unwrap();
    rrt.clear();
    let c = rrt.solve(&p, IterationLimit(1_000_000)).unwrap();
    assert_eq!(a.path, c.path);
    assert_ne!(a.path, b.path);
    assert_eq!(rrt.threads(), 2);
}

#[test]
fn a_sequence_of_races_repeats_whatever_the_schedule() {
    // How far the losing workers got in a race depends on the schedule; the next solve must not.
    let p = narrow_2d();
    let run = || {
        let mut rrt = ParallelRrtConnect::new(params(4, 3, 0));
        (0..6)
            .map(|_| rrt.solve(&p, IterationLimit(1_000_000)).unwrap().path)
            .collect::<Vec<_>>()
    };
    let first = run();
    for _ in 0..4 {
        assert_eq!(run(), first);
    }
    // Solves after a race are not the first one's again.
    assert_ne!(first[1], first[0]);
}

#[test]
fn helpers_handed_a_search_that_worker_0_finishes_alone_change_nothing() {
    // Half-way through worker 0's solo stretch the helpers start searching; a solve that worker
    // 0 finishes in the second half is still exactly the single-threaded one, and so are the
    // solves after it (the helpers' streams, moved by however far they got, are reset).
    let p = narrow_2d();
    let solves = 8;
    let mut single = RrtConnect::new(params(5, 2, 0).rrt);
    let alone: Vec<_> = (0..solves)
        .map(|_| single.solve(&p, IterationLimit(1_000_000)).unwrap())
        .collect();
    let iterations: Vec<u64> = alone.iter().map(|s| s.stats.iterations).collect();
    let longest = *iterations.iter().max().unwrap();
    // The stretch covers every solve, so none races; those past its half were handed over.
    let handed_over = iterations.iter().filter(|&&n| n > longest / 2).count();
    assert!(handed_over >= 2, "iterations {iterations:?}");
    let mut par = ParallelRrtConnect::new(params(5, 2, longest));
    for (i, expected) in alone.iter().enumerate() {
        let s = par.solve(&p, IterationLimit(1_000_000)).unwrap();
        assert_eq!(s.path, expected.path, "solve {i}");
        assert_eq!(s.stats.iterations, expected.stats.iterations, "solve {i}");
    }
    // A stretch in the middle of the solves: some race, some are handed over and finished
    // alone, some never hand over; the sequence repeats whatever the schedule.
    let mut sorted = iterations.clone();
    sorted.sort_unstable();
    let stretch = sorted[solves / 2];
    let run = || {
        let mut rrt = ParallelRrtConnect::new(params(5, 2, stretch));
        (0..solves)
            .map(|_| rrt.solve(&p, IterationLimit(1_000_000)).unwrap().path)
            .collect::<Vec<_>>()
    };
    let first = run();
    for _ in 0..4 {
        assert_eq!(run(), first);
    }
}
