//! Solves a small constrained NLP written against the [`ry_optim::Nlp`] trait:
//! min (x-1)² + (y-1)² subject to x + y - 1 <= 0 and x - y - 0.2 = 0.
//!
//! `cargo run -p ry_optim --example solve_nlp`

use ry_optim::{Method, Nlp, ObjectiveType, OptimError, Solver, SolverOptions, SparseJacobian};

#[derive(Debug)]
struct Textbook;

impl Nlp for Textbook {
    fn dimension(&self) -> usize {
        2
    }
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (vec![-2.0, -2.0], vec![2.0, 2.0])
    }
    fn feature_types(&self) -> Vec<ObjectiveType> {
        vec![
            ObjectiveType::Sos,
            ObjectiveType::Sos,
            ObjectiveType::Ineq,
            ObjectiveType::Eq,
        ]
    }
    fn evaluate(
        &mut self,
        x: &[f64],
        phi: &mut Vec<f64>,
        jac: &mut SparseJacobian,
    ) -> Result<(), OptimError> {
        phi.extend([x[0] - 1.0, x[1] - 1.0, x[0] + x[1] - 1.0, x[0] - x[1] - 0.2]);
        // Non-zeros of the Jacobian as (row, column, value).
        jac.triplets.extend([
            (0, 0, 1.0),
            (1, 1, 1.0),
            (2, 0, 1.0),
            (2, 1, 1.0),
            (3, 0, 1.0),
            (3, 1, -1.0),
        ]);
        Ok(())
    }
    fn initialization(&mut self) -> Vec<f64> {
        vec![0.0, 0.0]
    }
}

fn main() -> Result<(), OptimError> {
    for method in [Method::Sqp, Method::AugmentedLag] {
        let mut options = SolverOptions::with_method(method);
        options.verbose = 0;
        let mut solver = Solver::new(options);
        let ret = solver.solve(&mut Textbook, None)?;
        println!(
            "{method:?}: x = {:?}, eq {:.1e}, ineq {:.1e}, {} evaluations, feasible {}",
            ret.x, ret.eq, ret.ineq, ret.evals, ret.feasible
        );
    }
    Ok(())
}
