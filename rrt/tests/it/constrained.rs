//! Planning under an equality constraint with Newton projection (OpenRAVE semantics).

use splice_rrt::{
    EqualityFunction, IterationLimit, NewtonProjection, Planner, Problem, ProjectionParams,
    RealVectorSpace, RrtConnect, RrtConnectParams, Simplifier, SimplifyParams,
};

/// The unit sphere in ℝ³: f(q) = |q|² − 1.
#[derive(Debug)]
struct UnitSphere;

impl EqualityFunction for UnitSphere {
    fn outputs(&self) -> usize {
        1
    }
    fn value(&self, q: &[f64], out: &mut [f64]) {
        out[0] = q.iter().map(|x| x * x).sum::<f64>() - 1.0;
    }
    fn jacobian(&self, q: &[f64], out: &mut [f64]) {
        for (o, x) in out.iter_mut().zip(q) {
            *o = 2.0 * x;
        }
    }
}

#[test]
fn plans_on_the_sphere_around_an_obstacle() {
    let space = RealVectorSpace::new(vec![-1.5; 3], vec![1.5; 3]).unwrap();
    // A ball at (1, 0, 0) blocks the short arc from start to goal.
    let free = |q: &[f64]| (q[0] - 1.0).powi(2) + q[1] * q[1] + q[2] * q[2] > 0.25;
    let start = vec![0.6, -0.8, 0.0];
    let goal = vec![0.6, 0.8, 0.0];
    let proj = NewtonProjection::new(UnitSphere, 3, ProjectionParams::default()).unwrap();
    let problem = Problem::new(space, free, start, goal)
        .unwrap()
        .with_constraint(proj)
        .unwrap();
    let mut ok = 0;
    for seed in 0..20 {
        let mut rrt = RrtConnect::new(RrtConnectParams {
            range: Some(0.15),
            seed,
            ..Default::default()
        });
        let sol = rrt.solve(&problem, IterationLimit(20_000)).unwrap();
        if !sol.is_exact() {
            continue;
        }
        ok += 1;
        // Path::check tests every state and every interpolated edge state against the
        // constraint's edge tolerance.
        assert_eq!(sol.path.check(&problem), Ok(()));
        for s in sol.path.states() {
            let r = s.iter().map(|x| x * x).sum::<f64>().sqrt();
            assert!((r - 1.0).abs() < 1e-4, "vertex off the sphere: |q| = {r}");
        }
        let mut path = sol.path.clone();
        Simplifier::new(SimplifyParams {
            seed,
            ..Default::default()
        })
        .simplify(&problem, &mut path);
        assert_eq!(path.check(&problem), Ok(()));
    }
    assert!(ok >= 19, "{ok}/20");
    // A goal off the sphere is refused.
    let space = RealVectorSpace::new(vec![-1.5; 3], vec![1.5; 3]).unwrap();
    let proj = NewtonProjection::new(UnitSphere, 3, ProjectionParams::default()).unwrap();
    let bad = Problem::new(space, free, vec![0.6, -0.8, 0.0], vec![0.0, 0.0, 1.2])
        .unwrap()
        .with_constraint(proj);
    assert!(matches!(
        bad.err(),
        Some(splice_rrt::PlanError::InvalidGoal {
            defect: splice_rrt::StateDefect::ViolatesConstraint
        })
    ));
}
