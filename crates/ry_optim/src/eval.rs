//! The solvers' view of a problem: [`Problem`] wraps an [`Nlp`], checks every evaluation
//! against the signature, counts and traces evaluations, and stores the result of one
//! evaluation as a [`Point`] (features, Jacobian in CSR, optional f-Hessian, error sums).

use crate::linalg::Csr;
use crate::nlp::{summarize_errors, Nlp, ObjectiveType, SparseMatrix};
use crate::OptimError;

/// One evaluated point.
#[derive(Clone, Debug, Default)]
pub(crate) struct Point {
    pub(crate) x: Vec<f64>,
    pub(crate) phi: Vec<f64>,
    pub(crate) jac: Csr,
    /// Upper triangle of the symmetrized f-Hessian, one CSR row per column.
    pub(crate) f_hess: Option<Csr>,
    /// `[f, sos, ineq, eq]`.
    pub(crate) errs: [f64; 4],
    /// False if `phi`, the Jacobian or the f-Hessian hold NaN or infinite values.
    pub(crate) finite: bool,
}

impl Point {
    /// `f + sos`.
    pub(crate) fn cost(&self) -> f64 {
        self.errs[0] + self.errs[1]
    }
    /// `ineq + eq`.
    pub(crate) fn violation(&self) -> f64 {
        self.errs[2] + self.errs[3]
    }
}

/// The problem signature plus evaluation bookkeeping.
pub(crate) struct Problem<'a> {
    nlp: &'a mut dyn Nlp,
    pub(crate) n: usize,
    pub(crate) m: usize,
    pub(crate) types: Vec<ObjectiveType>,
    pub(crate) lo: Vec<f64>,
    pub(crate) hi: Vec<f64>,
    /// Coordinate `i` is bounded iff `lo[i] <= hi[i]`.
    pub(crate) bounded: Vec<bool>,
    pub(crate) has_f: bool,
    pub(crate) evals: usize,
    finite_difference: f64,
    phi_buf: Vec<f64>,
    jac_buf: SparseMatrix,
    fd_phi: Vec<f64>,
    fd_x: Vec<f64>,
    trace_x: Option<&'a mut Vec<Vec<f64>>>,
    trace_errs: Option<&'a mut Vec<[f64; 4]>>,
}

impl<'a> Problem<'a> {
    /// Reads and checks the signature of `nlp`.
    pub(crate) fn new(
        nlp: &'a mut dyn Nlp,
        finite_difference: f64,
        trace_x: Option<&'a mut Vec<Vec<f64>>>,
        trace_errs: Option<&'a mut Vec<[f64; 4]>>,
    ) -> Result<Self, OptimError> {
        let n = nlp.dimension();
        let types = nlp.feature_types();
        let m = types.len();
        let (mut lo, mut hi) = nlp.bounds();
        if lo.is_empty() && hi.is_empty() {
            lo = vec![0.0; n];
            hi = vec![-1.0; n];
        }
        if lo.len() != n {
            return Err(OptimError::DimensionMismatch {
                what: "bounds (lower)",
                expected: n,
                got: lo.len(),
            });
        }
        if hi.len() != n {
            return Err(OptimError::DimensionMismatch {
                what: "bounds (upper)",
                expected: n,
                got: hi.len(),
            });
        }
        // NaN bounds compare false and so count as unbounded.
        let bounded = lo.iter().zip(&hi).map(|(l, h)| l <= h).collect();
        let has_f = types.contains(&ObjectiveType::F);
        Ok(Self {
            nlp,
            n,
            m,
            types,
            lo,
            hi,
            bounded,
            has_f,
            evals: 0,
            finite_difference,
            phi_buf: Vec::with_capacity(m),
            jac_buf: SparseMatrix::new(m, n),
            fd_phi: Vec::new(),
            fd_x: Vec::new(),
            trace_x,
            trace_errs,
        })
    }

    /// Number of entries of the given types.
    pub(crate) fn count(&self, pred: impl Fn(ObjectiveType) -> bool) -> usize {
        self.types.iter().filter(|&&t| pred(t)).count()
    }

