//! Path simplification keeps paths valid and makes them shorter.

use splice_rrt::simplify::interpolate;
use splice_rrt::{
    CheckStats, IterationLimit, Planner, RrtConnect, RrtConnectParams, Simplifier, SimplifyParams,
    StateSpace,
};

use crate::common::cspace_files;

#[test]
fn simplified_paths_stay_valid_and_get_shorter() {
    for f in cspace_files() {
        let p = f.cspace_problem().unwrap();
        let step = f.motion_validator().unwrap().max_step();
        for seed in 0..10 {
            let mut rrt = RrtConnect::new(RrtConnectParams {
                seed,
                ..Default::default()
            });
            let sol = rrt.solve(&p, IterationLimit(3_000_000)).unwrap();
            assert!(sol.is_exact(), "{} seed {seed}", f.name);
            let mut path = sol.path.clone();
            let params = SimplifyParams {
                seed,
                interpolate_to: Some(step),
                ..Default::default()
            };
            let rep = Simplifier::new(params).simplify(&p, &mut path);
            assert_eq!(path.check(&p), Ok(()), "{} seed {seed}", f.name);
            assert!(
                rep.length_after <= rep.length_before + 1e-9,
                "{} seed {seed}",
                f.name
            );
            assert!((rep.length_after - path.length(p.space())).abs() < 1e-9);
            // Interpolated: no edge longer than the step, except edges that could not be split.
            let long = path
                .states()
                .zip(path.states().skip(1))
                .filter(|(a, b)| p.space().distance(a, b) > step * (1.0 + 1e-9))
                .count();
            assert!(
                long * 10 <= path.len(),
                "{} seed {seed}: {long} long edges of {}",
                f.name,
                path.len()
            );
        }
    }
}

#[test]
fn interpolation_subdivides_free_edges() {
    let f = &cspace_files()[0];
    let p = f.cspace_problem().unwrap();
    let mut path = splice_rrt::Path::from_states(2, [p.start(), p.goal()]);
    // The straight start → goal edge of cspace_2d_open crosses the central sphere: kept as is.
    let mut st = CheckStats::default();
    assert_eq!(interpolate(&p, &mut path, 0.05, &mut st), 1);
    assert_eq!(path.len(), 2);
    let r = f.reference_solution.as_ref().unwrap();
    let mut path = splice_rrt::Path::from_states(2, r.path.iter().map(Vec::as_slice));
    assert_eq!(interpolate(&p, &mut path, 0.05, &mut st), 0);
    assert!(path.len() > r.path.len() * 5);
    assert_eq!(path.check(&p), Ok(()));
}
