//! The skill file: versioned JSON.
//!
//! ```text
//! { "format": "splice-skill", "version": 2,
//!   "robot": "katana" | "none", "steps": T, "s": [..T], "duration": seconds,
//!   "channels": ["q0", ..], "frames": ["cup", ..],
//!   "joint": { "mean": [[..dof] ×T], "latent_var": [...], "noise_var": [...] } | null,
//!   "objects": [ { "object": "cup", "mean": [[..3] ×T], "latent_var": ..., "noise_var": ... } ],
//!   "fits": [ { "frame": "joint", "channel": "q0", "lml": .., "n_points": ..,
//!               "hyperparameters": [ { "name": "length_scale", "value": .. }, .. ] } ],
//!   "coupling": { "context": "own" | "own_and_joint" | "all", "shrinkage": [λ per frame],
//!                 "joint": { "gain": [[[..c] ×d] ×T], "cov": [[[..d] ×d] ×T],
//!                            "offset": [[..d] ×T], "context_mean": [..c] } | null,
//!                 "objects": [ { "object": "cup", "gain": .., "cov": .. } ] }   (optional) }
//! ```
//!
//! `coupling` (version 2) is the start coupling of [`crate::coupling`]: per frame and step the
//! gain G_k and the covariance left given the start, matrices as rows. Version 1 files (no
//! coupling) are still read; they reproduce with the independent per-step product.
//!
//! Numbers are written with serde_json's shortest round-trip representation and read back with
//! `float_roundtrip`, so a loaded skill holds the same bits and reproduces exactly what the
//! saved one did. An unknown `format` or `version` is a typed error, checked before the rest.

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::error::{Result, SkillError};
use super::{ChannelFit, Skill};
use nalgebra::DMatrix;

use crate::coupling::{Context, FrameCoupling, ModelCoupling};
use crate::defaults::{SKILL_FORMAT, SKILL_VERSION, SKILL_VERSIONS_READ};
use crate::estimates::{FramePolicy, JointPolicy, StepEstimate, StepModel};

/// The first two fields, read before anything else so a foreign file is named as such.
#[derive(Deserialize)]
struct Header {
    format: String,
    version: u64,
}

#[derive(Serialize, Deserialize)]
struct Estimates {
    mean: Vec<Vec<f64>>,
    latent_var: Vec<Vec<f64>>,
    noise_var: Vec<Vec<f64>>,
}

#[derive(Serialize, Deserialize)]
struct ObjectEstimates {
    object: String,
    #[serde(flatten)]
    estimates: Estimates,
}

/// A d × d matrix per step, each as its rows.
type Mats = Vec<Vec<Vec<f64>>>;

#[derive(Serialize, Deserialize)]
struct CouplingMats {
    gain: Mats,
    cov: Mats,
    offset: Vec<Vec<f64>>,
    context_mean: Vec<f64>,
}

#[derive(Serialize, Deserialize)]
struct ObjectCoupling {
    object: String,
    #[serde(flatten)]
    mats: CouplingMats,
}

#[derive(Serialize, Deserialize)]
struct CouplingFile {
    context: String,
    shrinkage: Vec<f64>,
    joint: Option<CouplingMats>,
    objects: Vec<ObjectCoupling>,
}

fn rows(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    m.row_iter().map(|r| r.iter().copied().collect()).collect()
}

fn matrix(rows: &[Vec<f64>], what: &str) -> Result<DMatrix<f64>> {
    let (n, m) = (rows.len(), rows.first().map_or(0, Vec::len));
    if rows.iter().any(|r| r.len() != m) {
        return Err(SkillError::Inconsistent(format!(
            "{what}: the rows of a coupling matrix differ in length"
        )));
    }
    Ok(DMatrix::from_fn(n, m, |i, j| rows[i][j]))
}

