//! Re-timing a planned path to a cut's duration.
//!
//! The planned path is a polyline in joint space. It is followed at a minimum-jerk speed
//! profile, `s(τ) = L (10τ³ − 15τ⁴ + 6τ⁵)` with τ the normalised time of the cut and `L` the
//! polyline's length: position, velocity and acceleration are continuous inside the cut, and
//! velocity and acceleration are zero at both ends. The ends are the planned path's ends, bit for
//! bit, so the cut splices onto its kept neighbours without a gap. The velocity jump at a
//! junction is therefore the kept side's own speed there; it is reported per segment
//! ([`super::Planned::junction_speed_jump`]), and the test suite bounds it by that speed.

use splice_rrt::Path;

/// The minimum-jerk profile: 0 at 0, 1 at 1, zero slope and curvature at both ends.
fn min_jerk(tau: f64) -> f64 {
    let t = tau.clamp(0.0, 1.0);
    t * t * t * (10.0 + t * (-15.0 + 6.0 * t))
}

/// Samples `path` at `times` (increasing; the first maps to the path's start and the last to
/// its end) with the minimum-jerk profile along its arc length. Returns one state per time.
pub fn retime(path: &Path, times: &[f64]) -> Path {
    let dim = path.dimension();
    let mut out = Path::new(dim);
    let (Some(&t0), Some(&t1)) = (times.first(), times.last()) else {
        return out;
    };
    if path.is_empty() {
        return out;
    }
    let states: Vec<&[f64]> = path.states().collect();
    let mut cumulative = Vec::with_capacity(states.len());
    let mut total = 0.0;
    cumulative.push(0.0);
    for w in states.windows(2) {
        total += w[0]
            .iter()
            .zip(w[1])
            .map(|(a, b)| (a - b) * (a - b))
            .sum::<f64>()
            .sqrt();
        cumulative.push(total);
    }
    let last = states.len() - 1;
    let span = t1 - t0;
    let mut q = vec![0.0; dim];
    for (k, &t) in times.iter().enumerate() {
        if k == 0 {
            out.push(states[0]);
            continue;
        }
        if k == times.len() - 1 {
            out.push(states[last]);
            continue;
        }
        let tau = if span > 0.0 { (t - t0) / span } else { 1.0 };
        let s = total * min_jerk(tau);
        // The edge that contains arc length s.
        let edge = cumulative[1..]
            .iter()
            .position(|&c| c >= s)
            .unwrap_or(last.saturating_sub(1))
            .min(last.saturating_sub(1));
        let (a, b) = (states[edge], states[(edge + 1).min(last)]);
        let len = cumulative[(edge + 1).min(last)] - cumulative[edge];
        let u = if len > 0.0 {
            ((s - cumulative[edge]) / len).clamp(0.0, 1.0)
        } else {
            0.0
        };
        for ((o, x), y) in q.iter_mut().zip(a).zip(b) {
            *o = x + u * (y - x);
        }
        out.push(&q);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ends_are_exact_and_the_profile_is_monotone() {
        let path = Path::from_states(2, [&[0.0, 0.0][..], &[1.0, 0.0], &[1.0, 0.7]]);
        let times: Vec<f64> = (0..=20).map(|k| 0.1 * k as f64).collect();
        let r = retime(&path, &times);
        assert_eq!(r.len(), times.len());
        assert_eq!(r.state(0), &[0.0, 0.0]);
        assert_eq!(r.state(20), &[1.0, 0.7]);
        // Arc length from the start increases with time, slowly at both ends.
        let arc = |q: &[f64]| if q[1] == 0.0 { q[0] } else { 1.0 + q[1] };
        let s: Vec<f64> = r.states().map(arc).collect();
        assert!(s.windows(2).all(|w| w[1] >= w[0]));
        let first = s[1] - s[0];
        let middle = s[11] - s[10];
        assert!(first < 0.05 * middle, "{first} vs {middle}");
        assert!((min_jerk(0.5) - 0.5).abs() < 1e-15);
    }
}