    /// Clips `x` into the bounds (bounded coordinates only).
    pub(crate) fn clip(&self, x: &mut [f64]) {
        for (i, xi) in x.iter_mut().enumerate() {
            if self.bounded[i] {
                *xi = xi.max(self.lo[i]).min(self.hi[i]);
            }
        }
    }

    /// The problem's default start point, checked for length.
    pub(crate) fn initialization(&mut self) -> Result<Vec<f64>, OptimError> {
        let x = self.nlp.initialization();
        if x.len() != self.n {
            return Err(OptimError::DimensionMismatch {
                what: "initialization",
                expected: self.n,
                got: x.len(),
            });
        }
        Ok(x)
    }

    /// Evaluates at `x` into `out`. Returns `Ok(out.finite)`; a non-finite evaluation is
    /// not an error (line searches reject such points).
    pub(crate) fn evaluate(&mut self, x: &[f64], out: &mut Point) -> Result<bool, OptimError> {
        let (n, m) = (self.n, self.m);
        self.phi_buf.clear();
        self.jac_buf.reset(m, n);
        self.nlp.evaluate(x, &mut self.phi_buf, &mut self.jac_buf)?;
        self.evals += 1;
        if self.phi_buf.len() != m {
            return Err(OptimError::DimensionMismatch {
                what: "phi",
                expected: m,
                got: self.phi_buf.len(),
            });
        }
        if self.finite_difference > 0.0 {
            self.finite_difference_jacobian(x)?;
        }
        out.x.clear();
        out.x.extend_from_slice(x);
        out.phi.clear();
        out.phi.extend_from_slice(&self.phi_buf);
        out.jac
            .assign_triplets("Jacobian", m, n, &self.jac_buf.triplets)?;
        out.finite = self.phi_buf.iter().all(|v| v.is_finite()) && out.jac.first_non_finite().is_none();
        out.f_hess = None;
        if self.has_f {
            if let Some(h) = self.nlp.f_hessian(x) {
                let mut upper = Vec::with_capacity(h.triplets.len());
                for &(r, c, v) in &h.triplets {
                    if r >= n || c >= n {
                        return Err(OptimError::SparseIndex {
                            what: "f-Hessian",
                            row: r,
                            col: c,
                            rows: n,
                            cols: n,
                        });
                    }
                    // Row of the by-column CSR = column index; entry of (H + Hᵀ)/2.
                    let w = if r == c { v } else { 0.5 * v };
                    upper.push((r.max(c), r.min(c), w));
                }
                let mut csr = Csr::default();
                csr.assign_triplets("f-Hessian", n, n, &upper)?;
                if csr.first_non_finite().is_some() {
                    out.finite = false;
                }
                out.f_hess = Some(csr);
            }
        }
        out.errs = summarize_errors(&self.types, &out.phi);
        if let Some(t) = self.trace_x.as_deref_mut() {
            t.push(x.to_vec());
        }
        if let Some(t) = self.trace_errs.as_deref_mut() {
            t.push(out.errs);
        }
        Ok(out.finite)
    }

    /// Replaces the Jacobian in `jac_buf` by forward differences of `phi`.
    fn finite_difference_jacobian(&mut self, x: &[f64]) -> Result<(), OptimError> {
        let (n, m) = (self.n, self.m);
        let eps = self.finite_difference;
        self.fd_x.clear();
        self.fd_x.extend_from_slice(x);
        let mut triplets = Vec::new();
        let mut scratch = SparseMatrix::new(m, n);
        for j in 0..n {
            let xj = self.fd_x[j];
            self.fd_x[j] = xj + eps;
            self.fd_phi.clear();
            scratch.reset(m, n);
            self.nlp.evaluate(&self.fd_x, &mut self.fd_phi, &mut scratch)?;
            self.fd_x[j] = xj;
            if self.fd_phi.len() != m {
                return Err(OptimError::DimensionMismatch {
                    what: "phi",
                    expected: m,
                    got: self.fd_phi.len(),
                });
            }
            for (i, (&p1, &p0)) in self.fd_phi.iter().zip(&self.phi_buf).enumerate() {
                let d = (p1 - p0) / eps;
                if d != 0.0 {
                    triplets.push((i, j, d));
                }
            }
        }
        self.jac_buf.triplets = triplets;
        Ok(())
    }
}
