//! SerialChain against naive references and bad input.

use approx::assert_relative_eq;
use nalgebra::{Isometry3, Matrix6xX, Translation3, Unit, UnitQuaternion, Vector3};
use splice_kinematics::{
    DhConvention, DhRow, Joint, JointKind, JointLimit, KinError, Kinematics, SerialChain,
};

fn lim() -> JointLimit {
    JointLimit::new(-3.0, 3.0)
}

/// A small chain with every kind of joint and tilted axes.
pub(crate) fn mixed_chain() -> (Vec<Joint>, Isometry3<f64>) {
    let o = |x: f64, y: f64, z: f64, r: f64, p: f64, yw: f64| {
        Isometry3::from_parts(
            Translation3::new(x, y, z),
            UnitQuaternion::from_euler_angles(r, p, yw),
        )
    };
    let joints = vec![
        Joint::revolute("a", o(0.0, 0.0, 0.3, 0.0, 0.0, 0.0), lim()),
        Joint::revolute("b", o(0.1, 0.0, 0.0, 1.0, 0.2, -0.3), lim())
            .with_axis(Unit::new_normalize(Vector3::new(0.3, -0.5, 0.8))),
        Joint::fixed("f", o(0.0, 0.2, 0.05, 0.0, 0.5, 0.0)),
        Joint::prismatic(
            "c",
            o(0.0, 0.0, 0.1, 0.3, 0.0, 0.0),
            JointLimit::new(0.0, 0.5),
        )
        .with_axis(Unit::new_normalize(Vector3::new(1.0, 1.0, 0.0))),
        Joint::revolute("d", o(0.2, 0.0, 0.0, 0.0, 0.0, 1.2), lim()).with_axis(-Vector3::z_axis()),
    ];
    (joints, o(0.0, 0.0, 0.12, 0.1, 0.2, 0.3))
}

fn naive(joints: &[Joint], tool: &Isometry3<f64>, q: &[f64]) -> Vec<Isometry3<f64>> {
    let mut t = Isometry3::identity();
    let mut frames = Vec::new();
    let mut k = 0;
    for j in joints {
        t *= j.origin;
        match j.kind {
            JointKind::Fixed => continue,
            JointKind::Revolute => t *= UnitQuaternion::from_axis_angle(&j.axis, q[k]),
            JointKind::Prismatic => t *= Translation3::from(j.axis.into_inner() * q[k]),
        }
        k += 1;
        frames.push(t);
    }
    frames.push(t * tool);
    frames
}

#[test]
fn from_joints_matches_naive_composition() {
    let (joints, tool) = mixed_chain();
    let chain = SerialChain::from_joints("base", &joints, tool, "tool").unwrap();
    assert_eq!(chain.dof(), 4);
    for q in [[0.0; 4], [0.3, -1.2, 0.25, 2.0], [-2.5, 0.7, 0.1, -0.4]] {
        let want = naive(&joints, &tool, &q);
        let got = chain.frames(&q).unwrap();
        for (w, g) in want.iter().zip(&got) {
            assert_relative_eq!(w.to_homogeneous(), g.to_homogeneous(), epsilon = 1e-13);
        }
        let pose = chain.forward(&q).unwrap();
        assert_relative_eq!(
            pose.to_homogeneous(),
            want[4].to_homogeneous(),
            epsilon = 1e-13
        );
    }
}

fn dh_reference(rows: &[DhRow], conv: DhConvention, q: &[f64]) -> Isometry3<f64> {
    let rx = |a: f64| Isometry3::rotation(Vector3::x() * a);
    let rz = |a: f64| Isometry3::rotation(Vector3::z() * a);
    let tx = |a: f64| Isometry3::translation(a, 0.0, 0.0);
    let tz = |a: f64| Isometry3::translation(0.0, 0.0, a);
    let mut t = Isometry3::identity();
    for (r, &qi) in rows.iter().zip(q) {
        let (th, d) = match r.kind {
            JointKind::Prismatic => (r.theta_offset, r.d + qi),
            _ => (r.theta_offset + qi, r.d),
        };
        t *= match conv {
            DhConvention::Standard => rz(th) * tz(d) * tx(r.a) * rx(r.alpha),
            DhConvention::Modified => rx(r.alpha) * tx(r.a) * rz(th) * tz(d),
        };
    }
    t
}

