//! Projected outlines of the scene's obstacles, for `scene.svg`.
//!
//! Every obstacle shape is convex, and the orthographic projection of a convex body is the
//! convex hull of the projection of any point set whose hull is the body. So a box is the hull
//! of its 8 corners (exact), a cylinder the hull of its two cap circles, a capsule the hull of
//! the two discs its end spheres project to, and a sphere a disc (circles sampled finely
//! enough that the drawn polygon is within 0.2 % of the radius).

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion};
use splice_kinematics::scene::{SceneObstacle, Shape};

/// Points per sampled circle.
const CIRCLE_POINTS: usize = 48;

/// A view: which two world axes are drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum View {
    /// From above: x to the right, y up.
    Top,
    /// From the side (looking along +y): x to the right, z up.
    Side,
}

impl View {
    /// The world point's coordinates in the view.
    pub(crate) fn project(self, p: [f64; 3]) -> [f64; 2] {
        match self {
            View::Top => [p[0], p[1]],
            View::Side => [p[0], p[2]],
        }
    }

    /// The names of the view's horizontal and vertical axes.
    pub(crate) fn axes(self) -> (&'static str, &'static str) {
        match self {
            View::Top => ("x", "y"),
            View::Side => ("x", "z"),
        }
    }
}

/// The obstacle's pose, or why it has none (a bad rotation field).
pub(crate) fn obstacle_pose(o: &SceneObstacle) -> Result<Isometry3<f64>, String> {
    let rotation: UnitQuaternion<f64> = o.orientation().rotation()?;
    let [x, y, z] = o.position;
    Ok(Isometry3::from_parts(Translation3::new(x, y, z), rotation))
}

/// The outline of `shape` at `pose` seen in `view`: a convex polygon, counter-clockwise.
pub(crate) fn outline(shape: &Shape, pose: &Isometry3<f64>, view: View) -> Vec<[f64; 2]> {
    let world = |x: f64, y: f64, z: f64| -> [f64; 2] {
        let p = pose * Point3::new(x, y, z);
        view.project([p.x, p.y, p.z])
    };
    let mut points = Vec::new();
    match *shape {
        Shape::Box {
            half_extents: [a, b, c],
        } => {
            for sx in [-a, a] {
                for sy in [-b, b] {
                    for sz in [-c, c] {
                        points.push(world(sx, sy, sz));
                    }
                }
            }
        }
        Shape::Sphere { radius } => {
            points.extend(disc(world(0.0, 0.0, 0.0), radius));
        }
        Shape::Cylinder {
            radius,
            half_height,
        } => {
            for z in [-half_height, half_height] {
                for k in 0..CIRCLE_POINTS {
                    let (s, c) = angle(k).sin_cos();
                    points.push(world(radius * c, radius * s, z));
                }
            }
        }
        Shape::Capsule {
            radius,
            half_height,
        } => {
            for z in [-half_height, half_height] {
                points.extend(disc(world(0.0, 0.0, z), radius));
            }
        }
    }
    convex_hull(points)
}

/// The bounding box `(min, max)` of the finite points, `None` if there is none.
pub(crate) fn extent(points: &[[f64; 2]]) -> Option<([f64; 2], [f64; 2])> {
    let finite = points
        .iter()
        .filter(|p| p[0].is_finite() && p[1].is_finite());
    finite.fold(None, |acc, p| match acc {
        None => Some((*p, *p)),
        Some((lo, hi)) => Some((
            [lo[0].min(p[0]), lo[1].min(p[1])],
            [hi[0].max(p[0]), hi[1].max(p[1])],
        )),
    })
}

fn angle(k: usize) -> f64 {
    std::f64::consts::TAU * k as f64 / CIRCLE_POINTS as f64
}

/// A circle of `radius` about `centre` in the view plane (a projected sphere).
fn disc(centre: [f64; 2], radius: f64) -> impl Iterator<Item = [f64; 2]> {
    (0..CIRCLE_POINTS).map(move |k| {
        let (s, c) = angle(k).sin_cos();
        [centre[0] + radius * c, centre[1] + radius * s]
    })
}

