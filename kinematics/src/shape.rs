//! Collision primitives attached to links (and used for obstacles).

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use crate::Pose;
use crate::error::{KinError, Result};

/// A convex primitive in its own frame. Cylinders and capsules have their axis along local z,
/// centred at the origin (as in URDF).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Primitive {
    /// Axis-aligned box with the given half extents (m).
    Box {
        /// Half extents along x, y, z.
        half_extents: [f64; 3],
    },
    /// Sphere.
    Sphere {
        /// Radius (m).
        radius: f64,
    },
    /// Cylinder along z.
    Cylinder {
        /// Radius (m).
        radius: f64,
        /// Half of the length (m).
        half_length: f64,
    },
    /// Capsule along z: a segment of length `2·half_length` swept by a sphere.
    Capsule {
        /// Radius (m).
        radius: f64,
        /// Half of the segment length (m).
        half_length: f64,
    },
}

impl Primitive {
    /// Radius of the smallest sphere about the primitive's origin that encloses it.
    pub fn bounding_radius(&self) -> f64 {
        match *self {
            Primitive::Box { half_extents: h } => Vector3::from(h).norm(),
            Primitive::Sphere { radius } => radius,
            Primitive::Cylinder {
                radius,
                half_length,
            } => radius.hypot(half_length),
            Primitive::Capsule {
                radius,
                half_length,
            } => radius + half_length,
        }
    }

    /// Checks that all sizes are finite and non-negative (radii positive).
    ///
    /// # Errors
    /// [`KinError::InvalidModel`] with `index` as given.
    pub fn validate(&self, index: usize) -> Result<()> {
        let ok = match *self {
            Primitive::Box { half_extents } => {
                half_extents.iter().all(|x| x.is_finite() && *x >= 0.0)
            }
            Primitive::Sphere { radius } => radius.is_finite() && radius > 0.0,
            Primitive::Cylinder {
                radius,
                half_length,
            }
            | Primitive::Capsule {
                radius,
                half_length,
            } => {
                radius.is_finite() && radius > 0.0 && half_length.is_finite() && half_length >= 0.0
            }
        };
        if ok {
            Ok(())
        } else {
            Err(KinError::InvalidModel {
                what: "shape size",
                index,
                reason: "sizes must be finite, radii positive, lengths non-negative",
            })
        }
    }
}

/// A primitive rigidly attached to one body of a robot.
///
/// Bodies are numbered as links: 0 = base, i = child link of joint i (1..=dof), dof + 1 = tool
/// frame (rigidly attached to link dof).
#[derive(Debug, Clone, PartialEq)]
pub struct LinkShape {
    /// Body index.
    pub body: usize,
    /// The primitive.
    pub shape: Primitive,
    /// Pose of the primitive in the body's link frame.
    pub pose: Pose,
}

impl LinkShape {
    /// A capsule whose segment runs from `a` to `b` (link frame) with radius `r`.
    pub fn capsule_between(body: usize, a: [f64; 3], b: [f64; 3], radius: f64) -> Self {
        let (a, b) = (Vector3::from(a), Vector3::from(b));
        let d = b - a;
        let half_length = d.norm() / 2.0;
        let rot = if half_length > 0.0 {
            UnitQuaternion::rotation_between(&Vector3::z(), &d).unwrap_or_else(|| {
                UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI)
            })
        } else {
            UnitQuaternion::identity()
        };
        Self {
            body,
            shape: Primitive::Capsule {
                radius,
                half_length,
            },
            pose: Isometry3::from_parts(Translation3::from((a + b) / 2.0), rot),
        }
    }

    /// A sphere at `c` (link frame).
    pub fn sphere(body: usize, c: [f64; 3], radius: f64) -> Self {
        Self {
            body,
            shape: Primitive::Sphere { radius },
            pose: Isometry3::translation(c[0], c[1], c[2]),
        }
    }
}
