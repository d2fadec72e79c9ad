//! The scene a skill is reproduced in, and a robot problem is planned in: named objects (the
//! frames a skill knows), named obstacles (everything the arm must avoid) and an optional table.
//!
//! The JSON form is the scene format of the design (`docs/ARCHITECTURE.md`, "Files and
//! formats"), and the `scene` field of robot planning problems (MotionBenchMaker's obstacles use
//! `quaternion_xyzw`):
//!
//! ```json
//! {"objects":   [{"name": "cup", "position": [0.4, 0.1, 0.05]}],
//!  "obstacles": [{"name": "box", "shape": {"box": {"half_extents": [0.05, 0.05, 0.1]}},
//!                 "position": [0.3, 0.0, 0.1], "rotation_rpy": [0, 0, 0.3]}],
//!  "table_height": 0.0}
//! ```
//!
//! Shapes are `box` (`half_extents`), `sphere` (`radius`), `cylinder` and `capsule` (`radius`,
//! `half_height`, axis the obstacle's local z, centred at its position). A pose gives at most one
//! of `rotation_rpy` (roll, pitch, yaw about fixed x, y, z, as URDF) and `quaternion_xyzw`; none
//! is the identity. Objects may have any dimension (a robot-free skill's objects are points of its
//! own task space); obstacles are 3-D, in the robot's base frame, metres.
//!
//! Every number is checked when the scene is read ([`Scene::validate`]), and errors name the
//! object or obstacle and the field, so a hand-written scene fails with a message that says
//! what to fix.

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};
use serde::{Deserialize, Serialize};

use crate::Pose;
use crate::collision::Obstacle;
use crate::defaults;
use crate::shape::Primitive;

/// What is wrong with a scene.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SceneError {
    /// The text is not a scene (JSON syntax, a missing field, an unknown shape).
    #[error("scene JSON: {0}")]
    Json(String),
    /// A field of an object, obstacle or the table is invalid.
    #[error("{what} `{name}`: {field} {reason}")]
    Invalid {
        /// "object", "obstacle" or "table".
        what: &'static str,
        /// Its name.
        name: String,
        /// The field.
        field: &'static str,
        /// Why.
        reason: String,
    },
    /// Two objects, or two obstacles, share a name.
    #[error("two {what}s are named `{name}`: names must be unique")]
    DuplicateName {
        /// "object" or "obstacle".
        what: &'static str,
        /// The name.
        name: String,
    },
}

/// A named object: a frame of the skill (its start pose in the scene).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneObject {
    /// Name, as the demonstrations call it (`cup`, `trash`, …).
    pub name: String,
    /// Position (m; any dimension for robot-free skills).
    pub position: Vec<f64>,
    /// Orientation as roll, pitch, yaw (3-D objects only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rotation_rpy: Option<[f64; 3]>,
    /// Orientation as a unit quaternion `[x, y, z, w]` (3-D objects only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub quaternion_xyzw: Option<[f64; 4]>,
}

impl SceneObject {
    /// An object at `position` without an orientation.
    pub fn at(name: &str, position: &[f64]) -> Self {
        Self {
            name: name.to_owned(),
            position: position.to_vec(),
            rotation_rpy: None,
            quaternion_xyzw: None,
        }
    }

    /// Its orientation fields.
    pub fn orientation(&self) -> Orientation {
        Orientation {
            rotation_rpy: self.rotation_rpy,
            quaternion_xyzw: self.quaternion_xyzw,
        }
    }
}

/// An obstacle's shape, as it is written in JSON.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase", deny_unknown_fields)]
pub enum Shape {
    /// A box.
    Box {
        /// Half extents along the local x, y, z (m).
        half_extents: [f64; 3],
    },
    /// A sphere.
    Sphere {
        /// Radius (m).
        radius: f64,
    },
    /// A cylinder along the local z.
    Cylinder {
        /// Radius (m).
        radius: f64,
        /// Half of its height (m).
        half_height: f64,
    },
    /// A capsule along the local z: a segment of length `2·half_height` swept by a sphere.
    Capsule {
        /// Radius (m).
        radius: f64,
        /// Half of the segment's length (m).
        half_height: f64,
    },
}

impl Shape {
    /// The collision primitive.
    pub fn primitive(&self) -> Primitive {
        match *self {
            Shape::Box { half_extents } => Primitive::Box { half_extents },
            Shape::Sphere { radius } => Primitive::Sphere { radius },
            Shape::Cylinder {
                radius,
                half_height,
            } => Primitive::Cylinder {
                radius,
                half_length: half_height,
            },
            Shape::Capsule {
                radius,
                half_height,
            } => Primitive::Capsule {
                radius,
                half_length: half_height,
            },
        }
    }

