//! Rigid frames of a batch of configurations, one lane per configuration (structure of arrays),
//! and the constant frames of a chain in `f32`.

use super::lanes::{LANES, Lane, madd, sin_cos, splat};
use crate::frame::Frame;

/// Entries of a constant frame within this of 0 (or ±1) count as exactly that for
/// [`ConstFrame::axes`]. URDFs give right angles to 11 or 12 digits (the Panda's
/// `rpy="1.57079632679 0 0"` leaves 5e-12 in its cosine, so the scalar chain's tighter test
/// does not take them); dropping such an entry moves a point by at most 1e-9 of its distance,
/// far below the kernel's `f32` rounding (6e-8) and its margin.
const AXIS_TOLERANCE: f64 = 1e-9;

/// A constant frame (`x_parent = r x_child + p`), `r[col][row]`, in `f32`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ConstFrame {
    pub(crate) r: [[f32; 3]; 3],
    pub(crate) p: [f32; 3],
    /// `(axis, sign)` per column when the rotation is a signed permutation (column `j` is
    /// `sign · e_axis`, [`Frame::as_signed_permutation`]): URDF joints are mostly set at right
    /// angles to each other (all of the Panda's and the Katana's), and a product with such a
    /// frame only picks and negates columns, where a general one costs 27 multiply-adds per
    /// lane.
    pub(crate) axes: Option<[(usize, f32); 3]>,
    /// Bit `k` set when `p[k]` is not 0 (the zero terms of the translation are skipped).
    p_nonzero: u8,
}

impl ConstFrame {
    pub(crate) fn from_frame(f: &Frame) -> Self {
        let a = &f.r.data.0;
        let p = [f.p.x, f.p.y, f.p.z];
        Self {
            r: a.map(|col| col.map(|x| x as f32)),
            p: p.map(|x| x as f32),
            axes: f
                .as_signed_permutation(AXIS_TOLERANCE)
                .map(|axes| axes.map(|(k, sign)| (k, sign as f32))),
            p_nonzero: (0..3).fold(0, |m, k| m | u8::from(p[k] != 0.0) << k),
        }
    }
}

/// One frame per lane: `r[col][row][lane]`, `p[row][lane]`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct LaneFrame {
    pub(crate) r: [[Lane; 3]; 3],
    pub(crate) p: [Lane; 3],
}

impl LaneFrame {
    pub(crate) const IDENTITY: LaneFrame = LaneFrame {
        r: [
            [[1.0; LANES], [0.0; LANES], [0.0; LANES]],
            [[0.0; LANES], [1.0; LANES], [0.0; LANES]],
            [[0.0; LANES], [0.0; LANES], [1.0; LANES]],
        ],
        p: [[0.0; LANES]; 3],
    };

    /// `self * b` for a constant `b` (products and sums fused with `FMA`, [`madd`]).
    #[inline(always)]
    pub(crate) fn mul_const<const FMA: bool>(&self, b: &ConstFrame) -> LaneFrame {
        let mut out = LaneFrame::IDENTITY;
        for j in 0..3 {
            for i in 0..3 {
                for l in 0..LANES {
                    out.r[j][i][l] = madd::<FMA>(
                        self.r[2][i][l],
                        b.r[j][2],
                        madd::<FMA>(self.r[1][i][l], b.r[j][1], self.r[0][i][l] * b.r[j][0]),
                    );
                }
            }
        }
        out.p = self.apply::<FMA>(&b.p);
        out
    }

    /// `r v + p` for a constant point `v`.
    #[inline(always)]
    pub(crate) fn apply<const FMA: bool>(&self, v: &[f32; 3]) -> [Lane; 3] {
        let mut out = [splat(0.0); 3];
        for (i, o) in out.iter_mut().enumerate() {
            for l in 0..LANES {
                let x = madd::<FMA>(self.r[0][i][l], v[0], self.p[i][l]);
                let x = madd::<FMA>(self.r[1][i][l], v[1], x);
                o[l] = madd::<FMA>(self.r[2][i][l], v[2], x);
            }
        }
        out
    }

