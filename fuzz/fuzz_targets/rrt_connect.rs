//! RRT-Connect (`splice_rrt::RrtConnect`) in 2-D with arbitrary bounds, up to 8 disc obstacles,
//! starts and goals, motion-check resolutions (state by state, in rake order with lazy or whole
//! edges, or exact segments), extension ranges, nearest-neighbour structures (SoA scan, linear
//! scan, kd-tree) and budgets.
//!
//! Invariants:
//! - the problem builds or says why not (bounds, obstacles, start or goal in collision);
//! - under an iteration budget (≤ 400, ranges ≥ 1 % of the extent) the planner reports at most that many iterations; an
//!   exact path passes `Path::check` (start and goal exact, bit for bit, every state and edge
//!   valid under the problem's motion validator); an approximate one starts at the start, bit
//!   for bit, with every edge valid; a fresh planner with the same seed returns the same path;
//! - under a time limit of a few milliseconds (with any resolution, even one that makes a single
//!   motion check endless) the call returns within the limit plus the documented
//!   `TIME_LIMIT_MARGIN`, plus 2 s of slack for a loaded machine (libFuzzer's own timeout is
//!   10 s), and an interrupted solve is never reported exact with an invalid path.
#![no_main]

use std::time::{Duration, Instant};

use arbitrary::Arbitrary;
use libfuzzer_sys::fuzz_target;
use splice_fuzz::{Num, check_message};
use splice_rrt::defaults::TIME_LIMIT_MARGIN;
use splice_rrt::{
    CheckStats, DiscreteMotionValidator, IterationLimit, KdTree, LinearScan, MotionValidator,
    NearestNeighbors, Path, Planner, Problem, RakeMotionValidator, RealVectorSpace, RrtConnect,
    RrtConnectParams, SoaScan, Solution, SphereWorld, StateSpace, TimeLimit, ValidityChecker,
};

#[derive(Debug, Arbitrary)]
enum Point {
    /// Fractions of the box.
    Inside(u8, u8),
    Raw(Num, Num),
}

#[derive(Debug, Arbitrary)]
enum Resolution {
    /// 2^-k for k in 0..=10: ordinary resolutions.
    Power(u8),
    Raw(Num),
}

#[derive(Debug, Arbitrary)]
struct Input {
    lower: [Num; 2],
    upper: [Num; 2],
    obstacles: Vec<(Point, Num)>,
    start: Point,
    goal: Point,
    resolution: Resolution,
    exact_motion: bool,
    range: Option<Num>,
    nn: u8,
    seed: u64,
    budget: u16,
    time_limit_ms: Option<u8>,
}

fn point(p: &Point, lo: &[f64], hi: &[f64]) -> Vec<f64> {
    match *p {
        Point::Inside(a, b) => {
            let f = |t: u8, i: usize| lo[i] + f64::from(t) / 255.0 * (hi[i] - lo[i]);
            vec![f(a, 0), f(b, 1)]
        }
        Point::Raw(a, b) => vec![a.0, b.0],
    }
}

fn edges_valid<S, V, M>(problem: &Problem<S, V, splice_rrt::Unconstrained, M>, path: &Path) -> bool
where
    S: StateSpace,
    V: ValidityChecker,
    M: MotionValidator<S>,
{
    let mut scratch = vec![0.0; problem.dimension()];
    let mut stats = CheckStats::default();
    let states: Vec<&[f64]> = path.states().collect();
    states.iter().all(|q| problem.is_valid(q, &mut stats))
        && states
            .windows(2)
            .all(|w| problem.check_motion(w[0], w[1], &mut scratch, &mut stats))
}

fn check_solution<S, V, M>(problem: &Problem<S, V, splice_rrt::Unconstrained, M>, sol: &Solution)
where
    S: StateSpace,
    V: ValidityChecker,
    M: MotionValidator<S>,
{
    if sol.is_exact() {
        if let Err(defect) = sol.path.check(problem) {
            panic!(
                "exact path fails its check: {defect:?}\n{:?}",
                sol.path.to_vecs()
            );
        }
    } else {
        assert!(!sol.path.is_empty(), "an empty approximate path");
        assert_eq!(
            sol.path.state(0),
            problem.start(),
            "approximate path does not start at the start"
        );
        assert!(
            edges_valid(problem, &sol.path),
            "approximate path with an invalid state or edge"
        );
    }
}

