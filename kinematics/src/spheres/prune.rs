//! Static pruning of self-collision sphere pairs: a pair of spheres on two bodies that no
//! configuration within the joint limits brings within reach of each other is never tested.
//!
//! Why: self-collision was about 40 % of the vectorised checker's time on MotionBenchMaker,
//! and most of its sphere pairs (link 5 against the far side of the hand, say) cannot touch
//! at all. The proof is a branch and bound over the joints between the two bodies but the
//! last: over the last joint's whole interval the nearest the point comes is exact (it sweeps
//! an arc or a segment, [`Sweep`]), so a box holds values of the other joints only. That exact
//! distance at the centre of a box, minus how far the other joints can move the point within
//! the box, bounds the distance below on the whole box. Joint `j` moves a point at most `L_j`
//! per unit (a revolute joint: the point's largest distance from the joint's origin, bounded by
//! the offsets and prismatic strokes after it, as in [`super::reach`]; a prismatic one: 1), so
//! over a box of half-widths `h` the point stays within `Σ L_j h_j` of where it is at the
//! centre. A box whose bound clears the reach is pruned; a box whose exact distance is within
//! reach proves the pair can touch (the distance is attained); otherwise the box is split.
//! Bodies one joint apart need no box at all. Only bodies at most [`MAX_JOINTS`] joints apart
//! are tried, with at most [`MAX_BOXES`] boxes per pair: a pair that is not proved apart is
//! kept.

use nalgebra::Vector3;

use crate::chain::{Motion, SerialChain};
use crate::frame::Frame;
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

/// A box, and the cosine and sine of its centre on each joint (used for revolute joints before
/// the last): a split turns the halves' centres by a quarter of its width from the box's, so a
/// box costs one `sin_cos` instead of one per joint.
#[derive(Clone, Copy)]
struct Cell {
    range: JointBox,
    centre: [(f64, f64); MAX_JOINTS],
}

