//! Obstacles as the vectorised checker tests them: the squared distance from a batch of points
//! (one per lane) to a box, cylinder, sphere or capsule with any pose.
//!
//! Every test has the form "a robot sphere of radius `r` centred at `c` hits the obstacle iff
//! `d²(c) < (r + inflate)²`", with `d` the distance from `c` to the obstacle's solid (box,
//! cylinder), to its centre (sphere, `inflate` = its radius) or to its axis segment (capsule,
//! `inflate` = its radius). Touching (`d = r + inflate`) is free, as in VAMP and the
//! MotionBenchMaker rule. Each is exact: the closest point of a box or a cylinder to `c` is `c`
//! clamped to it in the obstacle's frame.
//!
//! Most scenes stand their furniture upright (MotionBenchMaker's shelves, tables and cans are
//! turned about the vertical only): for such an obstacle the frame change skips the terms that
//! are zero, 4 products instead of 9 per point.

use super::lanes::{LANES, Lane, madd, splat};
use crate::collision::Obstacle;
use crate::error::{KinError, Result};
use crate::shape::Primitive;

/// Rotation entries within this of 0 (or 1) count as exactly that for [`LaneObstacle::upright`]:
/// dropping them moves a local coordinate by at most 3e-12 of the point's distance, far below
/// the `f32` margin of the checker (2e-5 m), whose rounding of the other entries is larger.
const UPRIGHT_TOLERANCE: f64 = 1e-12;

#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    Sphere,
    Box { half: [f32; 3] },
    Cylinder { radius: f32, half_length: f32 },
    Capsule { half_length: f32 },
}

/// One obstacle in `f32`, with the rotation stored transposed (world → obstacle frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct LaneObstacle {
    kind: Kind,
    /// Rows of Rᵀ: `local = rt (c − t)`.
    rt: [[f32; 3]; 3],
    t: [f32; 3],
    /// The obstacle's z axis is the world's (it is only turned about the vertical): the local
    /// z is the world one, and x and y need 2 × 2 products.
    upright: bool,
    /// Added to the robot sphere's radius (see the module docs).
    pub(crate) inflate: f32,
}

impl LaneObstacle {
    /// The obstacle (index `index`, for messages).
    ///
    /// # Errors
    /// [`KinError::InvalidModel`] for sizes or a pose that are not finite.
    pub(crate) fn new(o: &Obstacle, index: usize) -> Result<Self> {
        o.shape
            .validate(index)
            .map_err(|_| KinError::InvalidModel {
                what: "obstacle",
                index,
                reason: "sizes must be finite, radii positive, lengths non-negative",
            })?;
        let r = o.pose.rotation.to_rotation_matrix().into_inner();
        let t = o.pose.translation.vector;
        if !(r.iter().all(|x| x.is_finite()) && t.iter().all(|x| x.is_finite())) {
            return Err(KinError::InvalidModel {
                what: "obstacle",
                index,
                reason: "pose is not finite",
            });
        }
        let zero = |i, k| f64::abs(r[(i, k)]) <= UPRIGHT_TOLERANCE;
        let upright = zero(0, 2)
            && zero(1, 2)
            && zero(2, 0)
            && zero(2, 1)
            && (r[(2, 2)] - 1.0).abs() <= UPRIGHT_TOLERANCE;
        // Row i of Rᵀ is column i of R.
        let rt = std::array::from_fn(|i| std::array::from_fn(|k| r[(k, i)] as f32));
        let (kind, inflate) = match o.shape {
            Primitive::Sphere { radius } => (Kind::Sphere, radius as f32),
            Primitive::Box { half_extents } => (
                Kind::Box {
                    half: half_extents.map(|h| h as f32),
                },
                0.0,
            ),
            Primitive::Cylinder {
                radius,
                half_length,
            } => (
                Kind::Cylinder {
                    radius: radius as f32,
                    half_length: half_length as f32,
                },
                0.0,
            ),
            Primitive::Capsule {
                radius,
                half_length,
            } => (
                Kind::Capsule {
                    half_length: half_length as f32,
                },
                radius as f32,
            ),
        };
        Ok(Self {
            kind,
            rt,
            t: [t.x as f32, t.y as f32, t.z as f32],
            upright,
            inflate,
        })
    }