impl CouplingMats {
    fn of(c: &FrameCoupling) -> Self {
        Self {
            gain: c.gain.iter().map(rows).collect(),
            cov: c.cov.iter().map(rows).collect(),
            offset: c.offset.clone(),
            context_mean: c.context_mean.clone(),
        }
    }

    fn coupling(&self, what: &str) -> Result<FrameCoupling> {
        let all = |m: &Mats| {
            m.iter()
                .map(|r| matrix(r, what))
                .collect::<Result<Vec<_>>>()
        };
        Ok(FrameCoupling {
            gain: all(&self.gain)?,
            cov: all(&self.cov)?,
            offset: self.offset.clone(),
            context_mean: self.context_mean.clone(),
        })
    }
}

#[derive(Serialize, Deserialize)]
struct File {
    format: String,
    version: u32,
    robot: String,
    steps: usize,
    s: Vec<f64>,
    duration: f64,
    channels: Vec<String>,
    frames: Vec<String>,
    joint: Option<Estimates>,
    objects: Vec<ObjectEstimates>,
    fits: Vec<ChannelFit>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    coupling: Option<CouplingFile>,
}

impl Estimates {
    fn of(steps: &[StepEstimate]) -> Self {
        Self {
            mean: steps.iter().map(|e| e.mean.clone()).collect(),
            latent_var: steps.iter().map(|e| e.latent_var.clone()).collect(),
            noise_var: steps.iter().map(|e| e.noise_var.clone()).collect(),
        }
    }

    fn steps(self, what: &str) -> Result<Vec<StepEstimate>> {
        let t = self.mean.len();
        if self.latent_var.len() != t || self.noise_var.len() != t {
            return Err(SkillError::Inconsistent(format!(
                "{what}: {t} means, {} latent variances, {} noise variances",
                self.latent_var.len(),
                self.noise_var.len()
            )));
        }
        Ok(self
            .mean
            .into_iter()
            .zip(self.latent_var)
            .zip(self.noise_var)
            .map(|((m, v), r)| StepEstimate::new(m, v, r))
            .collect())
    }
}

impl Skill {
    /// The skill as JSON (the format of [`crate::skill::json`]).
    pub fn to_json_string(&self) -> String {
        let m = &self.model;
        let file = File {
            format: SKILL_FORMAT.to_owned(),
            version: SKILL_VERSION,
            robot: self.robot.clone(),
            steps: m.steps(),
            s: m.s().to_vec(),
            duration: m.duration(),
            channels: self.channel_names.clone(),
            frames: m.frames().iter().map(|f| f.object.clone()).collect(),
            joint: m.joint().map(|j| Estimates::of(&j.steps)),
            objects: m
                .frames()
                .iter()
                .map(|f| ObjectEstimates {
                    object: f.object.clone(),
                    estimates: Estimates::of(&f.steps),
                })
                .collect(),
            fits: self.fits.clone(),
            coupling: m.coupling().map(|c| CouplingFile {
                context: c.context.name().to_owned(),
                shrinkage: c.shrinkage.clone(),
                joint: c.joint.as_ref().map(CouplingMats::of),
                objects: m
                    .frames()
                    .iter()
                    .zip(&c.frames)
                    .map(|(f, fc)| ObjectCoupling {
                        object: f.object.clone(),
                        mats: CouplingMats::of(fc),
                    })
                    .collect(),
            }),
        };
        // Plain data (strings, finite numbers, vectors): serialisation cannot fail.
        serde_json::to_string_pretty(&file).unwrap_or_default()
    }

