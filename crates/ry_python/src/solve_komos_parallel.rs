//! `solveKOMOsParallel`: many KOMO problems solved at once with the GIL released.

use crate::errors::{guard, write, CoreError};
use crate::komo::{restore_komo, PyKomo};
use crate::nlp_solver::default_options;
use crate::signals::SignalWatch;
use crate::solver_return::PySolverReturn;
use pyo3::prelude::*;

/// Solves many KOMO problems at once on `threads` threads (0: one per core) with the GIL
/// released, each from its initialization sample with the default solver; every problem
/// is left at its solution (`getPath`). Returns the results in input order. Use it for
/// batches of IK problems (many targets). Ctrl-C stops every worker before its next
/// evaluation and raises KeyboardInterrupt.
#[pyfunction]
#[pyo3(signature = (komos, threads = 0, stopTolerance = None))]
pub(crate) fn solveKOMOsParallel(
    py: Python<'_>,
    komos: Vec<Bound<'_, PyKomo>>,
    threads: usize,
    stopTolerance: Option<f64>,
) -> PyResult<Vec<PySolverReturn>> {
    // Take every problem out of its Python object: the objects are not borrowed while the
    // workers run, and each raises a RyError naming this call meanwhile.
    let mut problems: Vec<ry_komo::Komo> = Vec::with_capacity(komos.len());
    for (i, k) in komos.iter().enumerate() {
        match write(k, "the KOMO").and_then(|mut k| k.take_for("solveKOMOsParallel")) {
            Ok(p) => problems.push(p),
            Err(e) => {
                let duplicate = komos.iter().take(i).any(|earlier| earlier.is(k));
                for (k, p) in komos.iter().zip(problems.drain(..)) {
                    restore_komo(k, p)?;
                }
                if duplicate {
                    return Err(crate::errors::RyError::new_err(format!(
                        "solveKOMOsParallel: KOMO {i} is the same object as an earlier one; each problem may be given once"
                    )));
                }
                return Err(e);
            }
        }
    }
    let mut options = default_options(0);
    if let Some(t) = stopTolerance {
        options.stop_tolerance = t;
    }
    // This thread watches for Ctrl-C while the workers run (only the main thread gets it).
    let signals = SignalWatch::new();
    let interrupt = signals.interrupt();
    let results = {
        let mut refs: Vec<&mut ry_komo::Komo> = problems.iter_mut().collect();
        py.detach(|| {
            guard(|| {
                Ok(ry_komo::solve_parallel(
                    &mut refs,
                    threads,
                    &options,
                    Some(&interrupt),
                ))
            })
        })
    };
    for (k, p) in komos.iter().zip(problems) {
        restore_komo(k, p)?;
    }
    if let Some(e) = signals.take() {
        return Err(e);
    }
    results?
        .into_iter()
        .map(|r| {
            r.map(PySolverReturn::new)
                .map_err(|e| PyErr::from(CoreError::from(e)))
        })
        .collect()
}
