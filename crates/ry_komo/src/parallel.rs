//! [`solve_parallel`]: many KOMO problems solved at once on a few threads (batches of IK
//! problems, many targets), each left at its solution.

use crate::{Komo, KomoNlp};
use ry_optim::{Interrupt, Nlp, OptimError, Solver, SolverOptions, SolverReturn};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::Duration;

/// Solves every problem with `options` on `threads` threads (0: one per core), each from
/// its initialization sample, and leaves each at its solution. Returns the results in
/// input order.
///
/// The initialization noise comes from the process-wide generator ([`crate::rng`]); it is
/// drawn in input order before the threads start, so results do not depend on thread
/// scheduling.
///
/// While the workers run, the calling thread asks `interrupt` every 10 ms (Python's
/// signal handlers run only on the main thread, which is the caller); once it answers
/// true, every worker stops before its next evaluation with [`OptimError::Interrupted`].
/// A worker that panics (a bug) ends its problems with an error instead of the process.
#[must_use = "the results say which problems were solved"]
pub fn solve_parallel(
    problems: &mut [&mut Komo],
    threads: usize,
    options: &SolverOptions,
    interrupt: Option<&Interrupt>,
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
    let stop = Arc::new(AtomicBool::new(false));
    let running = AtomicUsize::new(0);
    std::thread::scope(|s| {
        for ((ps, xs), os) in problems
            .chunks_mut(chunk)
            .zip(starts.chunks(chunk))
            .zip(out.chunks_mut(chunk))
        {
            let options = options.clone();
            let stop = Arc::clone(&stop);
            let running = &running;
            running.fetch_add(1, Ordering::SeqCst);
            s.spawn(move || {
                let _running = Running(running);
                let mut solver = Solver::new(options);
                solver.set_tracing(false, false);
                solver.set_interrupt(Some(Interrupt::new(move || stop.load(Ordering::Relaxed))));
                for ((k, x0), o) in ps.iter_mut().zip(xs).zip(os.iter_mut()) {
                    let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                        let mut nlp = KomoNlp::new(k);
                        let r = solver.solve(&mut nlp, Some(x0));
                        if let Ok(ret) = &r {
                            let _ = nlp.komo.set_x(&ret.x);
                        }
                        r
                    }));
                    *o = Some(r.unwrap_or_else(|_| {
                        Err(OptimError::Evaluation {
                            message: "internal error (please report): the solver thread panicked".into(),
                        })
                    }));
                }
            });
        }
        if let Some(interrupt) = interrupt {
            while running.load(Ordering::SeqCst) > 0 {
                std::thread::sleep(Duration::from_millis(10));
                if interrupt.requested() {
                    stop.store(true, Ordering::Relaxed);
                }
            }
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

/// Counts a worker as running until it ends, also by a panic.
struct Running<'a>(&'a AtomicUsize);

impl Drop for Running<'_> {
    fn drop(&mut self) {
        self.0.fetch_sub(1, Ordering::SeqCst);
    }
}
