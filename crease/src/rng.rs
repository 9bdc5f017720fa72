//! A seeded random stream that is stable across platforms and releases.
//!
//! ChaCha8 (from `rand_chacha`, whose output is fixed by the cipher's specification) gives the
//! raw 64-bit words; uniform and Gaussian variates are derived here, by formulas this crate owns
//! (53-bit uniform in `[0, 1)`, Box–Muller for normals), so that no upstream change of a
//! distribution algorithm can change our noise.

use rand_chacha::rand_core::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Seeded, platform-independent random stream.
#[derive(Debug, Clone)]
pub struct StableRng {
    inner: ChaCha8Rng,
    spare: Option<f64>,
}

impl StableRng {
    /// A stream determined by `seed` alone.
    pub fn new(seed: u64) -> Self {
        StableRng {
            inner: ChaCha8Rng::seed_from_u64(seed),
            spare: None,
        }
    }

    /// Next raw 64-bit word.
    pub fn next_u64(&mut self) -> u64 {
        self.inner.next_u64()
    }

    /// Uniform in `[0, 1)` with 53 random bits.
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in `[lo, hi)`.
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }

    /// Uniform integer in `0..n` (`n > 0`), by rejection so there is no modulo bias.
    pub fn below(&mut self, n: u64) -> u64 {
        assert!(n > 0);
        let zone = u64::MAX - (u64::MAX % n);
        loop {
            let x = self.next_u64();
            if x < zone {
                return x % n;
            }
        }
    }

    /// Standard normal variate (Box–Muller, both values of a pair are used).
    pub fn normal(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        let u1 = 1.0 - self.uniform(); // (0, 1]
        let u2 = self.uniform();
        let r = (-2.0 * u1.ln()).sqrt();
        let (s, c) = (std::f64::consts::TAU * u2).sin_cos();
        self.spare = Some(r * s);
        r * c
    }

    /// A uniformly distributed unit vector (normalised Gaussian triple).
    pub fn unit_vector(&mut self) -> glam::DVec3 {
        loop {
            let v = glam::DVec3::new(self.normal(), self.normal(), self.normal());
            let l = v.length();
            if l > 1e-12 {
                return v / l;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_seed_same_stream_and_moments() {
        let mut a = StableRng::new(7);
        let mut b = StableRng::new(7);
        let xs: Vec<f64> = (0..20000).map(|_| a.normal()).collect();
        let ys: Vec<f64> = (0..20000).map(|_| b.normal()).collect();
        assert_eq!(xs, ys);
        let mean = xs.iter().sum::<f64>() / xs.len() as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / xs.len() as f64;
        assert!(mean.abs() < 0.03, "mean {mean}");
        assert!((var - 1.0).abs() < 0.03, "var {var}");
        let mut c = StableRng::new(8);
        assert_ne!(xs[0], c.normal());
    }
}
