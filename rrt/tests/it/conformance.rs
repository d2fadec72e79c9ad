//! The public conformance checkers on this crate's own planners.

use splice_rrt::check;
use splice_rrt::{KdTree, LinearScan, RrtConnect, RrtConnectParams, SoaScan};

use crate::common::cspace_files;

#[test]
fn rrt_connect_passes_the_planner_sequence() {
    for f in cspace_files()
        .into_iter()
        .filter(|f| f.level.as_deref() != Some("narrow"))
    {
        let p = f.cspace_problem().unwrap();
        let params = RrtConnectParams {
            seed: 11,
            ..Default::default()
        };
        check::planner(&mut RrtConnect::<KdTree>::with_nn(params), &p, 100_000).unwrap();
        check::planner(&mut RrtConnect::<LinearScan>::with_nn(params), &p, 100_000).unwrap();
        check::planner(&mut RrtConnect::<SoaScan>::with_nn(params), &p, 100_000).unwrap();
    }
}

#[test]
fn never_valid_checker_returns_within_budget() {
    for dim in [1, 2, 7] {
        check::planner_terminates(
            &mut RrtConnect::new(RrtConnectParams::default()),
            dim,
            2_000,
        )
        .unwrap();
    }
}

#[test]
fn nearest_neighbour_structures_give_the_same_paths() {
    for f in cspace_files()
        .into_iter()
        .filter(|f| f.level.as_deref() != Some("narrow"))
    {
        let p = f.cspace_problem().unwrap();
        for seed in 0..10 {
            let params = RrtConnectParams {
                seed,
                ..Default::default()
            };
            use splice_rrt::{IterationLimit, Planner};
            let a = RrtConnect::<KdTree>::with_nn(params)
                .solve(&p, IterationLimit(100_000))
                .unwrap();
            let b = RrtConnect::<LinearScan>::with_nn(params)
                .solve(&p, IterationLimit(100_000))
                .unwrap();
            assert_eq!(a.path, b.path, "{} seed {seed}", f.name);
        }
    }
}

#[test]
fn zero_range_is_a_typed_error() {
    use splice_rrt::{IterationLimit, PlanError, Planner};
    let f = &cspace_files()[0];
    let p = f.cspace_problem().unwrap();
    for r in [0.0, -1.0, f64::NAN] {
        let mut rrt = RrtConnect::new(RrtConnectParams {
            range: Some(r),
            seed: 0,
            ..Default::default()
        });
        assert!(matches!(
            rrt.solve(&p, IterationLimit(10)),
            Err(PlanError::InvalidParameter { name: "range", .. })
        ));
    }
}
