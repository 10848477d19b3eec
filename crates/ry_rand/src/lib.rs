//! The one seeded random generator of the workspace: SplitMix64 (Steele, Lea and Flood,
//! "Fast splittable pseudorandom number generators", 2014), with the few conversions its
//! users draw.
//!
//! Who uses it, and why they need determinism:
//! - `ry_komo::rng`: RAI's `rnd_seed` sequence and the per-problem noise streams;
//! - `ry_optim`'s restart noise, `ry_plan`'s path-finder samples;
//! - the integration tests and benches, so that every run checks and times the same cases.
//!
//! Each user keeps its own seeding (how a seed becomes a state), so each stream is the
//! one it always was; only the generator step and the conversions live here.
//!
//! ```
//! use ry_rand::SplitMix64;
//! let (mut a, mut b) = (SplitMix64::new(7), SplitMix64::new(7));
//! assert_eq!(a.next_u64(), b.next_u64());
//! let u = a.uniform(-1.0, 1.0);
//! assert!((-1.0..1.0).contains(&u));
//! ```

#![warn(missing_docs)]

/// The increment of the SplitMix64 state (2^64 / φ, odd).
pub const GOLDEN: u64 = 0x9E37_79B9_7F4A_7C15;

/// 2^-53: a 53-bit integer times this is a double in `[0, 1)`.
const UNIT: f64 = 1.0 / (1u64 << 53) as f64;

/// A SplitMix64 generator: 64 bits of state, one addition and a mixing function per draw.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// The generator whose state is `state` (the first draw mixes `state + GOLDEN`).
    #[must_use]
    pub const fn new(state: u64) -> SplitMix64 {
        SplitMix64 { state }
    }

    /// The current state (what [`SplitMix64::new`] would resume from).
    #[must_use]
    pub const fn state(&self) -> u64 {
        self.state
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(GOLDEN);
        mix(self.state)
    }

    /// Uniform in `[0, 1)` (the top 53 bits of a draw).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * UNIT
    }

    /// Uniform in `(0, 1]`: never 0, so its logarithm is finite.
    pub fn unit_nonzero(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 1.0) * UNIT
    }

    /// Uniform in `[lo, hi)`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }

    /// Uniform in `0 … n − 1` (`n ≥ 1`), by multiply-shift: unbiased enough for
    /// `n ≪ 2^64` and free of division.
    pub fn below(&mut self, n: usize) -> usize {
        ((u128::from(self.next_u64()) * n as u128) >> 64) as usize
    }

    /// A pair of independent standard normal samples (Box–Muller on two draws).
    pub fn normal_pair(&mut self) -> (f64, f64) {
        let r = (-2.0 * self.unit_nonzero().ln()).sqrt();
        let angle = std::f64::consts::TAU * self.unit();
        (r * angle.cos(), r * angle.sin())
    }

    /// A standard normal sample (the first of [`SplitMix64::normal_pair`]).
    pub fn normal(&mut self) -> f64 {
        self.normal_pair().0
    }
}

/// SplitMix64's output function: a bijection of 64-bit words that spreads every input
/// bit over the output (also a good one-round hash of a key).
#[must_use]
pub const fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

#[cfg(test)]
mod tests {
    use super::SplitMix64;

    #[test]
    fn the_reference_sequence_of_seed_zero() {
        // The first outputs of SplitMix64 from state 0, as published with the algorithm.
        let mut g = SplitMix64::new(0);
        assert_eq!(g.next_u64(), 0xE220_A839_7B1D_CDAF);
        assert_eq!(g.next_u64(), 0x6E78_9E6A_A1B9_65F4);
        assert_eq!(g.next_u64(), 0x06C4_5D18_8009_454F);
    }

    #[test]
    fn ranges_hold_and_the_mean_is_a_half() {
        let mut g = SplitMix64::new(7);
        let mut sum = 0.0;
        for _ in 0..20_000 {
            let u = g.unit();
            assert!((0.0..1.0).contains(&u));
            assert!(g.unit_nonzero() > 0.0);
            assert!(g.below(5) < 5);
            sum += u;
        }
        assert!((sum / 20_000.0 - 0.5).abs() < 0.01, "{sum}");
    }

    #[test]
    fn normals_have_unit_variance() {
        let mut g = SplitMix64::new(3);
        let n = 20_000;
        let (mut s, mut s2) = (0.0, 0.0);
        for _ in 0..n {
            let (a, b) = g.normal_pair();
            s += a + b;
            s2 += a * a + b * b;
        }
        let m = s / (2 * n) as f64;
        let v = s2 / (2 * n) as f64 - m * m;
        assert!(m.abs() < 0.02 && (v - 1.0).abs() < 0.03, "mean {m}, variance {v}");
    }

    #[test]
    fn draws_are_bit_for_bit_the_formulas_the_crates_used_before() {
        // The step and conversions as ry_komo, ry_plan and ry_optim wrote them inline
        // before they shared this crate: their streams must not change.
        fn step(s: &mut u64) -> u64 {
            *s = s.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = *s;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^ (z >> 31)
        }
        let (mut g, mut s) = (SplitMix64::new(0x5851_F42D_4C95_7F2D), 0x5851_F42D_4C95_7F2D_u64);
        for _ in 0..2000 {
            let u = (step(&mut s) >> 11) as f64 / (1u64 << 53) as f64;
            assert_eq!(g.unit().to_bits(), u.to_bits());
            let n = 1 + (u * 100.0) as usize;
            let b = ((u128::from(step(&mut s)) * n as u128) >> 64) as usize;
            assert_eq!(g.below(n), b);
            let u1 = ((step(&mut s) >> 11) as f64 + 1.0) / (1u64 << 53) as f64;
            let u2 = (step(&mut s) >> 11) as f64 / (1u64 << 53) as f64;
            let r = (-2.0 * u1.ln()).sqrt();
            let (a, c) = g.normal_pair();
            assert_eq!(
                a.to_bits(),
                (r * (2.0 * std::f64::consts::PI * u2).cos()).to_bits()
            );
            assert_eq!(
                c.to_bits(),
                (r * (2.0 * std::f64::consts::PI * u2).sin()).to_bits()
            );
        }
    }
}
