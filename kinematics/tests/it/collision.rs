//! Arm collision against scenes, attachments and itself.

use approx::assert_relative_eq;
use nalgebra::{Isometry3, Vector3};
use proptest::prelude::*;
use splice_kinematics::Kinematics;
use splice_kinematics::collision::{ArmCollision, Attachment, Contact, Obstacle, Part};
use splice_kinematics::urdf::{UrdfOptions, load_urdf};
use splice_kinematics::{
    DhConvention, DhRow, JointLimit, KinError, LinkShape, Primitive, Robot, SerialChain,
};

use crate::strategies::config;

fn sphere(name: &str, x: f64, y: f64, z: f64, r: f64) -> Obstacle {
    Obstacle::new(
        name,
        Primitive::Sphere { radius: r },
        Isometry3::translation(x, y, z),
    )
}

#[test]
fn clearance_of_the_stretched_katana_is_analytic() {
    // Gripper capsule ends 0.19 + 0.139 + 0.1523 + 0.12 along +x, radius 0.045.
    let cc = ArmCollision::new(
        &Robot::katana(),
        &[sphere("ball", 0.8, 0.0, 0.2015, 0.05)],
        &[],
    )
    .unwrap();
    let want = 0.8 - 0.05 - (0.19 + 0.139 + 0.1523 + 0.12 + 0.045);
    assert_relative_eq!(cc.clearance(&[0.0; 5]).unwrap(), want, epsilon = 1e-9);
    assert!(cc.is_free(&[0.0; 5]));
    let empty = ArmCollision::new(&Robot::katana(), &[], &[]).unwrap();
    assert!(empty.clearance(&[0.0; 5]).unwrap().is_infinite());
}

#[test]
fn first_collision_names_link_and_obstacle() {
    let obstacles = [
        sphere("far", -1.0, -1.0, 1.0, 0.1),
        sphere("at_wrist", 0.45, 0.0, 0.2015, 0.03),
    ];
    let cc = ArmCollision::new(&Robot::katana(), &obstacles, &[]).unwrap();
    let c = cc.first_collision(&[0.0; 5]).unwrap();
    assert_eq!(
        c,
        Some(Contact::Obstacle {
            part: Part::Link(4),
            obstacle: 1
        })
    );
    assert_eq!(cc.part_name(Part::Link(4)), "katana_motor4_lift_link");
    assert_relative_eq!(cc.clearance(&[0.0; 5]).unwrap(), 0.0);
}

#[test]
fn attached_cup_moves_with_the_tool() {
    let cup = Attachment {
        name: "cup".into(),
        shape: Primitive::Cylinder {
            radius: 0.04,
            half_length: 0.05,
        },
        // Held 0.06 m beyond the TCP along the approach axis (tool x), upright (tool z = up at q = 0).
        pose: Isometry3::translation(0.06, 0.0, 0.0),
    };
    let tcp_x = 0.19 + 0.139 + 0.3028;
    let obstacle = sphere("post", tcp_x + 0.06, 0.0, 0.2015 + 0.065, 0.02);
    let with_cup =
        ArmCollision::new(&Robot::katana(), std::slice::from_ref(&obstacle), &[cup]).unwrap();
    let without = ArmCollision::new(&Robot::katana(), &[obstacle], &[]).unwrap();
    assert_eq!(
        with_cup.first_collision(&[0.0; 5]).unwrap(),
        Some(Contact::Obstacle {
            part: Part::Attached(0),
            obstacle: 0
        })
    );
    assert_eq!(with_cup.part_name(Part::Attached(0)), "cup");
    assert!(without.is_free(&[0.0; 5]));
    // Turning the base carries the cup away.
    assert!(with_cup.is_free(&[1.0, 0.0, 0.0, 0.0, 0.0]));
}

/// Three unit links in a plane; folding the last one back hits the first.
fn planar3() -> Robot {
    let l = JointLimit::new(-3.0, 3.0);
    let chain = SerialChain::from_dh(
        &[
            DhRow::revolute(1.0, 0.0, 0.0, 0.0, l),
            DhRow::revolute(1.0, 0.0, 0.0, 0.0, l),
            DhRow::revolute(1.0, 0.0, 0.0, 0.0, l),
        ],
        DhConvention::Standard,
        Isometry3::identity(),
    )
    .unwrap();
    // Standard DH frame i sits at the end of link i: capsules run back along −x.
    let shapes = (1..=3)
        .map(|b| LinkShape::capsule_between(b, [-0.9, 0.0, 0.0], [-0.1, 0.0, 0.0], 0.05))
        .collect();
    Robot::new("planar3", chain, shapes, vec![]).unwrap()
}