/// Metres a box's bound must clear the reach by to be pruned: more than the rounding of a
/// point moved through a few hundred carried rotations and of the nearest point of a sweep
/// (about 10⁻¹³ m), so that rounding never turns a touching box into a pruned one.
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
    // The innermost joint's whole interval is solved exactly ([`Sweep`]), so the boxes split
    // only the joints before it: `pa` is brought into the innermost joint's frame through the
    // others, at the centre of a box, with the cosines and sines the box carries.
    let inner = n - 1;
    let sweep = Sweep::new(
        chain.joints[joints.start + inner].motion,
        range[inner],
        tool.map_or(*pb, |t| t.apply(pb)),
    );
    let pre_inverse: [Frame; MAX_JOINTS] = std::array::from_fn(|i| {
        if i < n {
            chain.joints[joints.start + i].pre.inverse()
        } else {
            Frame::IDENTITY
        }
    });
    let pa_inner = |cell: &Cell| {
        let mut c = *pa;
        for (i, j) in joints.clone().enumerate() {
            c = pre_inverse[i].apply(&c);
            if i == inner {
                break;
            }
            c = match chain.joints[j].motion {
                Motion::Revolute => {
                    let (co, si) = cell.centre[i];
                    Vector3::new(co * c.x + si * c.y, co * c.y - si * c.x, c.z)
                }
                Motion::Prismatic => c - Vector3::z() * (0.5 * (cell.range[i].0 + cell.range[i].1)),
            };
        }
        c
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
        // Attained: at the box's centre and the innermost joint's nearest value.
        let d = sweep.distance(&pa_inner(&cell));
        if d < reach {
            return true;
        }
        let moves: [f64; MAX_JOINTS] =
            std::array::from_fn(|i| speed[i] * 0.5 * (bx[i].1 - bx[i].0));
        if d - moves[..inner].iter().sum::<f64>() >= reach + ROUNDING_SLACK {
            continue;
        }
        // Within the rounding slack of the reach, with no joint left to split.
        if inner == 0 {
            return true;
        }
        // Split the joint that moves the point most.
        let k = (0..inner)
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

/// A point `w` fixed behind one joint, moved by the joint over an interval of its values: the
/// nearest it comes to a point `c` (both in the joint's frame before its motion), exactly.
enum Sweep {
    /// A revolute joint turns `w` about z: an arc of radius `rho` at height `z`, whose nearest
    /// point to `c` is the one in `c`'s direction when that direction lies within the arc
    /// (`cos_half`: the cosine of half its angle; `mid`: `w`'s x, y turned to the arc's
    /// middle), else an end.
    Arc {
        z: f64,
        rho: f64,
        mid: (f64, f64),
        cos_half: f64,
        ends: [Vector3<f64>; 2],
    },
    /// A prismatic joint slides `w` along z through `lo..=hi`.
    Slide { w: Vector3<f64>, lo: f64, hi: f64 },
}

impl Sweep {
    fn new(motion: Motion, (lo, hi): (f64, f64), w: Vector3<f64>) -> Self {
        let turn = |x: f64| {
            let (s, c) = x.sin_cos();
            Vector3::new(c * w.x - s * w.y, s * w.x + c * w.y, w.z)
        };
        match motion {
            Motion::Revolute => {
                let middle = turn(0.5 * (lo + hi));
                let half = 0.5 * (hi - lo);
                Sweep::Arc {
                    z: w.z,
                    rho: (w.x * w.x + w.y * w.y).sqrt(),
                    mid: (middle.x, middle.y),
                    // A half-angle of π or more: the whole circle.
                    cos_half: if half >= std::f64::consts::PI {
                        -1.0
                    } else {
                        half.cos()
                    },
                    ends: [turn(lo), turn(hi)],
                }
            }
            Motion::Prismatic => Sweep::Slide { w, lo, hi },
        }
    }

    fn distance(&self, c: &Vector3<f64>) -> f64 {
        match self {
            Sweep::Arc {
                z,
                rho,
                mid,
                cos_half,
                ends,
            } => {
                // Square roots, not `hypot` (a libm call): metres do not overflow.
                let r = (c.x * c.x + c.y * c.y).sqrt();
                if c.x * mid.0 + c.y * mid.1 >= r * rho * cos_half {
                    let (dr, dz) = (r - rho, c.z - z);
                    (dr * dr + dz * dz).sqrt()
                } else {
                    (c - ends[0]).norm().min((c - ends[1]).norm())
                }
            }
            Sweep::Slide { w, lo, hi } => {
                let x = (c.z - w.z).clamp(*lo, *hi);
                (c - w - Vector3::z() * x).norm()
            }
        }
    }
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

    /// A sweep's distance is the least over its interval: never above a sampled value, and
    /// within the sampling's spacing of the least sample (arcs narrow and wider than a turn,
    /// points on and off the axis, slides).
    #[test]
    fn sweeps_give_the_nearest_distance_over_the_interval() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let mut v = || {
            Vector3::new(
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
            )
        };
        let (mut samples, mut pts) = (Vec::new(), Vec::new());
        for _ in 0..200 {
            samples.push((v(), v()));
        }
        let mut rng = ChaCha8Rng::seed_from_u64(6);
        for (case, &(w, c)) in samples.iter().enumerate() {
            let w = if case % 10 == 0 {
                Vector3::new(0.0, 0.0, w.z)
            } else {
                w
            };
            let lo = rng.random_range(-4.0..3.0);
            let hi = lo + rng.random_range(0.0..8.0);
            for motion in [Motion::Revolute, Motion::Prismatic] {
                let sweep = Sweep::new(motion, (lo, hi), w);
                let exact = sweep.distance(&c);
                pts.clear();
                let steps = 20_000;
                for i in 0..=steps {
                    let x = lo + (hi - lo) * f64::from(i) / f64::from(steps);
                    let (s, co) = x.sin_cos();
                    pts.push(match motion {
                        Motion::Revolute => {
                            Vector3::new(co * w.x - s * w.y, s * w.x + co * w.y, w.z)
                        }
                        Motion::Prismatic => w + Vector3::z() * x,
                    });
                }
                let sampled = pts
                    .iter()
                    .map(|p| (p - c).norm())
                    .fold(f64::INFINITY, f64::min);
                // The nearest point is within half a step of a sample, and a step moves the point
                // by at most (hi − lo) / steps times max(ρ, 1) ≤ √2: twice that is allowed.
                let spacing = 2.0 * (hi - lo) / f64::from(steps) * 2.0;
                assert!(
                    exact <= sampled + 1e-12,
                    "{motion:?} case {case}: {exact} > {sampled}"
                );
                assert!(
                    exact >= sampled - spacing,
                    "{motion:?} case {case}: {exact} < {sampled}"
                );
            }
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
