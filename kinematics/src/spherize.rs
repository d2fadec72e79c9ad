//! Sphere covers of the collision primitives: [`spherize`] encloses a box, cylinder, capsule or
//! sphere in a union of spheres that sticks out of it by at most a stated `max_excess`.
//!
//! Why: the vectorised checker ([`crate::spheres`]) tests spheres only. A cover that *encloses*
//! the shape is a sound broad phase: a configuration whose cover spheres are all clear is clear.
//! Its excess says how often the broad phase sends a clear configuration to the exact checker.
//!
//! The excess of one sphere is exact, not estimated: for a convex shape `K` and a sphere of
//! radius `R` centred at `c` inside `K`, the largest distance from a point of the sphere to
//! `K` is `R − ρ(c)`, with `ρ(c)` the distance from `c` to `K`'s boundary (the support
//! function of `K − c` has its minimum `ρ(c)` over unit directions). So every sphere carries
//! its `inner` radius `ρ(c)`: the ball of that radius lies inside the shape (a contact of it
//! is a contact of the shape), and `radius − inner ≤ max_excess` is the bound.
//!
//! Layouts (all in the shape's own frame, axes along z as in [`Primitive`]):
//! - **sphere**: itself (excess 0);
//! - **capsule**: `k + 1` spheres evenly spaced along the segment, radius `√(r² + (h/k)²)`;
//! - **box**: a grid of congruent cells, each in its circumscribed sphere; the axis with the
//!   longest cell is split until the excess fits;
//! - **cylinder**: `k` slabs along the axis; each slab's disc is one sphere on the axis, or a
//!   central sphere and rings of spheres; the fewest spheres that fit are chosen.

use nalgebra::Point3;

use crate::error::{KinError, Result};
use crate::robot::Robot;
use crate::shape::{LinkShape, Primitive};

/// Most spheres [`spherize`] returns for one shape.
pub const MAX_COVER_SPHERES: usize = 256;

/// One sphere of a cover, in the shape's frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoverSphere {
    /// Centre (m), inside the shape.
    pub centre: [f64; 3],
    /// Radius (m): the cover encloses the shape.
    pub radius: f64,
    /// Distance from the centre to the shape's boundary (m): the ball of this radius lies
    /// inside the shape. `radius − inner` is how far this sphere sticks out.
    pub inner: f64,
}

impl CoverSphere {
    /// How far the sphere sticks out of its shape (m).
    pub fn excess(&self) -> f64 {
        (self.radius - self.inner).max(0.0)
    }
}

/// A union of spheres enclosing `shape` whose every point is within `max_excess` of it.
///
/// # Errors
/// [`KinError::InvalidModel`] for a shape that does not validate, a `max_excess` that is not
/// finite and positive, or a cover that would need more than [`MAX_COVER_SPHERES`] spheres
/// (`what = "sphere cover"`: a larger excess, or a smaller shape, fits).
///
/// # Examples
/// ```
/// use splice_kinematics::Primitive;
/// use splice_kinematics::spherize::spherize;
/// let arm = Primitive::Capsule { radius: 0.045, half_length: 0.095 };
/// let cover = spherize(&arm, 0.01).unwrap();
/// assert_eq!(cover.len(), 5);
/// assert!(cover.iter().all(|s| s.radius - s.inner <= 0.01));
/// ```
pub fn spherize(shape: &Primitive, max_excess: f64) -> Result<Vec<CoverSphere>> {
    check(shape, max_excess)?;
    cover(shape, max_excess, MAX_COVER_SPHERES).ok_or(KinError::InvalidModel {
        what: "sphere cover",
        index: 0,
        reason: "more spheres than spherize::MAX_COVER_SPHERES: allow a larger excess",
    })
}

fn check(shape: &Primitive, max_excess: f64) -> Result<()> {
    shape.validate(0)?;
    if max_excess.is_finite() && max_excess > 0.0 {
        Ok(())
    } else {
        Err(KinError::InvalidModel {
            what: "sphere cover",
            index: 0,
            reason: "the largest excess must be finite and positive",
        })
    }
}

/// The cover of a valid shape, `None` when it needs more than `max` spheres (at most
/// [`MAX_COVER_SPHERES`]).
fn cover(shape: &Primitive, e: f64, max: usize) -> Option<Vec<CoverSphere>> {
    let max = max.min(MAX_COVER_SPHERES);
    match *shape {
        Primitive::Sphere { radius } => Some(vec![CoverSphere {
            centre: [0.0; 3],
            radius,
            inner: radius,
        }]),
        Primitive::Capsule {
            radius,
            half_length,
        } => capsule(radius, half_length, e, max),
        Primitive::Box { half_extents } => cuboid(half_extents, e, max),
        Primitive::Cylinder {
            radius,
            half_length,
        } => cylinder(radius, half_length, e, max),
    }
}

