//! `rnd_seed`, `rnd_seed_random`: the seed of the random initializations.

use pyo3::prelude::*;

/// Reseeds the random source of initializations.
#[pyfunction]
pub(crate) fn rnd_seed(s: u64) {
    ry_komo::rng::seed(s);
}

/// Seeds the random source from the clock.
#[pyfunction]
pub(crate) fn rnd_seed_random() {
    ry_komo::rng::seed_random();
}
