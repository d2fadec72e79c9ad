//! Geometric Jacobian against central finite differences.

use proptest::prelude::*;
use splice_kinematics::{Kinematics, check};

use crate::strategies::{builtin_and_config, chain_and_config};

proptest! {
    #[test]
    fn builtin_jacobians_match_fd((robot, q) in builtin_and_config()) {
        let worst = check::jacobian_matches_fd(&robot.chain, &q, 1e-6, 1e-7).unwrap();
        prop_assert!(worst < 1e-7);
    }

    #[test]
    fn random_chain_jacobians_match_fd((chain, q) in chain_and_config(8)) {
        check::jacobian_matches_fd(&chain, &q, 1e-6, 1e-7).unwrap();
        // Position Jacobian = linear rows.
        let jp = chain.position_jacobian(&q).unwrap();
        let j = chain.jacobian(&q).unwrap();
        prop_assert_eq!(jp, j.fixed_rows::<3>(0).into_owned());
    }
}

#[test]
fn checker_detects_a_wrong_jacobian() {
    use nalgebra::Matrix6xX;
    use splice_kinematics::{JointLimit, KinError, Pose, Robot, SerialChain};
    /// A chain whose Jacobian is deliberately scaled.
    struct Broken(SerialChain);
    impl Kinematics for Broken {
        fn dof(&self) -> usize {
            self.0.dof()
        }
        fn limits(&self) -> &[JointLimit] {
            self.0.limits()
        }
        fn forward(&self, q: &[f64]) -> Result<Pose, KinError> {
            self.0.forward(q)
        }
        fn frames_into(&self, q: &[f64], out: &mut [Pose]) -> Result<(), KinError> {
            self.0.frames_into(q, out)
        }
        fn jacobian_into(&self, q: &[f64], out: &mut Matrix6xX<f64>) -> Result<Pose, KinError> {
            let p = self.0.jacobian_into(q, out)?;
            *out *= 1.01;
            Ok(p)
        }
    }
    let b = Broken(Robot::katana().chain);
    assert!(matches!(
        check::jacobian_matches_fd(&b, &[0.1, 0.2, 0.3, 0.4, 0.5], 1e-6, 1e-7),
        Err(KinError::JacobianMismatch { .. })
    ));
}
