//! Rigid frames of a batch of configurations, one lane per configuration (structure of arrays),
//! and the constant frames of a chain in `f32`.

use super::lanes::{LANES, Lane, splat};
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

    /// `self * b` for a constant `b`.
    #[inline(always)]
    pub(crate) fn mul_const(&self, b: &ConstFrame) -> LaneFrame {
        let mut out = LaneFrame::IDENTITY;
        for j in 0..3 {
            for i in 0..3 {
                for l in 0..LANES {
                    out.r[j][i][l] = self.r[0][i][l] * b.r[j][0]
                        + self.r[1][i][l] * b.r[j][1]
                        + self.r[2][i][l] * b.r[j][2];
                }
            }
        }
        out.p = self.apply(&b.p);
        out
    }

    /// `r v + p` for a constant point `v`.
    #[inline(always)]
    pub(crate) fn apply(&self, v: &[f32; 3]) -> [Lane; 3] {
        let mut out = [splat(0.0); 3];
        for (i, o) in out.iter_mut().enumerate() {
            for l in 0..LANES {
                o[l] = self.r[0][i][l] * v[0]
                    + self.r[1][i][l] * v[1]
                    + self.r[2][i][l] * v[2]
                    + self.p[i][l];
            }
        }
        out
    }

    /// `self * Rz(θ)` given cos θ and sin θ per lane.
    #[inline(always)]
    pub(crate) fn rot_z(&mut self, c: &Lane, s: &Lane) {
        for i in 0..3 {
            for l in 0..LANES {
                let (x, y) = (self.r[0][i][l], self.r[1][i][l]);
                self.r[0][i][l] = x * c[l] + y * s[l];
                self.r[1][i][l] = y * c[l] - x * s[l];
            }
        }
    }

    /// `self * Tz(d)` per lane.
    #[inline(always)]
    pub(crate) fn trans_z(&mut self, d: &Lane) {
        for i in 0..3 {
            for l in 0..LANES {
                self.p[i][l] += self.r[2][i][l] * d[l];
            }
        }
    }
}