/// The cover of `shape` with excess `max_excess`, or, when that needs more than `max_spheres`
/// spheres, with the smallest excess (`max_excess` grown by a quarter at a time) that fits:
/// the cover and the excess it was built with. For a broad phase, where the excess costs only
/// speed, a fat shape (a robot's base column, a cup) is better covered coarsely than by
/// hundreds of spheres.
///
/// # Errors
/// As [`spherize`], for `max_excess`; [`KinError::InvalidModel`] for `max_spheres = 0`.
pub fn spherize_at_most(
    shape: &Primitive,
    max_excess: f64,
    max_spheres: usize,
) -> Result<(Vec<CoverSphere>, f64)> {
    if max_spheres == 0 {
        return Err(KinError::InvalidModel {
            what: "sphere cover",
            index: 0,
            reason: "a cover needs at least one sphere",
        });
    }
    check(shape, max_excess)?;
    // Growing, the excess reaches one that one or two spheres meet (the bounding sphere's
    // excess for a box or cylinder, the half length for a capsule), so the loop ends.
    let mut e = max_excess;
    loop {
        if let Some(c) = cover(shape, e, max_spheres) {
            return Ok((c, e));
        }
        e *= 1.25;
        if !e.is_finite() {
            return Err(KinError::InvalidModel {
                what: "sphere cover",
                index: 0,
                reason: "no cover has that few spheres",
            });
        }
    }
}

/// The robot with every collision shape replaced by its cover ([`spherize_at_most`] with
/// `max_excess` and `max_spheres` per shape; spheres are kept as they are), in the order of
/// the shapes, with the same chain, allowed and checked pairs: a sphere body whose every link
/// encloses the original's.
///
/// # Errors
/// As [`spherize_at_most`] (naming no shape: `index` is the shape's); as [`Robot::new`] when
/// the covers together exceed [`crate::defaults::MAX_SHAPES`].
pub fn spherize_robot(robot: &Robot, max_excess: f64, max_spheres: usize) -> Result<Robot> {
    let mut shapes = Vec::new();
    for (i, s) in robot.shapes.iter().enumerate() {
        let (cover, _) =
            spherize_at_most(&s.shape, max_excess, max_spheres).map_err(|e| match e {
                KinError::InvalidModel { what, reason, .. } => KinError::InvalidModel {
                    what,
                    index: i,
                    reason,
                },
                other => other,
            })?;
        for c in cover {
            let centre = s.pose * Point3::from(c.centre);
            shapes.push(LinkShape::sphere(s.body, centre.coords.into(), c.radius));
        }
    }
    let mut out = Robot::new(
        &robot.name,
        robot.chain.clone(),
        shapes,
        robot.allowed_pairs.clone(),
    )?;
    out.checked_pairs.clone_from(&robot.checked_pairs);
    Ok(out)
}

/// A capsule is the union of balls of radius `r` on its segment; centres `h/k` apart at most
/// from every segment point cover it with radius `√(r² + (h/k)²)`, and each centre is `r` deep.
fn capsule(r: f64, h: f64, e: f64, max: usize) -> Option<Vec<CoverSphere>> {
    // Largest half spacing whose spheres stick out by at most e.
    let s = ((r + e) * (r + e) - r * r).sqrt();
    let k = (h / s).ceil();
    if k.is_nan() || (k >= 1.0 && k + 1.0 > max as f64) {
        return None;
    }
    if k < 1.0 {
        return Some(vec![CoverSphere {
            centre: [0.0; 3],
            radius: r,
            inner: r,
        }]);
    }
    let k = k as usize;
    let half = h / k as f64;
    let radius = r.hypot(half);
    Some(
        (0..=k)
            .map(|i| CoverSphere {
                centre: [0.0, 0.0, -h + 2.0 * half * i as f64],
                radius,
                inner: r,
            })
            .collect(),
    )
}

/// The centres of `n` equal cells along an extent `[−h, h]` (half size `h / n`).
fn cell_centres(h: f64, n: usize) -> impl Iterator<Item = f64> {
    let a = h / n as f64;
    (0..n).map(move |i| -h + a * (2 * i + 1) as f64)
}

