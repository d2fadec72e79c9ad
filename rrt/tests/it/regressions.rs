//! STYLE G7 (`rrt_plan_2d`) as a property test: arbitrary box obstacles, start and goal
//! (non-finite values included), a small iteration cap. The result is an exact path that passes
//! `Path::check` with exact endpoints, a valid approximate path, or a documented error. This is
//! the openrr/rrt class of bug (unchecked connection edges).

use proptest::prelude::*;
use splice_rrt::{
    IterationLimit, PlanError, Planner, Problem, RealVectorSpace, RrtConnect, RrtConnectParams,
};

fn coord() -> impl Strategy<Value = f64> {
    prop_oneof![
        8 => -1.2f64..1.2,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]
    #[test]
    fn rrt_plan_2d(
        boxes in prop::collection::vec((-1.0f64..1.0, -1.0f64..1.0, 0.0f64..0.6, 0.0f64..0.6), 0..12),
        start in (coord(), coord()),
        goal in (coord(), coord()),
        cap in 0u64..2000,
        seed in any::<u64>(),
    ) {
        let free = move |q: &[f64]| {
            boxes.iter().all(|&(x, y, w, h)| !(q[0] >= x && q[0] <= x + w && q[1] >= y && q[1] <= y + h))
        };
        let space = RealVectorSpace::new(vec![-1.0; 2], vec![1.0; 2]).unwrap();
        let problem = match Problem::new(space, free, vec![start.0, start.1], vec![goal.0, goal.1]) {
            Ok(p) => p,
            Err(e) => {
                prop_assert!(
                    matches!(e, PlanError::InvalidStart { .. } | PlanError::InvalidGoal { .. } | PlanError::NonFinite { .. }),
                    "{e:?}"
                );
                return Ok(());
            }
        };
        let mut rrt = RrtConnect::new(RrtConnectParams { seed, ..Default::default() });
        let sol = rrt.solve(&problem, IterationLimit(cap)).unwrap();
        prop_assert!(sol.stats.iterations <= cap);
        prop_assert_eq!(sol.path.state(0), problem.start());
        if sol.is_exact() {
            prop_assert_eq!(sol.path.check(&problem), Ok(()));
        } else {
            let tail = sol.path.state(sol.path.len() - 1).to_vec();
            let sub = Problem::new(problem.space().clone(), problem.checker().clone(), problem.start().to_vec(), tail);
            prop_assert_eq!(sol.path.check(&sub.unwrap()), Ok(()));
        }
    }
}
