//! What learning did and found: fits, warps, and each frame's variance structure.

use std::time::Duration;

use serde::{Deserialize, Serialize};

use super::fitted::NamedValue;
use crate::demo::align::Warp;
use crate::estimates::FramePolicy;

/// One channel's fit, for the record (also stored in the skill file).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ChannelFit {
    /// `"joint"` or the object.
    pub frame: String,
    /// The channel (`q0`, `cup.x`, …).
    pub channel: String,
    /// Log marginal likelihood at the fitted hyperparameters.
    pub lml: f64,
    /// Training points (T·D).
    pub n_points: usize,
    /// The fitted hyperparameters ([`NamedValue`]).
    pub hyperparameters: Vec<NamedValue>,
}

/// An inclusive range of grid steps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct StepRange {
    /// First step.
    pub first: usize,
    /// Last step (inclusive).
    pub last: usize,
}

/// Where a frame is tight: the steps whose total variance (v + r summed over the coordinates) is
/// below `fraction` × its maximum over the skill. These are the phases the frame dominates
/// reproduction in (the paper's Fig. 2: the cup frame at the grasp, the trash frame at the end).
#[derive(Debug, Clone, PartialEq)]
pub struct FrameVariance {
    /// The object.
    pub frame: String,
    /// Total variance per step.
    pub total_var: Vec<f64>,
    /// Its maximum.
    pub max: f64,
    /// The fraction of `max` below which a step is tight.
    pub fraction: f64,
    /// The maximal runs of tight steps.
    pub tight: Vec<StepRange>,
}

impl FrameVariance {
    pub(crate) fn of(frame: &FramePolicy, fraction: f64) -> Self {
        let total_var: Vec<f64> = frame
            .steps
            .iter()
            .map(|e| e.total_var().iter().sum())
            .collect();
        let max = total_var.iter().copied().fold(0.0, f64::max);
        let mut tight: Vec<StepRange> = Vec::new();
        for (k, &v) in total_var.iter().enumerate() {
            if v < fraction * max {
                match tight.last_mut() {
                    Some(r) if r.last + 1 == k => r.last = k,
                    _ => tight.push(StepRange { first: k, last: k }),
                }
            }
        }
        Self {
            frame: frame.object.clone(),
            total_var,
            max,
            fraction,
            tight,
        }
    }
}

/// The account of [`crate::skill::Skill::learn`].
#[derive(Debug, Clone, PartialEq)]
pub struct LearnReport {
    /// Every fitted channel as `frame/channel`, in fit order.
    pub channels: Vec<String>,
    /// The frames: `"joint"` first, then the objects.
    pub frames: Vec<String>,
    /// Wall time of the fits and predictions.
    pub fit_time: Duration,
    /// Per-channel fit summary.
    pub fits: Vec<ChannelFit>,
    /// The DTW warp per demonstration (empty without alignment).
    pub warps: Vec<Warp>,
    /// The variance structure per object frame.
    pub variance: Vec<FrameVariance>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::estimates::StepEstimate;

    #[test]
    fn tight_runs_are_the_maximal_runs_below_the_fraction() {
        let var = [1.0, 0.05, 0.05, 0.5, 0.01, 1.0, 0.09];
        let frame = FramePolicy {
            object: "cup".into(),
            steps: var
                .iter()
                .map(|&v| StepEstimate::new(vec![0.0; 2], vec![v / 4.0; 2], vec![v / 4.0; 2]))
                .collect(),
        };
        let f = FrameVariance::of(&frame, 0.1);
        assert_eq!(f.max.to_bits(), 1f64.to_bits());
        assert_eq!(
            f.tight,
            [
                StepRange { first: 1, last: 2 },
                StepRange { first: 4, last: 4 },
                StepRange { first: 6, last: 6 }
            ]
        );
    }
}
