//! RRT-Connect on the shared problems: valid paths, exact endpoints, success rates.

use splice_rrt::{
    Constraint, IterationLimit, MotionValidator, Planner, Problem, ProblemFile, RealVectorSpace,
    RrtConnect, RrtConnectParams, SphereWorld, StateSpace,
};

use crate::common::cspace_files;

/// Seeds per problem, as the acceptance asks (the narrow problems need ~10⁵ iterations
/// a solve: a few seconds in all).
const SEEDS: u64 = 100;

const BUDGET: IterationLimit = IterationLimit(3_000_000);

fn run<C: Constraint, M: MotionValidator<RealVectorSpace>>(
    f: &ProblemFile,
    p: &Problem<RealVectorSpace, SphereWorld, C, M>,
    finer: bool,
) {
    let fine = f.motion_validator().unwrap().max_step() / 10.0;
    let seeds = SEEDS;
    let mut solved = 0;
    for seed in 0..seeds {
        let mut rrt: RrtConnect = RrtConnect::new(RrtConnectParams {
            seed,
            ..Default::default()
        });
        let sol = rrt.solve(p, BUDGET).unwrap();
        if !sol.is_exact() {
            continue;
        }
        solved += 1;
        let path = &sol.path;
        assert_eq!(path.state(0), p.start(), "{} seed {seed}", f.name);
        assert_eq!(
            path.state(path.len() - 1),
            p.goal(),
            "{} seed {seed}",
            f.name
        );
        // Under the problem's own rule (the discrete rule, or the exact segment test).
        assert_eq!(path.check(p), Ok(()), "{} seed {seed}", f.name);
        if finer {
            assert_eq!(
                path.check_at_resolution(p, fine),
                Ok(()),
                "{} seed {seed}",
                f.name
            );
        }
        assert!(sol.stats.checks.state_checks > 0 && sol.stats.iterations > 0);
        assert!(sol.stats.start_tree_size + sol.stats.goal_tree_size >= path.len());
    }
    // >= 99 %
    assert!(solved * 100 >= seeds * 99, "{}: {solved}/{seeds}", f.name);
}

#[test]
fn paths_follow_the_discrete_rule() {
    for f in cspace_files() {
        run(&f, &f.cspace_problem().unwrap(), false);
    }
}

/// The discrete rule may graze a sphere between two checked states (the problems README's
/// `min_continuous_clearance` may be negative for that reason: `cspace_3d_vampsphere`'s reference
/// solution, in the copy under `tests/problems/`, has −5e-05), so "valid at 10× finer
/// resolution" is guaranteed by planning with the exact segment test.
#[test]
fn exact_validator_paths_are_valid_at_ten_times_finer_resolution() {
    for f in cspace_files() {
        run(&f, &f.cspace_problem_exact().unwrap(), true);
    }
}

#[test]
fn same_seed_same_path() {
    for f in cspace_files()
        .into_iter()
        .filter(|f| f.level.as_deref() != Some("narrow"))
    {
        let p = f.cspace_problem().unwrap();
        let solve = |seed| {
            let mut rrt: RrtConnect = RrtConnect::new(RrtConnectParams {
                seed,
                ..Default::default()
            });
            rrt.solve(&p, BUDGET).unwrap().path
        };
        assert_eq!(solve(5), solve(5), "{}", f.name);
        assert_ne!(solve(5), solve(6), "{}", f.name);
    }
}

#[test]
fn impossible_problem_returns_within_its_budget() {
    // The goal enclosed in a shell: start and goal valid, no path.
    let space = RealVectorSpace::new(vec![-1.0; 3], vec![1.0; 3]).unwrap();
    let shell = |q: &[f64]| {
        let r = q.iter().map(|x| x * x).sum::<f64>().sqrt();
        !(0.3..=0.5).contains(&r)
    };
    let p = Problem::new(
        space.clone(),
        shell,
        vec![0.9, 0.9, 0.9],
        vec![0.0, 0.0, 0.0],
    )
    .unwrap();
    let mut rrt: RrtConnect = RrtConnect::default();
    let sol = rrt.solve(&p, IterationLimit(5_000)).unwrap();
    assert!(!sol.is_exact());
    assert_eq!(sol.stats.iterations, 5_000);
    assert!(sol.stats.goal_distance > 0.5 - 1e-9);
    // The approximate path is a valid path from the start.
    assert_eq!(sol.path.state(0), p.start());
    let tail = sol.path.state(sol.path.len() - 1);
    assert!((space.distance(tail, p.goal()) - sol.stats.goal_distance).abs() < 1e-12);
    let as_problem = Problem::new(space, shell, p.start().to_vec(), tail.to_vec()).unwrap();
    assert_eq!(sol.path.check(&as_problem), Ok(()));
}
