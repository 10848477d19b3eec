//! Seeded random numbers (RAI's `rnd_seed`): a fresh process behaves like seed 0.
//! SplitMix64 plus Box–Muller: small, fast, reproducible.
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

const GOLDEN: u64 = 0x9E37_79B9_7F4A_7C15;

static STATE: Mutex<u64> = Mutex::new(GOLDEN);
/// The state right after the last [`seed`]: what streams mix their keys into.
static SEED_STATE: AtomicU64 = AtomicU64::new(GOLDEN);

fn splitmix(s: &mut u64) -> u64 {
    *s = s.wrapping_add(GOLDEN);
    let mut z = *s;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Reseeds the process-wide sequence and the base of all later streams.
pub fn seed(s: u64) {
    let mut st = STATE.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
    *st = GOLDEN ^ s.wrapping_mul(0xD1B5_4A32_D192_ED03);
    SEED_STATE.store(*st, Ordering::Relaxed);
}

/// Seeds from the clock (RAI's `rnd_seed_random`).
pub fn seed_random() {
    let t = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(1, |d| d.as_nanos() as u64);
    seed(t);
}

fn gaussians(st: &mut u64, n: usize) -> Vec<f64> {
    let mut out = Vec::with_capacity(n);
    while out.len() < n {
        let u1 = ((splitmix(st) >> 11) as f64 + 1.0) / (1u64 << 53) as f64;
        let u2 = (splitmix(st) >> 11) as f64 / (1u64 << 53) as f64;
        let r = (-2.0 * u1.ln()).sqrt();
        out.push(r * (2.0 * std::f64::consts::PI * u2).cos());
        if out.len() < n {
            out.push(r * (2.0 * std::f64::consts::PI * u2).sin());
        }
    }
    out
}

fn uniforms(st: &mut u64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|_| (splitmix(st) >> 11) as f64 / (1u64 << 53) as f64)
        .collect()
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
    state: u64,
}

/// The stream of `key` under the current seed: the same seed and key always give the same
/// numbers, whatever other threads draw.
#[must_use]
pub fn stream(key: u64) -> Stream {
    let mut state = SEED_STATE.load(Ordering::Relaxed) ^ key.wrapping_mul(0xA24B_AED4_963E_E407);
    // One round decorrelates keys that differ in few bits.
    let _ = splitmix(&mut state);
    Stream { state }
}

impl Stream {
    /// `n` standard normal samples.
    pub fn gaussian(&mut self, n: usize) -> Vec<f64> {
        gaussians(&mut self.state, n)
    }

    /// `n` uniform samples in [0, 1).
    pub fn uniform(&mut self, n: usize) -> Vec<f64> {
        uniforms(&mut self.state, n)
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
    splitmix(&mut h)
}
