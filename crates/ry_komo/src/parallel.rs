//! [`solve_parallel`]: many KOMO problems solved at once on a few threads (batches of IK
//! problems, many targets), each left at its solution.

use crate::{Komo, KomoNlp};
use ry_optim::{Nlp, OptimError, Solver, SolverOptions, SolverReturn};

/// Solves every problem with `options` on `threads` threads (0: one per core), each from
/// its initialization sample, and leaves each at its solution. Returns the results in
/// input order.
///
/// The initialization noise comes from the process-wide generator ([`crate::rng`]); it is
/// drawn in input order before the threads start, so results do not depend on thread
/// scheduling.
#[must_use = "the results say which problems were solved"]
pub fn solve_parallel(
    problems: &mut [&mut Komo],
    threads: usize,
    options: &SolverOptions,
) -> Vec<Result<SolverReturn, OptimError>> {
    let starts: Vec<Vec<f64>> = problems
        .iter_mut()
        .map(|k| KomoNlp::new(k).initialization())
        .collect();
    let threads = if threads == 0 {
        std::thread::available_parallelism().map_or(1, std::num::NonZero::get)
    } else {
        threads
    };
    let chunk = problems.len().div_ceil(threads.max(1)).max(1);
    let mut out: Vec<Option<Result<SolverReturn, OptimError>>> = (0..problems.len()).map(|_| None).collect();
    std::thread::scope(|s| {
        for ((ps, xs), os) in problems
            .chunks_mut(chunk)
            .zip(starts.chunks(chunk))
            .zip(out.chunks_mut(chunk))
        {
            let options = options.clone();
            s.spawn(move || {
                let mut solver = Solver::new(options);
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
}
