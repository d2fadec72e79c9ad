//! Which steps of a reproduced policy to keep and which to re-plan: the paper's green.
//!
//! A step is *low-variance* in a channel when the channel's variance there is below a threshold;
//! it is *kept* when it is low-variance in every channel. The kept and cut runs are then cleaned:
//! hysteresis (a kept run goes on while every channel stays below `hysteresis` × its threshold),
//! kept runs shorter than `min_kept` steps are cut, and cut runs shorter than `min_cut` steps are
//! kept (a brief bump of the variance inside a constrained phase is not worth a re-plan). The
//! result partitions `0..T` into ordered [`Segment`]s. The first and last steps are boundaries
//! whatever their class: the splicer never moves them (a cut that starts at step 0 plans from
//! the policy's own start).
//!
//! # Which variance ([`Signal`])
//! Not the latent variance alone (method notes §1.7): it shrinks like r(t)/n as demonstrations
//! are added, so with enough of them every step would look certain. The signals offered all
//! carry the noise term r(t) — how much the demonstrations disagree:
//! - [`Signal::Task`] (default): the fused step's **end-effector position variance**,
//!   `diag(J Σ_θ Jᵀ)` with `Σ_θ` the fused joint covariance (total predictive variances of every
//!   frame and the joint policy) and `J` the position Jacobian at the step. Channels x, y, z.
//! - [`Signal::Joint`]: the fused per-joint variance (the paper's Fig. 3 read literally).
//! - [`Signal::JointNoise`]: the joint policy's noise term r(t) per joint.
//!
//! Why `Task` is the default, measured with `cargo run --release -p splice-hybrid --example
//! classify_signal` (grasp-and-empty, 3, 4, 6 and 8 synthetic demonstrations, Katana and Panda):
//! in joint space the demonstrations disagree wherever the objects moved between them, also at
//! the grasp, and the per-joint GPs do not see that the joints vary together so as to hold the
//! tool on the cup. The fused joint variance of the Katana's q1–q3 differs by less than 10×
//! between grasp and transfer, the Panda's (redundant) joints by less than 2×, and r(t) of the
//! joints is largest *at* the grasp. The task-space variance separates them by 30–100× in
//! standard deviation on both robots (0.1–0.5 mm at the grasp and while emptying, 1–3 cm in the
//! transfer), and its kept segments stay put as demonstrations are added, while a latent-only
//! signal keeps more and more of the trajectory.
//!
//! # Threshold ([`Threshold`])
//! Default: a standard deviation of 2 mm per coordinate ([`crate::defaults::KEPT_STD_DEV`]).
//! Or relative: a fraction of each channel's range of motion over the trajectory.

use std::ops::Range;

use splice_kinematics::Kinematics;
use splice_lfd::reproduce::{Policy, PolicyKind};

use crate::defaults;
use crate::error::{HybridError, Result};

/// Which per-step variance the classifier reads (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Signal {
    /// The fused end-effector position variance `diag(J Σ_θ Jᵀ)` (robot-free: the fused
    /// variance of the position itself).
    #[default]
    Task,
    /// The fused variance of each joint.
    Joint,
    /// The joint policy's noise term r(t) per joint.
    JointNoise,
}

/// When a channel's variance counts as low.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Threshold {
    /// Below this standard deviation (the channel's unit: m for [`Signal::Task`], rad for
    /// joints).
    StdDev(f64),
    /// Below this fraction of the channel's range of motion (max − min of the policy's mean
    /// over the trajectory) as a standard deviation.
    Relative(f64),
}

/// Settings of the [`SegmentClassifier`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClassifyParams {
    /// Which variance.
    pub signal: Signal,
    /// Which threshold.
    pub threshold: Threshold,
    /// A kept run continues while every channel stays below this multiple of its threshold (in
    /// variance; ≥ 1).
    pub hysteresis: f64,
    /// Kept runs shorter than this are cut.
    pub min_kept: usize,
    /// Cut runs shorter than this are kept.
    pub min_cut: usize,
}

