use approx::assert_relative_eq;
use nalgebra::Isometry3;
use proptest::prelude::*;
use splice_hybrid::HybridError;
use splice_hybrid::arm::{ArmChecker, TiltFunction, Upright, upright_constraint};
use splice_kinematics::collision::{ArmCollision, Obstacle};
use splice_kinematics::{KinError, Kinematics, Primitive, Robot};
use splice_rrt::{
    Constraint, EqualityFunction, IterationLimit, Planner, Problem, RrtConnect, RrtConnectParams,
};

const UP: [f64; 3] = [0.0, 0.0, 1.0];
const PANDA_START: [f64; 7] = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];

fn config(robot: &Robot, u: &[f64]) -> Vec<f64> {
    robot
        .chain
        .limits()
        .iter()
        .zip(u)
        .map(|(l, t)| l.lo + (l.hi - l.lo) * (0.05 + 0.9 * t))
        .collect()
}

fn unit_vec(n: usize) -> impl Strategy<Value = Vec<f64>> {
    proptest::collection::vec(0.0..1.0f64, n)
}

fn check_jacobian(robot: &Robot, q_ref: &[f64], q: &[f64]) {
    let f = TiltFunction::new(&robot.chain, q_ref, UP).unwrap();
    let d = q.len();
    let mut jac = vec![0.0; 2 * d];
    f.jacobian(q, &mut jac);
    let h = 1e-6;
    for j in 0..d {
        let (mut qp, mut qm) = (q.to_vec(), q.to_vec());
        qp[j] += h;
        qm[j] -= h;
        let (mut fp, mut fm) = ([0.0; 2], [0.0; 2]);
        f.value(&qp, &mut fp);
        f.value(&qm, &mut fm);
        for k in 0..2 {
            let fd = (fp[k] - fm[k]) / (2.0 * h);
            assert!(
                (jac[k * d + j] - fd).abs() < 1e-7,
                "row {k} col {j}: analytic {} vs fd {fd}",
                jac[k * d + j]
            );
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn tilt_jacobian_matches_finite_differences_panda(u in unit_vec(7), v in unit_vec(7)) {
        let panda = Robot::panda();
        check_jacobian(&panda, &config(&panda, &u), &config(&panda, &v));
    }

    #[test]
    fn tilt_jacobian_matches_finite_differences_katana(u in unit_vec(5), v in unit_vec(5)) {
        let katana = Robot::katana();
        check_jacobian(&katana, &config(&katana, &u), &config(&katana, &v));
    }

    /// METHOD §3.1: the Katana's world-up in the tool frame depends only on q2 + q3 − q4 and q5,
    /// so moving along the upright subspace never tilts the tool.
    #[test]
    fn katana_tilt_is_zero_on_its_linear_subspace(u in unit_vec(5), du in proptest::collection::vec(-1.0..1.0f64, 3)) {
        let katana = Robot::katana();
        let q_ref = config(&katana, &u);
        let f = TiltFunction::new(&katana.chain, &q_ref, UP).unwrap();
        let mut q = q_ref.clone();
        q[0] += du[0];
        q[1] += du[1];
        q[2] += du[2];
        q[3] += du[1] + du[2];
        prop_assert!(f.tilt(&q) < 1e-9, "tilt {}", f.tilt(&q));
    }

}

/// Projection lands within tolerance, upright, from configurations near the manifold, and it
/// succeeds for nearly all of them (a count, so a projection that always gave up would fail).
#[test]
fn projection_restores_upright() {
    use rand::{Rng, SeedableRng};
    let panda = Robot::panda();
    let c = upright_constraint(&panda.chain, &PANDA_START, UP, 1e-3).unwrap();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    const TRIALS: usize = 200;
    let mut projected = 0;
    for _ in 0..TRIALS {
        let mut q: Vec<f64> = PANDA_START
            .iter()
            .map(|a| a + rng.random_range(-0.3..0.3))
            .collect();
        if c.apply(&PANDA_START, &mut q) {
            projected += 1;
            assert!(c.is_satisfied(&q), "projected but not satisfied: {q:?}");
            assert!(
                c.function().tilt(&q) < 1e-3,
                "tilt {}",
                c.function().tilt(&q)
            );
        }
    }
    // The code projects all 200 (seed 11); 98 % leaves room for floating-point differences
    // between platforms, not for a projection that gives up on some of them.
    assert!(
        projected >= TRIALS * 98 / 100,
        "{projected}/{TRIALS} projected"
    );
}

#[test]
fn reference_configuration_has_zero_tilt_and_rejects_bad_up() {
    let panda = Robot::panda();
    let f = TiltFunction::new(&panda.chain, &PANDA_START, UP).unwrap();
    assert!(f.tilt(&PANDA_START) < 1e-12);
    assert_relative_eq!(f.tilt(&[f64::NAN; 7]), std::f64::consts::PI);
    for up in [[0.0; 3], [f64::NAN, 0.0, 1.0]] {
        let r = TiltFunction::new(&panda.chain, &PANDA_START, up);
        assert!(
            matches!(r, Err(HybridError::Upright { .. })),
            "up {up:?}: {r:?}"
        );
    }
    let r = TiltFunction::new(&panda.chain, &[0.0; 3], UP);
    assert!(
        matches!(
            r,
            Err(HybridError::Kinematics(KinError::DofMismatch {
                expected: 7,
                got: 3
            }))
        ),
        "short q_ref: {r:?}"
    );
    let r = upright_constraint(&panda.chain, &PANDA_START, UP, 0.0);
    assert!(
        matches!(r, Err(HybridError::Plan(_))),
        "zero tolerance: {:?}",
        r.err()
    );
}

/// A Panda carries a cup around a sphere it would otherwise pass through, keeping it upright:
/// every state of the returned path, and every state between them at the motion resolution,
/// stays within the tilt tolerance.
#[test]
fn panda_plans_around_an_obstacle_keeping_the_cup_upright() {
    let panda = Robot::panda();
    let start = PANDA_START.to_vec();
    let mut goal = start.clone();
    goal[0] = 1.6; // swing the arm about the base: yaw only, still upright
    let ball = Obstacle::new(
        "ball",
        Primitive::Sphere { radius: 0.12 },
        Isometry3::translation(0.25, 0.3, 0.5),
    );
    let checker = ArmChecker::new(ArmCollision::new(&panda, &[ball], &[]).unwrap());
    let space = splice_rrt::RealVectorSpace::new(
        panda.chain.limits().iter().map(|l| l.lo).collect(),
        panda.chain.limits().iter().map(|l| l.hi).collect(),
    )
    .unwrap();
    let tol = 0.02;
    let problem = Problem::new(space, checker, start.clone(), goal.clone())
        .unwrap()
        .with_constraint(upright_constraint(&panda.chain, &start, UP, tol).unwrap())
        .unwrap();
    let mut planner: RrtConnect = RrtConnect::new(RrtConnectParams {
        seed: 5,
        ..Default::default()
    });
    let solution = planner.solve(&problem, IterationLimit(50_000)).unwrap();
    assert!(solution.is_exact(), "{:?}", solution.stats);
    assert_eq!(solution.path.check(&problem), Ok(()));
    let tilt = TiltFunction::new(&panda.chain, &start, UP).unwrap();
    for q in solution.path.states() {
        assert!(tilt.tilt(q) <= tol * 1.01, "tilt {}", tilt.tilt(q));
    }
}

/// A tool axis given outright is measured from world up wherever the arm is: zero where the
/// axis is vertical, the angle between them elsewhere; no direction is an error.
#[test]
fn a_given_tool_axis_is_measured_from_world_up() {
    let panda = Robot::panda();
    let pose = panda.chain.forward(&PANDA_START).unwrap();
    let up_in_tool = pose.rotation.inverse() * nalgebra::Vector3::from(UP);
    let f = TiltFunction::with_axis(&panda.chain, up_in_tool.into(), UP).unwrap();
    assert!(f.tilt(&PANDA_START) < 1e-12);
    // An axis 0.1 rad off the vertical one in the tool frame reads 0.1 rad at the same pose.
    let off = nalgebra::Rotation3::from_axis_angle(
        &nalgebra::Unit::new_normalize(up_in_tool.cross(&nalgebra::Vector3::x())),
        0.1,
    ) * up_in_tool;
    let g = TiltFunction::with_axis(&panda.chain, off.into(), UP).unwrap();
    assert_relative_eq!(g.tilt(&PANDA_START), 0.1, epsilon = 1e-12);
    for axis in [[0.0; 3], [f64::INFINITY, 0.0, 0.0]] {
        let r = TiltFunction::with_axis(&panda.chain, axis, UP);
        assert!(
            matches!(r, Err(HybridError::Upright { .. })),
            "{axis:?}: {r:?}"
        );
    }
}

/// [`Upright::accepting`]: states are projected onto the reference's orientation but accepted
/// by the other function's tilt. With a reference tilted 0.03 rad from the cup's axis, a
/// projected state has the reference's orientation, so a tolerance of 0.02 about the cup's
/// axis refuses it while one of 0.04 accepts it.
#[test]
fn acceptance_is_measured_by_the_given_function() {
    let panda = Robot::panda();
    let pose = panda.chain.forward(&PANDA_START).unwrap();
    let up_in_tool = pose.rotation.inverse() * nalgebra::Vector3::from(UP);
    let cup = nalgebra::Rotation3::from_axis_angle(
        &nalgebra::Unit::new_normalize(up_in_tool.cross(&nalgebra::Vector3::y())),
        0.03,
    ) * up_in_tool;
    let world = TiltFunction::with_axis(&panda.chain, cup.into(), UP).unwrap();
    assert_relative_eq!(world.tilt(&PANDA_START), 0.03, epsilon = 1e-12);
    for (tol, accepted) in [(0.02, false), (0.04, true)] {
        let c = Upright::new(
            TiltFunction::new(&panda.chain, &PANDA_START, UP).unwrap(),
            tol,
        )
        .unwrap()
        .accepting(world.clone());
        let mut q = [0.3, -0.6, 0.2, -2.0, 0.1, 1.4, 0.5];
        assert_eq!(c.apply(&PANDA_START, &mut q), accepted, "tolerance {tol}");
        assert_eq!(c.is_satisfied(&PANDA_START), accepted, "tolerance {tol}");
        assert!(
            c.function().tilt(&q) < tol,
            "projected onto the reference either way"
        );
        assert_relative_eq!(c.acceptance().tilt(&q), 0.03, epsilon = 1e-3);
    }
}
