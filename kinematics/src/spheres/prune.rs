//! Static pruning of self-collision sphere pairs: a pair of spheres on two bodies that no
//! configuration within the joint limits brings within reach of each other is never tested.
//!
//! Why: self-collision was about 40 % of the vectorised checker's time on MotionBenchMaker,
//! and most of its sphere pairs (link 5 against the far side of the hand, say) cannot touch
//! at all. The proof is a branch and bound over the joints between the two bodies: the
//! distance at the centre of a box of joint values, minus how far the point can move within
//! the box, bounds the distance below on the whole box. Joint `j` moves a point at most
//! `L_j` per unit (a revolute joint: the point's largest distance from the joint's origin,
//! bounded by the offsets and prismatic strokes after it, as in [`super::reach`]; a prismatic
//! one: 1), so over a box of half-widths `h` the point stays within `Σ L_j h_j` of where it
//! is at the centre. A box whose bound clears the reach is pruned; a box whose centre is
//! within reach proves the pair can touch; otherwise the box is split. Only bodies at most
//! [`MAX_JOINTS`] joints apart are tried, with at most [`MAX_BOXES`] boxes per pair: a pair
//! that is not proved apart is kept.

use nalgebra::Vector3;

use crate::chain::{Motion, SerialChain};
use crate::kinematics::Kinematics;

/// Most joints between two bodies for which a proof is tried (the box search grows with the
/// dimension; the Panda's link 5 and hand are 2 apart).
pub(crate) const MAX_JOINTS: usize = 3;

/// Most boxes examined per sphere pair before giving up (and keeping the pair).
const MAX_BOXES: usize = 400;

/// Whether the point `pa` of body `a` and the point `pb` of body `b` (`a < b`; body `j + 1`
/// moves with joint `j`, `dof + 1` is the tool) can come closer than `reach` at some
/// configuration within the chain's limits. `true` unless proved otherwise.
pub(crate) fn can_touch(
    chain: &SerialChain,
    a: usize,
    pa: &Vector3<f64>,
    b: usize,
    pb: &Vector3<f64>,
    reach: f64,
) -> bool {
    can_touch_within(chain, a, pa, b, pb, reach, None)
}

/// Bins of the first joint's range for [`gate`].
const GATE_BINS: usize = 32;

/// A point pair of bodies `a < b`: `(pa, pb, reach)` as in [`can_touch`].
pub(crate) type PointPair = (Vector3<f64>, Vector3<f64>, f64);

/// The joint values `(joint, lo, hi)` of the first joint between bodies `a < b` outside
/// which none of `pairs` can touch (at any values of the other joints within the limits), when
/// that is narrower than the joint's range: a test of these pairs can be skipped when no lane
/// has the joint in `lo..=hi`. The range is split into [`GATE_BINS`] bins, and each bin
/// where no pair can touch is dropped from the ends; an empty interval (`lo > hi`) when none
/// touch anywhere.
pub(crate) fn gate(
    chain: &SerialChain,
    a: usize,
    b: usize,
    pairs: &[PointPair],
) -> Option<(usize, f64, f64)> {
    let dof = chain.dof();
    let j = a.min(dof);
    // Bodies more than MAX_JOINTS apart touch in every bin, and get no gate.
    if j >= b.min(dof) {
        return None;
    }
    let l = chain.limits()[j];
    if !(l.lo.is_finite() && l.hi.is_finite() && l.lo < l.hi) {
        return None;
    }
    let edge = |i: usize| {
        if i == GATE_BINS {
            l.hi
        } else {
            l.lo + (l.hi - l.lo) * i as f64 / GATE_BINS as f64
        }
    };
    let touches = |i: usize| {
        pairs.iter().any(|(pa, pb, reach)| {
            can_touch_within(chain, a, pa, b, pb, *reach, Some((edge(i), edge(i + 1))))
        })
    };
    let Some(first) = (0..GATE_BINS).find(|&i| touches(i)) else {
        return Some((j, f64::INFINITY, f64::NEG_INFINITY));
    };
    let last = (first..GATE_BINS)
        .rev()
        .find(|&i| touches(i))
        .unwrap_or(first);
    (first > 0 || last + 1 < GATE_BINS).then(|| (j, edge(first), edge(last + 1)))
}

