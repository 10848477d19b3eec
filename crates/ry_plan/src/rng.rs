//! A seeded generator (the workspace's SplitMix64): a path-finding run owns one, so its samples
//! depend only on the seed it was given, never on other users of randomness.

use ry_rand::SplitMix64;

/// A SplitMix64 stream (the workspace's [`ry_rand::SplitMix64`], seeded the path finder's way).
#[derive(Debug, Clone)]
pub struct Rng {
    generator: SplitMix64,
}

impl Rng {
    /// The stream of a seed.
    #[must_use]
    pub fn new(seed: u64) -> Rng {
        Rng {
            generator: SplitMix64::new(seed ^ 0x5851_F42D_4C95_7F2D),
        }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.generator.next_u64()
    }

    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        self.generator.unit()
    }

    /// Uniform in 0 … n − 1 (n ≥ 1).
    pub fn below(&mut self, n: usize) -> usize {
        self.generator.below(n)
    }

    /// A standard normal sample (Box–Muller, one of the pair).
    pub fn normal(&mut self) -> f64 {
        self.generator.normal()
    }
}

#[cfg(test)]
mod tests {
    use super::Rng;

    #[test]
    fn same_seed_same_stream_and_ranges_hold() {
        let (mut a, mut b) = (Rng::new(7), Rng::new(7));
        for _ in 0..1000 {
            let (x, y) = (a.uniform(), b.uniform());
            assert_eq!(x.to_bits(), y.to_bits());
            assert!((0.0..1.0).contains(&x));
            assert!(a.below(5) < 5 && b.below(5) < 5);
        }
        let mean: f64 = (0..20_000).map(|_| a.uniform()).sum::<f64>() / 20_000.0;
        assert!((mean - 0.5).abs() < 0.01, "{mean}");
        assert_ne!(Rng::new(1).next_u64(), Rng::new(2).next_u64());
    }
}