#[test]
fn dh_tables_match_reference_products() {
    let mut rows = vec![
        DhRow::revolute(0.1, 0.3, 0.5, 0.2, lim()),
        DhRow::revolute(-0.2, 0.0, -1.1, 0.0, lim()),
        DhRow {
            kind: JointKind::Prismatic,
            ..DhRow::revolute(0.05, 0.1, 0.7, -0.4, JointLimit::new(0.0, 1.0))
        },
        DhRow::revolute(0.0, 0.2, 1.4, 1.0, lim()),
    ];
    rows[3].a = 0.3;
    let q = [0.4, -0.9, 0.3, 1.7];
    for conv in [DhConvention::Standard, DhConvention::Modified] {
        let chain = SerialChain::from_dh(&rows, conv, Isometry3::identity()).unwrap();
        let got = chain.forward(&q).unwrap();
        let want = dh_reference(&rows, conv, &q);
        assert_relative_eq!(got.to_homogeneous(), want.to_homogeneous(), epsilon = 1e-13);
        // Intermediate frames are the DH frames.
        let frames = chain.frames(&q).unwrap();
        let want1 = dh_reference(&rows[..2], conv, &q[..2]);
        assert_relative_eq!(
            frames[1].to_homogeneous(),
            want1.to_homogeneous(),
            epsilon = 1e-13
        );
    }
}

#[test]
fn bad_configurations_are_typed_errors() {
    let (joints, tool) = mixed_chain();
    let chain = SerialChain::from_joints("base", &joints, tool, "tool").unwrap();
    assert_eq!(
        chain.forward(&[0.0; 3]),
        Err(KinError::DofMismatch {
            expected: 4,
            got: 3
        })
    );
    assert!(matches!(
        chain.forward(&[0.0, f64::NAN, 0.0, 0.0]),
        Err(KinError::NonFinite { index: 1, .. })
    ));
    assert!(matches!(
        chain.jacobian(&[0.0, 0.0, f64::INFINITY, 0.0]),
        Err(KinError::NonFinite { index: 2, .. })
    ));
    assert!(matches!(
        chain.check_limits(&[0.0, 0.0, 0.7, 0.0]),
        Err(KinError::OutOfLimits { joint: 2, .. })
    ));
    assert!(chain.check_limits(&[0.0, 0.0, 0.3, 0.0]).is_ok());
    let mut small = Matrix6xX::zeros(3);
    assert!(matches!(
        chain.jacobian_into(&[0.0; 4], &mut small),
        Err(KinError::BufferSize {
            expected: 4,
            got: 3,
            ..
        })
    ));
    let mut frames = vec![Isometry3::identity(); 2];
    assert!(matches!(
        chain.frames_into(&[0.0; 4], &mut frames),
        Err(KinError::BufferSize { .. })
    ));
}

#[test]
fn invalid_models_are_rejected() {
    let bad_limit = [Joint::revolute(
        "a",
        Isometry3::identity(),
        JointLimit::new(1.0, -1.0),
    )];
    assert!(matches!(
        SerialChain::from_joints("b", &bad_limit, Isometry3::identity(), "t"),
        Err(KinError::InvalidModel {
            what: "joint limit",
            index: 0,
            ..
        })
    ));
    let nan_origin = [Joint::revolute(
        "a",
        Isometry3::translation(f64::NAN, 0.0, 0.0),
        lim(),
    )];
    assert!(matches!(
        SerialChain::from_joints("b", &nan_origin, Isometry3::identity(), "t"),
        Err(KinError::InvalidModel {
            what: "joint origin",
            ..
        })
    ));
    let many = vec![DhRow::revolute(0.1, 0.0, 0.0, 0.0, lim()); 17];
    assert!(matches!(
        SerialChain::from_dh(&many, DhConvention::Standard, Isometry3::identity()),
        Err(KinError::TooManyJoints { dof: 17, .. })
    ));
}
