//! Inputs the fuzzer (`fuzz/`, target `rrt_connect`) found, kept as tests: each failed before its
//! fix.

use splice_rrt::{
    IterationLimit, ParallelParams, ParallelRrtConnect, Planner, Problem, RealVectorSpace,
    RrtConnect, RrtConnectParams, SphereWorld,
};

/// Start (-0.0, 0.0) and goal (0.0, 0.0): equal numbers, different states. The planner took
/// them for start == goal and returned the start alone as an exact path, which `Path::check`
/// (ends bit for bit) rejected as not reaching the goal. Now the two are joined by a motion.
#[test]
fn a_start_of_negative_zero_is_not_the_goal() {
    let (lower, upper) = (vec![0.0, 0.0], vec![1e-8, 2.125]);
    let world = SphereWorld::new(lower.clone(), upper.clone(), &[]).unwrap();
    let space = RealVectorSpace::new(lower, upper).unwrap();
    let problem = Problem::new(space, world, vec![-0.0, 0.0], vec![0.0, 0.0]).unwrap();
    let params = RrtConnectParams {
        seed: 5086418402677248,
        ..Default::default()
    };
    for budget in [0, 1, 100] {
        let sol = RrtConnect::new(params)
            .solve(&problem, IterationLimit(budget))
            .unwrap();
        assert!(sol.stats.iterations <= budget);
        assert_eq!(sol.path.state(0)[0].to_bits(), (-0.0f64).to_bits());
        if sol.is_exact() {
            assert_eq!(sol.path.check(&problem), Ok(()), "budget {budget}");
        }
        if budget > 0 {
            assert!(
                sol.is_exact(),
                "budget {budget}: the goal is in plain sight"
            );
            assert_eq!(sol.path.len(), 2, "[start, goal]");
        }
        let parallel = ParallelRrtConnect::new(ParallelParams {
            rrt: params,
            threads: 2,
            solo_iterations: 0,
        })
        .solve(&problem, IterationLimit(budget))
        .unwrap();
        if parallel.is_exact() {
            assert_eq!(
                parallel.path.check(&problem),
                Ok(()),
                "parallel, budget {budget}"
            );
        }
    }
}
