//! start == goal: the trivial path (the start alone), length 0, no detour, in every planner.

use splice_rrt::{
    IterationLimit, ParallelParams, ParallelRrtConnect, PlanError, Planner, Problem, Race,
    RealVectorSpace, RrtConnect, RrtConnectParams, Solution, StateDefect,
};

use crate::common::cspace_files;

fn assert_trivial(sol: &Solution, start: &[f64], what: &str) {
    assert!(sol.is_exact(), "{what}");
    assert_eq!(sol.path.len(), 1, "{what}: no detour");
    assert_eq!(sol.path.state(0), start, "{what}");
    let space = RealVectorSpace::new(vec![-10.0; start.len()], vec![10.0; start.len()]).unwrap();
    // +0.0 exactly (a sum of no edges would be -0.0).
    assert_eq!(
        sol.path.length(&space).to_bits(),
        0.0f64.to_bits(),
        "{what}"
    );
    assert_eq!(sol.stats.iterations, 0, "{what}");
}

#[test]
fn start_equal_to_goal_returns_the_start_alone() {
    for f in cspace_files() {
        let mut f = f;
        f.goal = f.start.clone();
        let p = f.cspace_problem().unwrap();
        for seed in 0..3 {
            let params = RrtConnectParams {
                seed,
                ..Default::default()
            };
            let sol = RrtConnect::new(params)
                .solve(&p, IterationLimit(1000))
                .unwrap();
            assert_trivial(&sol, p.start(), &format!("{} single seed {seed}", f.name));
            assert_eq!(sol.path.check(&p), Ok(()));
            for (threads, race) in [
                (2, Race::FewestIterations { solo_iterations: 0 }),
                (
                    3,
                    Race::FewestIterations {
                        solo_iterations: 1000,
                    },
                ),
                (
                    2,
                    Race::FirstToConnect {
                        solo: std::time::Duration::ZERO,
                        skip_when_busy: false,
                    },
                ),
                (3, Race::default()),
            ] {
                let sol = ParallelRrtConnect::new(ParallelParams {
                    rrt: params,
                    threads,
                    race,
                })
                .solve(&p, IterationLimit(1000))
                .unwrap();
                assert_trivial(
                    &sol,
                    p.start(),
                    &format!("{} parallel {threads} {race:?}", f.name),
                );
            }
            let sol = RrtConnect::new(params)
                .solve(&f.cspace_problem_exact().unwrap(), IterationLimit(1000))
                .unwrap();
            assert_trivial(&sol, p.start(), &format!("{} exact motions", f.name));
        }
    }
}

#[test]
fn start_equal_to_goal_but_invalid_is_still_an_error() {
    let space = RealVectorSpace::new(vec![-1.0; 2], vec![1.0; 2]).unwrap();
    let free = |q: &[f64]| q[0] > 0.0;
    assert_eq!(
        Problem::new(space, free, vec![-0.5, 0.0], vec![-0.5, 0.0]).err(),
        Some(PlanError::InvalidStart {
            defect: StateDefect::Invalid { contact: None }
        })
    );
}
