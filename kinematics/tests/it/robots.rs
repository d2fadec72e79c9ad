//! Built-in robots against references written straight from the published tables.

use approx::assert_relative_eq;
use nalgebra::{Matrix3, Matrix4, Rotation3, Vector3};
use proptest::prelude::*;
use splice_kinematics::{Kinematics, Robot};

/// METHOD §3.1 closed form (URDF angles, 6M180): TCP position and approach axis.
fn katana_closed_form(q: &[f64]) -> (Vector3<f64>, Vector3<f64>) {
    let (l1, l2, l34) = (0.190, 0.139, 0.3028);
    let e = q[1] + q[2] - q[3];
    let rho = l1 * q[1].cos() + l2 * (q[1] + q[2]).cos() + l34 * e.cos();
    let h = l1 * q[1].sin() + l2 * (q[1] + q[2]).sin() + l34 * e.sin();
    let p = Vector3::new(rho * q[0].cos(), rho * q[0].sin(), 0.2015 + h);
    let a = Vector3::new(e.cos() * q[0].cos(), e.cos() * q[0].sin(), e.sin());
    (p, a)
}

/// Full closed-form rotation: R = Rz(q1) Ry(−e) Rx(−q5) (product of exponentials about the
/// zero-configuration axes z, −y, −y, +y, −x; the tool frame at q = 0 is aligned with the base).
fn katana_closed_rotation(q: &[f64]) -> Matrix3<f64> {
    let e = q[1] + q[2] - q[3];
    (Rotation3::from_axis_angle(&Vector3::z_axis(), q[0])
        * Rotation3::from_axis_angle(&Vector3::y_axis(), -e)
        * Rotation3::from_axis_angle(&Vector3::x_axis(), -q[4]))
    .into_inner()
}

/// Modified DH transform written out as a 4×4 matrix (Craig 3.6).
fn mdh(a: f64, d: f64, alpha: f64, theta: f64) -> Matrix4<f64> {
    let (st, ct) = theta.sin_cos();
    let (sa, ca) = alpha.sin_cos();
    Matrix4::new(
        ct,
        -st,
        0.0,
        a, //
        st * ca,
        ct * ca,
        -sa,
        -sa * d, //
        st * sa,
        ct * sa,
        ca,
        ca * d, //
        0.0,
        0.0,
        0.0,
        1.0,
    )
}

fn panda_reference(q: &[f64]) -> Matrix4<f64> {
    let half_pi = std::f64::consts::FRAC_PI_2;
    let table: [(f64, f64, f64); 7] = [
        (0.0, 0.333, 0.0),
        (0.0, 0.0, -half_pi),
        (0.0, 0.316, half_pi),
        (0.0825, 0.0, half_pi),
        (-0.0825, 0.384, -half_pi),
        (0.0, 0.0, half_pi),
        (0.088, 0.0, half_pi),
    ];
    let mut t = Matrix4::<f64>::identity();
    for (&(a, d, al), &qi) in table.iter().zip(q) {
        t *= mdh(a, d, al, qi);
    }
    t * mdh(0.0, 0.107, 0.0, 0.0)
}

fn config_in(limits: Vec<(f64, f64)>) -> impl Strategy<Value = Vec<f64>> {
    limits
        .into_iter()
        .map(|(lo, hi)| lo..hi)
        .collect::<Vec<_>>()
}

fn limits_of(r: &Robot) -> Vec<(f64, f64)> {
    r.chain.limits().iter().map(|l| (l.lo, l.hi)).collect()
}

proptest! {
    #[test]
    fn katana_matches_closed_form(q in config_in(limits_of(&Robot::katana()))) {
        let k = Robot::katana();
        let pose = k.chain.forward(&q).unwrap();
        let (p, a) = katana_closed_form(&q);
        let r = pose.rotation.to_rotation_matrix().into_inner();
        assert_relative_eq!(pose.translation.vector, p, epsilon = 1e-12);
        assert_relative_eq!(r.column(0).into_owned(), a, epsilon = 1e-12);
        assert_relative_eq!(r, katana_closed_rotation(&q), epsilon = 1e-12);
    }

    #[test]
    fn panda_matches_modified_dh_table(q in config_in(limits_of(&Robot::panda()))) {
        let p = Robot::panda();
        let got = p.chain.forward(&q).unwrap().to_homogeneous();
        assert_relative_eq!(got, panda_reference(&q), epsilon = 1e-12);
    }
}

#[test]
fn katana_zero_is_stretched_along_x() {
    let pose = Robot::katana().chain.forward(&[0.0; 5]).unwrap();
    assert_relative_eq!(
        pose.translation.vector,
        Vector3::new(0.190 + 0.139 + 0.3028, 0.0, 0.2015),
        epsilon = 1e-14
    );
}

