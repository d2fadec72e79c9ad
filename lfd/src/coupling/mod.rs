//! The start coupling: what the demonstrations say about the whole route once the start is
//! known (issue 10, "use what the GP knows across time").
//!
//! The per-step model ([`crate::estimates`]) gives each frame, at every step k, an independent
//! Gaussian N(μ_k, diag(v_k + r_k)). Fusing such independent per-step estimates cannot couple
//! the start to the route: demonstrations that start in different places and take different
//! routes (LASA's `Multi_Models_1`; a reach whose shape depends on where the cup stands relative
//! to the start) all get the same mean route. ProMP gets such shapes right because it keeps the
//! covariance of the trajectory *across time* and conditions it on the start. This module does
//! the same for every frame of a skill.
//!
//! # The model
//! Per frame (the joint frame and every object frame; d coordinates), a new trajectory is
//! y(t_k) = μ_k + g(t_k), where μ_k is the GP mean and g the demonstration's own deviation, a
//! zero-mean Gaussian process over the grid whose covariance S(k, l) (d × d blocks) is
//! estimated from the demonstrations' centred residuals e_i(k) = y_i(k) − ȳ(k), i = 1..n:
//!
//! ```text
//! S(k, l) = 1/(n−1) ∑ᵢ e_i(k) e_i(l)ᵀ
//! Ŝ(k, l) = (1−λ) S(k, l) + λ T(k, l)            (shrinkage, λ ∈ [0, 1])
//! T(k, l) = diag(r_k) if k = l, else 0            (the per-step model: no coupling)
//! ```
//!
//! With n = 4..7 demonstrations S has rank ≤ n − 1 and its cross-time entries carry spurious
//! correlation of order 1/√n; λ pulls them toward the per-step model the GP learned (λ = 1 is
//! today's independent per-step product, λ = 0 the raw sample covariance).
//!
//! # Conditioning on the start
//! At reproduction the frame's context at step 0, z₀, is known ([`Context`]): the start
//! configuration θ₀ for the joint frame, A'ᵀ(FK(θ₀) − o') for an object frame; for a
//! robot-free skill the fused step-0 estimate of the scene (the start point when a frame pins
//! it, as LASA's `start` frame does). Gaussian conditioning of the deviation on
//! g(t₀) = z₀ − z̄₀ gives, for every step k,
//!
//! ```text
//! A    = Ŝ(0, 0) + ε·diag(r₀ + v₀)                 (ε = COUPLING_JITTER: the start is exact)
//! G_k  = Ŝ(k, 0) A⁻¹                               (gain, d × c)
//! C_k  = Ŝ(k, k) − G_k Ŝ(0, k)                     (deviation covariance left, PSD)
//! mean = ȳ_k + G_k (z₀ − z̄₀),   cov = diag(v_k) + D_k C_k D_k      (ȳ, z̄: sample means)
//! ```
//!
//! where D_k = diag(√(r_k / Ŝ(k, k)ᵢᵢ)) rescales C_k to the GP's own noise term r_k, so that a
//! frame the start says nothing about keeps exactly its per-step estimate N(μ_k, diag(v_k+r_k)).
//! At step 0 the frame's own block of G is the identity and C₀ ≈ 0: every frame starts at the
//! start. The latent variance v_k (the GP's uncertainty about its mean) is not explained by the
//! start and stays. The conditioned estimate replaces the frame's step estimate before fusion;
//! the policy reports diag(D_k C_k D_k) as the noise term r(t) given the start.
//!
//! With the context [`Context::All`] (or [`Context::OwnAndJoint`]) z₀ stacks the step-0 values
//! of several frames, so an object frame also learns how the route depends on where the
//! *other* objects and the start are; Ŝ(k, 0) is then d × c and Ŝ(0, 0) c × c.
//!
//! # Measured (why it is on by default, with [`Context::All`], [`Shrinkage::Evidence`] and
//! the sample-mean intercept)
//! LASA leave-one-out (`examples/lasa_loo.rs`, 21 reproductions, RMSE median / p90 in mm):
//! uncoupled 3.67 / 4.96; Schäfer–Strimmer's single λ ([`Shrinkage::Auto`]) 2.62 / 4.39; λ per
//! context block by the evidence 2.69 / 4.34 (`Multi_Models_1` 1.00 / 1.57, ProMP's 1.00 /
//! 1.57); fixed λ = 0 over-fits 6 demonstrations (2.93 / 6.33). Synthetic grasp-and-empty, 4
//! demonstrations differing in their objects only, own scene (`examples/own_scene.rs`, worst
//! step over the 4 demonstrations): Katana 17.6 mm uncoupled, 10.2 with `Auto`, 9.1 with
//! `Evidence`; Panda 14.5, 11.4, 6.3. `Auto`'s one λ regresses the route on every context
//! coordinate alike, so when every demonstration starts at the same pose the start's sensor
//! noise counts as much as where the objects are; the evidence gives that block λ = 1 and the
//! objects' a small λ. With the full variation (start, via-point and timing jitter) the two are
//! within a few millimetres of each other. New scenes (`examples/generalise.rs`, 50 scenes,
//! max grasp / end error): Katana 0.93 / 0.92 mm, Panda 1.28 / 0.80 mm. The evidence search
//! adds 4–8 ms to a learn.
//!
//! The intercept: the GP shrinks its mean toward the prior where r(t) is large, but much of
//! that r(t) is what the start explains; the regression on the start is the least-squares line
//! through the demonstrations, so it is centred on their sample means ȳ_k and z̄₀ and the
//! conditioned mean is ȳ_k + G_k (z₀ − z̄₀) (stored as the offset ȳ_k − μ_k and z̄₀).
//!
//! [`FrameCoupling`] stores G_k and D_k C_k D_k per step, so reproduction needs neither the
//! demonstrations nor the estimator; [`ModelCoupling`] holds one per frame, in the model's
//! order; the skill file keeps them (format version 2).