    /// Whether the frame change takes the upright shortcut (see the module docs).
    #[cfg(test)]
    pub(crate) fn is_upright(&self) -> bool {
        self.upright
    }

    /// The points in the obstacle's frame.
    #[inline(always)]
    fn local<const FMA: bool>(&self, c: &[Lane; 3]) -> [Lane; 3] {
        let mut d = [splat(0.0); 3];
        for (k, dk) in d.iter_mut().enumerate() {
            for l in 0..LANES {
                dk[l] = c[k][l] - self.t[k];
            }
        }
        if self.upright {
            let mut out = [splat(0.0), splat(0.0), d[2]];
            for (i, o) in out.iter_mut().take(2).enumerate() {
                let row = &self.rt[i];
                for l in 0..LANES {
                    o[l] = madd::<FMA>(row[1], d[1][l], row[0] * d[0][l]);
                }
            }
            return out;
        }
        let mut out = [splat(0.0); 3];
        for (i, o) in out.iter_mut().enumerate() {
            let row = &self.rt[i];
            for l in 0..LANES {
                o[l] = madd::<FMA>(
                    row[2],
                    d[2][l],
                    madd::<FMA>(row[1], d[1][l], row[0] * d[0][l]),
                );
            }
        }
        out
    }

    /// Whether it is a sphere ([`centre_distance_squared`](Self::centre_distance_squared) is
    /// then its `d²`).
    pub(crate) fn is_sphere(&self) -> bool {
        self.kind == Kind::Sphere
    }

    /// The squared distance to its centre per lane: `d²` of a sphere, with no dispatch on the
    /// kind (the culling loop over a checker's sphere obstacles).
    #[inline(always)]
    pub(crate) fn centre_distance_squared<const FMA: bool>(&self, c: &[Lane; 3]) -> Lane {
        let mut out = splat(0.0);
        for l in 0..LANES {
            let (x, y, z) = (
                c[0][l] - self.t[0],
                c[1][l] - self.t[1],
                c[2][l] - self.t[2],
            );
            out[l] = madd::<FMA>(z, z, madd::<FMA>(y, y, x * x));
        }
        out
    }

    /// `d²` of the module docs, per lane (products and sums fused with `FMA`, [`madd`]).
    #[inline(always)]
    pub(crate) fn distance_squared<const FMA: bool>(&self, c: &[Lane; 3]) -> Lane {
        let mut out = splat(0.0);
        match self.kind {
            Kind::Sphere => out = self.centre_distance_squared::<FMA>(c),
            Kind::Box { half } => {
                let p = self.local::<FMA>(c);
                for l in 0..LANES {
                    let dx = (p[0][l].abs() - half[0]).max(0.0);
                    let dy = (p[1][l].abs() - half[1]).max(0.0);
                    let dz = (p[2][l].abs() - half[2]).max(0.0);
                    out[l] = madd::<FMA>(dz, dz, madd::<FMA>(dy, dy, dx * dx));
                }
            }
            Kind::Cylinder {
                radius,
                half_length,
            } => {
                let p = self.local::<FMA>(c);
                for l in 0..LANES {
                    let radial = madd::<FMA>(p[1][l], p[1][l], p[0][l] * p[0][l]).sqrt();
                    let dr = (radial - radius).max(0.0);
                    let dz = (p[2][l].abs() - half_length).max(0.0);
                    out[l] = madd::<FMA>(dz, dz, dr * dr);
                }
            }
            Kind::Capsule { half_length } => {
                let p = self.local::<FMA>(c);
                for l in 0..LANES {
                    let dz = (p[2][l].abs() - half_length).max(0.0);
                    out[l] = madd::<FMA>(dz, dz, madd::<FMA>(p[1][l], p[1][l], p[0][l] * p[0][l]));
                }
            }
        }
        out
    }
}