proptest! {
    /// Method notes §3.1: world-up in the tool frame depends only on (q2 + q3 − q4, q5).
    #[test]
    fn katana_up_vector_depends_on_tilt_only(
        q in config_in(limits_of(&Robot::katana())),
        d in prop::array::uniform3(-0.5..0.5f64),
    ) {
        use splice_kinematics::robot::katana_tilt;
        let k = Robot::katana();
        // Change q1, q2 and q3 but keep e = q2 + q3 − q4 and q5.
        let q2 = [q[0] + d[0], q[1] + d[1], q[2] + d[2], q[3] + d[1] + d[2], q[4]];
        let (t1, t2) = (katana_tilt(&q).unwrap(), katana_tilt(&q2).unwrap());
        prop_assert!((t1.0 - t2.0).abs() < 1e-12 && (t1.1 - t2.1).abs() < 1e-15);
        let up = |q: &[f64]| k.chain.forward(q).unwrap().rotation.inverse() * Vector3::z();
        assert_relative_eq!(up(&q), up(&q2), epsilon = 1e-12);
    }
}

/// Franka's coarse capsules (franka_ros 0.10.2 `franka_arm.xacro` / `franka_hand.xacro`, as
/// tabulated in `../shared/robots/README.md` §2), copied here so the test runs without it:
/// (body, centre, unit axis, centre-to-centre length, base radius) in the link frame. The hand
/// rows are converted from the hand frame (flange turned −π/4 about z, 0.107 m beyond joint 7).
type CapsuleRow = (usize, [f64; 3], [f64; 3], f64, f64);

fn franka_table() -> Vec<CapsuleRow> {
    let h = std::f64::consts::FRAC_1_SQRT_2;
    vec![
        (0, [-0.075, 0.0, 0.06], [1.0, 0.0, 0.0], 0.03, 0.06),
        (1, [0.0, 0.0, -0.1915], [0.0, 0.0, 1.0], 0.283, 0.06),
        (3, [0.0, 0.0, -0.145], [0.0, 0.0, 1.0], 0.15, 0.06),
        (5, [0.0, 0.08, -0.13], [0.0, 0.0, 1.0], 0.14, 0.025),
        (6, [0.0, 0.0, -0.03], [0.0, 0.0, 1.0], 0.08, 0.05),
        (7, [0.0424, 0.0424, 0.082], [h, h, 0.0], 0.01, 0.03),
        (7, [0.0, 0.0, 0.107 + 0.04], [h, h, 0.0], 0.10, 0.04),
        (7, [0.0, 0.0, 0.107 + 0.10], [h, h, 0.0], 0.10, 0.02),
    ]
}

#[test]
fn panda_capsules_are_frankas_own_uninflated() {
    let panda = Robot::panda();
    for (body, c, axis, len, r) in franka_table() {
        let (c, axis) = (Vector3::from(c), Vector3::from(axis));
        let found = panda.shapes.iter().any(|s| {
            let splice_kinematics::Primitive::Capsule {
                radius,
                half_length,
            } = s.shape
            else {
                return false;
            };
            let centre = s.pose.translation.vector;
            let dir = s.pose.rotation * Vector3::z();
            s.body == body
                && (radius - r).abs() < 1e-12
                && (2.0 * half_length - len).abs() < 1e-12
                // The table rounds 0.06/√2 to 0.0424.
                && (centre - c).norm() < 1e-4
                && dir.cross(&axis).norm() < 1e-12
        });
        assert!(
            found,
            "no capsule on body {body} at {c:?} along {axis:?}, length {len}, radius {r}"
        );
    }
    assert_eq!(
        panda.shapes.len(),
        12,
        "two capsules on link 5, four on link 7 with the hand"
    );
}

#[test]
fn panda_hand_is_part_of_the_body() {
    use nalgebra::Isometry3;
    use splice_kinematics::Primitive;
    use splice_kinematics::collision::{ArmCollision, Obstacle};
    use splice_kinematics::robot::PANDA_READY;
    let panda = Robot::panda();
    let flange = panda.chain.forward(&PANDA_READY).unwrap();
    // A 1 cm ball 0.115 m beyond the flange: only the fingertips (hand z = 0.10, radius 0.02)
    // reach it; the palm ends at 0.08 and the bare flange at 0.
    let tip = flange * nalgebra::Point3::new(0.0, 0.0, 0.115);
    let ball = Obstacle::new(
        "ball",
        Primitive::Sphere { radius: 0.01 },
        Isometry3::translation(tip.x, tip.y, tip.z),
    );
    let cc = ArmCollision::new(&panda, &[ball], &[]).unwrap();
    assert!(
        !cc.is_free(&PANDA_READY),
        "the fingertips must touch the ball"
    );
    // The ready pose itself is free of self-collision with the hand on.
    let free = ArmCollision::new(&panda, &[], &[]).unwrap();
    assert!(free.is_free(&PANDA_READY));
}
