//! The planning-problem JSON format (`"format": "rrtc-bench-problem"`, version 1) of
//! `../shared/problems/README.md`, read by this crate and by the OMPL peer alike.

use serde::{Deserialize, Serialize};

use crate::constraint::Unconstrained;
use crate::cspace::SphereWorld;
use crate::error::{PlanError, Result};
use crate::motion::DiscreteMotionValidator;
use crate::problem::Problem;
use crate::space::RealVectorSpace;

/// The `format` field this crate reads.
pub const FORMAT: &str = "rrtc-bench-problem";
/// The `format_version` this crate reads.
pub const FORMAT_VERSION: u32 = 1;

/// C-space or robot problem.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ProblemKind {
    /// Hyperspheres in the configuration space itself.
    Cspace,
    /// A robot among workspace spheres; its validity needs a robot model (the `hybrid` crate).
    Robot,
}

/// The box of the state space.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Bounds {
    /// Lower bounds.
    pub lower: Vec<f64>,
    /// Upper bounds.
    pub upper: Vec<f64>,
}

/// A sphere (C-space: d-dimensional; robot: 3-D, metres, robot base at the origin).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sphere {
    /// Centre.
    pub center: Vec<f64>,
    /// Radius.
    pub radius: f64,
}

/// Labelled configurations for cross-checking a validity checker.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ValiditySamples {
    /// How the configurations were drawn.
    #[serde(default)]
    pub distribution: String,
    /// The configurations.
    pub configs: Vec<Vec<f64>>,
    /// Their validity labels.
    pub valid: Vec<bool>,
    /// Robot problems: the labels with self-collision only (no obstacles).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub valid_without_obstacles: Option<Vec<bool>>,
}

/// A known solution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReferenceSolution {
    /// How it was found.
    #[serde(default)]
    pub method: String,
    /// Its states.
    pub path: Vec<Vec<f64>>,
    /// Its length.
    pub length: f64,
    /// C-space: exact segment-to-sphere clearance (may be slightly negative: the rule is
    /// discrete).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min_continuous_clearance: Option<f64>,
    /// Time the generator's verification solve took.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub verify_solve_seconds: Option<f64>,
}

/// One problem file, every field of the format typed (informational fields optional).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ProblemFile {
    /// Must be [`FORMAT`].
    pub format: String,
    /// Must be [`FORMAT_VERSION`].
    pub format_version: u32,
    /// Problem name.
    pub name: String,
    /// C-space or robot.
    pub kind: ProblemKind,
    /// open / cluttered / narrow.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub level: Option<String>,
    /// Free text.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// The state dimension d.
    pub dimension: usize,
    /// The box.
    pub bounds: Bounds,
    /// Obstacle spheres (may be absent in a robot problem whose obstacles are its `scene`).
    #[serde(default)]
    pub obstacles: Vec<Sphere>,
    /// `cspace_3d_vampsphere`: the workspace spheres before inflation by `robot_radius`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub workspace_obstacles: Option<Vec<Sphere>>,
    /// `cspace_3d_vampsphere`: the ball robot's radius.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub robot_radius: Option<f64>,
    /// Start state.
    pub start: Vec<f64>,
    /// Goal state.
    pub goal: Vec<f64>,
    /// Motion-check resolution as a fraction of the extent (OMPL's longest valid segment
    /// fraction).
    pub resolution: f64,
    /// ‖upper − lower‖₂ (convenience).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub extent: Option<f64>,
    /// `resolution · extent` (convenience).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_step: Option<f64>,
    /// Robot problems: the validity rule in words.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub validity: Option<String>,
    /// Robot problems: how VAMP's motion rule differs.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub motion_rule_note: Option<String>,
    /// Robot problems: the robot, kept as raw JSON. This crate knows no robot (DESIGN's
    /// rule); `splice_hybrid::arm::RobotSpec` reads and checks this section.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub robot: Option<serde_json::Value>,
    /// Robot problems: a scene of boxes, cylinders and spheres with full poses (the
    /// MotionBenchMaker files), kept as raw JSON like `robot`; `splice_kinematics::Scene` reads
    /// it (its `obstacles` count beside the spheres of `obstacles`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scene: Option<serde_json::Value>,
    /// Robot problems: FK reference configurations, kept as raw JSON (read by
    /// `splice_hybrid::arm::FkReference`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fk_reference: Option<serde_json::Value>,
    /// Generator script, seed and parameters (kept as raw JSON).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub generator: Option<serde_json::Value>,
    /// Monte Carlo estimate of the free fraction.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub free_fraction_estimate: Option<f64>,
    /// Labelled samples for cross-checking a checker.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub validity_samples: Option<ValiditySamples>,
    /// Whether the straight start → goal motion is valid.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub straight_line_valid: Option<bool>,
    /// A known solution.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reference_solution: Option<ReferenceSolution>,
}

impl ProblemFile {
    /// Parses and validates a problem file's text (a leading UTF-8 byte-order mark is skipped).
    ///
    /// # Errors
    /// [`PlanError::Parse`] (not JSON, or a field missing or of the wrong type),
    /// [`PlanError::UnsupportedFormat`], and everything [`validate`](Self::validate) reports.
    pub fn from_json_str(text: &str) -> Result<Self> {
        // A UTF-8 byte-order mark (editors on Windows write one) is not JSON; skip it, as the
        // CSV reader does.
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let file: Self = serde_json::from_str(text).map_err(|e| PlanError::Parse {
            line: e.line(),
            column: e.column(),
            message: e.to_string(),
        })?;
        file.validate()?;
        Ok(file)
    }

