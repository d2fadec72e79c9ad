use splice_hybrid::{HybridError, robot_problem};
use splice_rrt::{
    IterationLimit, Planner, ProblemFile, RrtConnect, RrtConnectParams, StateSpace, ValidityChecker,
};

const CAGE: &str = include_str!("../problems/robot_panda_sphere_cage.json");

fn cage() -> ProblemFile {
    ProblemFile::from_json_str(CAGE).unwrap()
}

#[test]
fn panda_sphere_cage_is_solved_with_valid_paths() {
    let file = cage();
    let problem = robot_problem(&file).unwrap();
    let fine_step = file.resolution * file.space().unwrap().maximum_extent() / 10.0;
    let mut solved = 0;
    for seed in 0..100 {
        let mut planner: RrtConnect = RrtConnect::new(RrtConnectParams {
            seed,
            ..Default::default()
        });
        let solution = planner.solve(&problem, IterationLimit(20_000)).unwrap();
        if !solution.is_exact() {
            continue;
        }
        solved += 1;
        let path = &solution.path;
        assert_eq!(path.state(0), file.start.as_slice());
        assert_eq!(path.state(path.len() - 1), file.goal.as_slice());
        // Re-check every edge at 10x the problem's resolution with the full arm checker.
        let states: Vec<&[f64]> = path.states().collect();
        for w in states.windows(2) {
            let d = problem.space().distance(w[0], w[1]);
            let n = (d / fine_step).ceil().max(1.0) as usize;
            for i in 0..=n {
                let t = i as f64 / n as f64;
                let q: Vec<f64> = w[0]
                    .iter()
                    .zip(w[1])
                    .map(|(a, b)| a + (b - a) * t)
                    .collect();
                assert!(
                    problem.checker().is_valid(&q),
                    "seed {seed}: invalid state {q:?}"
                );
            }
        }
    }
    assert!(solved >= 99, "solved {solved}/100");
}

#[test]
fn same_seed_same_path() {
    let problem = robot_problem(&cage()).unwrap();
    let solve = || {
        let mut p: RrtConnect = RrtConnect::new(RrtConnectParams {
            seed: 3,
            ..Default::default()
        });
        p.solve(&problem, IterationLimit(20_000))
            .unwrap()
            .path
            .to_vecs()
    };
    assert_eq!(solve(), solve());
}

#[test]
fn start_in_collision_names_the_link_and_the_obstacle() {
    let mut file = cage();
    // Arm reaching forward and down into the sphere at (0.55, 0, 0.25).
    file.start = vec![0.0, 1.0, 0.0, -1.2, 0.0, 2.0, 0.785];
    match robot_problem(&file) {
        Err(HybridError::EndpointInCollision { endpoint, contact }) => {
            assert_eq!(endpoint, "start");
            assert!(contact.contains("touches"), "{contact}");
        }
        other => panic!("expected a start collision, got {other:?}"),
    }
}

#[test]
fn refuses_unknown_robots_wrong_dimensions_and_cspace_files() {
    let mut file = cage();
    file.robot.as_mut().unwrap().name = "r2d2".into();
    assert!(matches!(
        robot_problem(&file),
        Err(HybridError::Kinematics(_))
    ));

    let mut file = cage();
    file.robot.as_mut().unwrap().name = "katana".into();
    assert!(matches!(
        robot_problem(&file),
        Err(HybridError::DimensionMismatch {
            expected: 5,
            got: 7,
            ..
        })
    ));

    let mut file = cage();
    file.kind = splice_rrt::ProblemKind::Cspace;
    assert!(matches!(
        robot_problem(&file),
        Err(HybridError::NotARobotProblem { .. })
    ));
}
