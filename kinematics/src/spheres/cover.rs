//! The spheres the vectorised checker tests: each robot shape and each attached object as its
//! sphere cover ([`crate::spherize`]), placed in its body's internal frame.
//!
//! Why a cover and not the shapes: the lanes test spheres only. A sphere shape is itself (its
//! tests are exact); any other shape's cover encloses it, so it is a broad phase: a lane whose
//! cover spheres are clear is clear, a lane where one may touch goes to the exact checker, and
//! a lane where a cover sphere's *inner* ball (inside the shape) overlaps is a contact for
//! certain. The excess only costs speed, so a fat shape is covered coarsely rather than by
//! hundreds of spheres ([`COVER_MAX_SPHERES`]).

use nalgebra::{Point3, Vector3};

use crate::collision::Attachment;
use crate::error::Result;
use crate::kinematics::Kinematics;
use crate::robot::Robot;
use crate::spherize::spherize_at_most;

/// Excess (m) the covers of non-sphere shapes aim at: 1 cm, about a link radius's quarter.
pub const COVER_EXCESS: f64 = 0.01;

/// Most spheres per non-sphere shape; a shape that needs more at [`COVER_EXCESS`] gets the
/// smallest larger excess that fits.
pub const COVER_MAX_SPHERES: usize = 8;

/// One sphere of the checker, in its body's internal frame.
#[derive(Debug, Clone, Copy)]
pub(crate) struct LocalSphere {
    pub(crate) body: usize,
    /// Part of an attached object (tested against obstacles only, as the scalar checker does).
    pub(crate) attached: bool,
    pub(crate) centre: Vector3<f64>,
    /// The cover's radius: the shape is inside.
    pub(crate) radius: f64,
    /// The inner radius: this ball is inside the shape (= `radius` for a sphere shape).
    pub(crate) inner: f64,
}

/// The spheres of the robot's shapes (in their order, each shape's cover in turn), then of
/// the attachments (on the tool frame, body `dof + 1`).
///
/// # Errors
/// As [`spherize_at_most`] for a shape or attachment that does not validate.
pub(crate) fn body_spheres(robot: &Robot, attachments: &[Attachment]) -> Result<Vec<LocalSphere>> {
    let tool = robot.chain.dof() + 1;
    let parts = robot
        .shapes
        .iter()
        .map(|s| (s.body, false, &s.shape, &s.pose))
        .chain(attachments.iter().map(|a| (tool, true, &a.shape, &a.pose)));
    let mut out = Vec::new();
    for (body, attached, shape, pose) in parts {
        let (cover, _) = spherize_at_most(shape, COVER_EXCESS, COVER_MAX_SPHERES)?;
        let offset = robot.chain.body_offset(body);
        for c in cover {
            let link = pose * Point3::from(c.centre);
            out.push(LocalSphere {
                body,
                attached,
                centre: offset.apply(&link.coords),
                radius: c.radius,
                inner: c.inner,
            });
        }
    }
    Ok(out)
}
