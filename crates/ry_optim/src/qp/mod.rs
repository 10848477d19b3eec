//! Convex QPs in inequality form,
//!
//! ```text
//!   minimize ½ zᵀ P z + qᵀ z   subject to   G z <= h,
//! ```
//!
//! and the two engines that solve them: [`clarabel`] (sparse interior point, the general
//! path) and [`dense`] (a small dense Mehrotra interior point for QPs of a few dozen
//! variables, where Clarabel's setup would dominate). [`QpEngine`] picks one per
//! [`QpBackend`].

pub(crate) mod clarabel;
pub(crate) mod dense;

use crate::linalg::{Csr, SymUpper};
use crate::options::{DENSE_QP_MAX_ROWS, DENSE_QP_MAX_VARS};
use crate::QpBackend;

/// QP data: `P` (upper triangle, PSD), `q`, `G` (rows), `h`.
#[derive(Clone, Debug, Default)]
pub(crate) struct Qp {
    pub(crate) p: SymUpper,
    pub(crate) q: Vec<f64>,
    pub(crate) g: Csr,
    pub(crate) h: Vec<f64>,
}

impl Qp {
    pub(crate) fn n(&self) -> usize {
        self.q.len()
    }
    pub(crate) fn m(&self) -> usize {
        self.h.len()
    }
}

/// Outcome quality of a QP solve.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum QpStatus {
    Solved,
    /// Usable, but the tolerances were not all met.
    Inaccurate,
    Failed,
}

/// Primal solution `z` and multipliers `lambda >= 0` with `P z + q + Gᵀ lambda = 0`.
#[derive(Clone, Debug, Default)]
pub(crate) struct QpSolution {
    pub(crate) z: Vec<f64>,
    pub(crate) lambda: Vec<f64>,
    pub(crate) status: Option<QpStatus>,
}

/// Dispatches QPs to the dense solver or to Clarabel and keeps their workspaces.
#[derive(Debug, Default)]
pub(crate) struct QpEngine {
    backend: QpBackend,
    dense: dense::DenseIpm,
    clarabel: clarabel::ClarabelQp,
    pub(crate) dense_failures: usize,
    /// QP solves so far.
    pub(crate) solves: usize,
    /// Seconds spent in QP solves.
    pub(crate) secs: f64,
}

impl QpEngine {
    pub(crate) fn new(backend: QpBackend) -> Self {
        Self {
            backend,
            ..Self::default()
        }
    }

    /// Solves `qp` into `sol`; on a failure of the dense engine, Clarabel retries.
    pub(crate) fn solve(&mut self, qp: &Qp, sol: &mut QpSolution) -> QpStatus {
        let t0 = std::time::Instant::now();
        self.solves += 1;
        let st = self.solve_inner(qp, sol);
        self.secs += t0.elapsed().as_secs_f64();
        st
    }

    fn solve_inner(&mut self, qp: &Qp, sol: &mut QpSolution) -> QpStatus {
        let use_dense = match self.backend {
            QpBackend::Dense => true,
            QpBackend::Clarabel => false,
            QpBackend::Auto => qp.n() <= DENSE_QP_MAX_VARS && qp.m() <= DENSE_QP_MAX_ROWS,
        };
        let status = if use_dense {
            let s = self.dense.solve(qp, sol);
            if s != QpStatus::Solved {
                self.dense_failures += 1;
            }
            if s == QpStatus::Failed && self.backend == QpBackend::Auto {
                self.clarabel.solve(qp, sol)
            } else {
                s
            }
        } else {
            self.clarabel.solve(qp, sol)
        };
        sol.status = Some(status);
        status
    }

    /// `(fresh setups, data updates)` of the Clarabel engine so far.
    pub(crate) fn clarabel_stats(&self) -> (usize, usize) {
        (self.clarabel.setups, self.clarabel.updates)
    }
}
