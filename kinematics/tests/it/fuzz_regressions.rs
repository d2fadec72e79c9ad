//! Inputs the fuzzer (`fuzz/`, target `ik`) found, kept as tests: each failed before its fix.

use nalgebra::{Isometry3, Vector3};
use splice_kinematics::ik::{DlsIk, IkError, IkParams, IkSolver, IkTarget};
use splice_kinematics::{Joint, JointLimit, Kinematics, SerialChain};

/// A joint limited to [−f64::MAX, f64::MAX]: both ends finite, so random restarts drew from
/// `random_range(lo..=hi)`, whose width overflows to ∞, and `rand` panicked. Restarts now draw
/// such a joint as a convex combination of its ends.
#[test]
fn restarts_inside_limits_wider_than_f64_max() {
    let limit = JointLimit::new(-f64::MAX, f64::MAX);
    let joints = [Joint::revolute("j0", Isometry3::identity(), limit)];
    let tool = Isometry3::translation(1.0, 0.0, 0.0);
    let chain = SerialChain::from_joints("base", &joints, tool, "tool").unwrap();
    let ik = DlsIk {
        params: IkParams {
            attempts: 3,
            max_iter: 20,
            ..IkParams::default()
        },
    };
    // Out of reach (the tool circles at radius 1), so every attempt is made.
    let target = IkTarget::Position(Vector3::new(5.0, 0.0, 0.0));
    match ik.solve(&chain, &target, &[0.3]) {
        Err(IkError::NotConverged { best_q, .. }) => {
            assert_eq!(chain.check_limits(&best_q), Ok(()));
        }
        other => panic!("{other:?}"),
    }
}
