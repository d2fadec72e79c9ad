//! Planning inputs of docs/ROBUSTNESS.md (`splice-rrt` rows) that `files::bad_files_give_typed_errors`
//! does not already cover: an unsolvable problem, degenerate obstacles, odd budgets.

use std::time::{Duration, Instant};

use splice_rrt::{
    PlanError, Planner, ProblemFile, RrtConnect, RrtConnectParams, TimeLimit, ValidityChecker,
    defaults,
};

/// `cspace_2d_open` with its obstacles replaced by `obstacles` (centre, radius).
fn with_obstacles(obstacles: &[([f64; 2], f64)]) -> Result<ProblemFile, PlanError> {
    let mut v: serde_json::Value =
        serde_json::from_str(include_str!("../problems/cspace_2d_open.json")).unwrap();
    v["obstacles"] = obstacles
        .iter()
        .map(|(c, r)| serde_json::json!({"center": c, "radius": r}))
        .collect();
    ProblemFile::from_json_str(&v.to_string())
}

/// A wall of overlapping discs across the whole box at x = 0: start and goal are valid, and no
/// path joins them.
fn walled() -> ProblemFile {
    let wall: Vec<([f64; 2], f64)> = (0..=20)
        .map(|i| ([0.0, -1.0 + 0.1 * f64::from(i)], 0.08))
        .collect();
    with_obstacles(&wall).unwrap()
}

#[test]
fn an_unsolvable_problem_returns_unsolved_within_its_budget_with_a_valid_partial_path() {
    let p = walled().cspace_problem().unwrap();
    let limit = Duration::from_millis(200);
    let t = Instant::now();
    let sol = RrtConnect::new(RrtConnectParams::default())
        .solve(&p, TimeLimit::new(limit))
        .unwrap();
    assert!(
        t.elapsed() < limit + defaults::TIME_LIMIT_MARGIN,
        "{:?}",
        t.elapsed()
    );
    assert!(!sol.is_exact());
    // every state of the approximate path is valid and on the start's side of the wall
    for q in sol.path.to_vecs() {
        assert!(p.checker().is_valid(&q), "{q:?}");
        assert!(q[0] < 0.0, "crossed the wall at {q:?}");
    }
    assert!(sol.stats.goal_distance > 0.0);
}

#[test]
fn a_zero_time_limit_returns_at_once() {
    let p = walled().cspace_problem().unwrap();
    for limit in [
        TimeLimit::seconds(0.0),
        TimeLimit::seconds(-1.0),
        TimeLimit::seconds(f64::NAN),
    ] {
        let t = Instant::now();
        let sol = RrtConnect::new(RrtConnectParams::default())
            .solve(&p, limit)
            .unwrap();
        assert!(
            t.elapsed() < defaults::TIME_LIMIT_MARGIN,
            "{:?}",
            t.elapsed()
        );
        assert!(!sol.is_exact());
    }
}

#[test]
fn a_zero_radius_obstacle_is_a_point_and_a_negative_one_is_refused() {
    // radius 0: a point; valid means strictly outside, so only the centre itself is invalid
    let p = with_obstacles(&[([0.5, 0.5], 0.2), ([0.0, 0.0], 0.0)])
        .unwrap()
        .cspace_problem()
        .unwrap();
    assert!(!p.checker().is_valid(&[0.0, 0.0]));
    assert!(p.checker().is_valid(&[1e-9, 0.0]));
    let e = with_obstacles(&[([0.5, 0.5], 0.2), ([0.0, 0.0], -0.1)]).unwrap_err();
    assert!(
        matches!(e, PlanError::InvalidRadius { index: 1, .. }),
        "{e:?}"
    );
}

#[test]
fn an_obstacle_of_the_wrong_dimension_is_named() {
    let mut v: serde_json::Value =
        serde_json::from_str(include_str!("../problems/cspace_2d_open.json")).unwrap();
    v["obstacles"][1]["center"] = serde_json::json!([0.1, 0.2, 0.3]);
    let e = ProblemFile::from_json_str(&v.to_string())
        .and_then(|f| f.cspace_problem())
        .unwrap_err();
    assert!(
        matches!(
            e,
            PlanError::DimensionMismatch {
                expected: 2,
                got: 3,
                ..
            }
        ),
        "{e:?}"
    );
}

#[test]
fn a_start_inside_an_obstacle_is_named_with_the_obstacle() {
    let mut f = walled();
    f.start = vec![0.0, 0.0];
    let e = f.cspace_problem().unwrap_err();
    assert!(e.to_string().contains("start state is invalid"), "{e}");
    assert!(matches!(e, PlanError::InvalidStart { .. }), "{e:?}");
}
