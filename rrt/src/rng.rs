//! The planner's sampler: xoshiro256++ (Blackman and Vigna, 2019), seeded per stream.
//!
//! RRT-Connect draws one uniform state per iteration, and on narrow problems an iteration is
//! little more than that draw, a nearest-neighbour scan and one failed state check: ChaCha8's
//! block refills took 16 % of a 7-D narrow solve (perf). xoshiro256++ makes a 64-bit word in
//! about a nanosecond, passes BigCrush and PractRand, and its 2^256 − 1 period leaves
//! no room for two streams to meet in any planning run. It is not for cryptography, which
//! sampling does not need.
//!
//! Streams (one per racing worker and per race, see
//! [`ParallelRrtConnect`](crate::ParallelRrtConnect)) are separate seeds: the 256-bit state
//! is four SplitMix64 outputs of a word that mixes the seed with the stream number, as the
//! generator's authors recommend for seeding.

use rand::RngCore;

/// xoshiro256++ with the state of `(seed, stream)`.
#[derive(Debug, Clone)]
pub(crate) struct SampleRng {
    s: [u64; 4],
}

/// SplitMix64's step: a bijective mixer of all 64 bits, the recommended seeder.
fn splitmix64(x: &mut u64) -> u64 {
    *x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *x;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

impl SampleRng {
    /// The generator of stream `stream` of `seed`.
    pub(crate) fn new(seed: u64, stream: u64) -> Self {
        // Mix the stream in through SplitMix64 first, so that (seed, stream) pairs with the
        // same sum or xor do not share a state.
        let mut x = seed;
        let mut y = splitmix64(&mut x) ^ stream.wrapping_mul(0xD1B5_4A32_D192_ED03);
        let s = [
            splitmix64(&mut y),
            splitmix64(&mut y),
            splitmix64(&mut y),
            splitmix64(&mut y),
        ];
        // An all-zero state would stay zero; SplitMix64 outputs are a bijection of distinct
        // inputs, so four in a row are never all zero.
        Self { s }
    }
}

impl RngCore for SampleRng {
    #[inline]
    fn next_u64(&mut self) -> u64 {
        let s = &mut self.s;
        let result = s[0].wrapping_add(s[3]).rotate_left(23).wrapping_add(s[0]);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        result
    }

    #[inline]
    fn next_u32(&mut self) -> u32 {
        // The high bits are the better ones.
        (self.next_u64() >> 32) as u32
    }

    fn fill_bytes(&mut self, dst: &mut [u8]) {
        for chunk in dst.chunks_mut(8) {
            let bytes = self.next_u64().to_le_bytes();
            chunk.copy_from_slice(&bytes[..chunk.len()]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::Rng;

    #[test]
    fn matches_the_reference_implementation() {
        // xoshiro256++ from the state [1, 2, 3, 4]: the first outputs of the authors' C code
        // (prng.di.unimi.it/xoshiro256plusplus.c), as also listed by rand_xoshiro's tests.
        let mut rng = SampleRng { s: [1, 2, 3, 4] };
        let expected: [u64; 10] = [
            41943041,
            58720359,
            3588806011781223,
            3591011842654386,
            9228616714210784205,
            9973669472204895162,
            14011001112246962877,
            12406186145184390807,
            15849039046786891736,
            10450023813501588000,
        ];
        for e in expected {
            assert_eq!(rng.next_u64(), e);
        }
    }

    #[test]
    fn streams_and_seeds_give_different_sequences_and_repeat() {
        let draw = |seed, stream| {
            let mut r = SampleRng::new(seed, stream);
            (0..4).map(|_| r.next_u64()).collect::<Vec<_>>()
        };
        assert_eq!(draw(7, 0), draw(7, 0));
        assert_ne!(draw(7, 0), draw(7, 1));
        assert_ne!(draw(7, 0), draw(8, 0));
        // (seed, stream) pairs with the same xor or sum are not the same stream.
        assert_ne!(draw(1, 2), draw(2, 1));
        assert_ne!(draw(3, 0), draw(0, 3));
    }

    #[test]
    fn uniform_draws_have_the_mean_and_variance_of_the_unit_interval() {
        let mut r = SampleRng::new(42, 3);
        let n = 200_000;
        let xs: Vec<f64> = (0..n).map(|_| r.random::<f64>()).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        // Standard errors: 1/sqrt(12 n) = 6.5e-4 for the mean, about 2.9e-4 for the variance.
        assert!((mean - 0.5).abs() < 4e-3, "{mean}");
        assert!((var - 1.0 / 12.0).abs() < 2e-3, "{var}");
        assert!(xs.iter().all(|x| (0.0..1.0).contains(x)));
    }
}
