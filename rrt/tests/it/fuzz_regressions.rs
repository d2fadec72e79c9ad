//! Inputs the fuzzer (`fuzz/`, target `rrt_connect`) found, kept as tests: each failed before its
//! fix.

use splice_rrt::{
    CheckStats, DiscreteMotionValidator, IterationLimit, MotionValidator, ParallelParams,
    ParallelRrtConnect, PlanError, Planner, Problem, Race, RealVectorSpace, RrtConnect,
    RrtConnectParams, SphereWorld,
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
            race: Race::FewestIterations { solo_iterations: 0 },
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

/// Target `rrt_connect` (a timeout): a range of 2.2e-16 in a box of extent 2.56 made one CONNECT
/// take ~10¹⁶ steps inside a single iteration, so a 10-iteration budget did not bound the solve.
/// Ranges below `MIN_RANGE_AS_EXTENT_FRACTION` of the extent are now a typed error.
#[test]
fn a_range_too_small_for_the_space_is_an_error() {
    let (lower, upper) = (vec![0.0, 0.0], vec![1e-8, 2.5625]);
    let world = SphereWorld::new(lower.clone(), upper.clone(), &[]).unwrap();
    let space = RealVectorSpace::new(lower, upper).unwrap();
    let goal = vec![2.0 / 255.0 * 1e-8, 0.0];
    let problem = Problem::new(space, world, vec![0.0, 0.0], goal).unwrap();
    let mut rrt = RrtConnect::new(RrtConnectParams {
        range: Some(f64::EPSILON),
        seed: 279275991990272,
        ..Default::default()
    });
    match rrt.solve(&problem, IterationLimit(10)) {
        Err(PlanError::InvalidParameter { name: "range", .. }) => {}
        other => panic!("{other:?}"),
    }
    // At the smallest accepted range the solve is bounded: one CONNECT is ≤ 10⁶ steps.
    let mut rrt = RrtConnect::new(RrtConnectParams {
        range: Some(2.6e-6),
        seed: 1,
        ..Default::default()
    });
    let sol = rrt.solve(&problem, IterationLimit(3)).unwrap();
    assert!(sol.stats.iterations <= 3);
}

/// A step the coordinates' rounding swallows (bounds at 10¹⁶, where one ulp is 2, and a range
/// of 10⁻⁴) made no progress, and a CONNECT would add the same state forever. Such a step is now
/// TRAPPED, and the solve ends within its budget.
#[test]
fn a_step_rounding_swallows_is_trapped() {
    let (lower, upper) = (vec![1e16, 1e16], vec![1e16 + 8.0, 1e16 + 8.0]);
    let world = SphereWorld::new(lower.clone(), upper.clone(), &[]).unwrap();
    let space = RealVectorSpace::new(lower, upper).unwrap();
    let problem =
        Problem::new(space, world, vec![1e16, 1e16], vec![1e16 + 8.0, 1e16 + 8.0]).unwrap();
    let mut rrt = RrtConnect::new(RrtConnectParams {
        range: Some(1.2e-5),
        seed: 3,
        ..Default::default()
    });
    let sol = rrt.solve(&problem, IterationLimit(50)).unwrap();
    assert!(sol.stats.iterations <= 50);
    assert!(!sol.is_exact());
    assert_eq!(sol.path.state(0), problem.start());
}

/// Target `rrt_connect`: a resolution of 3.8e-270 makes a motion's segment count saturate at
/// `usize::MAX`, and the coarse-to-fine visit overflowed `i + step` after its first state (a
/// panic with overflow checks, a wrapped index without). The visit now stops at the end of the
/// index range, and the check goes on with the next, finer stride.
#[test]
fn a_saturated_segment_count_does_not_overflow() {
    use std::cell::Cell;
    let space = RealVectorSpace::new(vec![0.0, 0.0], vec![2.8e-7, 0.5]).unwrap();
    let mv = DiscreteMotionValidator::with_resolution(&space, 3.786221906975094e-270).unwrap();
    assert_eq!(mv.segment_count(0.5), usize::MAX);
    // Valid for the first three interior states, then not: the visit must get past the end of
    // its first stride (i = 2⁶³, then i + 2⁶³ overflows) to see the fourth.
    let calls = Cell::new(0u32);
    let checker = |_: &[f64]| {
        calls.set(calls.get() + 1);
        calls.get() <= 4
    };
    let mut scratch = [0.0; 2];
    let mut stats = CheckStats::default();
    let ok = mv.check_motion(
        &space,
        &checker,
        &[0.0, 0.0],
        &[0.0, 0.5],
        &mut scratch,
        &mut stats,
    );
    assert!(!ok);
    assert_eq!(calls.get(), 5, "the end state, then four interior states");
}

/// A rake at a resolution of 2e-306 of the extent: the motion's state count saturates at
/// `usize::MAX`, and the step past the last run of a round overflowed (a panic with overflow
/// checks, an index out of bounds without them). Found once the target checked edges in rake
/// order, lazily: a first pass is one round, so it returns at once.
#[test]
fn a_rake_round_of_a_saturated_count_ends_at_its_last_run() {
    use splice_rrt::{FirstPass, RakeMotionValidator};
    let space = RealVectorSpace::new(vec![-7.1875, 0.0], vec![0.0625, 0.25]).unwrap();
    let rake = RakeMotionValidator::with_max_step(2e-306).unwrap();
    let seen = std::cell::Cell::new(0usize);
    let free = |_: &[f64]| {
        seen.set(seen.get() + 1);
        true
    };
    let (mut scratch, mut stats) = ([0.0; 2], CheckStats::default());
    let (a, b) = ([-5.8e-7, 0.0], [-7.0, 0.2]);
    let first =
        rake.check_motion_first_pass(&space, &free, &a, &b, false, &mut scratch, &mut stats);
    assert_eq!(first, FirstPass::Pending);
    assert_eq!(
        seen.get(),
        8,
        "one round: the end and 7 states spread along the motion"
    );
}
