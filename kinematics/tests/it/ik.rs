//! FK → IK round trips and IK failure reporting.

use nalgebra::Vector3;
use proptest::prelude::*;
use splice_kinematics::check::{TargetKind, ik_round_trip};
use splice_kinematics::ik::{DlsIk, IkError, IkParams, IkSolver, IkTarget};
use splice_kinematics::{KinError, Kinematics, Robot};

use crate::strategies::builtin_and_config;

const TRIALS: usize = 200;

fn round_trip(robot: &Robot, kind: TargetKind) {
    let rep = ik_round_trip(
        &DlsIk::default(),
        &robot.chain,
        kind,
        TRIALS,
        0.3,
        (1e-6, 1e-6),
        7,
    )
    .unwrap();
    assert!(
        rep.successes * 100 >= rep.trials * 99,
        "{} {kind:?}: {}/{} round trips",
        robot.name,
        rep.successes,
        rep.trials
    );
    assert!(rep.worst_pos_err < 1e-6);
}

#[test]
fn katana_round_trips() {
    let k = Robot::katana();
    for kind in [TargetKind::Position, TargetKind::Pose, TargetKind::Upright] {
        round_trip(&k, kind);
    }
}

#[test]
fn panda_round_trips() {
    let p = Robot::panda();
    for kind in [TargetKind::Position, TargetKind::Pose, TargetKind::Upright] {
        round_trip(&p, kind);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    /// Whatever IK returns as a success is inside the limits and reproduces the target.
    #[test]
    fn successes_are_real((robot, q) in builtin_and_config(), dq in prop::collection::vec(-0.3..0.3f64, 7)) {
        let goal = robot.chain.forward(&q).unwrap();
        let seed: Vec<f64> = q.iter().zip(&dq).map(|(a, b)| a + b).collect();
        if let Ok(sol) = DlsIk::default().solve(&robot.chain, &IkTarget::Pose(goal), &seed) {
            prop_assert!(robot.chain.check_limits(&sol.q).is_ok());
            let got = robot.chain.forward(&sol.q).unwrap();
            prop_assert!((got.translation.vector - goal.translation.vector).norm() < 1e-6);
            prop_assert!(got.rotation.angle_to(&goal.rotation) < 1e-6);
        }
    }
}

#[test]
fn unreachable_target_returns_best_attempt() {
    let k = Robot::katana();
    let far = IkTarget::Position(Vector3::new(2.0, 0.0, 0.2));
    let params = IkParams {
        attempts: 3,
        ..IkParams::default()
    };
    match (DlsIk { params }).solve(&k.chain, &far, &[0.0; 5]) {
        Err(IkError::NotConverged {
            pos_err, best_q, ..
        }) => {
            // Best reach ≈ 2.0 − (0.19 + 0.139 + 0.3028).
            assert!(pos_err > 1.3 && pos_err < 1.4, "pos_err = {pos_err}");
            assert!(k.chain.check_limits(&best_q).is_ok());
        }
        other => panic!("expected NotConverged, got {other:?}"),
    }
}

#[test]
fn bad_ik_input_is_typed() {
    let k = Robot::katana();
    let ik = DlsIk::default();
    let t = IkTarget::Position(Vector3::new(0.3, 0.0, 0.3));
    assert_eq!(
        ik.solve(&k.chain, &t, &[0.0; 4]),
        Err(IkError::Kin(KinError::DofMismatch {
            expected: 5,
            got: 4
        }))
    );
    assert_eq!(
        ik.solve(
            &k.chain,
            &IkTarget::Position(Vector3::new(f64::NAN, 0.0, 0.0)),
            &[0.0; 5]
        ),
        Err(IkError::NonFiniteTarget)
    );
    let bad = DlsIk {
        params: IkParams {
            pos_tol: -1.0,
            ..IkParams::default()
        },
    };
    assert!(matches!(
        bad.solve(&k.chain, &t, &[0.0; 5]),
        Err(IkError::InvalidParameter {
            name: "pos_tol",
            ..
        })
    ));
}

#[test]
fn same_seed_same_answer() {
    let p = Robot::panda();
    let goal = p
        .chain
        .forward(&[0.5, 0.3, -0.2, -1.5, 0.4, 1.2, 0.1])
        .unwrap();
    let ik = DlsIk::default();
    let a = ik.solve(
        &p.chain,
        &IkTarget::Pose(goal),
        &[0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0],
    );
    let b = ik.solve(
        &p.chain,
        &IkTarget::Pose(goal),
        &[0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0],
    );
    assert_eq!(a, b);
}

#[test]
fn tilt_error_ignores_yaw() {
    use nalgebra::{UnitQuaternion, Vector3};
    use splice_kinematics::Pose;
    use splice_kinematics::ik::tilt_error;
    let up = Vector3::z_axis();
    let yawed = Pose::from_parts(
        Vector3::zeros().into(),
        UnitQuaternion::from_euler_angles(0.0, 0.0, 1.2),
    );
    assert!(tilt_error(&yawed, &up).norm() < 1e-15);
    let tilted = Pose::from_parts(
        Vector3::zeros().into(),
        UnitQuaternion::from_euler_angles(0.3, 0.0, 1.2),
    );
    assert!((tilt_error(&tilted, &up).norm() - 0.3).abs() < 1e-12);
}
