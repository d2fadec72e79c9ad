use splice_hybrid::HybridError;
use splice_hybrid::arm::{RobotSpec, robot_problem, robot_problem_in_dir};
use splice_kinematics::KinError;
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
    let r = robot_problem(&file);
    assert!(r.as_ref().is_err_and(HybridError::is_invalid_endpoint));
    match r {
        Err(HybridError::EndpointInCollision { endpoint, contact }) => {
            assert_eq!(endpoint, "start");
            assert!(contact.contains("touches"), "{contact}");
        }
        other => panic!("expected a start collision, got {other:?}"),
    }
}

#[test]
fn refuses_unknown_robots_wrong_dimensions_and_cspace_files() {
    // Without a URDF in `robot.model` the body is the built-in robot of that name.
    let builtin = |name: &str| {
        let mut file = cage();
        edit_robot(&mut file, |spec| {
            spec.name = name.into();
            spec.model = String::new();
            spec.n_spheres = None;
            spec.lower.clear();
            spec.upper.clear();
        });
        file
    };
    let r = robot_problem(&builtin("r2d2"));
    assert!(
        matches!(&r, Err(HybridError::Kinematics(KinError::UnknownRobot { name })) if name == "r2d2"),
        "{r:?}"
    );
    assert!(
        !r.is_err_and(|e| e.is_invalid_endpoint()),
        "a bad body is not an answer"
    );
    let r = robot_problem(&builtin("katana"));
    assert!(
        matches!(
            r,
            Err(HybridError::DimensionMismatch {
                expected: 5,
                got: 7,
                ..
            })
        ),
        "{r:?}"
    );

    let mut file = cage();
    edit_robot(&mut file, |s| s.dof = 6);
    let r = robot_problem(&file);
    assert!(
        matches!(
            r,
            Err(HybridError::DimensionMismatch {
                what: "robot.dof",
                expected: 7,
                got: 6
            })
        ),
        "{r:?}"
    );

    let mut file = cage();
    file.kind = splice_rrt::ProblemKind::Cspace;
    let r = robot_problem(&file);
    assert!(
        matches!(r, Err(HybridError::NotARobotProblem { .. })),
        "{r:?}"
    );
}

#[test]
fn a_named_body_is_never_replaced_by_another() {
    // The file says 59 spheres but names no URDF: the built-in Panda's capsules are refused.
    let mut file = cage();
    edit_robot(&mut file, |s| s.model = "the Panda".into());
    let r = robot_problem(&file);
    assert!(
        matches!(r, Err(HybridError::BodyMismatch { expected: 59, .. })),
        "{r:?}"
    );
    // A URDF named by a relative path needs the file's directory, and must exist there.
    let mut file = cage();
    edit_robot(&mut file, |s| {
        s.model = "body from (robots/missing.urdf)".into();
    });
    let r = robot_problem(&file);
    assert!(
        matches!(&r, Err(HybridError::BodyUnavailable { model, .. }) if model == "robots/missing.urdf"),
        "{r:?}"
    );
    let dir = std::env::temp_dir();
    let r = robot_problem_in_dir(&file, Some(&dir));
    assert!(
        matches!(&r, Err(HybridError::BodyUnavailable { reason, .. }) if reason.contains("cannot read")),
        "{r:?}"
    );
}

#[test]
fn a_urdf_next_to_the_problem_is_loaded() {
    // Seven revolute joints and no collision shapes: every configuration in limits is valid.
    let mut urdf = String::from(r#"<robot name="seven"><link name="l0"/>"#);
    for i in 1..=7 {
        urdf += &format!(
            r#"<link name="l{i}"/><joint name="j{i}" type="revolute"><parent link="l{}"/>
               <child link="l{i}"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>
               <limit lower="-4" upper="4"/></joint>"#,
            i - 1
        );
    }
    urdf += "</robot>";
    let dir = std::env::temp_dir().join(format!("splice-hybrid-urdf-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("seven.urdf"), urdf).unwrap();
    let mut file = cage();
    edit_robot(&mut file, |spec| {
        spec.model = "seven.urdf".into();
        spec.n_spheres = None;
        spec.lower.clear();
        spec.upper.clear();
    });
    let problem = robot_problem_in_dir(&file, Some(&dir)).unwrap();
    assert_eq!(problem.checker().collision().robot().name, "seven");
    // The configuration that hits the cage's spheres with the Panda is valid for this body.
    assert!(
        problem
            .checker()
            .is_valid(&[0.0, 1.0, 0.0, -1.2, 0.0, 2.0, 0.785])
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_endpoint_outside_the_limits_is_reported_as_such() {
    let mut file = cage();
    // Joint 4 of the file's limits is [-3.1416, 0.0873].
    file.goal[3] = 0.5;
    let r = robot_problem(&file);
    assert!(r.as_ref().is_err_and(HybridError::is_invalid_endpoint));
    match r {
        Err(HybridError::EndpointOutOfLimits {
            endpoint,
            joint,
            name,
            value,
            lo,
            hi,
        }) => {
            assert_eq!(
                (endpoint, joint, name.as_str()),
                ("goal", 3, "panda_joint4")
            );
            let spec = RobotSpec::from_problem(&cage()).unwrap();
            assert_eq!(
                [value, lo, hi].map(f64::to_bits),
                [0.5, spec.lower[3], spec.upper[3]].map(f64::to_bits)
            );
        }
        other => panic!("expected the goal outside the limits, got {other:?}"),
    }
}

/// Edits the typed robot section of a problem file and writes it back as the file's raw JSON.
fn edit_robot(file: &mut splice_rrt::ProblemFile, f: impl FnOnce(&mut RobotSpec)) {
    let mut spec = RobotSpec::from_problem(file).unwrap();
    f(&mut spec);
    file.robot = Some(serde_json::to_value(&spec).unwrap());
}
