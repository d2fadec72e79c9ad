//! The robot half of the planning-problem format: the `robot` and `fk_reference` sections.
//!
//! `rrt` reads the rest of the file and keeps these two sections as raw JSON, because it knows
//! no robot (DESIGN's rule); this module gives them their types and checks them against the
//! file. The file format itself is unchanged.

use serde::{Deserialize, Serialize};
use splice_rrt::{ProblemFile, ProblemKind};

use crate::error::{HybridError, Result};

/// The robot of a robot problem (`robot` section).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RobotSpec {
    /// Built-in robot name (e.g. "panda").
    pub name: String,
    /// Degrees of freedom.
    pub dof: usize,
    /// Where the collision model comes from.
    #[serde(default)]
    pub model: String,
    /// Joint names.
    #[serde(default)]
    pub joint_names: Vec<String>,
    /// Collision spheres in the reference model.
    #[serde(default)]
    pub n_spheres: Option<usize>,
    /// Joint lower limits.
    #[serde(default)]
    pub lower: Vec<f64>,
    /// Joint upper limits.
    #[serde(default)]
    pub upper: Vec<f64>,
}

/// A forward-kinematics reference configuration of a robot problem (`fk_reference` entries).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FkReference {
    /// Joint configuration.
    pub q: Vec<f64>,
    /// Its validity label.
    pub valid: bool,
    /// World-frame collision spheres `[x, y, z, r]`.
    pub spheres_xyzr: Vec<[f64; 4]>,
}

impl RobotSpec {
    /// The typed `robot` section of a robot problem file, checked against the file: `robot.dof`
    /// equals the dimension, and limits, when given, have one entry per joint.
    ///
    /// # Errors
    /// [`HybridError::NotARobotProblem`] for a C-space file or one without a `robot` section;
    /// [`HybridError::RobotSection`] when the section does not have the format's fields;
    /// [`HybridError::DimensionMismatch`] (`robot.dof`, `robot.lower`, `robot.upper`).
    pub fn from_problem(file: &ProblemFile) -> Result<Self> {
        let raw = match (&file.kind, &file.robot) {
            (ProblemKind::Robot, Some(raw)) => raw,
            _ => {
                return Err(HybridError::NotARobotProblem {
                    name: file.name.clone(),
                });
            }
        };
        let spec: Self =
            serde_json::from_value(raw.clone()).map_err(|e| HybridError::RobotSection {
                name: file.name.clone(),
                message: e.to_string(),
            })?;
        let d = file.dimension;
        if spec.dof != d {
            return Err(HybridError::DimensionMismatch {
                what: "robot.dof",
                expected: d,
                got: spec.dof,
            });
        }
        for (what, v) in [("robot.lower", &spec.lower), ("robot.upper", &spec.upper)] {
            if !v.is_empty() && v.len() != d {
                return Err(HybridError::DimensionMismatch {
                    what,
                    expected: d,
                    got: v.len(),
                });
            }
        }
        Ok(spec)
    }
}

impl FkReference {
    /// The typed `fk_reference` entries of a problem file (empty when it has none).
    ///
    /// # Errors
    /// [`HybridError::RobotSection`] when the section is not a list of such entries.
    pub fn from_problem(file: &ProblemFile) -> Result<Vec<Self>> {
        file.fk_reference.as_ref().map_or(Ok(Vec::new()), |raw| {
            serde_json::from_value(raw.clone()).map_err(|e| HybridError::RobotSection {
                name: file.name.clone(),
                message: format!("fk_reference: {e}"),
            })
        })
    }
}
