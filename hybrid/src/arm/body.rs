//! Which robot body a robot problem names, and loading it.
//!
//! A problem's validity rule is the body it was labelled with, so the checker must use that
//! body and never quietly another. The rule, applied to the file's `robot` section:
//!
//! 1. `robot.model` is searched for a word ending in `.urdf` (a path; surrounding brackets,
//!    quotes and punctuation are ignored).
//!    - Its file name is `panda_spherized.urdf`: the vendored MotionBenchMaker / VAMP Panda
//!      ([`Robot::panda_spherized`]); this covers the sphere-cage file (which names
//!      `resources/panda/panda_spherized.urdf` of the vamp sdist) and the MBM files (which name
//!      `../../robots/panda_spherized.urdf`).
//!    - Any other path: that URDF, absolute or relative to the problem file's directory (given to
//!      [`robot_body`]); it must load, else the problem is refused.
//! 2. No URDF named: the built-in robot `robot.name` ([`Robot::builtin`]).
//! 3. `robot.n_spheres`, when given, must equal the body's number of shapes: a file labelled with
//!    59 spheres is never checked with a different body.
//! 4. Joint limits: the file's `robot.lower` / `robot.upper` when given (VAMP's limits for the
//!    shared files), else the body's own.

use std::path::{Path, PathBuf};

use super::spec::RobotSpec;
use crate::error::{HybridError, Result};
use splice_kinematics::urdf::{UrdfOptions, load_urdf};
use splice_kinematics::{JointLimit, Kinematics, Robot, panda_spherized};

/// Where a problem's body comes from (step 1–2 of the module rule).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum BodySource {
    /// The vendored spherized Panda.
    PandaSpherized,
    /// A URDF file (as written in the problem).
    Urdf(PathBuf),
    /// A built-in robot by name.
    Builtin(String),
}

/// The body source a robot section names (no file is read).
pub fn body_source(spec: &RobotSpec) -> BodySource {
    let urdf = spec
        .model
        .split_whitespace()
        .map(|w| {
            // Brackets, quotes and a sentence's full stop around the path are not part of it.
            w.trim_start_matches(|c: char| !(c.is_alphanumeric() || "._-/\\~".contains(c)))
                .trim_end_matches(|c: char| !(c.is_alphanumeric() || "_-/\\~".contains(c)))
        })
        .find(|w| w.ends_with(".urdf"));
    match urdf {
        Some(p) if Path::new(p).file_name() == Some(panda_spherized::FILE_NAME.as_ref()) => {
            BodySource::PandaSpherized
        }
        Some(p) => BodySource::Urdf(PathBuf::from(p)),
        None => BodySource::Builtin(spec.name.clone()),
    }
}

/// Loads the body a robot section names, with the file's joint limits (module rule).
/// `dir` is the problem file's directory, for relative URDF paths.
///
/// # Errors
/// [`HybridError::Kinematics`] for an unknown built-in name; [`HybridError::BodyUnavailable`]
/// when a named URDF cannot be found or loaded; [`HybridError::BodyMismatch`] when
/// `n_spheres` disagrees with the body; [`HybridError::DimensionMismatch`] for limits of the
/// wrong length; [`HybridError::Kinematics`] for invalid limits.
pub fn robot_body(spec: &RobotSpec, dir: Option<&Path>) -> Result<Robot> {
    let robot = match body_source(spec) {
        BodySource::PandaSpherized => Robot::panda_spherized(),
        BodySource::Builtin(name) => Robot::builtin(&name)?,
        BodySource::Urdf(path) => {
            let full = match dir {
                _ if path.is_absolute() => path.clone(),
                Some(d) => d.join(&path),
                None => {
                    return Err(HybridError::BodyUnavailable {
                        model: path.display().to_string(),
                        reason: "a relative URDF path needs the problem file's directory".into(),
                    });
                }
            };
            load_urdf(&full, &UrdfOptions::default())
                .map_err(|e| HybridError::BodyUnavailable {
                    model: full.display().to_string(),
                    reason: e.to_string(),
                })?
                .robot
        }
    };
    if let Some(n) = spec.n_spheres
        && robot.shapes.len() != n
    {
        return Err(HybridError::BodyMismatch {
            robot: robot.name.clone(),
            expected: n,
            got: robot.shapes.len(),
        });
    }
    with_file_limits(robot, spec)
}

fn with_file_limits(mut robot: Robot, spec: &RobotSpec) -> Result<Robot> {
    if spec.lower.is_empty() && spec.upper.is_empty() {
        return Ok(robot);
    }
    let dof = robot.chain.dof();
    for (what, v) in [("robot.lower", &spec.lower), ("robot.upper", &spec.upper)] {
        if v.len() != dof {
            return Err(HybridError::DimensionMismatch {
                what,
                expected: dof,
                got: v.len(),
            });
        }
    }
    let limits: Vec<JointLimit> = spec
        .lower
        .iter()
        .zip(&spec.upper)
        .map(|(&lo, &hi)| JointLimit::new(lo, hi))
        .collect();
    robot.chain = robot.chain.with_limits(&limits)?;
    Ok(robot)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(model: &str) -> RobotSpec {
        RobotSpec {
            name: "panda".into(),
            dof: 7,
            model: model.into(),
            joint_names: Vec::new(),
            n_spheres: None,
            lower: Vec::new(),
            upper: Vec::new(),
        }
    }

    #[test]
    fn model_texts_of_the_shared_files_name_the_spherized_panda() {
        // `robot.model` of the shared sphere cage and of `problems/mbm/*.json` (verbatim), and
        // the relative path the MBM README gives.
        for model in [
            "vamp-planner 0.6.4 `vamp.panda`: 59 collision spheres (resources/panda/panda_spherized.urdf in the vamp-planner sdist; MBM Panda, fingers 6.5 cm apart), base at the world origin; self-collision pairs as generated by VAMP (panda.srdf).",
            "MotionBenchMaker Panda, 59 collision spheres (panda_spherized.urdf), fingers 6.5 cm apart",
            "../../robots/panda_spherized.urdf",
        ] {
            assert_eq!(
                body_source(&spec(model)),
                BodySource::PandaSpherized,
                "{model}"
            );
        }
        assert_eq!(
            body_source(&spec("my arm: `arms/seven.urdf`.")),
            BodySource::Urdf(PathBuf::from("arms/seven.urdf"))
        );
        assert_eq!(body_source(&spec("")), BodySource::Builtin("panda".into()));
    }
}
