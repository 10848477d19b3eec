//! A running solve stops when its `Interrupt` says so, before the next evaluation, with
//! `OptimError::Interrupted` naming how far it got; without a request it runs as usual.

#![allow(clippy::unwrap_used, reason = "tests fail loudly")]

use ry_optim::{Interrupt, Method, Nlp, ObjectiveType, OptimError, Solver, SolverOptions, SparseJacobian};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

/// The Rosenbrock valley as sum of squares: many iterations from (-1.2, 1).
struct Rosenbrock {
    evals: Arc<AtomicUsize>,
}

impl Nlp for Rosenbrock {
    fn dimension(&self) -> usize {
        2
    }
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (vec![-10.0; 2], vec![10.0; 2])
    }
    fn feature_types(&self) -> Vec<ObjectiveType> {
        vec![ObjectiveType::Sos; 2]
    }
    fn evaluate(
        &mut self,
        x: &[f64],
        phi: &mut Vec<f64>,
        jac: &mut SparseJacobian,
    ) -> Result<(), OptimError> {
        self.evals.fetch_add(1, Ordering::Relaxed);
        phi.extend([10.0 * (x[1] - x[0] * x[0]), 1.0 - x[0]]);
        jac.push(0, 0, -20.0 * x[0]);
        jac.push(0, 1, 10.0);
        jac.push(1, 0, -1.0);
        Ok(())
    }
    fn initialization(&mut self) -> Vec<f64> {
        vec![-1.2, 1.0]
    }
}

fn options() -> SolverOptions {
    SolverOptions {
        method: Method::Newton,
        ..SolverOptions::quiet()
    }
}

#[test]
fn an_interrupt_stops_the_solve_before_the_next_evaluation() {
    let evals = Arc::new(AtomicUsize::new(0));
    let seen = Arc::clone(&evals);
    let mut solver = Solver::new(options());
    // Stop once three evaluations have run.
    solver.set_interrupt(Some(Interrupt::new(move || seen.load(Ordering::Relaxed) >= 3)));
    let mut problem = Rosenbrock {
        evals: Arc::clone(&evals),
    };
    match solver.solve(&mut problem, None) {
        Err(OptimError::Interrupted { evals: done }) => assert_eq!(done, 3),
        other => panic!("expected Interrupted, got {other:?}"),
    }
    assert_eq!(evals.load(Ordering::Relaxed), 3);
    assert_eq!(
        OptimError::Interrupted { evals: 3 }.to_string(),
        "the solve was interrupted after 3 evaluations"
    );
}

#[test]
fn an_interrupt_that_never_fires_changes_nothing() {
    let run = |interrupt: Option<Interrupt>| {
        let mut solver = Solver::new(options());
        solver.set_interrupt(interrupt);
        let mut problem = Rosenbrock {
            evals: Arc::new(AtomicUsize::new(0)),
        };
        solver.solve(&mut problem, None).unwrap()
    };
    let plain = run(None);
    let asked = run(Some(Interrupt::new(|| false)));
    assert_eq!(plain.x, asked.x);
    assert_eq!(plain.evals, asked.evals);
    assert!(plain.evals > 3, "the interrupt test above stops a longer run");
}
