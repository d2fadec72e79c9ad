//! Inverse kinematics (`splice_kinematics::ik::DlsIk`) on arbitrary serial chains of up to 7
//! joints (revolute, prismatic, fixed; arbitrary origins, axes and limits, including infinite
//! and huge ones) and arbitrary targets: reachable ones (the FK of a configuration inside the
//! limits, as a position, a pose or an upright target) and arbitrary points.
//!
//! Invariants: the chain builds or says why not; the solver returns `Ok` or an error with a
//! message; a converged answer is inside the joint limits and FK(q), recomputed here, is
//! within the position tolerance of the target (and the rotation tolerance for pose and upright
//! targets); a non-converged answer's best configuration is inside the limits; the same seed
//! gives the same answer.
#![no_main]

use arbitrary::Arbitrary;
use libfuzzer_sys::fuzz_target;
use nalgebra::{Unit, Vector3};
use splice_fuzz::{Num, check_message};
use splice_kinematics::chain::pose_from_xyz_rpy;
use splice_kinematics::ik::{DlsIk, IkError, IkParams, IkSolver, IkTarget, tilt_error};
use splice_kinematics::{Joint, JointLimit, Kinematics, SerialChain};

#[derive(Debug, Arbitrary)]
struct JointInput {
    kind: u8,
    xyz: [Num; 3],
    rpy: [Num; 3],
    axis: [Num; 3],
    lo: Num,
    hi: Num,
}

#[derive(Debug, Arbitrary)]
enum TargetInput {
    /// The FK of the configuration at these fractions of each limit range.
    Reachable {
        fractions: [u8; 7],
        kind: u8,
    },
    Point([Num; 3]),
}

#[derive(Debug, Arbitrary)]
struct Input {
    joints: Vec<JointInput>,
    tool_xyz: [Num; 3],
    target: TargetInput,
    seed_q: [Num; 7],
    max_iter: u8,
    attempts: u8,
    pos_tol: Option<Num>,
    rot_tol: Option<Num>,
    damping: Option<Num>,
    rot_weight: Option<Num>,
    seed: u64,
}

fn at_fraction(l: &JointLimit, f: u8) -> f64 {
    let t = f64::from(f) / 255.0;
    let x = l.lo + t * (l.hi - l.lo);
    if x.is_finite() {
        l.clamp(x)
    } else {
        l.clamp(t - 0.5)
    }
}

fuzz_target!(|input: Input| {
    if input.joints.len() > 7 {
        return;
    }
    let joints: Vec<Joint> = input
        .joints
        .iter()
        .enumerate()
        .map(|(i, j)| {
            let origin = pose_from_xyz_rpy(j.xyz.map(|n| n.0), j.rpy.map(|n| n.0));
            let limit = JointLimit::new(j.lo.0, j.hi.0);
            let name = format!("j{i}");
            let a = Vector3::new(j.axis[0].0, j.axis[1].0, j.axis[2].0);
            let axis = Unit::try_new(a, 1e-9).unwrap_or_else(|| Unit::new_unchecked(a));
            let joint = match j.kind % 3 {
                0 => Joint::revolute(&name, origin, limit),
                1 => Joint::prismatic(&name, origin, limit),
                _ => Joint::fixed(&name, origin),
            };
            joint.with_axis(axis).with_child_link(&format!("l{i}"))
        })
        .collect();
    let tool = pose_from_xyz_rpy(input.tool_xyz.map(|n| n.0), [0.0; 3]);
    let chain = match SerialChain::from_joints("base", &joints, tool, "tool") {
        Ok(c) => c,
        Err(e) => return check_message(&e),
    };
    let n = chain.dof();
    let limits = chain.limits().to_vec();
    let target = match &input.target {
        TargetInput::Reachable { fractions, kind } => {
            let q: Vec<f64> = limits
                .iter()
                .zip(fractions)
                .map(|(l, &f)| at_fraction(l, f))
                .collect();
            let Ok(pose) = chain.forward(&q) else { return };
            match kind % 3 {
                0 => IkTarget::Position(pose.translation.vector),
                1 => IkTarget::Pose(pose),
                _ => IkTarget::upright_like(&pose),
            }
        }
        TargetInput::Point(p) => IkTarget::Position(Vector3::new(p[0].0, p[1].0, p[2].0)),
    };
    let d = IkParams::default();
    let params = IkParams {
        max_iter: 1 + usize::from(input.max_iter % 60),
        attempts: usize::from(input.attempts % 4),
        pos_tol: input.pos_tol.map_or(d.pos_tol, |v| v.0),
        rot_tol: input.rot_tol.map_or(d.rot_tol, |v| v.0),
        initial_damping: input.damping.map_or(d.initial_damping, |v| v.0),
        rot_weight: input.rot_weight.map_or(d.rot_weight, |v| v.0),
        seed: input.seed,
    };
    let seed_q: Vec<f64> = input.seed_q[..n.min(7)].iter().map(|v| v.0).collect();
    let ik = DlsIk { params };
    let result = ik.solve(&chain, &target, &seed_q);
    let again = ik.solve(&chain, &target, &seed_q);
    assert_eq!(
        format!("{result:?}"),
        format!("{again:?}"),
        "same seed, different answer"
    );
    match result {
        Ok(sol) => {
            assert_eq!(
                chain.check_limits(&sol.q),
                Ok(()),
                "converged outside the limits: {:?}",
                sol.q
            );
            let pose = chain.forward(&sol.q).expect("FK of a solution");
            assert!(
                sol.pos_err <= params.pos_tol && sol.rot_err <= params.rot_tol,
                "{sol:?}"
            );
            let slack = 1e-9 * (1.0 + pose.translation.vector.norm());
            let (goal, rot) = match target {
                IkTarget::Position(p) => (p, 0.0),
                IkTarget::Pose(t) => (
                    t.translation.vector,
                    (t.rotation * pose.rotation.inverse()).angle(),
                ),
                IkTarget::Upright { position, tool_up } => {
                    (position, tilt_error(&pose, &tool_up).norm())
                }
            };
            let err = (goal - pose.translation.vector).norm();
            assert!(
                err <= params.pos_tol + slack,
                "FK misses the target by {err} (tolerance {})",
                params.pos_tol
            );
            assert!(
                rot <= params.rot_tol + 1e-9,
                "rotation error {rot} (tolerance {})",
                params.rot_tol
            );
        }
        Err(IkError::NotConverged { best_q, .. }) => {
            if best_q.iter().all(|x| x.is_finite()) {
                assert_eq!(
                    chain.check_limits(&best_q),
                    Ok(()),
                    "best attempt outside the limits"
                );
            }
        }
        Err(e) => check_message(&e),
    }
});