    /// `self * b * Rz(θ)` given cos θ and sin θ per lane, for a `b` whose rotation picks
    /// signed columns (`axes` of [`ConstFrame`]): the revolute joint of a chain set at right
    /// angles in about a third of the operations of [`mul_const`](Self::mul_const) and
    /// [`rot_z`](Self::rot_z), and with the same result when `b`'s entries are exactly 0 and
    /// ±1 in `f32` (the products skipped are by 0, the signs are exact).
    #[inline(always)]
    pub(crate) fn mul_axes_rot_z<const FMA: bool>(
        &mut self,
        b: &ConstFrame,
        axes: &[(usize, f32); 3],
        c: &Lane,
        s: &Lane,
    ) {
        for k in 0..3 {
            if b.p_nonzero & (1 << k) != 0 {
                for i in 0..3 {
                    for l in 0..LANES {
                        self.p[i][l] = madd::<FMA>(self.r[k][i][l], b.p[k], self.p[i][l]);
                    }
                }
            }
        }
        // As the scalar chain's `Frame::mul_perm_rot_z`: the signs folded into the cos and sin
        // coefficients, columns picked by index.
        let r = self.r;
        let [(k0, s0), (k1, s1), (k2, s2)] = *axes;
        let (x0, x1, x2) = (&r[k0], &r[k1], &r[k2]);
        let (u0, v0, u1, v1): (Lane, Lane, Lane, Lane) = (
            std::array::from_fn(|l| s0 * c[l]),
            std::array::from_fn(|l| s1 * s[l]),
            std::array::from_fn(|l| s1 * c[l]),
            std::array::from_fn(|l| s0 * s[l]),
        );
        for i in 0..3 {
            for l in 0..LANES {
                self.r[0][i][l] = madd::<FMA>(x0[i][l], u0[l], x1[i][l] * v0[l]);
                self.r[1][i][l] = madd::<FMA>(x1[i][l], u1[l], -(x0[i][l] * v1[l]));
                self.r[2][i][l] = s2 * x2[i][l];
            }
        }
    }

    /// `self * Rz(θ)` given cos θ and sin θ per lane.
    #[inline(always)]
    pub(crate) fn rot_z<const FMA: bool>(&mut self, c: &Lane, s: &Lane) {
        for i in 0..3 {
            for l in 0..LANES {
                let (x, y) = (self.r[0][i][l], self.r[1][i][l]);
                self.r[0][i][l] = madd::<FMA>(x, c[l], y * s[l]);
                self.r[1][i][l] = madd::<FMA>(y, c[l], -(x * s[l]));
            }
        }
    }

    /// `self * Tz(d)` per lane.
    #[inline(always)]
    pub(crate) fn trans_z<const FMA: bool>(&mut self, d: &Lane) {
        for i in 0..3 {
            for l in 0..LANES {
                self.p[i][l] = madd::<FMA>(self.r[2][i][l], d[l], self.p[i][l]);
            }
        }
    }
}

/// One actuated joint: the constant frame before it and its motion about/along local z.
#[derive(Debug, Clone, Copy)]
pub(crate) struct LaneJoint {
    pub(crate) pre: ConstFrame,
    pub(crate) revolute: bool,
}

/// Forward kinematics over the lanes, one body at a time: body 0 is the base, body `j + 1`
/// moves with joint `j`, body `dof + 1` is the tool. A plain struct rather than a visitor
/// closure, so that the whole check inlines into one function and is compiled for the ISA of
/// its caller (the AVX2 kernel of [`super::SphereCollision`]).
#[derive(Debug)]
pub(crate) struct ChainWalk<'a, const FMA: bool> {
    joints: &'a [LaneJoint],
    tool: &'a ConstFrame,
    q: &'a [[f64; LANES]],
    frame: LaneFrame,
    body: usize,
}

impl<'a, const FMA: bool> ChainWalk<'a, FMA> {
    /// At the base; `q` has one row per joint.
    #[inline(always)]
    pub(crate) fn new(
        joints: &'a [LaneJoint],
        tool: &'a ConstFrame,
        q: &'a [[f64; LANES]],
    ) -> Self {
        Self {
            joints,
            tool,
            q,
            frame: LaneFrame::IDENTITY,
            body: 0,
        }
    }

