//! proptest strategies: random chains and configurations.

use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};
use proptest::prelude::*;
use splice_kinematics::{Joint, JointKind, JointLimit, Kinematics, Robot, SerialChain};

fn origin() -> impl Strategy<Value = Isometry3<f64>> {
    (
        prop::array::uniform3(-0.3..0.3f64),
        prop::array::uniform3(-3.1..3.1f64),
    )
        .prop_map(|(t, r)| {
            Isometry3::from_parts(
                Translation3::new(t[0], t[1], t[2]),
                UnitQuaternion::from_euler_angles(r[0], r[1], r[2]),
            )
        })
}

fn axis() -> impl Strategy<Value = Unit<Vector3<f64>>> {
    prop::array::uniform3(-1.0..1.0f64)
        .prop_filter("non-zero axis", |a| Vector3::from(*a).norm() > 0.1)
        .prop_map(|a| Unit::new_normalize(Vector3::from(a)))
}

fn joint() -> impl Strategy<Value = Joint> {
    (origin(), axis(), 0..10u8).prop_map(|(o, a, k)| {
        let j = match k {
            0 => Joint::fixed("j", o),
            1 | 2 => Joint::prismatic("j", o, JointLimit::new(-0.3, 0.3)),
            _ => Joint::revolute("j", o, JointLimit::new(-3.0, 3.0)),
        };
        j.with_axis(a)
    })
}

/// A random chain of up to `max` joints (at least one actuated) with random origins, axes and
/// kinds, and a random tool offset.
pub(crate) fn serial_chain(max: usize) -> impl Strategy<Value = SerialChain> {
    (prop::collection::vec(joint(), 1..=max), origin())
        .prop_filter("at least one actuated joint", |(js, _)| {
            js.iter().any(|j| j.kind != JointKind::Fixed)
        })
        .prop_map(|(js, tool)| SerialChain::from_joints("base", &js, tool, "tool").unwrap())
}

/// A chain and a configuration inside its limits.
pub(crate) fn chain_and_config(max: usize) -> impl Strategy<Value = (SerialChain, Vec<f64>)> {
    serial_chain(max).prop_flat_map(|c| {
        let q = config(&c);
        (Just(c), q)
    })
}

/// A configuration inside the limits of `k`.
pub(crate) fn config<K: Kinematics>(k: &K) -> impl Strategy<Value = Vec<f64>> + use<K> {
    k.limits().iter().map(|l| l.lo..l.hi).collect::<Vec<_>>()
}

/// Either built-in robot with a configuration strictly inside its limits.
pub(crate) fn builtin_and_config() -> impl Strategy<Value = (Robot, Vec<f64>)> {
    prop_oneof![Just(Robot::katana()), Just(Robot::panda())].prop_flat_map(|r| {
        let q = config(&r.chain);
        (Just(r), q)
    })
}
