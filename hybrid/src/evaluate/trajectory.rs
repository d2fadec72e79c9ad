//! A timed joint trajectory, as a mode hands it to the check: what the robot would execute,
//! linear in joint space between samples.

use splice_lfd::reproduce::Policy;

/// Joint configurations at increasing times.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    /// Sample times (s), non-decreasing.
    pub times: Vec<f64>,
    /// One configuration per time.
    pub q: Vec<Vec<f64>>,
}

impl Trajectory {
    /// The policy's configurations at its step times.
    pub fn from_policy(policy: &Policy) -> Self {
        Self {
            times: policy.steps.iter().map(|s| s.time).collect(),
            q: policy.steps.iter().map(|s| s.mean.clone()).collect(),
        }
    }

    /// Why the trajectory cannot be executed by a `dof`-joint arm (no samples, lengths that
    /// differ, times that are not finite or go back, a configuration of the wrong length or
    /// not finite), or `None`.
    pub fn defect(&self, dof: usize) -> Option<String> {
        if self.q.is_empty() || self.times.len() != self.q.len() {
            return Some(format!(
                "{} times for {} configurations",
                self.times.len(),
                self.q.len()
            ));
        }
        if let Some(k) = self.times.iter().position(|t| !t.is_finite()) {
            return Some(format!("time {k} is not finite"));
        }
        if let Some(k) = self.times.windows(2).position(|w| w[1] < w[0]) {
            return Some(format!("time {} goes back", k + 1));
        }
        if let Some(k) = self
            .q
            .iter()
            .position(|q| q.len() != dof || q.iter().any(|x| !x.is_finite()))
        {
            return Some(format!(
                "configuration {k} is not {dof} finite joint values"
            ));
        }
        None
    }

    /// The configuration at time `t` (linear between samples, clamped at the ends). Needs a
    /// trajectory without [`defect`](Self::defect).
    pub fn at(&self, t: f64) -> Vec<f64> {
        let n = self.times.len();
        let Some(last) = n.checked_sub(1) else {
            return Vec::new();
        };
        if t <= self.times[0] {
            return self.q[0].clone();
        }
        if t >= self.times[last] {
            return self.q[last].clone();
        }
        let k = self.times.partition_point(|&x| x <= t).clamp(1, last);
        let (t0, t1) = (self.times[k - 1], self.times[k]);
        let a = if t1 > t0 { (t - t0) / (t1 - t0) } else { 1.0 };
        lerp(&self.q[k - 1], &self.q[k], a)
    }

    /// Duration (s): last time minus first.
    pub fn duration(&self) -> f64 {
        match (self.times.first(), self.times.last()) {
            (Some(a), Some(b)) => b - a,
            _ => 0.0,
        }
    }
}

/// `a + (b − a)·t`, per joint.
pub fn lerp(a: &[f64], b: &[f64], t: f64) -> Vec<f64> {
    a.iter().zip(b).map(|(x, y)| x + (y - x) * t).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_and_clamps() {
        let t = Trajectory {
            times: vec![0.0, 1.0, 3.0],
            q: vec![vec![0.0], vec![1.0], vec![3.0]],
        };
        assert_eq!(t.defect(1), None);
        assert_eq!(t.at(-1.0), vec![0.0]);
        assert_eq!(t.at(0.5), vec![0.5]);
        assert_eq!(t.at(2.0), vec![2.0]);
        assert_eq!(t.at(5.0), vec![3.0]);
        assert!(t.defect(2).is_some());
        let back = Trajectory {
            times: vec![0.0, -1.0],
            q: vec![vec![0.0], vec![1.0]],
        };
        assert!(back.defect(1).is_some());
    }
}
