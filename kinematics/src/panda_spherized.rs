//! The MotionBenchMaker / VAMP Panda: the body that defines validity in VAMP and in the
//! MotionBenchMaker problems, loaded from a vendored copy of its URDF.
//!
//! - URDF: `robots/panda_spherized.urdf`, byte-identical to `resources/panda/panda_spherized.urdf`
//!   of KavrakiLab/vamp at commit f6de6a7 (Apache-2.0; see `robots/README.md`). 59 collision
//!   spheres: link0 1, link1–link4 4 each, link5 12, link6 3, link7 5, hand 18, each finger 2.
//! - Chain: `panda_link0` to VAMP's end effector `panda_grasptarget` (0.105 m along the hand's
//!   z). The fingers are fixed joints in this file (6.5 cm apart, as MBM and VAMP's generated
//!   code hold them), so their spheres, like the hand's, belong to body 7 (link7).
//! - Joint limits: the file's, which are VAMP's (±2.9671 etc., wider than libfranka's).
//! - Self-collision: exactly the 21 link pairs VAMP's generated code checks
//!   ([`VAMP_PANDA_SELF_PAIRS`]), i.e. all link pairs minus the `disable_collisions` of VAMP's
//!   `resources/panda/panda.srdf`. With the hand and fingers merged into body 7 they are the
//!   9 body pairs 0–5, 0–6, 0–7, 1–5, 1–6, 1–7, 2–5, 2–7, 5–7 (each hand and finger pair has
//!   the same partners as link7, so the merge loses nothing).
//! - Sphere against sphere counts as a collision only on overlap (centre distance strictly
//!   below the sum of the radii), as VAMP's `sphere_sphere_sql2(..) < 0`; see
//!   [`crate::collision`].

use crate::error::{KinError, Result};
use crate::urdf::{UrdfModel, UrdfOptions, parse_urdf};

/// The vendored URDF text.
pub const URDF: &str = include_str!("../robots/panda_spherized.urdf");

/// File name under which problem files name this body.
pub const FILE_NAME: &str = "panda_spherized.urdf";

/// Number of collision spheres of the body.
pub const N_SPHERES: usize = 59;

/// Tip link of the chain: VAMP's `end_effector`.
pub const TIP_LINK: &str = "panda_grasptarget";

/// The link pairs VAMP checks for self-collision (`fkcc` of `src/impl/vamp/robots/panda.hh` at
/// commit f6de6a7: every sphere of the first link against every sphere of the second).
pub const VAMP_PANDA_SELF_PAIRS: [(&str, &str); 21] = [
    ("panda_link0", "panda_link5"),
    ("panda_link0", "panda_link6"),
    ("panda_link0", "panda_link7"),
    ("panda_link0", "panda_hand"),
    ("panda_link0", "panda_leftfinger"),
    ("panda_link0", "panda_rightfinger"),
    ("panda_link1", "panda_link5"),
    ("panda_link1", "panda_link6"),
    ("panda_link1", "panda_link7"),
    ("panda_link1", "panda_hand"),
    ("panda_link1", "panda_leftfinger"),
    ("panda_link1", "panda_rightfinger"),
    ("panda_link2", "panda_link5"),
    ("panda_link2", "panda_link7"),
    ("panda_link2", "panda_hand"),
    ("panda_link2", "panda_leftfinger"),
    ("panda_link2", "panda_rightfinger"),
    ("panda_link5", "panda_link7"),
    ("panda_link5", "panda_hand"),
    ("panda_link5", "panda_leftfinger"),
    ("panda_link5", "panda_rightfinger"),
];

/// Body pairs of a loaded model from link-name pairs (duplicates after merging removed).
///
/// # Errors
/// [`KinError::UrdfNoSuchLink`] for a link that is not part of the model;
/// [`KinError::InvalidModel`] for a pair of links merged into one body.
pub fn body_pairs(model: &UrdfModel, pairs: &[(&str, &str)]) -> Result<Vec<(usize, usize)>> {
    let body = |l: &str| {
        model
            .body_of(l)
            .ok_or_else(|| KinError::UrdfNoSuchLink { link: l.to_owned() })
    };
    let mut out: Vec<(usize, usize)> = Vec::new();
    for (i, &(a, b)) in pairs.iter().enumerate() {
        let (a, b) = (body(a)?, body(b)?);
        if a == b {
            return Err(KinError::InvalidModel {
                what: "self-collision pair",
                index: i,
                reason: "both links belong to one body",
            });
        }
        let p = (a.min(b), a.max(b));
        if !out.contains(&p) {
            out.push(p);
        }
    }
    Ok(out)
}

/// Loads the vendored body with its chain, limits and self-collision pairs.
///
/// # Errors
/// Never for the vendored file (tested); the `Result` is the URDF loader's.
pub fn model() -> Result<UrdfModel> {
    let options = UrdfOptions {
        tip_link: Some(TIP_LINK.to_owned()),
        ..UrdfOptions::default()
    };
    let mut m = parse_urdf(URDF, &options)?;
    let pairs = body_pairs(&m, &VAMP_PANDA_SELF_PAIRS)?;
    m.robot = m.robot.with_checked_pairs(pairs)?;
    m.robot.name = "panda_spherized".to_owned();
    Ok(m)
}