impl Default for ClassifyParams {
    fn default() -> Self {
        Self {
            signal: Signal::Task,
            threshold: Threshold::StdDev(defaults::KEPT_STD_DEV),
            hysteresis: defaults::KEPT_HYSTERESIS,
            min_kept: defaults::MIN_KEPT_STEPS,
            min_cut: defaults::MIN_CUT_STEPS,
        }
    }
}

/// Kept (the demonstrations agree: the task's constraint) or cut (re-planned).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SegmentKind {
    /// Low variance in every channel.
    Kept,
    /// Not.
    Cut,
}

/// A run of steps of one kind.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Segment {
    /// The steps (half-open).
    pub steps: Range<usize>,
    /// Kept or cut.
    pub kind: SegmentKind,
}

/// The classification of a policy.
#[derive(Debug, Clone, PartialEq)]
pub struct Classification {
    /// Ordered, partitioning `0..T`, kinds alternating.
    pub segments: Vec<Segment>,
    /// Per step: whether it is low-variance in every channel (before hysteresis and the
    /// minimum lengths).
    pub low: Vec<bool>,
    /// Per step: the largest ratio variance / threshold over the channels.
    pub ratio: Vec<f64>,
}

/// Splits a policy into kept and cut segments (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SegmentClassifier {
    params: ClassifyParams,
}

impl SegmentClassifier {
    /// A classifier with these settings.
    ///
    /// # Errors
    /// [`HybridError::InvalidParameter`] for a threshold that is not finite and > 0, a
    /// hysteresis below 1, or a minimum length of 0.
    pub fn new(params: ClassifyParams) -> Result<Self> {
        let t = match params.threshold {
            Threshold::StdDev(t) | Threshold::Relative(t) => t,
        };
        if !(t.is_finite() && t > 0.0) {
            return Err(HybridError::InvalidParameter {
                name: "threshold",
                value: t,
                reason: "must be finite and > 0",
            });
        }
        if !(params.hysteresis.is_finite() && params.hysteresis >= 1.0) {
            return Err(HybridError::InvalidParameter {
                name: "hysteresis",
                value: params.hysteresis,
                reason: "must be finite and ≥ 1",
            });
        }
        for (name, v) in [("min_kept", params.min_kept), ("min_cut", params.min_cut)] {
            if v == 0 {
                return Err(HybridError::InvalidParameter {
                    name,
                    value: 0.0,
                    reason: "a run has at least one step",
                });
            }
        }
        Ok(Self { params })
    }

    /// The settings.
    pub fn params(&self) -> &ClassifyParams {
        &self.params
    }

    /// Classifies a policy. `chain` is the robot the policy was reproduced with ([`Signal::Task`]
    /// needs its Jacobian; robot-free policies ignore it).
    ///
    /// # Errors
    /// As [`signal`] and [`classify_variances`](Self::classify_variances).
    pub fn classify<K: Kinematics + ?Sized>(
        &self,
        policy: &Policy,
        chain: Option<&K>,
    ) -> Result<Classification> {
        let (var, mean) = signal(policy, chain, self.params.signal)?;
        self.classify_variances(&var, &mean)
    }

