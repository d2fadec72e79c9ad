//! The C-space validity checker of the shared problems: a box minus hyperspheres.

use crate::error::{Contact, PlanError, Result};
use crate::motion::{CheckStats, MotionValidator};
use crate::space::StateSpace;
use crate::validity::ValidityChecker;

/// Obstacles processed together; 4 × f64 fills an AVX2 register, and the compiler vectorises
/// the fixed-width inner loop.
const LANES: usize = 4;

/// `q` is valid iff `lower ≤ q ≤ upper` and `Σᵢ (qᵢ − cᵢ)² > r²` (strictly outside) for every
/// sphere: the rule of `../shared/problems/README.md` and of the OMPL peer.
///
/// Obstacles are stored structure-of-arrays in blocks of 4 and sorted by decreasing radius, so a
/// colliding state usually exits after the first block; the answer does not depend on the order.
#[derive(Debug, Clone, PartialEq)]
pub struct SphereWorld {
    dim: usize,
    lower: Vec<f64>,
    upper: Vec<f64>,
    /// Per block: `dim` rows of LANES centre coordinates.
    centers: Vec<[f64; LANES]>,
    /// Per block: LANES squared radii (padding: −1, never hit).
    radii2: Vec<[f64; LANES]>,
    /// Sorted position → index in the input list.
    order: Vec<usize>,
}

impl SphereWorld {
    /// A world of spheres `(centre, radius)` inside the box `[lower, upper]`.
    ///
    /// # Errors
    /// [`PlanError::ZeroDimension`], [`PlanError::DimensionMismatch`] (a bound or a centre of the
    /// wrong length), [`PlanError::NonFinite`], [`PlanError::InvalidBounds`],
    /// [`PlanError::InvalidRadius`] (negative or non-finite).
    ///
    /// # Examples
    /// ```
    /// use splice_rrt::{SphereWorld, ValidityChecker};
    /// let w = SphereWorld::new(vec![-1.0; 2], vec![1.0; 2], &[(vec![0.0, 0.0], 0.5)]).unwrap();
    /// assert!(w.is_valid(&[0.9, 0.0]));
    /// assert!(!w.is_valid(&[0.5, 0.0])); // on the sphere: not strictly outside
    /// assert!(!w.is_valid(&[1.5, 0.0])); // out of the box
    /// ```
    pub fn new(lower: Vec<f64>, upper: Vec<f64>, spheres: &[(Vec<f64>, f64)]) -> Result<Self> {
        let dim = lower.len();
        if dim == 0 {
            return Err(PlanError::ZeroDimension);
        }
        if upper.len() != dim {
            return Err(PlanError::DimensionMismatch {
                what: "bounds.upper",
                expected: dim,
                got: upper.len(),
            });
        }
        for (what, v) in [("bounds.lower", &lower), ("bounds.upper", &upper)] {
            if let Some(index) = v.iter().position(|x| !x.is_finite()) {
                return Err(PlanError::NonFinite { what, index });
            }
        }
        for (index, (&lo, &hi)) in lower.iter().zip(&upper).enumerate() {
            if lo >= hi {
                return Err(PlanError::InvalidBounds {
                    index,
                    lower: lo,
                    upper: hi,
                });
            }
        }
        for (index, (c, r)) in spheres.iter().enumerate() {
            if c.len() != dim {
                return Err(PlanError::DimensionMismatch {
                    what: "obstacle centre",
                    expected: dim,
                    got: c.len(),
                });
            }
            if c.iter().any(|x| !x.is_finite()) {
                return Err(PlanError::NonFinite {
                    what: "obstacles",
                    index,
                });
            }
            if !(r.is_finite() && *r >= 0.0) {
                return Err(PlanError::InvalidRadius { index, radius: *r });
            }
        }
        let mut order: Vec<usize> = (0..spheres.len()).collect();
        order.sort_by(|&a, &b| spheres[b].1.total_cmp(&spheres[a].1).then(a.cmp(&b)));
        let blocks = spheres.len().div_ceil(LANES);
        let mut centers = vec![[0.0; LANES]; blocks * dim];
        let mut radii2 = vec![[-1.0; LANES]; blocks];
        for (pos, &k) in order.iter().enumerate() {
            let (b, lane) = (pos / LANES, pos % LANES);
            for i in 0..dim {
                centers[b * dim + i][lane] = spheres[k].0[i];
            }
            radii2[b][lane] = spheres[k].1 * spheres[k].1;
        }
        Ok(Self {
            dim,
            lower,
            upper,
            centers,
            radii2,
            order,
        })
    }