    /// Checks what the format promises: format and version, dimension > 0, every vector of the
    /// right length and finite, non-empty bounds with a finite extent, a resolution in (0, 1],
    /// obstacle radii ≥ 0. The `robot` section is checked by the crate that knows robots
    /// (`splice_hybrid::arm::RobotSpec::from_problem`).
    /// Start and goal *validity* is checked when the problem is built
    /// ([`cspace_problem`](Self::cspace_problem)).
    ///
    /// # Errors
    /// [`PlanError::UnsupportedFormat`], [`PlanError::ZeroDimension`],
    /// [`PlanError::DimensionMismatch`], [`PlanError::NonFinite`], [`PlanError::InvalidBounds`],
    /// [`PlanError::ExtentNotFinite`],
    /// [`PlanError::InvalidParameter`] (resolution), [`PlanError::InvalidRadius`].
    pub fn validate(&self) -> Result<()> {
        if self.format != FORMAT || self.format_version != FORMAT_VERSION {
            return Err(PlanError::UnsupportedFormat {
                format: self.format.clone(),
                version: self.format_version,
            });
        }
        let d = self.dimension;
        if d == 0 {
            return Err(PlanError::ZeroDimension);
        }
        for (what, v) in [
            ("bounds.lower", &self.bounds.lower),
            ("bounds.upper", &self.bounds.upper),
            ("start", &self.start),
            ("goal", &self.goal),
        ] {
            if v.len() != d {
                return Err(PlanError::DimensionMismatch {
                    what,
                    expected: d,
                    got: v.len(),
                });
            }
            if let Some(index) = v.iter().position(|x| !x.is_finite()) {
                return Err(PlanError::NonFinite { what, index });
            }
        }
        for (index, (&lo, &hi)) in self.bounds.lower.iter().zip(&self.bounds.upper).enumerate() {
            if lo >= hi {
                return Err(PlanError::InvalidBounds {
                    index,
                    lower: lo,
                    upper: hi,
                });
            }
        }
        self.space()?;
        if !(self.resolution.is_finite() && self.resolution > 0.0 && self.resolution <= 1.0) {
            return Err(PlanError::InvalidParameter {
                name: "resolution",
                value: self.resolution,
                reason: "must be a fraction of the extent in (0, 1]",
            });
        }
        let centre_dim = match self.kind {
            ProblemKind::Cspace => d,
            ProblemKind::Robot => 3,
        };
        for (index, o) in self.obstacles.iter().enumerate() {
            if o.center.len() != centre_dim {
                return Err(PlanError::DimensionMismatch {
                    what: "obstacle centre",
                    expected: centre_dim,
                    got: o.center.len(),
                });
            }
            if o.center.iter().any(|x| !x.is_finite()) {
                return Err(PlanError::NonFinite {
                    what: "obstacles",
                    index,
                });
            }
            if !(o.radius.is_finite() && o.radius >= 0.0) {
                return Err(PlanError::InvalidRadius {
                    index,
                    radius: o.radius,
                });
            }
        }
        Ok(())
    }

    /// The state space (the bounds, unit weights).
    ///
    /// # Errors
    /// As [`RealVectorSpace::new`].
    pub fn space(&self) -> Result<RealVectorSpace> {
        RealVectorSpace::new(self.bounds.lower.clone(), self.bounds.upper.clone())
    }

    /// The motion validator at the file's resolution.
    ///
    /// # Errors
    /// [`PlanError::InvalidParameter`] for the resolution.
    pub fn motion_validator(&self) -> Result<DiscreteMotionValidator> {
        DiscreteMotionValidator::with_resolution(&self.space()?, self.resolution)
    }

    /// The C-space checker: bounds and strictly outside every hypersphere.
    ///
    /// # Errors
    /// [`PlanError::RobotProblem`] for a robot problem; as [`SphereWorld::new`].
    pub fn sphere_world(&self) -> Result<SphereWorld> {
        if self.kind != ProblemKind::Cspace {
            return Err(PlanError::RobotProblem {
                name: self.name.clone(),
            });
        }
        let spheres: Vec<(Vec<f64>, f64)> = self
            .obstacles
            .iter()
            .map(|o| (o.center.clone(), o.radius))
            .collect();
        SphereWorld::new(
            self.bounds.lower.clone(),
            self.bounds.upper.clone(),
            &spheres,
        )
    }

    /// The C-space planning problem (space, sphere checker, the file's motion resolution).
    ///
    /// # Errors
    /// [`PlanError::RobotProblem`]; [`PlanError::InvalidStart`] / [`PlanError::InvalidGoal`]
    /// naming the obstacle that contains it or the coordinate out of bounds.
    ///
    /// # Examples
    /// ```
    /// # let text = include_str!("../tests/problems/cspace_2d_open.json");
    /// let file = splice_rrt::ProblemFile::from_json_str(text).unwrap();
    /// let problem = file.cspace_problem().unwrap();
    /// assert_eq!(problem.start(), &[-0.8, -0.8]);
    /// ```
    pub fn cspace_problem(&self) -> Result<Problem<RealVectorSpace, SphereWorld>> {
        let world = self.sphere_world()?;
        let space = self.space()?;
        let mv = DiscreteMotionValidator::with_resolution(&space, self.resolution)?;
        Ok(
            Problem::new(space, world, self.start.clone(), self.goal.clone())?
                .with_motion_validator(mv),
        )
    }

    /// The C-space problem with the world as an exact segment validator (see
    /// [`SphereWorld`]'s `MotionValidator` impl): paths valid at every resolution.
    ///
    /// # Errors
    /// As [`cspace_problem`](Self::cspace_problem).
    pub fn cspace_problem_exact(
        &self,
    ) -> Result<Problem<RealVectorSpace, SphereWorld, Unconstrained, SphereWorld>> {
        let p = self.cspace_problem()?;
        let world = p.checker().clone();
        Ok(p.with_motion_validator(world))
    }
}