    /// A skill from JSON (a leading byte-order mark is accepted). The model is checked as
    /// [`StepModel::new`] checks it.
    ///
    /// # Errors
    /// [`SkillError::Json`] (not JSON, truncated, missing fields), [`SkillError::Format`],
    /// [`SkillError::Version`], [`SkillError::Inconsistent`], [`SkillError::Reproduce`] (an
    /// invalid model).
    pub fn from_json_str(text: &str) -> Result<Self> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let header: Header = serde_json::from_str(text)?;
        if header.format != SKILL_FORMAT {
            return Err(SkillError::Format {
                found: header.format,
            });
        }
        if !SKILL_VERSIONS_READ.contains(&header.version) {
            return Err(SkillError::Version {
                found: header.version,
                supported: SKILL_VERSION,
            });
        }
        let file: File = serde_json::from_str(text)?;
        if file.steps != file.s.len() {
            return Err(SkillError::Inconsistent(format!(
                "steps = {} but s has {} entries",
                file.steps,
                file.s.len()
            )));
        }
        let names: Vec<&str> = file.objects.iter().map(|o| o.object.as_str()).collect();
        if names != file.frames.iter().map(String::as_str).collect::<Vec<_>>() {
            return Err(SkillError::Inconsistent(format!(
                "frames {:?} but estimates for {names:?}",
                file.frames
            )));
        }
        let joint = match file.joint {
            Some(j) => {
                let steps = j.steps("joint")?;
                if let Some(e) = steps.first()
                    && e.dim() != file.channels.len()
                {
                    return Err(SkillError::Inconsistent(format!(
                        "{} channels but the joint policy is {}-D",
                        file.channels.len(),
                        e.dim()
                    )));
                }
                Some(JointPolicy { steps })
            }
            None => None,
        };
        let frames = file
            .objects
            .into_iter()
            .map(|o| {
                let steps = o.estimates.steps(&o.object)?;
                Ok(FramePolicy {
                    object: o.object,
                    steps,
                })
            })
            .collect::<Result<Vec<_>>>()?;
        let mut model = StepModel::new(file.s, file.duration, frames, joint)?;
        if let Some(c) = file.coupling {
            let names: Vec<&str> = c.objects.iter().map(|o| o.object.as_str()).collect();
            if names != file.frames.iter().map(String::as_str).collect::<Vec<_>>() {
                return Err(SkillError::Inconsistent(format!(
                    "frames {:?} but a coupling for {names:?}",
                    file.frames
                )));
            }
            let context = Context::from_name(&c.context).ok_or_else(|| {
                SkillError::Inconsistent(format!(
                    "coupling context `{}` is none of own, own_and_joint, all",
                    c.context
                ))
            })?;
            let coupling = ModelCoupling {
                context,
                shrinkage: c.shrinkage,
                joint: c.joint.map(|j| j.coupling("joint")).transpose()?,
                frames: c
                    .objects
                    .iter()
                    .map(|o| o.mats.coupling(&o.object))
                    .collect::<Result<_>>()?,
            };
            model = model.with_coupling(coupling)?;
        }
        Ok(Self {
            robot: file.robot,
            channel_names: file.channels,
            model,
            fits: file.fits,
        })
    }

    /// Writes the skill to `path` atomically: to a temporary file beside it, then renamed, so a
    /// reader never sees half a skill.
    ///
    /// # Errors
    /// [`SkillError::Io`].
    pub fn save(&self, path: impl AsRef<Path>) -> Result<()> {
        let path = path.as_ref();
        let io = |source| SkillError::Io {
            path: path.display().to_string(),
            source,
        };
        let mut name = path.file_name().unwrap_or_default().to_os_string();
        name.push(format!(".tmp{}", std::process::id()));
        let tmp = path.with_file_name(name);
        std::fs::write(&tmp, self.to_json_string()).map_err(io)?;
        std::fs::rename(&tmp, path).map_err(|e| {
            let _ = std::fs::remove_file(&tmp);
            io(e)
        })
    }

    /// Reads a skill from `path`.
    ///
    /// # Errors
    /// [`SkillError::Io`] and those of [`Skill::from_json_str`].
    pub fn load(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|source| SkillError::Io {
            path: path.display().to_string(),
            source,
        })?;
        Self::from_json_str(&text)
    }
}
