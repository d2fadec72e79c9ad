#![doc = include_str!("../README.md")]
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]
#![deny(rustdoc::broken_intra_doc_links)]

pub mod coupling;
pub mod defaults;
pub mod demo;
pub mod error;
pub mod estimates;
pub mod fusion;
pub mod lasa;
pub mod product;
pub mod reproduce;
pub mod skill;
pub mod synth;

pub use demo::{Demonstration, Resampled, SceneObject};
pub use error::{DemoError, Location, Part, ProductError, ReproduceError, SynthError};
pub use estimates::{FramePolicy, JointPolicy, StepEstimate, StepModel};
pub use product::{Factor, Gaussian, Information, product, product_of};
pub use reproduce::{Policy, PolicyStep, Reproducer, Space};
pub use skill::{LearnConfig, LearnReport, Skill, SkillError};
