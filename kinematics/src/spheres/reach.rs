//! Static culling: where a point of a body can be at all, so that the vectorised checker skips,
//! once per checker, the obstacles no configuration brings near a group of spheres.
//!
//! Joint `k` turns its body about the z axis of its internal frame, which leaves that frame's
//! origin in place. The first joint's origin is fixed in the world; so is the next joint's when
//! it lies on the first joint's axis, and each further one that coincides with the previous
//! (offset zero; the Panda's shoulder is of this kind). From the deepest such origin `o`, a point
//! of a body is reached through the remaining constant offsets, which joints rotate but never
//! stretch, the prismatic strokes and the point's own offset: by the triangle inequality it
//! stays within the sum of their lengths of `o`, at every configuration within the limits.

use nalgebra::Vector3;

use crate::chain::{Motion, SerialChain};
use crate::kinematics::Kinematics;

/// Offsets shorter than this count as zero (rounding of URDF origins composed in `f64`).
const ON_AXIS: f64 = 1e-12;

/// A ball fixed in the world, `(centre, radius)`, that holds `point` (in the internal frame of
/// `body`: 0 the base, `j + 1` moved by joint `j`, `dof + 1` the tool) at every configuration
/// within the chain's limits; the radius is +∞ when a prismatic stroke is unbounded.
pub(crate) fn reach(chain: &SerialChain, body: usize, point: &Vector3<f64>) -> (Vector3<f64>, f64) {
    let joints = &chain.joints;
    let moving = body.min(joints.len());
    if moving == 0 {
        return (*point, 0.0);
    }
    // The deepest fixed joint origin, `k`, and its world frame at q = 0 (its origin is the same
    // at every q).
    let mut k = 0;
    let mut frame = joints[0].pre;
    let on_first_axis = |p: &Vector3<f64>| p.x.abs() <= ON_AXIS && p.y.abs() <= ON_AXIS;
    if moving >= 2 && joints[0].motion == Motion::Revolute && on_first_axis(&joints[1].pre.p) {
        k = 1;
        frame = frame.mul(&joints[1].pre);
        while k + 1 < moving
            && joints[k].motion == Motion::Revolute
            && joints[k + 1].pre.p.norm() <= ON_AXIS
        {
            k += 1;
            frame = frame.mul(&joints[k].pre);
        }
    }
    let offsets: f64 = joints[k + 1..moving].iter().map(|j| j.pre.p.norm()).sum();
    let tool = if body > joints.len() {
        chain.tool.p.norm()
    } else {
        0.0
    };
    let strokes: f64 = (k..moving)
        .filter(|&i| joints[i].motion == Motion::Prismatic)
        .map(|i| {
            let l = chain.limits()[i];
            l.lo.abs().max(l.hi.abs())
        })
        .sum();
    (frame.p, offsets + tool + strokes + point.norm())
}

/// The world position of `point` of `body` at `q`, as the lane walk composes it (the tests'
/// reference, here and in [`super::prune`]).
#[cfg(test)]
pub(crate) fn place(
    chain: &SerialChain,
    body: usize,
    point: &Vector3<f64>,
    q: &[f64],
) -> Vector3<f64> {
    let mut f = crate::frame::Frame::IDENTITY;
    for (j, &x) in chain.joints.iter().zip(q).take(body) {
        f = f.mul(&j.pre);
        f = match j.motion {
            Motion::Revolute => f.rot_z(x.cos(), x.sin()),
            Motion::Prismatic => f.trans_z(x),
        };
    }
    if body > chain.joints.len() {
        f = f.mul(&chain.tool);
    }
    f.apply(point)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Robot;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn every_configuration_keeps_a_point_in_its_ball() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for robot in [Robot::panda_spherized(), Robot::katana()] {
            let chain = &robot.chain;
            let dof = chain.joints.len();
            for body in 0..=dof + 1 {
                let point = Vector3::new(
                    rng.random_range(-0.2..0.2),
                    rng.random_range(-0.2..0.2),
                    rng.random_range(-0.2..0.2),
                );
                let (centre, radius) = reach(chain, body, &point);
                assert!(radius.is_finite());
                for _ in 0..200 {
                    let q: Vec<f64> = chain
                        .limits()
                        .iter()
                        .map(|l| rng.random_range(l.lo..=l.hi))
                        .collect();
                    let d = (place(chain, body, &point, &q) - centre).norm();
                    assert!(d <= radius + 1e-9, "body {body}: {d} > {radius}");
                }
            }
        }
    }

    #[test]
    fn the_panda_shoulder_is_the_fixed_point_of_the_arm() {
        let robot = Robot::panda_spherized();
        let (centre, radius) = reach(&robot.chain, 3, &Vector3::zeros());
        assert!(
            (centre - Vector3::new(0.0, 0.0, 0.333)).norm() < 1e-9,
            "{centre}"
        );
        assert!((radius - 0.316).abs() < 1e-9, "{radius}");
    }
}