mod condition;
mod estimate;

use nalgebra::DMatrix;

pub(crate) use condition::condition;
pub(crate) use estimate::{FrameSamples, estimate};

impl ModelCoupling {
    /// The frames (model order, the joint frame as `None`) in the context of frame `frame`
    /// (`None`: the joint frame), given which frames the model has.
    pub(crate) fn context_of(
        &self,
        frame: Option<usize>,
        frames: usize,
        has_joint: bool,
    ) -> Vec<Option<usize>> {
        let joint = has_joint.then_some(None);
        match (self.context, frame) {
            (Context::Own, f) => vec![f],
            (Context::OwnAndJoint, None) => vec![None],
            (Context::OwnAndJoint, Some(i)) => joint.into_iter().chain([Some(i)]).collect(),
            (Context::All, _) => joint.into_iter().chain((0..frames).map(Some)).collect(),
        }
    }
}

use crate::defaults;
use crate::error::ReproduceError;

/// How much the demonstrations' sample covariance is shrunk toward the per-step model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shrinkage {
    /// A fixed λ ∈ [0, 1].
    Fixed(f64),
    /// λ from the data, per frame (Schäfer & Strimmer 2005, "A shrinkage approach to
    /// large-scale covariance matrix estimation", target D): the estimated variance of the
    /// standardised cross-covariances over their squares, λ = ∑ Var̂(ρ̂) / ∑ ρ̂², summed over
    /// every step's correlation with the context. Few demonstrations or weak coupling give a
    /// λ near 1; a strong, consistent coupling a λ near 0. With fewer than 3 demonstrations
    /// λ = 1 (no coupling): two give every sample correlation ±1.
    Auto,
    /// λ that maximises the demonstrations' marginal likelihood (type-II maximum likelihood):
    /// the shrunk conditioning is Bayesian linear regression of each step on the context with
    /// prior weights ∝ diag(r₀)⁻¹ and a noise-to-signal ratio γ = (n−1)λ/(1−λ); every step's
    /// channel has its own signal scale (profiled out), and λ is the one value that makes the
    /// residuals of all steps most probable. Where the context
    /// explains the route (the demonstrations differ in their objects only), it chooses a small
    /// λ; where the demonstrations also vary independently of it, a large one.
    Evidence,
}

/// What each frame is conditioned on: the step-0 values of which frames (always in the
/// model's order, the joint frame first).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Context {
    /// Its own step-0 value only.
    Own,
    /// The joint frame's and its own (the joint frame: its own).
    OwnAndJoint,
    /// Every frame's: the start and, through the object frames, where every object is
    /// relative to it. Frames whose object the scene lacks then leave every frame unconditioned.
    All,
}

impl Context {
    /// Its name in the skill file.
    pub fn name(self) -> &'static str {
        match self {
            Context::Own => "own",
            Context::OwnAndJoint => "own_and_joint",
            Context::All => "all",
        }
    }

    /// The context of this name.
    pub fn from_name(name: &str) -> Option<Self> {
        [Context::Own, Context::OwnAndJoint, Context::All]
            .into_iter()
            .find(|c| c.name() == name)
    }
}

/// How [`crate::skill::Skill::learn`] estimates the start coupling.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CouplingConfig {
    /// Whether to learn a coupling at all (without one, reproduction is the independent
    /// per-step product).
    pub enabled: bool,
    /// λ: how far the sample covariance is shrunk toward the per-step model
    /// ([`defaults::COUPLING_SHRINKAGE`]).
    pub shrinkage: Shrinkage,
    /// What each frame is conditioned on ([`defaults::COUPLING_CONTEXT`]).
    pub context: Context,
    /// Whether the regression on the start is centred on the demonstrations' sample means
    /// (`true`: mean = ȳ_k + G_k(z₀ − z̄₀), the least-squares line through the data) or on the
    /// GP means (`false`: μ_k + G_k(z₀ − μ₀); the GP shrinks its mean toward the prior where
    /// r(t) is large, which the start may explain) ([`defaults::COUPLING_INTERCEPT`]).
    pub intercept: bool,
}