    /// The dimension.
    pub fn dimension(&self) -> usize {
        self.dim
    }

    /// The number of obstacles.
    pub fn obstacle_count(&self) -> usize {
        self.order.len()
    }

    /// The input index of the first obstacle containing `q` (in checking order).
    pub fn colliding_obstacle(&self, q: &[f64]) -> Option<usize> {
        for (b, r2) in self.radii2.iter().enumerate() {
            let s = self.block_distances(b, q);
            for lane in 0..LANES {
                if s[lane] <= r2[lane] {
                    return self.order.get(b * LANES + lane).copied();
                }
            }
        }
        None
    }

    #[inline(always)]
    fn block_distances(&self, b: usize, q: &[f64]) -> [f64; LANES] {
        let mut s = [0.0; LANES];
        let rows = &self.centers[b * self.dim..(b + 1) * self.dim];
        for (row, &x) in rows.iter().zip(q) {
            for lane in 0..LANES {
                let e = x - row[lane];
                s[lane] += e * e;
            }
        }
        s
    }

    #[inline(always)]
    fn in_bounds(&self, q: &[f64]) -> bool {
        q.len() == self.dim
            && q.iter()
                .zip(self.lower.iter().zip(&self.upper))
                .all(|(x, (lo, hi))| *lo <= *x && *x <= *hi)
    }
}

/// Whether `q` is strictly outside every sphere; `D` = dimension, so the coordinate loop unrolls.
#[inline(always)]
fn outside_all<const D: usize>(
    centers: &[[f64; LANES]],
    radii2: &[[f64; LANES]],
    q: &[f64],
) -> bool {
    let mut qa = [0.0; D];
    qa.copy_from_slice(&q[..D]);
    for (rows, r2) in centers.chunks_exact(D).zip(radii2) {
        let mut s = [0.0; LANES];
        for k in 0..D {
            let row = rows[k];
            for lane in 0..LANES {
                let e = qa[k] - row[lane];
                s[lane] += e * e;
            }
        }
        let mut hit = false;
        for lane in 0..LANES {
            hit |= s[lane] <= r2[lane];
        }
        if hit {
            return false;
        }
    }
    true
}

impl ValidityChecker for SphereWorld {
    #[inline]
    fn is_valid(&self, q: &[f64]) -> bool {
        if q.len() != self.dim {
            return false;
        }
        // Spheres first: in cluttered and narrow spaces they reject most states, and the bounds
        // test is the same AND either way.
        let (c, r) = (&self.centers[..], &self.radii2[..]);
        let outside = match self.dim {
            1 => outside_all::<1>(c, r, q),
            2 => outside_all::<2>(c, r, q),
            3 => outside_all::<3>(c, r, q),
            4 => outside_all::<4>(c, r, q),
            5 => outside_all::<5>(c, r, q),
            6 => outside_all::<6>(c, r, q),
            7 => outside_all::<7>(c, r, q),
            8 => outside_all::<8>(c, r, q),
            _ => self.colliding_obstacle(q).is_none(),
        };
        outside && self.in_bounds(q)
    }

    fn contact(&self, q: &[f64]) -> Option<Contact> {
        if !self.in_bounds(q) {
            return None;
        }
        self.colliding_obstacle(q).map(|o| Contact {
            body: None,
            obstacle: Some(o),
        })
    }
}