/// A grid of `n[0] × n[1] × n[2]` cells, each in its circumscribed sphere: the boundary cells'
/// centres are `min(a)` deep, so the excess is `|a| − min(a)` with `a` the cell's half sizes.
fn cuboid(h: [f64; 3], e: f64, max: usize) -> Option<Vec<CoverSphere>> {
    let mut n = [1usize; 3];
    let cell = |n: &[usize; 3]| -> [f64; 3] { std::array::from_fn(|i| h[i] / n[i] as f64) };
    loop {
        let a = cell(&n);
        let radius = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
        let min = a.iter().copied().fold(f64::INFINITY, f64::min);
        if radius - min <= e {
            break;
        }
        let longest = (0..3).max_by(|&i, &j| a[i].total_cmp(&a[j])).unwrap_or(0);
        n[longest] += 1;
        if n.iter().product::<usize>() > max {
            return None;
        }
    }
    let a = cell(&n);
    let radius = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    let mut out = Vec::with_capacity(n.iter().product());
    for x in cell_centres(h[0], n[0]) {
        for y in cell_centres(h[1], n[1]) {
            for z in cell_centres(h[2], n[2]) {
                let c = [x, y, z];
                let inner = (0..3)
                    .map(|i| h[i] - c[i].abs())
                    .fold(f64::INFINITY, f64::min);
                out.push(CoverSphere {
                    centre: c,
                    radius,
                    inner,
                });
            }
        }
    }
    Some(out)
}

/// One disc layout of a cylinder's cross-section: a central disc of radius `r/m` and `m − 1`
/// rings of equal width, ring `j` cut into `counts[j]` sectors. Each cell (disc or annular
/// sector) has one sphere centred on its bisector at mid-radius; the cell's farthest points
/// from there are its corners.
#[derive(Debug, Clone)]
struct DiscLayout {
    /// Per cell: (radial position of the centre, angle of the centre, in-plane reach, depth
    /// from the rim).
    cells: Vec<(f64, f64, f64, f64)>,
}

/// The fewest sectors per ring such that every sphere of a slab of half height `t`, whose
/// centre is `depth_z` from the end faces at most, sticks out by at most `e`; `None` when a
/// ring would need more than [`MAX_COVER_SPHERES`].
fn disc_layout(r: f64, m: usize, t: f64, depth_z: f64, e: f64, max: usize) -> Option<DiscLayout> {
    let fits = |reach2d: f64, depth: f64| reach2d.hypot(t) - depth.min(depth_z) <= e;
    let w = r / m as f64;
    // Central disc: centre on the axis, reach w, depth r from the rim.
    if !fits(w, r) {
        return None;
    }
    let mut cells = vec![(0.0, 0.0, w, r)];
    for j in 1..m {
        let (lo, hi) = (w * j as f64, w * (j + 1) as f64);
        let rho = 0.5 * (lo + hi);
        let depth = r - rho;
        // However many sectors, the reach is at least the half width.
        if !fits(0.5 * w, depth) {
            return None;
        }
        // Distance from the centre to the corners of a sector of half angle `half`.
        let reach = |half: f64| {
            let corner = |rad: f64| (rad * rad + rho * rho - 2.0 * rad * rho * half.cos()).sqrt();
            corner(hi).max(corner(lo))
        };
        // The widest half angle that fits, from `corner(rad)² + t² ≤ (e + depth)²` at both
        // radii, then the fewest sectors at most that wide (checked, against rounding).
        let budget = (e + depth.min(depth_z)).powi(2) - t * t;
        let widest = [lo, hi]
            .iter()
            .map(|&rad| {
                let cos = (rad * rad + rho * rho - budget) / (2.0 * rad * rho);
                cos.clamp(-1.0, 1.0).acos()
            })
            .fold(std::f64::consts::PI, f64::min);
        let first = (std::f64::consts::PI / widest).ceil().max(3.0);
        if first.is_nan() || first > MAX_COVER_SPHERES as f64 {
            return None;
        }
        let first = first as usize;
        let n = (first..=(first + 2).min(MAX_COVER_SPHERES))
            .find(|&n| fits(reach(std::f64::consts::PI / n as f64), depth))?;
        let half = std::f64::consts::PI / n as f64;
        let reach = reach(half);
        cells.extend((0..n).map(|i| (rho, 2.0 * half * i as f64, reach, depth)));
        if cells.len() > max {
            return None;
        }
    }
    Some(DiscLayout { cells })
}