/// A box of joint values, one range per joint between the bodies (the first `n`).
type JointBox = [(f64, f64); MAX_JOINTS];

/// A box, and the cosine and sine of its centre on each joint (used for revolute joints): a
/// split turns the halves' centres by a quarter of its width from the box's, so a box costs one
/// `sin_cos` instead of one per joint.
#[derive(Clone, Copy)]
struct Cell {
    range: JointBox,
    centre: [(f64, f64); MAX_JOINTS],
}

/// Metres a box's bound must clear the reach by to be pruned: more than the rounding of a
/// centre placed through a few hundred carried rotations (about 10⁻¹³ m), so that rounding
/// never turns a touching box into a pruned one.
const ROUNDING_SLACK: f64 = 1e-9;

/// [`can_touch`] with the first joint's range replaced by `first` (within its limits).
fn can_touch_within(
    chain: &SerialChain,
    a: usize,
    pa: &Vector3<f64>,
    b: usize,
    pb: &Vector3<f64>,
    reach: f64,
    first: Option<(f64, f64)>,
) -> bool {
    let dof = chain.dof();
    let (a, b) = (a.min(dof + 1), b.min(dof + 1));
    let joints = a.min(dof)..b.min(dof);
    let n = joints.len();
    if a >= b || n > MAX_JOINTS {
        return true;
    }
    let tool = if b > dof { Some(chain.tool) } else { None };
    // Each joint's range, and how fast it can move `pb` (see the module docs).
    let mut range: JointBox = [(0.0, 0.0); MAX_JOINTS];
    let mut speed = [0.0; MAX_JOINTS];
    for (i, j) in joints.clone().enumerate() {
        let joint = &chain.joints[j];
        let l = chain.limits()[j];
        let (lo, hi) = match joint.motion {
            Motion::Revolute if !(l.lo.is_finite() && l.hi.is_finite()) => {
                (-std::f64::consts::PI, std::f64::consts::PI)
            }
            _ => (l.lo, l.hi),
        };
        range[i] = match first {
            Some(r) if i == 0 => r,
            _ => (lo, hi),
        };
        speed[i] = match joint.motion {
            Motion::Prismatic => 1.0,
            Motion::Revolute => {
                let later: f64 = (j + 1..joints.end)
                    .map(|k| {
                        let stroke = if chain.joints[k].motion == Motion::Prismatic {
                            let l = chain.limits()[k];
                            l.lo.abs().max(l.hi.abs())
                        } else {
                            0.0
                        };
                        chain.joints[k].pre.p.norm() + stroke
                    })
                    .sum();
                later + tool.map_or(0.0, |t| t.p.norm()) + pb.norm()
            }
        };
        let (lo, hi) = range[i];
        if !(lo.is_finite() && hi.is_finite() && lo <= hi && speed[i].is_finite()) {
            return true;
        }
    }
    // `pb` in body a's frame at the centre of a box, applied from the tool inwards (a point
    // through each joint, not frame products), with the cosines and sines the box carries:
    // these proofs are most of a Panda checker's setup time.
    let place_centre = |cell: &Cell| {
        let mut v = tool.map_or(*pb, |t| t.apply(pb));
        for (i, j) in joints.clone().enumerate().rev() {
            let joint = &chain.joints[j];
            v = match joint.motion {
                Motion::Revolute => {
                    let (c, s) = cell.centre[i];
                    Vector3::new(c * v.x - s * v.y, s * v.x + c * v.y, v.z)
                }
                Motion::Prismatic => v + Vector3::z() * (0.5 * (cell.range[i].0 + cell.range[i].1)),
            };
            v = joint.pre.apply(&v);
        }
        v
    };
    let mut boxes = Vec::with_capacity(64);
    let cos_sin = |x: f64| {
        let (s, c) = x.sin_cos();
        (c, s)
    };
    boxes.push(Cell {
        range,
        centre: std::array::from_fn(|i| cos_sin(0.5 * (range[i].0 + range[i].1))),
    });
    for _ in 0..MAX_BOXES {
        let Some(cell) = boxes.pop() else {
            return false;
        };
        let bx = cell.range;
        let d = (place_centre(&cell) - pa).norm();
        if d < reach {
            return true;
        }
        let moves: [f64; MAX_JOINTS] =
            std::array::from_fn(|i| speed[i] * 0.5 * (bx[i].1 - bx[i].0));
        if d - moves[..n].iter().sum::<f64>() >= reach + ROUNDING_SLACK {
            continue;
        }
        // Split the joint that moves the point most.
        let k = (0..n)
            .max_by(|&i, &j| moves[i].total_cmp(&moves[j]))
            .unwrap_or(0);
        let mid = 0.5 * (bx[k].0 + bx[k].1);
        let (mut left, mut right) = (cell, cell);
        left.range[k].1 = mid;
        right.range[k].0 = mid;
        let (c, s) = cell.centre[k];
        let (cd, sd) = cos_sin(0.25 * (bx[k].1 - bx[k].0));
        left.centre[k] = (c * cd + s * sd, s * cd - c * sd);
        right.centre[k] = (c * cd - s * sd, s * cd + c * sd);
        boxes.push(left);
        boxes.push(right);
    }
    !boxes.is_empty()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Robot;
    use crate::collision::checks_body_pair;
    use crate::spheres::cover::body_spheres;
    use crate::spheres::reach::place;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Every pair proved apart stays apart on random configurations within the limits, and
    /// near the limits' corners; the proof prunes some pairs of the Panda and keeps others.
    #[test]
    fn pruned_pairs_never_touch_within_the_limits() {
        let mut rng = ChaCha8Rng::seed_from_u64(17);
        for robot in [Robot::panda_spherized(), Robot::katana()] {
            let chain = &robot.chain;
            let spheres = body_spheres(&robot, &[]).unwrap();
            let (mut pruned, mut kept) = (Vec::new(), 0);
            for (i, x) in spheres.iter().enumerate() {
                for y in &spheres[i + 1..] {
                    let (a, b) = if x.body < y.body { (x, y) } else { (y, x) };
                    if a.body == b.body || !checks_body_pair(&robot, a.body, b.body) {
                        continue;
                    }
                    let reach = a.radius + b.radius;
                    if can_touch(chain, a.body, &a.centre, b.body, &b.centre, reach) {
                        kept += 1;
                    } else {
                        pruned.push((a, b, reach));
                    }
                }
            }
            if robot.chain.dof() == 7 {
                assert!(pruned.len() > 50 && kept > 50, "{} / {kept}", pruned.len());
            }
            let limits = chain.limits();
            let mut closest = f64::INFINITY;
            for n in 0..20_000 {
                let q: Vec<f64> = limits
                    .iter()
                    .map(|l| match n % 4 {
                        0 => l.lo,
                        1 => l.hi,
                        _ => rng.random_range(l.lo..=l.hi),
                    })
                    .collect();
                for (a, b, reach) in &pruned {
                    let d = (place(chain, a.body, &a.centre, &q)
                        - place(chain, b.body, &b.centre, &q))
                    .norm();
                    assert!(d >= *reach, "a pruned pair touches at {q:?}");
                    closest = closest.min(d - reach);
                }
            }
            assert!(closest.is_finite() || pruned.is_empty());
        }
    }

    #[test]
    fn unbounded_or_distant_bodies_are_kept() {
        let robot = Robot::panda_spherized();
        let p = Vector3::zeros();
        // Bodies 0 and 7 are 7 joints apart: no proof is tried.
        assert!(can_touch(&robot.chain, 0, &p, 7, &p, 0.01));
        // Two points 1 km apart can never touch.
        let far = Vector3::new(1000.0, 0.0, 0.0);
        assert!(!can_touch(&robot.chain, 5, &p, 7, &far, 0.1));
    }
}
