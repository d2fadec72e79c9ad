//! Recording a plan: the joint path through the via-points (minimum-jerk segments in joint
//! space, rests at dwells) sampled at the recording rate, kept upright while carrying, plus
//! sensor noise.
//!
//! Joint-space interpolation between two upright configurations keeps the Katana upright exactly
//! (its tilt coordinates are linear in q) but not a general arm, so on carried segments every
//! sample is projected back onto the upright set: a few damped-least-squares steps from the
//! interpolated q to an upright pose at the same tool position (no restarts, so the projection is
//! the nearby solution and the path stays smooth).

use nalgebra::{Unit, Vector3};
use splice_kinematics::ik::{DlsIk, IkParams, IkSolver, IkTarget};
use splice_kinematics::{Kinematics, Robot};

use super::minjerk::min_jerk_between;
use super::noise::Noise;
use super::plan::Plan;
use crate::error::SynthError;

/// Noise-free joint configuration of `plan` at time `t` (s).
fn configuration(
    robot: &Robot,
    plan: &Plan,
    demo: usize,
    t: f64,
    project: &DlsIk,
) -> Result<Vec<f64>, SynthError> {
    let points = &plan.points;
    for (i, p) in points.iter().enumerate() {
        if t <= p.leave {
            if t >= p.arrive || i == 0 {
                return Ok(p.q.clone());
            }
            let a = &points[i - 1];
            let tau = (t - a.leave) / (p.arrive - a.leave);
            let q = min_jerk_between(&a.q, &p.q, tau);
            if !a.carried_upright {
                return Ok(q);
            }
            let lost = || SynthError::UprightLost {
                demo,
                after: a.via_point,
                time: t,
            };
            let pose = robot.chain.forward(&q).map_err(|_| lost())?;
            let goal = IkTarget::Upright {
                position: pose.translation.vector,
                tool_up: Unit::new_normalize(Vector3::from(plan.tool_up)),
            };
            return project
                .solve(&robot.chain, &goal, &q)
                .map(|s| s.q)
                .map_err(|_| lost());
        }
    }
    Ok(points.last().map(|p| p.q.clone()).unwrap_or_default())
}

/// Sample times and joint values (`channels[j][k]`, joint j at `times[k]`) of the plan recorded
/// at `rate_hz`, sensor noise of std `sensor_noise` added and clamped to the joint limits.
pub(crate) fn record(
    robot: &Robot,
    plan: &Plan,
    demo: usize,
    rate_hz: f64,
    sensor_noise: f64,
    noise: &mut Noise,
) -> Result<(Vec<f64>, Vec<Vec<f64>>), SynthError> {
    let duration = plan.duration();
    let samples = (duration * rate_hz).ceil() as usize + 1;
    let project = DlsIk {
        params: IkParams {
            attempts: 1,
            ..IkParams::default()
        },
    };
    let limits = robot.chain.limits();
    let mut times = Vec::with_capacity(samples);
    let mut channels = vec![Vec::with_capacity(samples); robot.chain.dof()];
    for k in 0..samples {
        let t = k as f64 / rate_hz;
        let q = configuration(robot, plan, demo, t.min(duration), &project)?;
        times.push(t);
        for (j, (x, l)) in q.iter().zip(limits).enumerate() {
            channels[j].push(l.clamp(x + noise.gauss(sensor_noise)));
        }
    }
    Ok((times, channels))
}
