//! Clarabel as the sparse QP engine. `G z <= h` becomes Clarabel's `A z + s = b`,
//! `s ∈ R^m_+`, with `A = G`, `b = h`; Clarabel's dual `z` is our `λ`.
//!
//! The solver object is kept between calls: when `P` and `G` have the same sparsity
//! pattern as in the previous call (the usual case within one SQP solve), the data are
//! overwritten with `update_P/update_A/update_q/update_b`, which keeps Clarabel's
//! equilibration and KKT symbolic structure (AMD ordering, elimination tree) instead of
//! rebuilding them. Presolve and zero dropping are disabled for that reason (Clarabel
//! refuses data updates otherwise).

use std::panic::{catch_unwind, AssertUnwindSafe};

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};

use super::{Qp, QpSolution, QpStatus};
use crate::linalg::Csr;

/// Cached Clarabel solver plus the pattern it was set up with.
#[derive(Default)]
pub(crate) struct ClarabelQp {
    solver: Option<DefaultSolver<f64>>,
    p_colptr: Vec<usize>,
    p_rowidx: Vec<usize>,
    a_colptr: Vec<usize>,
    a_rowidx: Vec<usize>,
    m: usize,
    gt: Csr,
    pub(crate) setups: usize,
    pub(crate) updates: usize,
}

impl std::fmt::Debug for ClarabelQp {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ClarabelQp")
            .field("cached", &self.solver.is_some())
            .field("setups", &self.setups)
            .field("updates", &self.updates)
            .finish_non_exhaustive()
    }
}

fn settings() -> DefaultSettings<f64> {
    DefaultSettings {
        verbose: false,
        presolve_enable: false,
        input_sparse_dropzeros: false,
        max_iter: 100,
        ..DefaultSettings::default()
    }
}

impl ClarabelQp {
    /// Solves `qp` into `sol`.
    pub(crate) fn solve(&mut self, qp: &Qp, sol: &mut QpSolution) -> QpStatus {
        let n = qp.n();
        let m = qp.m();
        qp.g.transpose_into(&mut self.gt);
        let same_pattern = self.solver.is_some()
            && self.m == m
            && self.p_colptr == qp.p.colptr
            && self.p_rowidx == qp.p.rowidx
            && self.a_colptr == self.gt.ptr
            && self.a_rowidx == self.gt.idx;
        let gt = &self.gt;
        let mut updated = false;
        if same_pattern {
            if let Some(solver) = self.solver.as_mut() {
                let res = catch_unwind(AssertUnwindSafe(|| {
                    solver.update_P(&qp.p.val)?;
                    solver.update_A(&gt.val)?;
                    solver.update_q(&qp.q)?;
                    solver.update_b(&qp.h)
                }));
                updated = matches!(res, Ok(Ok(())));
            }
        }
        if updated {
            self.updates += 1;
        } else {
            self.solver = None;
            let built = catch_unwind(AssertUnwindSafe(|| {
                let p = CscMatrix::new(n, n, qp.p.colptr.clone(), qp.p.rowidx.clone(), qp.p.val.clone());
                let a = CscMatrix::new(m, n, gt.ptr.clone(), gt.idx.clone(), gt.val.clone());
                let cones = [SupportedConeT::NonnegativeConeT(m)];
                DefaultSolver::new(&p, &qp.q, &a, &qp.h, &cones, settings())
            }));
            match built {
                Ok(Ok(s)) => {
                    self.solver = Some(s);
                    self.m = m;
                    self.p_colptr.clone_from(&qp.p.colptr);
                    self.p_rowidx.clone_from(&qp.p.rowidx);
                    self.a_colptr.clone_from(&self.gt.ptr);
                    self.a_rowidx.clone_from(&self.gt.idx);
                    self.setups += 1;
                }
                _ => return QpStatus::Failed,
            }
        }
        let Some(solver) = self.solver.as_mut() else {
            return QpStatus::Failed;
        };
        let ran = catch_unwind(AssertUnwindSafe(|| solver.solve()));
        if ran.is_err() {
            self.solver = None;
            return QpStatus::Failed;
        }
        let s = &solver.solution;
        sol.z.clear();
        sol.z.extend_from_slice(&s.x);
        sol.lambda.clear();
        sol.lambda.extend_from_slice(&s.z);
        let finite = sol.z.iter().chain(&sol.lambda).all(|v| v.is_finite());
        match s.status {
            SolverStatus::Solved if finite && sol.z.len() == n && sol.lambda.len() == m => QpStatus::Solved,
            SolverStatus::AlmostSolved | SolverStatus::MaxIterations | SolverStatus::InsufficientProgress
                if finite && sol.z.len() == n && sol.lambda.len() == m =>
            {
                QpStatus::Inaccurate
            }
            _ => QpStatus::Failed,
        }
    }
}
