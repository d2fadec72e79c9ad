//! Damped pseudoinverse, null space and the differential step.

use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;
use splice_kinematics::pinv::{PinvParams, damped_pinv};
use splice_kinematics::{KinError, Kinematics, Robot};

use crate::strategies::builtin_and_config;

fn to_dmatrix<R: nalgebra::Dim, C: nalgebra::Dim, S: nalgebra::storage::Storage<f64, R, C>>(
    m: &nalgebra::Matrix<f64, R, C, S>,
) -> DMatrix<f64> {
    DMatrix::from_iterator(m.nrows(), m.ncols(), m.iter().copied())
}

proptest! {
    /// The null-space part of the step does not move the end effector to first order:
    /// J N z = 0, and a small step along N z moves the tool by O(ε²) only.
    #[test]
    fn nullspace_step_does_not_move_end_effector(
        (robot, q) in builtin_and_config(),
        z in prop::collection::vec(-1.0..1.0f64, 7),
    ) {
        let chain = &robot.chain;
        let n = chain.dof();
        let jp = chain.position_jacobian(&q).unwrap();
        let p = damped_pinv(&jp, &PinvParams::default()).unwrap();
        let z = DVector::from_column_slice(&z[..n]);
        let dq = p.step(&DVector::zeros(3), &z).unwrap();
        let jdq = &jp * &dq;
        prop_assert!(jdq.norm() < 1e-10 * (1.0 + dq.norm()), "J N z = {}", jdq.norm());
        let eps = 1e-4;
        let x0 = chain.forward(&q).unwrap().translation.vector;
        let q1: Vec<f64> = q.iter().zip(dq.iter()).map(|(a, b)| a + eps * b).collect();
        let x1 = chain.forward(&q1).unwrap().translation.vector;
        // Second-order bound: |Δx| ≤ C ε² |dq|² with C of order the arm's reach.
        prop_assert!((x1 - x0).norm() <= 2.0 * eps * eps * dq.norm_squared() + 1e-12);
    }

    /// Away from singularities the step tracks dx exactly (J J⁺ = I for full row rank).
    #[test]
    fn step_tracks_task_increment((robot, q) in builtin_and_config(), dx in prop::array::uniform3(-0.01..0.01f64)) {
        let jp = robot.chain.position_jacobian(&q).unwrap();
        let p = damped_pinv(&jp, &PinvParams::default()).unwrap();
        prop_assume!(p.damping.abs() < f64::EPSILON);
        let dx = DVector::from_column_slice(&dx);
        let dq = p.step(&dx, &DVector::zeros(robot.chain.dof())).unwrap();
        prop_assert!((&jp * dq - &dx).norm() < 1e-10);
    }
}

#[test]
fn damping_grows_toward_a_singularity_and_is_reported() {
    // Katana stretched out (q2 = q3 = q4 = 0) is a singularity of the position Jacobian.
    let k = Robot::katana();
    let mut last = -1.0;
    for bend in [0.5, 0.1, 0.02, 0.005, 0.0] {
        let q = [0.0, 0.3, bend, 0.0, 0.0];
        let p = damped_pinv(
            &k.chain.position_jacobian(&q).unwrap(),
            &PinvParams::default(),
        )
        .unwrap();
        assert!(
            p.damping >= last,
            "damping must not shrink toward the singularity"
        );
        assert!(p.pinv.iter().all(|x| x.is_finite()));
        last = p.damping;
    }
    assert!(last > 0.0);
    assert!(last <= PinvParams::default().max_damping + 1e-15);
}

#[test]
fn pinv_rejects_bad_input() {
    let j = DMatrix::from_row_slice(1, 2, &[1.0, f64::NAN]);
    assert!(matches!(
        damped_pinv(&j, &PinvParams::default()),
        Err(KinError::NonFiniteInput { index: 1, .. })
    ));
    let empty = DMatrix::<f64>::zeros(0, 3);
    assert!(matches!(
        damped_pinv(&empty, &PinvParams::default()),
        Err(KinError::ShapeMismatch { .. })
    ));
    let p = damped_pinv(&DMatrix::<f64>::identity(2, 3), &PinvParams::default()).unwrap();
    assert!(matches!(
        p.step(&DVector::zeros(3), &DVector::zeros(3)),
        Err(KinError::ShapeMismatch {
            what: "task increment dx",
            ..
        })
    ));
    let j6 = Robot::panda().chain.jacobian(&[0.1; 7]).unwrap();
    let p6 = damped_pinv(&j6, &PinvParams::default()).unwrap();
    assert_eq!(p6.rank, 6);
    assert_eq!(to_dmatrix(&j6).nrows(), 6);
}
