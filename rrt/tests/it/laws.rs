//! Algebraic laws, by proptest.

use proptest::prelude::*;
use rand::SeedableRng;
use splice_rrt::{
    CheckStats, DiscreteMotionValidator, KdTree, LinearScan, MotionValidator, NearestNeighbors,
    RealVectorSpace, SphereWorld, StateSpace, check,
};

fn space_strategy() -> impl Strategy<Value = RealVectorSpace> {
    (1usize..8).prop_flat_map(|d| {
        (
            prop::collection::vec(-10.0f64..10.0, d),
            prop::collection::vec(0.01f64..5.0, d),
            prop::collection::vec(0.1f64..4.0, d),
        )
            .prop_map(|(lo, width, w)| {
                let hi = lo.iter().zip(&width).map(|(l, wd)| l + wd).collect();
                RealVectorSpace::with_weights(lo, hi, w).unwrap()
            })
    })
}

proptest! {
    #[test]
    fn real_vector_spaces_pass_sanity_checks(space in space_strategy(), seed in any::<u64>()) {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        prop_assert_eq!(check::state_space(&space, &mut rng, 20), Ok(()));
    }

    /// A segment outside the sphere (exact test) passes the discrete rule; a segment the discrete
    /// rule rejects is rejected by the exact test.
    #[test]
    fn exact_segment_test_is_stricter_than_the_discrete_rule(
        a in prop::collection::vec(-1.0f64..1.0, 3),
        b in prop::collection::vec(-1.0f64..1.0, 3),
        c in prop::collection::vec(-1.0f64..1.0, 3),
        r in 0.01f64..0.6,
        step in 0.005f64..0.2,
    ) {
        let world = SphereWorld::new(vec![-1.0; 3], vec![1.0; 3], &[(c, r)]).unwrap();
        let space = RealVectorSpace::new(vec![-1.0; 3], vec![1.0; 3]).unwrap();
        let mv = DiscreteMotionValidator::with_max_step(step).unwrap();
        let mut scratch = [0.0; 3];
        let mut st = CheckStats::default();
        use splice_rrt::ValidityChecker;
        prop_assume!(world.is_valid(&a));
        let discrete = mv.check_motion(&space, &world, &a, &b, &mut scratch, &mut st);
        let exact = world.is_valid(&b) && world.segment_is_free(&a, &b);
        prop_assert!(!exact || discrete);
        let exact_mv = <SphereWorld as MotionValidator<RealVectorSpace>>::check_motion(&world, &space, &world, &a, &b, &mut scratch, &mut st);
        prop_assert_eq!(exact, exact_mv);
    }

    #[test]
    fn kd_tree_finds_the_nearest_state(
        pts in prop::collection::vec(prop::collection::vec(-1.0f64..1.0, 4), 1..200),
        q in prop::collection::vec(-1.0f64..1.0, 4),
    ) {
        let space = RealVectorSpace::with_weights(vec![-1.0; 4], vec![1.0; 4], vec![1.0, 2.0, 0.5, 1.0]).unwrap();
        let mut data = Vec::new();
        let mut kd = KdTree::default();
        for (id, p) in pts.iter().enumerate() {
            data.extend_from_slice(p);
            kd.insert(&space, &data, id);
        }
        let a = kd.nearest(&space, &data, &q);
        let b = LinearScan.nearest(&space, &data, &q);
        let da = space.distance_squared(&pts[a], &q);
        let db = space.distance_squared(&pts[b], &q);
        prop_assert!(da <= db);
    }
}
