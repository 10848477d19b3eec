//! `robotic_rs._native`: the PyO3 binding of robotic-rs.
//!
//! A thin layer: argument checks and conversions (`conv`), the exception tree (`errors`),
//! one module per Python class or group (`config`, `frame`, `komo`, `render`, `sim`).
//! Algorithms live in the core crates.

#![allow(non_snake_case, reason = "Python names are robotic's camelCase exactly")]

mod config;
mod conv;
mod errors;
mod features;
mod frame;
mod komo;
mod render;
mod sim;

use pyo3::prelude::*;

/// The native module.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<config::Config>()?;
    m.add_class::<frame::Frame>()?;
    m.add_class::<komo::Komo>()?;
    m.add_class::<komo::Nlpy>()?;
    m.add_class::<komo::NlpFactory>()?;
    m.add_class::<komo::NlpSolver>()?;
    m.add_class::<komo::PySolverReturn>()?;
    m.add_function(wrap_pyfunction!(komo::rnd_seed, m)?)?;
    m.add_function(wrap_pyfunction!(komo::solveKOMOsParallel, m)?)?;
    m.add_function(wrap_pyfunction!(komo::rnd_seed_random, m)?)?;
    render::register(m)?;
    sim::register(m)?;
    errors::register(m)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
