//! URDF (`splice_kinematics::urdf::parse_urdf`).
//!
//! There is no URDF writer, so instead of a round trip the loaded robot is checked against
//! itself. Invariants: `Ok` or an error with a message; an `Ok` robot has one limit pair
//! `lo ≤ hi` per degree of freedom, link bodies that index its bodies, and forward kinematics
//! at a configuration inside the limits that is finite and agrees with its link frames and its
//! Jacobian's dimensions.
#![no_main]

use libfuzzer_sys::fuzz_target;
use splice_fuzz::check_message;
use splice_kinematics::Kinematics;
use splice_kinematics::urdf::{UrdfOptions, parse_urdf};

fuzz_target!(|text: &str| {
    let model = match parse_urdf(text, &UrdfOptions::default()) {
        Ok(model) => model,
        Err(e) => return check_message(&e),
    };
    for w in &model.warnings {
        check_message(w);
    }
    let chain = &model.robot.chain;
    let dof = chain.dof();
    assert_eq!(chain.limits().len(), dof);
    assert_eq!(chain.joint_names().len(), dof);
    assert_eq!(
        chain.link_names().len(),
        dof + 2,
        "base, one link per joint, tool"
    );
    for (_, body) in &model.link_bodies {
        assert!(*body <= dof, "body {body} of a {dof}-joint chain");
    }
    // A configuration inside the limits: the middle where both ends are finite, else a clamp of 0.
    let q: Vec<f64> = chain
        .limits()
        .iter()
        .map(|l| {
            assert!(l.lo <= l.hi, "limit [{}, {}]", l.lo, l.hi);
            let mid = 0.5 * l.lo + 0.5 * l.hi;
            if mid.is_finite() { mid } else { l.clamp(0.0) }
        })
        .collect();
    assert_eq!(chain.check_limits(&q), Ok(()));
    let pose = chain.forward(&q).expect("FK inside the limits");
    let frames = chain.frames(&q).expect("frames inside the limits");
    assert_eq!(frames.len(), dof + 1);
    let tool = frames[dof];
    let finite = |p: &splice_kinematics::Pose| {
        p.translation.vector.iter().all(|x| x.is_finite())
            && p.rotation.coords.iter().all(|x| x.is_finite())
    };
    if finite(&pose) {
        assert!(
            (tool.translation.vector - pose.translation.vector).norm()
                <= 1e-9 * (1.0 + pose.translation.vector.norm())
        );
    }
    let jac = chain.jacobian(&q).expect("Jacobian inside the limits");
    assert_eq!(jac.ncols(), dof);
});
