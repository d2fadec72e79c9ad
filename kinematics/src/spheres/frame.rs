//! Rigid frames of a batch of configurations, one lane per configuration (structure of arrays),
//! and the constant frames of a chain in `f32`.

use super::lanes::{LANES, Lane, madd, sin_cos, splat};
use crate::frame::Frame;

/// A constant frame (`x_parent = r x_child + p`), `r[col][row]`, in `f32`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ConstFrame {
    pub(crate) r: [[f32; 3]; 3],
    pub(crate) p: [f32; 3],
}

impl ConstFrame {
    pub(crate) fn from_frame(f: &Frame) -> Self {
        let a = &f.r.data.0;
        Self {
            r: a.map(|col| col.map(|x| x as f32)),
            p: [f.p.x as f32, f.p.y as f32, f.p.z as f32],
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
                    self.frame = self.frame.mul_const::<FMA>(&j.pre);
                    let x: Lane = qj.map(|v| v as f32);
                    if j.revolute {
                        let (s, c) = sin_cos::<FMA>(&x);
                        self.frame.rot_z::<FMA>(&c, &s);
                    } else {
                        self.frame.trans_z::<FMA>(&x);
                    }
                }
                _ => self.frame = self.frame.mul_const::<FMA>(self.tool),
            }
            self.body += 1;
        }
        &self.frame
    }
}
