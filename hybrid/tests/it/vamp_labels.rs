//! The robot checker against the labels VAMP gave the sphere-cage file: independent of any
//! planner, it compares our answers with the file's own, configuration by configuration.
//!
//! Data: `tests/problems/robot_panda_sphere_cage.json`, a copy of the shared
//! `problems/robot_panda_sphere_cage.json` (1000 `validity_samples` labelled by
//! `vamp.panda.validate(q, env, check_bounds=True)` of vamp-planner 0.6.4, with
//! `valid_without_obstacles` labelled without the obstacles, and 5 `fk_reference`
//! configurations with VAMP's 59 world-frame spheres each, rounded to 6 decimals).

use splice_hybrid::arm::{
    ArmChecker, BodySource, FkReference, RobotSpec, body_source, robot_body, robot_problem,
};
use splice_kinematics::collision::ArmCollision;
use splice_kinematics::{Primitive, Robot};
use splice_rrt::{ProblemFile, ValidityChecker};

const CAGE: &str = include_str!("../problems/robot_panda_sphere_cage.json");

fn cage() -> ProblemFile {
    ProblemFile::from_json_str(CAGE).unwrap()
}

/// The file rounds to 6 decimals (5e-7) and VAMP computes in float32 (about 1e-7 m here).
const CENTRE_TOLERANCE: f64 = 2e-6;

#[test]
fn the_cage_names_the_spherized_panda_and_gets_it() {
    let file = cage();
    let spec = &RobotSpec::from_problem(&file).unwrap();
    assert_eq!(body_source(spec), BodySource::PandaSpherized);
    let robot = robot_body(spec, None).unwrap();
    assert_eq!(robot.name, "panda_spherized");
    assert_eq!(robot.shapes.len(), 59);
    // The file's limits (VAMP's), not libfranka's: joint 4's upper limit is +0.0873.
    let hi = splice_kinematics::Kinematics::limits(&robot.chain)[3].hi;
    assert_eq!(
        hi.to_bits(),
        0.0873f64.to_bits(),
        "joint 4 upper limit {hi}"
    );
}

#[test]
fn fk_reference_spheres_match_vamp() {
    let file = cage();
    let problem = robot_problem(&file).unwrap();
    let cc = problem.checker().collision();
    let robot = cc.robot();
    let refs = &FkReference::from_problem(&file).unwrap();
    assert_eq!(refs.len(), 5);
    let mut worst = 0.0f64;
    for (k, r) in refs.iter().enumerate() {
        assert_eq!(r.spheres_xyzr.len(), robot.shapes.len());
        let ours = cc.shape_positions(&r.q).unwrap();
        for (i, (s, p)) in r.spheres_xyzr.iter().zip(&ours).enumerate() {
            let Primitive::Sphere { radius } = robot.shapes[i].shape else {
                panic!("shape {i} is not a sphere");
            };
            // Radii: the URDF's decimals, exactly as the file prints them.
            assert_eq!(
                radius.to_bits(),
                s[3].to_bits(),
                "reference {k}, sphere {i}: radius {radius} vs {}",
                s[3]
            );
            for d in 0..3 {
                let e = (p[d] - s[d]).abs();
                worst = worst.max(e);
                assert!(
                    e <= CENTRE_TOLERANCE,
                    "reference {k}, sphere {i}: ours {p:?}, VAMP {s:?}"
                );
            }
        }
        assert_eq!(
            problem.checker().is_valid(&r.q),
            r.valid,
            "reference {k}: label"
        );
    }
    assert!(worst < CENTRE_TOLERANCE, "worst centre error {worst}");
}

/// Indices where `checker` disagrees with `labels`.
fn disagreements(checker: &ArmChecker, configs: &[Vec<f64>], labels: &[bool]) -> Vec<usize> {
    configs
        .iter()
        .zip(labels)
        .enumerate()
        .filter(|(_, (q, l))| checker.is_valid(q) != **l)
        .map(|(i, _)| i)
        .collect()
}

#[test]
fn all_1000_validity_labels_agree_with_vamp() {
    let file = cage();
    let samples = file.validity_samples.as_ref().unwrap();
    assert_eq!(samples.configs.len(), 1000);
    let problem = robot_problem(&file).unwrap();
    let checker = problem.checker();
    let bad = disagreements(checker, &samples.configs, &samples.valid);
    let explained: Vec<String> = bad
        .iter()
        .map(|&i| {
            format!(
                "#{i}: file {}, ours {:?}",
                samples.valid[i],
                checker.explain(&samples.configs[i])
            )
        })
        .collect();
    assert!(
        bad.is_empty(),
        "{} disagreements: {explained:#?}",
        bad.len()
    );
    // The labels are not all alike, so agreement is informative.
    let valid = samples.valid.iter().filter(|&&v| v).count();
    assert!(valid > 100 && valid < 900, "{valid} valid labels");
}

#[test]
fn all_1000_self_collision_labels_agree_with_vamp() {
    let file = cage();
    let samples = file.validity_samples.as_ref().unwrap();
    let labels = samples.valid_without_obstacles.as_ref().unwrap();
    let robot: Robot = robot_body(&RobotSpec::from_problem(&file).unwrap(), None).unwrap();
    let checker = ArmChecker::new(ArmCollision::new(&robot, &[], &[]).unwrap());
    let bad = disagreements(&checker, &samples.configs, labels);
    let explained: Vec<String> = bad
        .iter()
        .map(|&i| {
            format!(
                "#{i}: file {}, ours {:?}",
                labels[i],
                checker.explain(&samples.configs[i])
            )
        })
        .collect();
    assert!(
        bad.is_empty(),
        "{} disagreements: {explained:#?}",
        bad.len()
    );
    let self_colliding = labels.iter().filter(|&&v| !v).count();
    assert!(
        self_colliding > 10,
        "{self_colliding} self-colliding labels"
    );
}

#[test]
fn vectorised_sphere_centres_match_vamp_and_so_do_its_labels() {
    let file = cage();
    let problem = robot_problem(&file).unwrap();
    let spheres = problem
        .checker()
        .spheres()
        .expect("the 59-sphere body is checked vectorised");
    for (k, r) in FkReference::from_problem(&file).unwrap().iter().enumerate() {
        let ours = spheres.sphere_centres(&r.q).unwrap();
        for (i, (s, p)) in r.spheres_xyzr.iter().zip(&ours).enumerate() {
            for d in 0..3 {
                // f32 lanes: VAMP's own precision, within the file's rounding.
                assert!(
                    (p[d] - s[d]).abs() <= 2.0 * CENTRE_TOLERANCE,
                    "reference {k}, sphere {i}: ours {p:?}, VAMP {s:?}"
                );
            }
            assert!((p[3] - s[3]).abs() < 1e-7, "radius of sphere {i}");
        }
    }
    let samples = file.validity_samples.as_ref().unwrap();
    let bad = disagreements(problem.checker(), &samples.configs, &samples.valid);
    assert!(bad.is_empty(), "{} disagreements: {bad:?}", bad.len());
}