/// `k` equal slabs along the axis, each covered by the same disc layout; the layout with the
/// fewest spheres that fits is chosen over 1–8 rings and any slab count.
fn cylinder(r: f64, h: f64, e: f64, max: usize) -> Option<Vec<CoverSphere>> {
    let mut best: Option<(usize, DiscLayout)> = None;
    for m in 1..=8 {
        for k in 1..=max {
            // k slabs hold at least k spheres (and m rings 3m − 2 a slab): no more slabs can
            // beat the best so far.
            let limit = best.as_ref().map_or(max + 1, |(bk, l)| bk * l.cells.len());
            if k * (3 * m - 2) >= limit {
                break;
            }
            let t = h / k as f64;
            let layout = disc_layout(r, m, t, t, e, (limit - 1) / k);
            if let Some(layout) = layout.filter(|l| k * l.cells.len() < limit) {
                best = Some((k, layout));
            }
        }
    }
    let (k, layout) = best?;
    let t = h / k as f64;
    let mut out = Vec::with_capacity(k * layout.cells.len());
    for z in cell_centres(h, k) {
        let depth_z = h - z.abs();
        for &(rho, angle, reach, depth) in &layout.cells {
            out.push(CoverSphere {
                centre: [rho * angle.cos(), rho * angle.sin(), z],
                radius: reach.hypot(t),
                inner: depth.min(depth_z),
            });
        }
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;
    use proptest::prelude::*;
    use rand::{Rng, SeedableRng};

    /// Distance from `p` to the solid shape (0 inside).
    fn distance(shape: &Primitive, p: Vector3<f64>) -> f64 {
        match *shape {
            Primitive::Sphere { radius } => (p.norm() - radius).max(0.0),
            Primitive::Box { half_extents: h } => {
                let q = Vector3::from_fn(|i, _| (p[i].abs() - h[i]).max(0.0));
                q.norm()
            }
            Primitive::Cylinder {
                radius,
                half_length,
            } => {
                let radial = (p.xy().norm() - radius).max(0.0);
                let axial = (p.z.abs() - half_length).max(0.0);
                radial.hypot(axial)
            }
            Primitive::Capsule {
                radius,
                half_length,
            } => {
                let z = p.z.clamp(-half_length, half_length);
                ((p - Vector3::new(0.0, 0.0, z)).norm() - radius).max(0.0)
            }
        }
    }

    fn shape_strategy() -> impl Strategy<Value = Primitive> {
        let size = 0.005f64..0.3;
        prop_oneof![
            size.clone().prop_map(|radius| Primitive::Sphere { radius }),
            (size.clone(), size.clone(), 0.0f64..0.3).prop_map(|(a, b, c)| Primitive::Box {
                half_extents: [a, b, c]
            }),
            (size.clone(), 0.0f64..0.3).prop_map(|(radius, half_length)| {
                Primitive::Cylinder {
                    radius,
                    half_length,
                }
            }),
            (size, 0.0f64..0.3).prop_map(|(radius, half_length)| Primitive::Capsule {
                radius,
                half_length,
            }),
        ]
    }

    /// A point of `shape` from three numbers in [0, 1) (a map onto the solid, not uniform).
    fn point_of(shape: &Primitive, u: [f64; 3]) -> Vector3<f64> {
        let s = |x: f64| 2.0 * x - 1.0;
        match *shape {
            Primitive::Box { half_extents: h } => {
                Vector3::new(s(u[0]) * h[0], s(u[1]) * h[1], s(u[2]) * h[2])
            }
            Primitive::Sphere { radius } | Primitive::Capsule { radius, .. } => {
                let dir = Vector3::new(s(u[0]), s(u[1]), s(u[2]));
                let n = dir.norm();
                let base = if n > 1.0 { dir / n } else { dir } * radius;
                match *shape {
                    Primitive::Capsule { half_length, .. } => {
                        base + Vector3::new(0.0, 0.0, s(u[2]) * half_length)
                    }
                    _ => base,
                }
            }
            Primitive::Cylinder {
                radius,
                half_length,
            } => {
                let a = u[0] * std::f64::consts::TAU;
                let rad = u[1].sqrt() * radius;
                Vector3::new(rad * a.cos(), rad * a.sin(), s(u[2]) * half_length)
            }
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(200))]

        /// Points of the shape (its boundary included) are inside the union; points of every
        /// sphere are within the excess bound of the shape; the inner ball is in the shape.
        #[test]
        fn the_cover_encloses_and_sticks_out_by_at_most_the_bound(
            shape in shape_strategy(),
            e in 0.003f64..0.05,
            points in proptest::collection::vec((0.0f64..1.0, 0.0f64..1.0, 0.0f64..1.0), 64),
            rim in proptest::collection::vec((0.0f64..1.0, 0.0f64..1.0), 32),
        ) {
            let cover = match spherize(&shape, e) {
                Ok(c) => c,
                Err(_) => return Ok(()),
            };
            prop_assert!(!cover.is_empty());
            let inside = |p: &Vector3<f64>| {
                cover.iter().any(|s| (p - Vector3::from(s.centre)).norm() <= s.radius + 1e-12)
            };
            for &(a, b, c) in &points {
                let p = point_of(&shape, [a, b, c]);
                prop_assert!(distance(&shape, p) < 1e-12);
                prop_assert!(inside(&p), "{shape:?} e {e}: {p:?} not covered");
                // The extreme point of the shape in the same direction (corners, rims).
                for corner in [[a.round(), b.round(), c.round()], [a, b, c.round()], [a, 1.0, c]] {
                    let q = point_of(&shape, corner);
                    prop_assert!(inside(&q), "{shape:?} e {e}: boundary {q:?} not covered");
                }
            }
            for s in &cover {
                prop_assert!(s.radius - s.inner <= e + 1e-12);
                let c = Vector3::from(s.centre);
                for &(a, b) in &rim {
                    // A point of the sphere's surface (the farthest points lie there).
                    let z = 2.0 * a - 1.0;
                    let phi = b * std::f64::consts::TAU;
                    let xy = (1.0 - z * z).max(0.0).sqrt();
                    let dir = Vector3::new(xy * phi.cos(), xy * phi.sin(), z);
                    prop_assert!(distance(&shape, c + dir * s.radius) <= e + 1e-9);
                    prop_assert!(distance(&shape, c + dir * s.inner) < 1e-9);
                }
            }
        }
    }

    #[test]
    fn layouts_are_as_documented_and_errors_say_why() {
        let ball = spherize(&Primitive::Sphere { radius: 0.1 }, 0.01).unwrap();
        assert_eq!(ball.len(), 1);
        assert!(ball[0].excess() <= 0.0);
        // A thin rod: one column of spheres on the axis.
        let rod = Primitive::Cylinder {
            radius: 0.01,
            half_length: 0.1,
        };
        let c = spherize(&rod, 0.005).unwrap();
        assert!(c.iter().all(|s| s.centre[0] == 0.0 && s.centre[1] == 0.0));
        // A fat disc needs rings.
        let disc = Primitive::Cylinder {
            radius: 0.1,
            half_length: 0.02,
        };
        let c = spherize(&disc, 0.01).unwrap();
        assert!(c.iter().any(|s| s.centre[0] != 0.0));
        // Smaller excess, more spheres.
        let cup = Primitive::Cylinder {
            radius: 0.04,
            half_length: 0.055,
        };
        assert!(spherize(&cup, 0.008).unwrap().len() > spherize(&cup, 0.02).unwrap().len());
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                spherize(&cup, bad),
                Err(KinError::InvalidModel {
                    what: "sphere cover",
                    ..
                })
            ));
        }
        let wall = Primitive::Box {
            half_extents: [1.0, 1.0, 1.0],
        };
        assert!(matches!(
            spherize(&wall, 1e-4),
            Err(KinError::InvalidModel {
                what: "sphere cover",
                ..
            })
        ));
        assert!(spherize(&Primitive::Sphere { radius: -1.0 }, 0.01).is_err());
    }

    /// The documented Katana sphere body: spheres per shape, and every shape of
    /// [`Robot::katana`] inside the union of its body's spheres.
    #[test]
    fn the_katana_sphere_body_is_as_documented_and_encloses_its_links() {
        let katana = Robot::katana();
        let body = Robot::katana_spherized();
        let per_body: Vec<usize> = (0..=5)
            .map(|b| body.shapes.iter().filter(|s| s.body == b).count())
            .collect();
        assert_eq!(per_body, [1, 2, 5, 4, 4, 3]);
        assert_eq!(body.allowed_pairs, katana.allowed_pairs);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        for s in &katana.shapes {
            let (_, e) = spherize_at_most(&s.shape, 0.01, 8).unwrap();
            assert!(
                e <= if s.body == 0 { 0.04 } else { 0.01 },
                "body {}: {e}",
                s.body
            );
            for _ in 0..2000 {
                let u = [rng.random(), rng.random(), rng.random()];
                let p = s.pose * nalgebra::Point3::from(point_of(&s.shape, u));
                let inside = body.shapes.iter().filter(|b| b.body == s.body).any(|b| {
                    let Primitive::Sphere { radius } = b.shape else {
                        return false;
                    };
                    (p.coords - b.pose.translation.vector).norm() <= radius + 1e-12
                });
                assert!(inside, "body {}: {p:?}", s.body);
            }
        }
    }
}