    fn check(&self) -> Option<&'static str> {
        let positive = |x: f64| x.is_finite() && x > 0.0;
        let non_negative = |x: f64| x.is_finite() && x >= 0.0;
        match *self {
            Shape::Box { half_extents } => (!half_extents.iter().all(|&h| positive(h)))
                .then_some("half_extents must be finite and positive"),
            Shape::Sphere { radius } => {
                (!positive(radius)).then_some("radius must be finite and positive")
            }
            Shape::Cylinder {
                radius,
                half_height,
            }
            | Shape::Capsule {
                radius,
                half_height,
            } => (!(positive(radius) && non_negative(half_height)))
                .then_some("radius must be positive and half_height non-negative, both finite"),
        }
    }
}

/// The two ways a pose may give its rotation (at most one of them): roll-pitch-yaw about the
/// fixed x, y, z axes (URDF's convention), or a unit quaternion `[x, y, z, w]`
/// (MotionBenchMaker's and ROS's order). Neither: the identity.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Orientation {
    /// Roll, pitch, yaw (rad).
    pub rotation_rpy: Option<[f64; 3]>,
    /// A unit quaternion `[x, y, z, w]`.
    pub quaternion_xyzw: Option<[f64; 4]>,
}

impl Orientation {
    /// The rotation, or why it is not one.
    ///
    /// # Errors
    /// A message naming the bad field: both given, not finite, or a quaternion whose norm is
    /// not 1.
    pub fn rotation(&self) -> Result<UnitQuaternion<f64>, String> {
        match (self.rotation_rpy, self.quaternion_xyzw) {
            (Some(_), Some(_)) => Err("gives both rotation_rpy and quaternion_xyzw".into()),
            (None, None) => Ok(UnitQuaternion::identity()),
            (Some(rpy), None) if rpy.iter().all(|x| x.is_finite()) => {
                Ok(UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]))
            }
            (Some(rpy), None) => Err(format!("rotation_rpy {rpy:?} is not finite")),
            (None, Some([x, y, z, w])) => {
                let q = Quaternion::new(w, x, y, z);
                let norm = q.norm();
                if !norm.is_finite() || (norm - 1.0).abs() > defaults::QUATERNION_NORM_TOLERANCE {
                    Err(format!(
                        "quaternion_xyzw [{x}, {y}, {z}, {w}] has norm {norm}, not 1 (within {})",
                        defaults::QUATERNION_NORM_TOLERANCE
                    ))
                } else {
                    Ok(UnitQuaternion::new_normalize(q))
                }
            }
        }
    }

    /// Whether an orientation is given.
    pub fn is_given(&self) -> bool {
        self.rotation_rpy.is_some() || self.quaternion_xyzw.is_some()
    }
}

/// A named obstacle with its shape and pose.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneObstacle {
    /// Name, reported in contacts.
    pub name: String,
    /// Shape.
    pub shape: Shape,
    /// Position of the shape's centre (m, robot base frame).
    pub position: [f64; 3],
    /// Orientation as roll, pitch, yaw.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rotation_rpy: Option<[f64; 3]>,
    /// Orientation as a unit quaternion `[x, y, z, w]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub quaternion_xyzw: Option<[f64; 4]>,
}

impl SceneObstacle {
    /// Its orientation fields.
    pub fn orientation(&self) -> Orientation {
        Orientation {
            rotation_rpy: self.rotation_rpy,
            quaternion_xyzw: self.quaternion_xyzw,
        }
    }
}

/// Objects, obstacles and an optional table; see the module docs for the JSON form.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// The objects (frames of a skill).
    #[serde(default)]
    pub objects: Vec<SceneObject>,
    /// The obstacles.
    #[serde(default)]
    pub obstacles: Vec<SceneObstacle>,
    /// Height of the table top (m), if there is a table: an obstacle filling
    /// [`defaults::TABLE_HALF_SIZE`] about the base in x and y, below this height.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub table_height: Option<f64>,
}

/// The name the table obstacle is reported by.
pub const TABLE_NAME: &str = "table";

