//! Ctrl-C during long native calls.
//!
//! Python runs its signal handlers (Ctrl-C → `KeyboardInterrupt`) only when the main
//! thread executes Python code or asks for them. A solve that runs with the GIL released
//! therefore asks, through the solver's [`ry_optim::Interrupt`]: at most every
//! [`CHECK_EVERY`], before an evaluation of the problem, it takes the GIL and runs the
//! handlers. A handler that raises stops the solve; its exception is kept and raised
//! once the solve has returned, so Ctrl-C comes out as `KeyboardInterrupt`.

use pyo3::prelude::*;
use std::sync::{Arc, Mutex, PoisonError};
use std::time::{Duration, Instant};

/// How often a running solve asks for signals (well within the 100 ms a person notices).
pub(crate) const CHECK_EVERY: Duration = Duration::from_millis(40);

#[derive(Debug)]
struct Shared {
    pending: Option<PyErr>,
    last_check: Instant,
}

/// The signal check of one native call.
#[derive(Debug, Clone)]
pub(crate) struct SignalWatch(Arc<Mutex<Shared>>);

impl SignalWatch {
    pub(crate) fn new() -> Self {
        Self(Arc::new(Mutex::new(Shared {
            pending: None,
            last_check: Instant::now(),
        })))
    }

    /// The interrupt to give the solver.
    pub(crate) fn interrupt(&self) -> ry_optim::Interrupt {
        let watch = self.clone();
        ry_optim::Interrupt::new(move || watch.check(false))
    }

    /// Runs the signal handlers if [`CHECK_EVERY`] has passed (or `now`); `true` once one
    /// has raised.
    pub(crate) fn check(&self, now: bool) -> bool {
        {
            let mut shared = self.0.lock().unwrap_or_else(PoisonError::into_inner);
            if shared.pending.is_some() {
                return true;
            }
            if !now && shared.last_check.elapsed() < CHECK_EVERY {
                return false;
            }
            shared.last_check = Instant::now();
        }
        // Not holding the lock while waiting for the GIL. Only the main thread runs
        // handlers; on other threads this returns at once.
        match Python::attach(|py| py.check_signals()) {
            Ok(()) => false,
            Err(e) => {
                self.0.lock().unwrap_or_else(PoisonError::into_inner).pending = Some(e);
                true
            }
        }
    }

    /// The exception a signal handler raised, if any.
    pub(crate) fn take(&self) -> Option<PyErr> {
        self.0
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .pending
            .take()
    }
}
