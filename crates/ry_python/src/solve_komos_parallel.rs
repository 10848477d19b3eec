//! `solveKOMOsParallel`: many KOMO problems solved at once with the GIL released.

use crate::errors::CoreError;
use crate::komo::PyKomo;
use crate::nlp_solver::default_options;
use crate::solver_return::PySolverReturn;
use pyo3::prelude::*;
use ry_komo::KomoNlp;
use ry_optim::{Nlp, OptimError};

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
    // The initialization noise comes from the process-wide generator: draw it in input
    // order before going parallel, so results do not depend on thread scheduling.
    let starts: Vec<Vec<f64>> = problems
        .iter_mut()
        .map(|k| KomoNlp::new(k).initialization())
        .collect();
    let threads = if threads == 0 {
        std::thread::available_parallelism().map_or(1, std::num::NonZero::get)
    } else {
        threads
    };
    let mut options = default_options(0);
    if let Some(t) = stopTolerance {
        options.stop_tolerance = t;
    }
    let results: Vec<Result<ry_optim::SolverReturn, OptimError>> = py.detach(|| {
        let chunk = problems.len().div_ceil(threads.max(1)).max(1);
        let mut out: Vec<Option<Result<ry_optim::SolverReturn, OptimError>>> =
            (0..problems.len()).map(|_| None).collect();
        std::thread::scope(|s| {
            for ((ps, xs), os) in problems
                .chunks_mut(chunk)
                .zip(starts.chunks(chunk))
                .zip(out.chunks_mut(chunk))
            {
                let options = options.clone();
                s.spawn(move || {
                    let mut solver = ry_optim::Solver::new(options);
                    solver.set_tracing(false, false);
                    for ((k, x0), o) in ps.iter_mut().zip(xs).zip(os.iter_mut()) {
                        let mut nlp = KomoNlp::new(k);
                        let r = solver.solve(&mut nlp, Some(x0));
                        if let Ok(ret) = &r {
                            let _ = nlp.komo.set_x(&ret.x);
                        }
                        *o = Some(r);
                    }
                });
            }
        });
        out.into_iter()
            .map(|o| {
                o.unwrap_or_else(|| {
                    Err(OptimError::Evaluation {
                        message: "worker thread did not run".into(),
                    })
                })
            })
            .collect()
    });
    results
        .into_iter()
        .map(|r| {
            r.map(|inner| PySolverReturn { inner })
                .map_err(|e| PyErr::from(CoreError::from(e)))
        })
        .collect()
}