    /// The frame of `body` (at most `dof + 1`, and not before the current one: bodies are
    /// visited in order).
    #[inline(always)]
    pub(crate) fn advance_to(&mut self, body: usize) -> &LaneFrame {
        while self.body < body && self.body <= self.joints.len() {
            match (self.joints.get(self.body), self.q.get(self.body)) {
                (Some(j), Some(qj)) => {
                    let x: Lane = qj.map(|v| v as f32);
                    match (&j.pre.axes, j.revolute) {
                        (Some(axes), true) => {
                            let (s, c) = sin_cos::<FMA>(&x);
                            self.frame.mul_axes_rot_z::<FMA>(&j.pre, axes, &c, &s);
                        }
                        (_, true) => {
                            self.frame = self.frame.mul_const::<FMA>(&j.pre);
                            let (s, c) = sin_cos::<FMA>(&x);
                            self.frame.rot_z::<FMA>(&c, &s);
                        }
                        (_, false) => {
                            self.frame = self.frame.mul_const::<FMA>(&j.pre);
                            self.frame.trans_z::<FMA>(&x);
                        }
                    }
                }
                _ => self.frame = self.frame.mul_const::<FMA>(self.tool),
            }
            self.body += 1;
        }
        &self.frame
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::Robot;

    /// A lane frame of some turned configurations, to multiply.
    fn turned(seed: f32) -> LaneFrame {
        let mut f = LaneFrame::IDENTITY;
        let angles: Lane = std::array::from_fn(|l| seed + 0.37 * l as f32);
        let (s, c) = sin_cos::<false>(&angles);
        f.rot_z::<false>(&c, &s);
        let tilt = ConstFrame::from_frame(&Frame {
            r: nalgebra::Rotation3::from_euler_angles(0.3, -0.8, 0.5).into_inner(),
            p: nalgebra::Vector3::new(0.1, -0.2, 0.3),
        });
        let mut f = f.mul_const::<false>(&tilt);
        f.rot_z::<false>(&s, &c);
        f
    }

    #[test]
    fn right_angle_joints_pick_columns_with_the_dense_product() {
        for robot in [Robot::panda_spherized(), Robot::katana()] {
            for (j, joint) in robot.chain.joints.iter().enumerate() {
                let pre = ConstFrame::from_frame(&joint.pre);
                let axes = pre
                    .axes
                    .unwrap_or_else(|| panic!("{} joint {j} is at right angles", robot.name));
                let base = turned(j as f32);
                let angles: Lane = std::array::from_fn(|l| -2.0 + 0.55 * l as f32);
                let (s, c) = sin_cos::<false>(&angles);
                let mut dense = base.mul_const::<false>(&pre);
                dense.rot_z::<false>(&c, &s);
                let mut picked = base;
                picked.mul_axes_rot_z::<false>(&pre, &axes, &c, &s);
                let worst = (0..3)
                    .flat_map(|i| (0..3).map(move |k| (i, k)))
                    .flat_map(|(i, k)| {
                        (0..LANES).map(move |l| {
                            (dense.r[i][k][l] - picked.r[i][k][l])
                                .abs()
                                .max((dense.p[k][l] - picked.p[k][l]).abs())
                        })
                    })
                    .fold(0.0f32, f32::max);
                assert!(worst < 1e-6, "{} joint {j}: off by {worst}", robot.name);
            }
        }
    }

    #[test]
    #[allow(
        clippy::approx_constant,
        reason = "right angles as URDFs write them, to 11 digits, on purpose"
    )]
    fn only_right_angles_pick_columns() {
        let f = |rpy: (f64, f64, f64)| Frame {
            r: nalgebra::Rotation3::from_euler_angles(rpy.0, rpy.1, rpy.2).into_inner(),
            p: nalgebra::Vector3::zeros(),
        };
        // Right angles to 11 digits, as URDFs write them.
        let axes = ConstFrame::from_frame(&f((1.57079632679, 0.0, 0.0))).axes;
        assert_eq!(axes, Some([(0, 1.0), (2, 1.0), (1, -1.0)]));
        assert!(
            ConstFrame::from_frame(&f((1.5707, 0.0, 0.0)))
                .axes
                .is_none()
        );
        assert!(
            ConstFrame::from_frame(&f((0.0, 0.0, -0.785398163397)))
                .axes
                .is_none()
        );
    }
}