fn plan<N, M>(
    input: &Input,
    problem: &Problem<RealVectorSpace, SphereWorld, splice_rrt::Unconstrained, M>,
) where
    N: NearestNeighbors,
    M: MotionValidator<RealVectorSpace>,
{
    let params = RrtConnectParams {
        range: input.range.map(|r| r.0),
        seed: input.seed,
        // Both turn rules, both sampling rules and both edge rules, from the seed's low bits.
        strict_alternation: input.seed & 1 == 1,
        dynamic_domain: input.seed & 2 == 2,
        lazy_edges: input.seed & 4 == 4,
    };
    let mut planner = RrtConnect::<N>::with_nn(params);
    if let Some(ms) = input.time_limit_ms {
        let limit = Duration::from_millis(1 + u64::from(ms % 20));
        let started = Instant::now();
        let result = planner.solve(problem, TimeLimit::new(limit));
        let took = started.elapsed();
        assert!(
            took <= limit + TIME_LIMIT_MARGIN + Duration::from_secs(2),
            "a {limit:?} solve took {took:?}"
        );
        match result {
            Ok(sol) => check_solution(problem, &sol),
            Err(e) => check_message(&e),
        }
        return;
    }
    // Under an iteration budget only ordinary ranges (≥ 1 % of the extent): one CONNECT takes
    // up to extent / range steps, each scanning the tree, so a range of 10⁻⁶ of the extent makes
    // an execution take minutes, slow but not wrong. Small ranges are tried under a time limit.
    if problem.space().maximum_extent() * 1e-2 > params.range.unwrap_or(f64::INFINITY) {
        return;
    }
    let budget = u64::from(input.budget % 401);
    let sol = match planner.solve(problem, IterationLimit(budget)) {
        Ok(sol) => sol,
        Err(e) => return check_message(&e),
    };
    assert!(
        sol.stats.iterations <= budget,
        "{} iterations, budget {budget}",
        sol.stats.iterations
    );
    check_solution(problem, &sol);
    let mut fresh = RrtConnect::<N>::with_nn(params);
    let again = fresh
        .solve(problem, IterationLimit(budget))
        .expect("the same solve again");
    assert_eq!(again.path, sol.path, "same seed, different path");
    assert_eq!(again.status, sol.status);
}

fn with_nn<M: MotionValidator<RealVectorSpace>>(
    input: &Input,
    problem: &Problem<RealVectorSpace, SphereWorld, splice_rrt::Unconstrained, M>,
) {
    match input.nn % 3 {
        0 => plan::<SoaScan, M>(input, problem),
        1 => plan::<LinearScan, M>(input, problem),
        _ => plan::<KdTree, M>(input, problem),
    }
}

fuzz_target!(|input: Input| {
    if input.obstacles.len() > 8 {
        return;
    }
    let lower = vec![input.lower[0].0, input.lower[1].0];
    let upper = vec![input.upper[0].0, input.upper[1].0];
    let spheres: Vec<(Vec<f64>, f64)> = input
        .obstacles
        .iter()
        .map(|(c, r)| (point(c, &lower, &upper), r.0))
        .collect();
    let world = match SphereWorld::new(lower.clone(), upper.clone(), &spheres) {
        Ok(w) => w,
        Err(e) => return check_message(&e),
    };
    let space = match RealVectorSpace::new(lower.clone(), upper.clone()) {
        Ok(s) => s,
        Err(e) => return check_message(&e),
    };
    let resolution = match input.resolution {
        Resolution::Power(k) => 0.5f64.powi(i32::from(k % 11)),
        Resolution::Raw(r) => r.0,
    };
    // Without a clock, a resolution finer than 2^-10 of the extent makes one execution slow, not
    // wrong: such resolutions are tried under a time limit only.
    let coarse = resolution >= 0.5f64.powi(10); // false for NaN
    if input.time_limit_ms.is_none() && !coarse && !input.exact_motion {
        return;
    }
    let motion = match DiscreteMotionValidator::with_resolution(&space, resolution) {
        Ok(m) => m,
        Err(e) => return check_message(&e),
    };
    let start = point(&input.start, &lower, &upper);
    let goal = point(&input.goal, &lower, &upper);
    let problem = match Problem::new(space, world.clone(), start, goal) {
        Ok(p) => p,
        Err(e) => return check_message(&e),
    };
    if input.exact_motion {
        with_nn(&input, &problem.with_motion_validator(world));
    } else if input.seed & 8 == 8 {
        // The same rule in rake order: the validator with a lazy first pass.
        with_nn(&input, &problem.with_motion_validator(RakeMotionValidator::new(motion)));
    } else {
        with_nn(&input, &problem.with_motion_validator(motion));
    }
});
