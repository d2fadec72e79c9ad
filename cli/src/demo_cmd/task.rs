//! What the demonstrations say about the task, beyond the joint angles a user's CSV files hold:
//! when the object is grasped, carried upright and released, and where the hand held it relative
//! to the objects. The demo knows this because it synthesised the demonstrations; it is what
//! the comparison judges a reproduction against (grasp error, target error, the cup's tilt).
//!
//! Times are normalised (s ∈ [0, 1], as the skill's grid), averaged over the demonstrations.

use splice_lfd::synth::{Generated, Task, ViaPoint};

/// The demonstrations' task facts, in normalised time and the robot's base frame.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct TaskFacts {
    /// The task.
    pub(crate) task: Task,
    /// s at the middle of the grasp rest.
    pub(crate) grasp_s: f64,
    /// s at the middle of the release rest (the pour, or the place).
    pub(crate) release_s: f64,
    /// Where the object is in the hand: from the grasp's middle to the end (grasp and empty: the
    /// cup stays in the hand) or to the release's end (pick and place).
    pub(crate) held: (f64, f64),
    /// The free transfer: from leaving the lift to arriving before the release.
    pub(crate) transfer: (f64, f64),
    /// The intervals over which the object is carried upright.
    pub(crate) upright: Vec<(f64, f64)>,
    /// The tool origin relative to the grasped object at the grasp (m; mean over demonstrations).
    pub(crate) grasp_offset: [f64; 3],
    /// The tool origin relative to the target object at the release (m; mean).
    pub(crate) release_offset: [f64; 3],
    /// The upright direction in tool coordinates.
    pub(crate) tool_up: [f64; 3],
}

/// The via-point where the object is released.
fn release_point(task: Task) -> ViaPoint {
    match task {
        Task::GraspAndEmpty => ViaPoint::Pour,
        Task::PickAndPlace => ViaPoint::Place,
    }
}

/// The via-point before the release.
fn before_release(task: Task) -> ViaPoint {
    match task {
        Task::GraspAndEmpty => ViaPoint::PrePour,
        Task::PickAndPlace => ViaPoint::PrePlace,
    }
}

impl TaskFacts {
    /// The facts of `demos` (their plans), or `None` when a plan lacks a via-point of the task
    /// or has no duration.
    pub(crate) fn from_demos(task: Task, demos: &[Generated]) -> Option<Self> {
        let n = demos.len() as f64;
        if demos.is_empty() {
            return None;
        }
        let mut facts = Self {
            task,
            grasp_s: 0.0,
            release_s: 0.0,
            held: (0.0, 0.0),
            transfer: (0.0, 0.0),
            upright: Vec::new(),
            grasp_offset: [0.0; 3],
            release_offset: [0.0; 3],
            tool_up: demos[0].plan.tool_up,
        };
        let mut release_end = 0.0;
        let mut upright: Vec<(f64, f64)> = Vec::new();
        for g in demos {
            let plan = &g.plan;
            let d = plan.duration();
            if !(d.is_finite() && d > 0.0) {
                return None;
            }
            let grasp = plan.point(ViaPoint::Grasp)?;
            let release = plan.point(release_point(task))?;
            facts.grasp_s += 0.5 * (grasp.arrive + grasp.leave) / d / n;
            facts.release_s += 0.5 * (release.arrive + release.leave) / d / n;
            release_end += release.leave / d / n;
            facts.transfer.0 += plan.point(ViaPoint::Lift)?.leave / d / n;
            facts.transfer.1 += plan.point(before_release(task))?.arrive / d / n;
            for k in 0..3 {
                facts.grasp_offset[k] += (grasp.target[k] - plan.objects[0][k]) / n;
                facts.release_offset[k] += (release.target[k] - plan.objects[1][k]) / n;
            }
            let spans: Vec<(f64, f64)> = plan
                .points
                .windows(2)
                .filter(|w| w[0].carried_upright)
                .map(|w| (w[0].leave / d / n, w[1].arrive / d / n))
                .collect();
            if upright.is_empty() {
                upright = spans;
            } else if upright.len() == spans.len() {
                for (u, s) in upright.iter_mut().zip(&spans) {
                    u.0 += s.0;
                    u.1 += s.1;
                }
            } else {
                return None;
            }
        }
        facts.upright = upright;
        facts.held = match task {
            Task::GraspAndEmpty => (facts.grasp_s, 1.0),
            Task::PickAndPlace => (facts.grasp_s, release_end),
        };
        Some(facts)
    }

    /// Whether the object is in the hand at `s`.
    pub(crate) fn is_held(&self, s: f64) -> bool {
        s >= self.held.0 && s <= self.held.1
    }

    /// Whether the object is carried upright at `s`.
    pub(crate) fn is_upright(&self, s: f64) -> bool {
        self.upright.iter().any(|&(a, b)| s >= a && s <= b)
    }
}

/// The step of `grid` (normalised times) nearest to `s`.
pub(crate) fn nearest_step(grid: &[f64], s: f64) -> usize {
    grid.iter()
        .enumerate()
        .min_by(|a, b| (a.1 - s).abs().total_cmp(&(b.1 - s).abs()))
        .map_or(0, |(i, _)| i)
}

#[cfg(test)]
mod tests {
    use super::*;
    use splice_kinematics::Robot;
    use splice_lfd::synth::{SynthParams, generate_detailed};

    #[test]
    fn facts_of_the_katana_task_are_ordered_and_near_the_geometry() {
        let robot = Robot::katana();
        let params = SynthParams::katana(Task::GraspAndEmpty);
        let demos = generate_detailed(&robot, &params, 3, 2).unwrap();
        let f = TaskFacts::from_demos(Task::GraspAndEmpty, &demos).unwrap();
        assert!(0.0 < f.grasp_s && f.grasp_s < f.release_s && f.release_s < 1.0);
        assert!(
            f.grasp_s < f.transfer.0 && f.transfer.0 < f.transfer.1 && f.transfer.1 < f.release_s
        );
        assert!(f.is_held(0.5 * (f.grasp_s + f.release_s)));
        assert!(!f.is_held(0.5 * f.grasp_s));
        // The transfer between grasp and release is carried upright somewhere.
        assert!(
            f.upright
                .iter()
                .any(|&(a, b)| a >= f.grasp_s && b <= f.release_s && a < b)
        );
        // Side grasp 10 cm above the cup's base, within the precise jitter.
        for (k, want) in params.geometry.grasp_offset.iter().enumerate() {
            assert!(
                (f.grasp_offset[k] - want).abs() < 0.005,
                "{:?}",
                f.grasp_offset
            );
        }
    }

    #[test]
    fn nearest_step_picks_the_closest_grid_point() {
        let grid = [0.0, 0.25, 0.5, 0.75, 1.0];
        assert_eq!(nearest_step(&grid, 0.3), 1);
        assert_eq!(nearest_step(&grid, 0.9), 4);
        assert_eq!(nearest_step(&grid, -1.0), 0);
    }
}