impl Scene {
    /// Reads a scene from JSON (a leading UTF-8 byte-order mark is allowed) and validates it.
    ///
    /// ```
    /// use splice_kinematics::{Scene, SceneError};
    /// let s = Scene::from_json_str(r#"{"objects": [{"name": "cup", "position": [0.4, 0, 0]}],
    ///     "obstacles": [{"name": "ball", "shape": {"sphere": {"radius": 0.1}},
    ///                    "position": [0.3, 0.2, 0.2]}], "table_height": 0}"#)?;
    /// assert_eq!(s.collision_obstacles()?.len(), 2); // the ball and the table
    /// let bad = Scene::from_json_str(r#"{"obstacles": [{"name": "ball",
    ///     "shape": {"sphere": {"radius": -1}}, "position": [0, 0, 0]}]}"#);
    /// assert_eq!(bad.unwrap_err().to_string(),
    ///            "obstacle `ball`: shape radius must be finite and positive");
    /// # Ok::<(), SceneError>(())
    /// ```
    ///
    /// # Errors
    /// [`SceneError::Json`] for text that is not a scene; as [`Scene::validate`].
    pub fn from_json_str(text: &str) -> Result<Self, SceneError> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let json = |e: serde_json::Error| SceneError::Json(e.to_string());
        let value: serde_json::Value = serde_json::from_str(text).map_err(json)?;
        // serde would also read a struct from an array of its fields: a scene is an object.
        if !value.is_object() {
            return Err(SceneError::Json("a scene is a JSON object".into()));
        }
        let scene: Scene = serde_json::from_value(value).map_err(json)?;
        scene.validate()?;
        Ok(scene)
    }

    /// The scene as pretty JSON (it reads back equal).
    pub fn to_json_string(&self) -> String {
        // Serialising plain data with string keys cannot fail.
        serde_json::to_string_pretty(self).unwrap_or_default()
    }

    /// Checks every number and name.
    ///
    /// # Errors
    /// [`SceneError::Invalid`] naming the object, obstacle or table and the field;
    /// [`SceneError::DuplicateName`].
    pub fn validate(&self) -> Result<(), SceneError> {
        for (i, o) in self.objects.iter().enumerate() {
            let invalid = |field, reason: String| SceneError::Invalid {
                what: "object",
                name: o.name.clone(),
                field,
                reason,
            };
            if o.position.is_empty() || o.position.iter().any(|x| !x.is_finite()) {
                return Err(invalid(
                    "position",
                    format!("{:?} must be non-empty and finite", o.position),
                ));
            }
            if o.orientation().is_given() && o.position.len() != 3 {
                return Err(invalid(
                    "orientation",
                    format!("needs a 3-D position, got {}-D", o.position.len()),
                ));
            }
            o.orientation()
                .rotation()
                .map_err(|r| invalid("orientation", r))?;
            if self.objects[..i].iter().any(|p| p.name == o.name) {
                return Err(SceneError::DuplicateName {
                    what: "object",
                    name: o.name.clone(),
                });
            }
        }
        for (i, o) in self.obstacles.iter().enumerate() {
            let invalid = |field, reason: String| SceneError::Invalid {
                what: "obstacle",
                name: o.name.clone(),
                field,
                reason,
            };
            if o.position.iter().any(|x| !x.is_finite()) {
                return Err(invalid(
                    "position",
                    format!("{:?} is not finite", o.position),
                ));
            }
            if let Some(reason) = o.shape.check() {
                return Err(invalid("shape", reason.into()));
            }
            o.orientation()
                .rotation()
                .map_err(|r| invalid("orientation", r))?;
            // The table is an obstacle too, under its own name.
            let clash = self.obstacles[..i].iter().any(|p| p.name == o.name)
                || (o.name == TABLE_NAME && self.table_height.is_some());
            if clash {
                return Err(SceneError::DuplicateName {
                    what: "obstacle",
                    name: o.name.clone(),
                });
            }
        }
        if let Some(h) = self.table_height
            && !h.is_finite()
        {
            return Err(SceneError::Invalid {
                what: "table",
                name: TABLE_NAME.into(),
                field: "table_height",
                reason: format!("{h} is not finite"),
            });
        }
        Ok(())
    }

    /// The object of that name.
    pub fn object(&self, name: &str) -> Option<&SceneObject> {
        self.objects.iter().find(|o| o.name == name)
    }

    /// The collision obstacles: every obstacle, then the table (named [`TABLE_NAME`]) if there
    /// is one.
    ///
    /// # Errors
    /// As [`Scene::validate`] (a scene built in code may not have been validated).
    pub fn collision_obstacles(&self) -> Result<Vec<Obstacle>, SceneError> {
        self.validate()?;
        let mut out = Vec::with_capacity(self.obstacles.len() + 1);
        for o in &self.obstacles {
            let rotation = o
                .orientation()
                .rotation()
                .map_err(|reason| SceneError::Invalid {
                    what: "obstacle",
                    name: o.name.clone(),
                    field: "orientation",
                    reason,
                })?;
            let [x, y, z] = o.position;
            let pose: Pose = Isometry3::from_parts(Translation3::new(x, y, z), rotation);
            out.push(Obstacle::new(&o.name, o.shape.primitive(), pose));
        }
        if let Some(h) = self.table_height {
            let t = defaults::TABLE_HALF_THICKNESS;
            out.push(Obstacle::new(
                TABLE_NAME,
                Primitive::Box {
                    half_extents: [defaults::TABLE_HALF_SIZE, defaults::TABLE_HALF_SIZE, t],
                },
                Isometry3::translation(0.0, 0.0, h - t),
            ));
        }
        Ok(out)
    }

    /// The pose of a 3-D object (identity rotation when it has no orientation); `None` for an
    /// unknown name or an object that is not 3-D.
    pub fn object_pose(&self, name: &str) -> Option<Pose> {
        let o = self.object(name)?;
        let [x, y, z] = <[f64; 3]>::try_from(o.position.as_slice()).ok()?;
        let rotation = o.orientation().rotation().ok()?;
        Some(Isometry3::from_parts(Translation3::new(x, y, z), rotation))
    }
}