#[test]
fn self_collision_between_non_adjacent_links() {
    let cc = ArmCollision::new(&planar3(), &[], &[]).unwrap();
    assert_eq!(cc.self_pair_count(), 1);
    assert!(cc.is_free(&[0.0, 0.0, 0.0]));
    assert!(cc.is_free(&[0.0, 2.5, 0.0]));
    let folded = [0.0, 2.6, 2.6];
    assert_eq!(
        cc.first_collision(&folded).unwrap(),
        Some(Contact::SelfCollision { a: 1, b: 3 })
    );
    let mut allowed = planar3();
    allowed.allowed_pairs.push((3, 1));
    assert!(
        ArmCollision::new(&allowed, &[], &[])
            .unwrap()
            .is_free(&folded)
    );
}

#[test]
fn builtins_are_free_at_home_and_urdf_allowed_pairs_match() {
    let k = ArmCollision::new(&Robot::katana(), &[], &[]).unwrap();
    assert!(k.is_free(&[0.0; 5]));
    let p = ArmCollision::new(&Robot::panda(), &[], &[]).unwrap();
    assert!(p.is_free(&splice_kinematics::robot::PANDA_READY));
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("robots/katana.urdf");
    let urdf = load_urdf(&path, &UrdfOptions::default()).unwrap().robot;
    // At the lower limit of joint 2 the upper arm dips onto the base column.
    let urdf = urdf
        .allow_pairs_touching_at(&[0.0, -0.135228, 0.0, 0.0, 0.0])
        .unwrap();
    assert_eq!(urdf.allowed_pairs, Robot::katana().allowed_pairs);
}

#[test]
fn bad_input_is_typed_and_not_free() {
    let cc = ArmCollision::new(&Robot::katana(), &[], &[]).unwrap();
    assert!(!cc.is_free(&[0.0; 4]));
    assert!(!cc.is_free(&[0.0, f64::NAN, 0.0, 0.0, 0.0]));
    assert_eq!(
        cc.first_collision(&[0.0; 6]),
        Err(KinError::DofMismatch {
            expected: 5,
            got: 6
        })
    );
    assert!(matches!(
        cc.clearance(&[f64::INFINITY; 5]),
        Err(KinError::NonFinite { index: 0, .. })
    ));
    let bad = Obstacle::new(
        "bad",
        Primitive::Sphere { radius: f64::NAN },
        Isometry3::identity(),
    );
    assert!(matches!(
        ArmCollision::new(&Robot::katana(), &[bad], &[]),
        Err(KinError::InvalidModel {
            what: "obstacle",
            index: 0,
            ..
        })
    ));
}

#[test]
fn shared_across_threads() {
    fn assert_sync<T: Send + Sync>(_: &T) {}
    let panda = Robot::panda();
    let ready = splice_kinematics::robot::PANDA_READY;
    // A small ball at the flange of the ready pose: ready hits it, turned half round it is free.
    let flange = panda.chain.forward(&ready).unwrap().translation.vector;
    let ball = sphere("s", flange.x, flange.y, flange.z, 0.02);
    let cc = ArmCollision::new(&panda, &[ball], &[]).unwrap();
    assert_sync(&cc);
    let mut turned = ready;
    turned[0] = 2.8;
    let configs = [ready, turned];
    let alone: Vec<bool> = configs.iter().map(|q| cc.is_free(q)).collect();
    assert_eq!(alone, [false, true]);
    let threaded: Vec<bool> = std::thread::scope(|s| {
        let hs: Vec<_> = configs
            .iter()
            .map(|q| {
                let cc = &cc;
                s.spawn(move || cc.is_free(q))
            })
            .collect();
        hs.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert_eq!(
        threaded, alone,
        "each thread gets the single-threaded answer"
    );
}

fn clutter() -> Vec<Obstacle> {
    (0..10)
        .map(|i| {
            let a = i as f64 * 0.63;
            let p = Isometry3::new(
                Vector3::new(0.45 * a.cos(), 0.45 * a.sin(), 0.1 + 0.06 * i as f64),
                Vector3::new(0.3, a, 0.0),
            );
            let shape = match i % 4 {
                0 => Primitive::Box {
                    half_extents: [0.04, 0.06, 0.08],
                },
                1 => Primitive::Sphere { radius: 0.05 },
                2 => Primitive::Cylinder {
                    radius: 0.03,
                    half_length: 0.08,
                },
                _ => Primitive::Capsule {
                    radius: 0.03,
                    half_length: 0.06,
                },
            };
            Obstacle::new(&format!("o{i}"), shape, p)
        })
        .collect()
}

proptest! {
    #[test]
    fn queries_agree_with_each_other(q in config(&Robot::katana().chain)) {
        let cc = ArmCollision::new(&Robot::katana(), &clutter(), &[]).unwrap();
        let c = cc.first_collision(&q).unwrap();
        prop_assert_eq!(cc.is_free(&q), c.is_none());
        let d = cc.clearance(&q).unwrap();
        match c {
            Some(Contact::Obstacle { .. }) => prop_assert!(d < 1e-9),
            _ => prop_assert!(d > 0.0),
        }
    }
}
