//! Seeded random numbers (RAI's `rnd_seed`): a fresh process behaves like seed 0.
//! The workspace's SplitMix64 ([`ry_rand`]) plus Box–Muller: small, fast, reproducible.
//!
//! Two kinds of draws:
//! - [`gaussian`] and [`uniform`] advance one process-wide sequence, as RAI's global
//!   generator does; what a draw returns depends on every draw before it, in whatever
//!   thread it happened.
//! - A [`Stream`] (from [`stream`]) is its own generator, seeded from the process seed
//!   and a key the caller derives from the problem. Solves draw their initialization
//!   noise from such streams, so a result depends only on the seed, the problem and
//!   that problem's own earlier draws, never on the timing of other threads.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;

use ry_rand::{SplitMix64, GOLDEN};

static STATE: Mutex<SplitMix64> = Mutex::new(SplitMix64::new(GOLDEN));
/// The state right after the last [`seed`]: what streams mix their keys into.
static SEED_STATE: AtomicU64 = AtomicU64::new(GOLDEN);

/// Reseeds the process-wide sequence and the base of all later streams.
pub fn seed(s: u64) {
    let mut st = STATE.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
    *st = SplitMix64::new(GOLDEN ^ s.wrapping_mul(0xD1B5_4A32_D192_ED03));
    SEED_STATE.store(st.state(), Ordering::Relaxed);
}

/// Seeds from the clock (RAI's `rnd_seed_random`).
pub fn seed_random() {
    let t = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(1, |d| d.as_nanos() as u64);
    seed(t);
}

fn gaussians(g: &mut SplitMix64, n: usize) -> Vec<f64> {
    let mut out = Vec::with_capacity(n);
    while out.len() < n {
        let (a, b) = g.normal_pair();
        out.push(a);
        if out.len() < n {
            out.push(b);
        }
    }
    out
}

fn uniforms(g: &mut SplitMix64, n: usize) -> Vec<f64> {
    (0..n).map(|_| g.unit()).collect()
}

/// `n` standard normal samples from the process-wide sequence.
#[must_use]
pub fn gaussian(n: usize) -> Vec<f64> {
    let mut st = STATE.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
    gaussians(&mut st, n)
}

/// `n` uniform samples in [0, 1) from the process-wide sequence.
#[must_use]
pub fn uniform(n: usize) -> Vec<f64> {
    let mut st = STATE.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
    uniforms(&mut st, n)
}

/// A generator of its own, seeded from the last [`seed`] and `key`.
#[derive(Debug, Clone)]
pub struct Stream {
    generator: SplitMix64,
}

/// The stream of `key` under the current seed: the same seed and key always give the same
/// numbers, whatever other threads draw.
#[must_use]
pub fn stream(key: u64) -> Stream {
    let state = SEED_STATE.load(Ordering::Relaxed) ^ key.wrapping_mul(0xA24B_AED4_963E_E407);
    let mut generator = SplitMix64::new(state);
    // One round decorrelates keys that differ in few bits.
    let _ = generator.next_u64();
    Stream { generator }
}

impl Stream {
    /// `n` standard normal samples.
    pub fn gaussian(&mut self, n: usize) -> Vec<f64> {
        gaussians(&mut self.generator, n)
    }

    /// `n` uniform samples in [0, 1).
    pub fn uniform(&mut self, n: usize) -> Vec<f64> {
        uniforms(&mut self.generator, n)
    }
}

/// A key from 64-bit words (FNV-1a over their bytes, then one SplitMix round): how a
/// problem names its stream from its content.
#[must_use]
pub fn key_of(words: impl IntoIterator<Item = u64>) -> u64 {
    let mut h: u64 = 0xCBF2_9CE4_8422_2325;
    for w in words {
        for b in w.to_le_bytes() {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0100_0000_01B3);
        }
    }
    SplitMix64::new(h).next_u64()
}
