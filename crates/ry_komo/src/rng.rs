//! The process-wide seeded random source of initializations (RAI's `rnd_seed`): a fresh
//! process behaves like seed 0. SplitMix64 plus Box–Muller: small, fast, reproducible.

use std::sync::Mutex;

static STATE: Mutex<u64> = Mutex::new(0x9E37_79B9_7F4A_7C15);

fn splitmix(s: &mut u64) -> u64 {
    *s = s.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *s;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Reseeds the generator.
pub fn seed(s: u64) {
    let mut st = STATE.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
    *st = 0x9E37_79B9_7F4A_7C15 ^ s.wrapping_mul(0xD1B5_4A32_D192_ED03);
}

/// Seeds from the clock (RAI's `rnd_seed_random`).
pub fn seed_random() {
    let t = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(1, |d| d.as_nanos() as u64);
    seed(t);
}

/// `n` standard normal samples.
#[must_use]
pub fn gaussian(n: usize) -> Vec<f64> {
    let mut st = STATE.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
    let mut out = Vec::with_capacity(n);
    while out.len() < n {
        let u1 = ((splitmix(&mut st) >> 11) as f64 + 1.0) / (1u64 << 53) as f64;
        let u2 = (splitmix(&mut st) >> 11) as f64 / (1u64 << 53) as f64;
        let r = (-2.0 * u1.ln()).sqrt();
        out.push(r * (2.0 * std::f64::consts::PI * u2).cos());
        if out.len() < n {
            out.push(r * (2.0 * std::f64::consts::PI * u2).sin());
        }
    }
    out
}

/// `n` uniform samples in [0, 1).
#[must_use]
pub fn uniform(n: usize) -> Vec<f64> {
    let mut st = STATE.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
    (0..n)
        .map(|_| (splitmix(&mut st) >> 11) as f64 / (1u64 << 53) as f64)
        .collect()
}
