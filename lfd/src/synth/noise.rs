//! Seeded random draws of the synthetic demonstrator: Gaussian and uniform numbers from one
//! ChaCha stream, so one seed fixes every variation of a whole set of demonstrations.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The demonstrator's random stream.
#[derive(Debug, Clone)]
pub(crate) struct Noise {
    rng: ChaCha8Rng,
}

impl Noise {
    /// A stream fixed by `seed`.
    pub(crate) fn new(seed: u64) -> Self {
        Self {
            rng: ChaCha8Rng::seed_from_u64(seed),
        }
    }

    /// A standard normal number (Box–Muller; `rand_distr` is not a dependency of the workspace's
    /// lock file, and two lines do not justify adding it).
    pub(crate) fn normal(&mut self) -> f64 {
        // u1 ∈ (0, 1] keeps the logarithm finite.
        let u1: f64 = 1.0 - self.rng.random::<f64>();
        let u2: f64 = self.rng.random::<f64>();
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }

    /// N(0, std²).
    pub(crate) fn gauss(&mut self, std: f64) -> f64 {
        std * self.normal()
    }

    /// A 3-vector of independent N(0, std²) entries.
    pub(crate) fn gauss3(&mut self, std: f64) -> [f64; 3] {
        [self.gauss(std), self.gauss(std), self.gauss(std)]
    }

    /// Uniform in [−half, half] (0 for half = 0).
    pub(crate) fn symmetric(&mut self, half: f64) -> f64 {
        half * (2.0 * self.rng.random::<f64>() - 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_has_unit_variance_and_zero_mean() {
        let mut n = Noise::new(7);
        let xs: Vec<f64> = (0..20_000).map(|_| n.normal()).collect();
        let mean = xs.iter().sum::<f64>() / xs.len() as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / xs.len() as f64;
        assert!(mean.abs() < 0.03, "{mean}");
        assert!((var - 1.0).abs() < 0.05, "{var}");
    }
}
