//! Minimum-jerk interpolation: the smooth rest-to-rest profile of human point-to-point reaching
//! (Flash & Hogan 1985), s(τ) = 10τ³ − 15τ⁴ + 6τ⁵, zero velocity and acceleration at both ends.

/// The minimum-jerk phase s ∈ [0, 1] at normalised time τ (clamped to [0, 1]).
pub fn min_jerk(tau: f64) -> f64 {
    let t = tau.clamp(0.0, 1.0);
    t * t * t * (10.0 + t * (-15.0 + 6.0 * t))
}

/// `a + s·(b − a)` per joint, with s the minimum-jerk phase at τ.
pub fn min_jerk_between(a: &[f64], b: &[f64], tau: f64) -> Vec<f64> {
    let s = min_jerk(tau);
    a.iter().zip(b).map(|(x, y)| x + s * (y - x)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn endpoints_midpoint_and_monotone() {
        // exact at the ends (bit for bit), clamped outside
        assert_eq!(min_jerk(0.0).to_bits(), 0f64.to_bits());
        assert_eq!(min_jerk(1.0).to_bits(), 1f64.to_bits());
        assert!((min_jerk(0.5) - 0.5).abs() < 1e-15);
        assert_eq!(min_jerk(-1.0).to_bits(), 0f64.to_bits());
        assert_eq!(min_jerk(2.0).to_bits(), 1f64.to_bits());
        let mut last = 0.0;
        for k in 1..=100 {
            let s = min_jerk(k as f64 / 100.0);
            assert!(s >= last);
            last = s;
        }
        // zero slope at the ends (finite difference)
        assert!(min_jerk(1e-4) < 1e-10);
        assert!(1.0 - min_jerk(1.0 - 1e-4) < 1e-10);
    }
}