    /// Classifies per-step variances `var[step][channel]`; `mean` (same shape) gives each
    /// channel's range of motion for [`Threshold::Relative`].
    ///
    /// # Errors
    /// [`HybridError::Classify`] for no steps, no channels, rows of different lengths, or a
    /// variance that is NaN or negative (naming the step and channel).
    pub fn classify_variances(
        &self,
        var: &[Vec<f64>],
        mean: &[Vec<f64>],
    ) -> Result<Classification> {
        let channels = var.first().map_or(0, Vec::len);
        if var.is_empty() || channels == 0 {
            return Err(HybridError::Classify {
                step: 0,
                channel: 0,
                reason: "the policy has no steps or no channels".into(),
            });
        }
        for (step, row) in var.iter().chain(mean).enumerate() {
            if row.len() != channels {
                return Err(HybridError::Classify {
                    step: step % var.len(),
                    channel: row.len(),
                    reason: format!("expected {channels} channels"),
                });
            }
        }
        if let Some((step, channel)) = find(var, |v| v.is_nan() || v < 0.0) {
            return Err(HybridError::Classify {
                step,
                channel,
                reason: format!("variance {} is not a number ≥ 0", var[step][channel]),
            });
        }
        let thresholds: Vec<f64> = (0..channels)
            .map(|c| match self.params.threshold {
                Threshold::StdDev(sd) => sd * sd,
                Threshold::Relative(f) => {
                    let (lo, hi) = mean
                        .iter()
                        .fold((f64::INFINITY, f64::NEG_INFINITY), |a, m| {
                            (a.0.min(m[c]), a.1.max(m[c]))
                        });
                    let sd = f * (hi - lo);
                    // A channel that does not move has no range to be relative to: any
                    // variance of it counts as low, so it never decides alone.
                    if sd.is_finite() && sd > 0.0 {
                        sd * sd
                    } else {
                        f64::INFINITY
                    }
                }
            })
            .collect();
        let ratio: Vec<f64> = var
            .iter()
            .map(|row| {
                row.iter()
                    .zip(&thresholds)
                    .map(|(v, t)| v / t)
                    .fold(0.0, f64::max)
            })
            .collect();
        let low: Vec<bool> = ratio.iter().map(|&r| r <= 1.0).collect();
        // Hysteresis: enter below the threshold, leave above hysteresis × threshold.
        let mut kept = Vec::with_capacity(low.len());
        let mut state = false;
        for &r in &ratio {
            state = if state {
                r <= self.params.hysteresis
            } else {
                r <= 1.0
            };
            kept.push(state);
        }
        let mut runs = runs_of(&kept);
        drop_short(&mut runs, SegmentKind::Kept, self.params.min_kept);
        drop_short(&mut runs, SegmentKind::Cut, self.params.min_cut);
        Ok(Classification {
            segments: runs,
            low,
            ratio,
        })
    }
}

fn find(rows: &[Vec<f64>], bad: impl Fn(f64) -> bool) -> Option<(usize, usize)> {
    rows.iter()
        .enumerate()
        .find_map(|(s, row)| row.iter().position(|&v| bad(v)).map(|c| (s, c)))
}

fn kind_of(kept: bool) -> SegmentKind {
    if kept {
        SegmentKind::Kept
    } else {
        SegmentKind::Cut
    }
}

/// Maximal runs of equal values, as segments.
fn runs_of(kept: &[bool]) -> Vec<Segment> {
    let mut out: Vec<Segment> = Vec::new();
    for (i, &k) in kept.iter().enumerate() {
        match out.last_mut() {
            Some(s) if s.kind == kind_of(k) => s.steps.end = i + 1,
            _ => out.push(Segment {
                steps: i..i + 1,
                kind: kind_of(k),
            }),
        }
    }
    out
}

/// Turns runs of `kind` shorter than `min` into the other kind and merges neighbours.
fn drop_short(runs: &mut Vec<Segment>, kind: SegmentKind, min: usize) {
    let other = match kind {
        SegmentKind::Kept => SegmentKind::Cut,
        SegmentKind::Cut => SegmentKind::Kept,
    };
    for s in runs.iter_mut() {
        if s.kind == kind && s.steps.len() < min {
            s.kind = other;
        }
    }
    let mut merged: Vec<Segment> = Vec::with_capacity(runs.len());
    for s in runs.drain(..) {
        match merged.last_mut() {
            Some(last) if last.kind == s.kind => last.steps.end = s.steps.end,
            _ => merged.push(s),
        }
    }
    *runs = merged;
}

/// Values per step and channel: `rows[step][channel]`.
pub type Rows = Vec<Vec<f64>>;

