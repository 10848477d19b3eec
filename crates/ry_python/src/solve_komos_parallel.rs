//! `solveKOMOsParallel`: many KOMO problems solved at once with the GIL released.

use crate::errors::CoreError;
use crate::komo::PyKomo;
use crate::nlp_solver::default_options;
use crate::solver_return::PySolverReturn;
use pyo3::prelude::*;

/// Solves many KOMO problems at once on `threads` threads (0: one per core) with the GIL
/// released, each from its initialization sample with the default solver; every problem
/// is left at its solution (`getPath`). Returns the results in input order. Use it for
/// batches of IK problems (many targets).
#[pyfunction]
#[pyo3(signature = (komos, threads = 0, stopTolerance = None))]
pub(crate) fn solveKOMOsParallel(
    py: Python<'_>,
    komos: Vec<Bound<'_, PyKomo>>,
    threads: usize,
    stopTolerance: Option<f64>,
) -> PyResult<Vec<PySolverReturn>> {
    let mut guards: Vec<PyRefMut<'_, PyKomo>> = komos
        .iter()
        .map(|k| {
            k.try_borrow_mut().map_err(|e| {
                crate::errors::RyError::new_err(format!("solveKOMOsParallel: {e} (the same KOMO twice?)"))
            })
        })
        .collect::<PyResult<_>>()?;
    let mut problems: Vec<&mut ry_komo::Komo> = Vec::with_capacity(guards.len());
    for g in &mut guards {
        problems.push(g.get()?);
    }
    let mut options = default_options(0);
    if let Some(t) = stopTolerance {
        options.stop_tolerance = t;
    }
    let results = py.detach(|| ry_komo::solve_parallel(&mut problems, threads, &options));
    results
        .into_iter()
        .map(|r| {
            r.map(|inner| PySolverReturn { inner })
                .map_err(|e| PyErr::from(CoreError::from(e)))
        })
        .collect()
}
