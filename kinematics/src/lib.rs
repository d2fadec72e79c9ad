#![doc = include_str!("../README.md")]
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

pub mod chain;
pub mod check;
pub mod collision;
pub mod defaults;
pub mod error;
pub(crate) mod frame;
pub mod ik;
pub mod joint;
pub mod kinematics;
pub mod panda_spherized;
pub mod pinv;
pub mod robot;
pub mod scene;
pub mod shape;
pub mod spheres;
pub mod spherize;
pub(crate) mod trig;
pub mod urdf;

pub use chain::SerialChain;
pub use error::{IkError, KinError};
pub use joint::{DhConvention, DhRow, Joint, JointKind, JointLimit};
pub use kinematics::Kinematics;
pub use robot::Robot;
pub use scene::{Scene, SceneError};
pub use shape::{LinkShape, Primitive};

/// A rigid pose: rotation (unit quaternion) and translation, in metres.
pub type Pose = nalgebra::Isometry3<f64>;