/// The convex hull (Andrew's monotone chain), counter-clockwise, without collinear points;
/// non-finite points are dropped.
pub(crate) fn convex_hull(mut points: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    points.retain(|p| p[0].is_finite() && p[1].is_finite());
    points.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    points.dedup();
    if points.len() < 3 {
        return points;
    }
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| {
        (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    };
    let mut hull: Vec<[f64; 2]> = Vec::with_capacity(2 * points.len());
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &[f64; 2]>> = if pass == 0 {
            Box::new(points.iter())
        } else {
            Box::new(points.iter().rev())
        };
        for &p in iter {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0
            {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
    }
    hull
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    fn pose(xyz: [f64; 3], rpy: [f64; 3]) -> Isometry3<f64> {
        Isometry3::from_parts(
            Translation3::new(xyz[0], xyz[1], xyz[2]),
            UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
        )
    }

    fn close(a: [f64; 2], b: [f64; 2]) -> bool {
        (a[0] - b[0]).abs() < 1e-12 && (a[1] - b[1]).abs() < 1e-12
    }

    fn area(poly: &[[f64; 2]]) -> f64 {
        let n = poly.len();
        (0..n)
            .map(|i| {
                let (a, b) = (poly[i], poly[(i + 1) % n]);
                a[0] * b[1] - a[1] * b[0]
            })
            .sum::<f64>()
            / 2.0
    }

    #[test]
    fn box_turned_45_degrees_about_z_is_a_diamond_from_above() {
        let shape = Shape::Box {
            half_extents: [0.1, 0.1, 0.3],
        };
        let p = pose([0.5, -0.2, 0.1], [0.0, 0.0, std::f64::consts::FRAC_PI_4]);
        let top = outline(&shape, &p, View::Top);
        assert_eq!(top.len(), 4, "{top:?}");
        let d = 0.1 * 2f64.sqrt();
        for v in [
            [0.5 + d, -0.2],
            [0.5 - d, -0.2],
            [0.5, -0.2 + d],
            [0.5, -0.2 - d],
        ] {
            assert!(top.iter().any(|&t| close(t, v)), "{v:?} not in {top:?}");
        }
        assert!(
            (area(&top) - 0.04).abs() < 1e-12,
            "counter-clockwise, area 0.2²"
        );
        // From the side the same box is 2·d wide and 0.6 tall.
        let side = outline(&shape, &p, View::Side);
        let (lo, hi) = extent(&side).unwrap();
        assert!(
            close(lo, [0.5 - d, -0.2]) && close(hi, [0.5 + d, 0.4]),
            "{lo:?} {hi:?}"
        );
    }

    #[test]
    fn box_tilted_about_y_shows_its_tilt_from_the_side() {
        let shape = Shape::Box {
            half_extents: [0.2, 0.05, 0.05],
        };
        let tilt = 0.3_f64;
        let p = pose([0.0, 0.0, 0.0], [0.0, tilt, 0.0]);
        let side = outline(&shape, &p, View::Side);
        assert_eq!(side.len(), 4);
        // A rotated rectangle keeps its area.
        assert!((area(&side) - 0.4 * 0.1).abs() < 1e-12);
        let (_, hi) = extent(&side).unwrap();
        assert!((hi[0] - (0.2 * tilt.cos() + 0.05 * tilt.sin())).abs() < 1e-12);
    }

    #[test]
    fn sphere_is_a_disc_in_both_views() {
        let shape = Shape::Sphere { radius: 0.05 };
        let p = pose([0.3, 0.1, 0.2], [0.4, 0.5, 0.6]);
        for view in [View::Top, View::Side] {
            let o = outline(&shape, &p, view);
            let c = view.project([0.3, 0.1, 0.2]);
            assert_eq!(o.len(), CIRCLE_POINTS);
            assert!(
                o.iter()
                    .all(|q| ((q[0] - c[0]).hypot(q[1] - c[1]) - 0.05).abs() < 1e-12)
            );
        }
    }

    #[test]
    fn upright_cylinder_is_a_circle_from_above_and_a_rectangle_from_the_side() {
        let shape = Shape::Cylinder {
            radius: 0.04,
            half_height: 0.1,
        };
        let p = pose([0.2, 0.3, 0.1], [0.0, 0.0, 0.0]);
        let top = outline(&shape, &p, View::Top);
        assert!(
            top.iter()
                .all(|q| ((q[0] - 0.2).hypot(q[1] - 0.3) - 0.04).abs() < 1e-12)
        );
        let side = outline(&shape, &p, View::Side);
        assert_eq!(side.len(), 4, "{side:?}");
        let (lo, hi) = extent(&side).unwrap();
        assert!(
            close(lo, [0.16, 0.0]) && close(hi, [0.24, 0.2]),
            "{lo:?} {hi:?}"
        );
    }

    #[test]
    fn lying_capsule_is_a_stadium_from_above() {
        let shape = Shape::Capsule {
            radius: 0.03,
            half_height: 0.1,
        };
        // Turned about y by 90°: its axis lies along x.
        let p = pose([0.0, 0.0, 0.5], [0.0, std::f64::consts::FRAC_PI_2, 0.0]);
        assert!((p.rotation * Vector3::z() - Vector3::x()).norm() < 1e-12);
        let top = outline(&shape, &p, View::Top);
        let (lo, hi) = extent(&top).unwrap();
        assert!((lo[0] + 0.13).abs() < 1e-12 && (hi[0] - 0.13).abs() < 1e-12);
        assert!((lo[1] + 0.03).abs() < 1e-12 && (hi[1] - 0.03).abs() < 1e-12);
        // The stadium's area: the rectangle plus the disc, within the sampling's error.
        let exact = 0.2 * 0.06 + std::f64::consts::PI * 0.03 * 0.03;
        assert!((area(&top) - exact).abs() / exact < 0.01, "{}", area(&top));
    }

    #[test]
    fn hull_drops_interior_collinear_and_non_finite_points() {
        let pts = vec![
            [0.0, 0.0],
            [1.0, 0.0],
            [0.5, 0.0],
            [1.0, 1.0],
            [0.0, 1.0],
            [0.5, 0.5],
            [f64::NAN, 3.0],
        ];
        let h = convex_hull(pts);
        assert_eq!(h.len(), 4, "{h:?}");
        assert!((area(&h) - 1.0).abs() < 1e-12);
        assert!(convex_hull(vec![[f64::INFINITY, 0.0]]).is_empty());
    }
}