impl SphereWorld {
    /// Whether the whole segment `a → b` stays strictly outside every sphere (exact: the point
    /// of the segment closest to each centre is tested). Bounds are not tested (the box is
    /// convex: a segment between states in it stays in it).
    pub fn segment_is_free(&self, a: &[f64], b: &[f64]) -> bool {
        if a.len() != self.dim || b.len() != self.dim {
            return false;
        }
        let len2: f64 = a.iter().zip(b).map(|(x, y)| (y - x) * (y - x)).sum();
        let inv = if len2 > 0.0 { 1.0 / len2 } else { 0.0 };
        for (blk, r2) in self.radii2.iter().enumerate() {
            let rows = &self.centers[blk * self.dim..(blk + 1) * self.dim];
            // t = clamp((c − a)·(b − a) / |b − a|², 0, 1) per lane, then |a + t(b − a) − c|².
            let mut dot = [0.0; LANES];
            for ((row, &x), &y) in rows.iter().zip(a).zip(b) {
                for lane in 0..LANES {
                    dot[lane] += (row[lane] - x) * (y - x);
                }
            }
            let mut s = [0.0; LANES];
            let t = dot.map(|v| (v * inv).clamp(0.0, 1.0));
            for ((row, &x), &y) in rows.iter().zip(a).zip(b) {
                for lane in 0..LANES {
                    let e = x + t[lane] * (y - x) - row[lane];
                    s[lane] += e * e;
                }
            }
            let mut hit = false;
            for lane in 0..LANES {
                hit |= s[lane] <= r2[lane];
            }
            if hit {
                return false;
            }
        }
        true
    }
}

/// The world as an *exact* motion validator: `b` is checked with the problem's checker (bounds,
/// spheres, constraint), then the whole segment against the spheres. Stricter than the discrete
/// rule (a motion valid here is valid at every resolution), and cheaper: one pass over the
/// obstacles instead of one per intermediate state. Intermediate states are not tested against
/// a constraint, so use it for unconstrained problems.
impl<S: StateSpace> MotionValidator<S> for SphereWorld {
    #[inline]
    fn check_motion<V: ValidityChecker + ?Sized>(
        &self,
        _space: &S,
        checker: &V,
        a: &[f64],
        b: &[f64],
        _scratch: &mut [f64],
        stats: &mut CheckStats,
    ) -> bool {
        stats.motion_checks += 1;
        stats.state_checks += 1;
        checker.is_valid(b) && self.segment_is_free(a, b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blocks_and_padding() {
        let spheres: Vec<(Vec<f64>, f64)> = (0..6)
            .map(|k| (vec![-0.8 + 0.3 * k as f64, 0.0], 0.05 + 0.01 * k as f64))
            .collect();
        let w = SphereWorld::new(vec![-1.0; 2], vec![1.0; 2], &spheres).unwrap();
        assert_eq!(w.obstacle_count(), 6);
        for (k, (c, _)) in spheres.iter().enumerate() {
            assert!(!w.is_valid(c));
            assert_eq!(
                w.contact(c),
                Some(Contact {
                    body: None,
                    obstacle: Some(k)
                })
            );
        }
        assert!(w.is_valid(&[0.0, 0.9]));
        assert_eq!(w.contact(&[0.0, 0.9]), None);
        assert!(SphereWorld::new(vec![-1.0; 2], vec![1.0; 2], &[(vec![0.0], 0.1)]).is_err());
        // A segment that passes through a sphere between two free endpoints.
        let (a, b) = ([-0.8, 0.2], [-0.8, -0.2]);
        assert!(w.is_valid(&a) && w.is_valid(&b));
        assert!(!w.segment_is_free(&a, &b));
        assert!(w.segment_is_free(&[-0.9, 0.5], &[0.9, 0.5]));
        assert!(!w.segment_is_free(&[-0.8, 0.0], &[-0.8, 0.0]));
        assert_eq!(
            SphereWorld::new(vec![-1.0; 2], vec![1.0; 2], &[(vec![0.0, 0.0], -0.1)]),
            Err(PlanError::InvalidRadius {
                index: 0,
                radius: -0.1
            })
        );
    }
}