impl Default for CouplingConfig {
    fn default() -> Self {
        Self {
            enabled: defaults::COUPLING_ENABLED,
            shrinkage: defaults::COUPLING_SHRINKAGE,
            context: defaults::COUPLING_CONTEXT,
            intercept: defaults::COUPLING_INTERCEPT,
        }
    }
}

impl CouplingConfig {
    /// No coupling: the independent per-step model.
    pub fn off() -> Self {
        Self {
            enabled: false,
            ..Self::default()
        }
    }
}

/// One frame's start coupling: per step k the gain G_k and the deviation covariance left once
/// the start is known (already on the scale of the GP's noise term r_k).
#[derive(Debug, Clone, PartialEq)]
pub struct FrameCoupling {
    /// G_k (d × c), one per step: c the length of the frame's context ([`Context`]).
    pub gain: Vec<DMatrix<f64>>,
    /// D_k C_k D_k (d × d, symmetric positive semidefinite), one per step.
    pub cov: Vec<DMatrix<f64>>,
    /// The regression's intercept relative to the GP mean, m_k − μ_k (d), one per step:
    /// zero, or the demonstrations' sample mean less the GP mean ([`CouplingConfig::intercept`]).
    pub offset: Vec<Vec<f64>>,
    /// The context's mean z̄₀ (c) the gain multiplies the start's deviation from.
    pub context_mean: Vec<f64>,
}

impl FrameCoupling {
    /// A coupling that changes nothing: G_k = 0, no offset and C_k = diag(r_k) (the noise terms
    /// given), with the context mean `context_mean`.
    pub fn none(noise: &[Vec<f64>], context_mean: Vec<f64>) -> Self {
        Self {
            offset: noise.iter().map(|r| vec![0.0; r.len()]).collect(),
            context_mean,
            gain: noise
                .iter()
                .map(|r| DMatrix::zeros(r.len(), r.len()))
                .collect(),
            cov: noise
                .iter()
                .map(|r| DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(r)))
                .collect(),
        }
    }

    pub(crate) fn validate(
        &self,
        frame: &str,
        steps: usize,
        dim: usize,
        columns: usize,
    ) -> Result<(), ReproduceError> {
        for (part, m) in [("coupling.gain", &self.gain), ("coupling.cov", &self.cov)] {
            if m.len() != steps {
                return Err(ReproduceError::StepCount {
                    frame: format!("{frame} ({part})"),
                    expected: steps,
                    got: m.len(),
                });
            }
            for (step, g) in m.iter().enumerate() {
                let cols = if part == "coupling.gain" {
                    columns
                } else {
                    dim
                };
                if g.nrows() != dim || g.ncols() != cols {
                    return Err(ReproduceError::Dimension {
                        frame: frame.to_owned(),
                        step,
                        part,
                        expected: dim,
                        got: g.nrows().max(g.ncols()),
                    });
                }
                if let Some(index) = g.iter().position(|x| !x.is_finite()) {
                    return Err(ReproduceError::NonFinite {
                        frame: frame.to_owned(),
                        step,
                        part,
                        index,
                        value: g[index],
                    });
                }
            }
        }
        if self.offset.len() != steps {
            return Err(ReproduceError::StepCount {
                frame: format!("{frame} (coupling.offset)"),
                expected: steps,
                got: self.offset.len(),
            });
        }
        for (step, o) in self.offset.iter().enumerate() {
            if o.len() != dim {
                return Err(ReproduceError::Dimension {
                    frame: frame.to_owned(),
                    step,
                    part: "coupling.offset",
                    expected: dim,
                    got: o.len(),
                });
            }
        }
        if self.context_mean.len() != columns {
            return Err(ReproduceError::Dimension {
                frame: frame.to_owned(),
                step: 0,
                part: "coupling.context_mean",
                expected: columns,
                got: self.context_mean.len(),
            });
        }
        for (part, v) in [
            ("coupling.offset", self.offset.concat()),
            ("coupling.context_mean", self.context_mean.clone()),
        ] {
            if let Some(index) = v.iter().position(|x| !x.is_finite()) {
                return Err(ReproduceError::NonFinite {
                    frame: frame.to_owned(),
                    step: 0,
                    part,
                    index,
                    value: v[index],
                });
            }
        }
        for (step, c) in self.cov.iter().enumerate() {
            if let Some(index) = (0..dim).find(|&i| c[(i, i)] < 0.0) {
                return Err(ReproduceError::BadVariance {
                    frame: frame.to_owned(),
                    step,
                    index,
                    latent: f64::NAN,
                    noise: c[(index, index)],
                });
            }
        }
        Ok(())
    }
}

/// The start coupling of a whole model: the joint frame's (if the model has a joint policy)
/// and one per object frame, in the model's frame order.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelCoupling {
    /// What each frame is conditioned on.
    pub context: Context,
    /// The shrinkage λ used, per frame (the joint frame first), for the record.
    pub shrinkage: Vec<f64>,
    /// The joint policy's coupling.
    pub joint: Option<FrameCoupling>,
    /// One per frame of the model.
    pub frames: Vec<FrameCoupling>,
}