/// The per-step variances and means a [`Signal`] reads from a policy: `(var, mean)`, each
/// `[step][channel]`.
///
/// # Errors
/// [`HybridError::Classify`] when the signal needs what the policy lacks ([`Signal::Task`] on a
/// robot policy without `chain`; [`Signal::JointNoise`] on a policy without a joint policy, or
/// a robot-free one), naming the step; [`HybridError::Kinematics`] for a configuration the
/// chain refuses.
pub fn signal<K: Kinematics + ?Sized>(
    policy: &Policy,
    chain: Option<&K>,
    signal: Signal,
) -> Result<(Rows, Rows)> {
    let mut var = Vec::with_capacity(policy.steps.len());
    let mut mean = Vec::with_capacity(policy.steps.len());
    for (k, st) in policy.steps.iter().enumerate() {
        match (signal, policy.kind) {
            (Signal::Task, PolicyKind::Robot) => {
                let chain = chain.ok_or_else(|| HybridError::Classify {
                    step: k,
                    channel: 0,
                    reason: "the task-space signal of a robot policy needs its chain".into(),
                })?;
                let j = chain.position_jacobian(&st.mean)?;
                let c = &j * &st.cov * j.transpose();
                var.push((0..3).map(|i| c[(i, i)]).collect());
                mean.push(st.position.clone());
            }
            (Signal::Task | Signal::Joint, _) => {
                var.push(st.var.clone());
                mean.push(st.mean.clone());
            }
            (Signal::JointNoise, PolicyKind::Robot) => {
                let r = st
                    .joint_noise_var
                    .clone()
                    .ok_or_else(|| HybridError::Classify {
                        step: k,
                        channel: 0,
                        reason: "the policy has no joint policy, so no joint noise term".into(),
                    })?;
                var.push(r);
                mean.push(st.mean.clone());
            }
            (Signal::JointNoise, PolicyKind::RobotFree) => {
                return Err(HybridError::Classify {
                    step: k,
                    channel: 0,
                    reason: "a robot-free policy has no joints".into(),
                });
            }
        }
    }
    Ok((var, mean))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn classify(params: ClassifyParams, var: &[f64]) -> Vec<(Range<usize>, SegmentKind)> {
        let rows: Vec<Vec<f64>> = var.iter().map(|&v| vec![v]).collect();
        SegmentClassifier::new(params)
            .unwrap()
            .classify_variances(&rows, &rows)
            .unwrap()
            .segments
            .into_iter()
            .map(|s| (s.steps, s.kind))
            .collect()
    }

    #[test]
    fn hysteresis_and_minimum_lengths() {
        use SegmentKind::{Cut, Kept};
        let p = ClassifyParams {
            threshold: Threshold::StdDev(1.0),
            hysteresis: 4.0,
            min_kept: 2,
            min_cut: 2,
            ..ClassifyParams::default()
        };
        // 3.0 does not end a kept run (hysteresis: only above 4 does); a lone low step is cut;
        // a lone high step, between kept runs or at the start, is kept.
        let v = [
            9.0, 0.5, 3.0, 0.5, 9.0, 0.5, 9.0, 9.0, 0.5, 0.5, 9.0, 0.5, 0.5,
        ];
        assert_eq!(
            classify(p, &v),
            vec![(0..4, Kept), (4..8, Cut), (8..13, Kept)]
        );
        let strict = ClassifyParams {
            hysteresis: 1.0,
            min_kept: 1,
            min_cut: 1,
            ..p
        };
        assert_eq!(
            classify(strict, &v[..4]),
            vec![(0..1, Cut), (1..2, Kept), (2..3, Cut), (3..4, Kept)]
        );
    }

    #[test]
    fn bad_input_names_the_step_and_channel() {
        let c = SegmentClassifier::default();
        let err = c
            .classify_variances(
                &[vec![0.0, 1.0], vec![0.0, f64::NAN]],
                &[vec![0.0; 2], vec![0.0; 2]],
            )
            .unwrap_err();
        assert!(
            matches!(
                err,
                HybridError::Classify {
                    step: 1,
                    channel: 1,
                    ..
                }
            ),
            "{err}"
        );
        assert!(c.classify_variances(&[], &[]).is_err());
        assert!(
            SegmentClassifier::new(ClassifyParams {
                hysteresis: 0.5,
                ..ClassifyParams::default()
            })
            .is_err()
        );
    }
}
