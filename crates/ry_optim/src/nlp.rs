//! The problem interface: [`Nlp`], its feature types and sparse Jacobians, and the
//! checks every implementation should pass ([`check_jacobian`]).
//!
//! An NLP maps a decision vector `x ∈ R^n` to a feature vector `phi(x) ∈ R^m` whose
//! entries are typed by [`ObjectiveType`]:
//!
//! ```text
//!   minimize    sum_{f} phi_i(x) + sum_{sos} phi_i(x)^2
//!   subject to  phi_i(x) = 0   (eq)        phi_i(x) <= 0   (ineq, ineqB, ineqP)
//!               lo <= x <= hi  (coordinates with lo > hi are unbounded)
//! ```

use crate::OptimError;

/// The type of one feature entry (RAI's `OT`; the discriminants are RAI's values).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ObjectiveType {
    /// Cost term: contributes `phi_i` linearly to the objective.
    F = 0,
    /// Sum-of-squares cost: contributes `phi_i^2`.
    Sos = 1,
    /// Inequality constraint `phi_i <= 0`.
    Ineq = 2,
    /// Equality constraint `phi_i = 0`.
    Eq = 3,
    /// Inequality `phi_i <= 0` that the penalty methods treat by a log barrier.
    IneqB = 4,
    /// Inequality `phi_i <= 0` that the penalty methods treat by a pure penalty.
    IneqP = 5,
    /// Ignored entry.
    None = 6,
}

impl ObjectiveType {
    /// All types, in the order of their RAI values.
    pub const ALL: [ObjectiveType; 7] = [
        ObjectiveType::F,
        ObjectiveType::Sos,
        ObjectiveType::Ineq,
        ObjectiveType::Eq,
        ObjectiveType::IneqB,
        ObjectiveType::IneqP,
        ObjectiveType::None,
    ];

    /// RAI's value of this type.
    #[must_use]
    pub fn value(self) -> i64 {
        self as i64
    }

    /// RAI's name: `"f"`, `"sos"`, `"ineq"`, `"eq"`, `"ineqB"`, `"ineqP"`, `"none"`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            ObjectiveType::F => "f",
            ObjectiveType::Sos => "sos",
            ObjectiveType::Ineq => "ineq",
            ObjectiveType::Eq => "eq",
            ObjectiveType::IneqB => "ineqB",
            ObjectiveType::IneqP => "ineqP",
            ObjectiveType::None => "none",
        }
    }

    /// True for the three inequality types.
    #[must_use]
    pub fn is_inequality(self) -> bool {
        matches!(
            self,
            ObjectiveType::Ineq | ObjectiveType::IneqB | ObjectiveType::IneqP
        )
    }

    /// True for equalities and inequalities.
    #[must_use]
    pub fn is_constraint(self) -> bool {
        self == ObjectiveType::Eq || self.is_inequality()
    }
}

/// The type with RAI value `value` (`f` 0 … `none` 6); the value itself when it names
/// none.
impl TryFrom<i64> for ObjectiveType {
    type Error = i64;

    fn try_from(value: i64) -> Result<ObjectiveType, i64> {
        usize::try_from(value)
            .ok()
            .and_then(|i| ObjectiveType::ALL.get(i).copied())
            .ok_or(value)
    }
}

/// A sparse matrix as a list of `(row, col, value)` triplets; duplicates are summed.
///
/// This is the exchange format of Jacobians (`rows = m` features, `cols = n` variables)
/// and of the optional f-Hessian (`n x n`, all entries of the symmetric matrix, or only
/// one triangle: the solver symmetrizes `(H + H^T) / 2` after summing duplicates,
/// so give both triangles or double the off-diagonal entries of one).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SparseMatrix {
    /// Number of rows.
    pub rows: usize,
    /// Number of columns.
    pub cols: usize,
    /// The entries; order is irrelevant, duplicates are summed.
    pub triplets: Vec<(usize, usize, f64)>,
}

/// The Jacobian type of [`Nlp::evaluate`]: `rows` = number of features, `cols` = dimension.
pub type SparseJacobian = SparseMatrix;

impl SparseMatrix {
    /// An empty (all-zero) `rows x cols` matrix.
    #[must_use]
    pub fn new(rows: usize, cols: usize) -> Self {
        Self {
            rows,
            cols,
            triplets: Vec::new(),
        }
    }

    /// Removes all entries and sets the shape.
    pub fn reset(&mut self, rows: usize, cols: usize) {
        self.rows = rows;
        self.cols = cols;
        self.triplets.clear();
    }

    /// Adds `value` at `(row, col)` (summed with earlier entries there).
    pub fn push(&mut self, row: usize, col: usize, value: f64) {
        self.triplets.push((row, col, value));
    }

    /// Adds a dense row-major block with its top-left corner at `(row0, col0)`,
    /// skipping exact zeros.
    pub fn push_dense_block(&mut self, row0: usize, col0: usize, block_cols: usize, values: &[f64]) {
        if block_cols == 0 {
            return;
        }
        for (k, &v) in values.iter().enumerate() {
            if v != 0.0 {
                self.triplets
                    .push((row0 + k / block_cols, col0 + k % block_cols, v));
            }
        }
    }

    /// A matrix holding the non-zeros of the dense row-major `rows x cols` array `values`.
    ///
    /// # Errors
    /// [`OptimError::DimensionMismatch`] if `values.len() != rows * cols`.
    pub fn from_dense(rows: usize, cols: usize, values: &[f64]) -> Result<Self, OptimError> {
        if values.len() != rows * cols {
            return Err(OptimError::DimensionMismatch {
                what: "dense matrix",
                expected: rows * cols,
                got: values.len(),
            });
        }
        let mut m = Self::new(rows, cols);
        m.push_dense_block(0, 0, cols, values);
        Ok(m)
    }

    /// The dense row-major array (duplicates summed).
    ///
    /// # Errors
    /// [`OptimError::SparseIndex`] if a triplet lies outside the matrix.
    pub fn to_dense(&self) -> Result<Vec<f64>, OptimError> {
        let mut out = vec![0.0; self.rows * self.cols];
        for &(r, c, v) in &self.triplets {
            if r >= self.rows || c >= self.cols {
                return Err(OptimError::SparseIndex {
                    what: "sparse matrix",
                    row: r,
                    col: c,
                    rows: self.rows,
                    cols: self.cols,
                });
            }
            if let Some(e) = out.get_mut(r * self.cols + c) {
                *e += v;
            }
        }
        Ok(out)
    }
}

/// A nonlinear program: dimension, bounds, feature types and the feature evaluation.
///
/// Implementations must be [`Send`] so that a solve can run on another thread (the
/// Python binding releases the GIL; many IK problems are solved in parallel).
pub trait Nlp: Send {
    /// Number of decision variables `n`.
    fn dimension(&self) -> usize;

    /// Lower and upper bounds, each of length `n` (or both empty: unbounded).
    /// A coordinate with `lo > hi` (RAI writes `[0, -1]`) is unbounded; infinite
    /// values are allowed.
    fn bounds(&self) -> (Vec<f64>, Vec<f64>);

    /// One type per entry of `phi`; its length `m` must not change between evaluations.
    fn feature_types(&self) -> Vec<ObjectiveType>;

    /// Evaluates the features at `x`.
    ///
    /// On entry `phi` is empty and `jac` is empty with shape `m x n`; fill `phi` with
    /// `m` values and push the Jacobian's non-zeros into `jac.triplets` (duplicates
    /// are summed, so several features may add to the same entry).
    ///
    /// # Errors
    /// Whatever the problem needs to report, typically as [`OptimError::Evaluation`].
    fn evaluate(&mut self, x: &[f64], phi: &mut Vec<f64>, jac: &mut SparseJacobian)
        -> Result<(), OptimError>;

    /// The default start point (KOMO: the current path plus a little noise).
    fn initialization(&mut self) -> Vec<f64>;

    /// Hessian (`n x n`) of the sum of all `f` features at `x`, if known. Called
    /// right after [`evaluate`](Nlp::evaluate) at the same `x`, and only for problems
    /// that have `f` features. `None` means zero (the `sos` terms always use the
    /// Gauss-Newton Hessian `2 J^T J`).
    fn f_hessian(&mut self, _x: &[f64]) -> Option<SparseMatrix> {
        None
    }
}

/// `[f, sos, ineq, eq]` of a feature vector (RAI's `summarizeErrors`):
/// `f = Σ_f phi`, `sos = Σ_sos phi²`, `ineq = Σ max(0, phi)` over `ineq`, `ineqB` and
/// `ineqP` entries, `eq = Σ_eq |phi|`. Entries beyond the shorter of the two slices are
/// ignored.
#[must_use]
pub fn summarize_errors(types: &[ObjectiveType], phi: &[f64]) -> [f64; 4] {
    let mut err = [0.0; 4];
    for (&t, &p) in types.iter().zip(phi) {
        match t {
            ObjectiveType::F => err[0] += p,
            ObjectiveType::Sos => err[1] += p * p,
            ObjectiveType::Ineq | ObjectiveType::IneqB | ObjectiveType::IneqP => err[2] += p.max(0.0),
            ObjectiveType::Eq => err[3] += p.abs(),
            ObjectiveType::None => {}
        }
    }
    err
}

/// Result of [`check_jacobian`].
#[derive(Clone, Debug, PartialEq)]
pub struct JacobianCheck {
    /// Largest absolute difference between the analytic and the numeric Jacobian.
    pub max_error: f64,
    /// Row (feature index) of the largest difference.
    pub row: usize,
    /// Column (variable index) of the largest difference.
    pub col: usize,
    /// The analytic value there.
    pub analytic: f64,
    /// The finite-difference value there.
    pub numeric: f64,
    /// `max_error <= tolerance`.
    pub passed: bool,
}

/// Compares the Jacobian of `nlp` at `x` with central finite differences
/// (step `1e-6`), entry by entry (RAI's `checkJacobian`).
///
/// # Errors
/// Evaluation errors of the problem; [`OptimError::DimensionMismatch`] if `x` or `phi`
/// have the wrong length; [`OptimError::SparseIndex`] for triplets outside the matrix.
pub fn check_jacobian(nlp: &mut dyn Nlp, x: &[f64], tolerance: f64) -> Result<JacobianCheck, OptimError> {
    const EPS: f64 = 1e-6;
    let n = nlp.dimension();
    let m = nlp.feature_types().len();
    if x.len() != n {
        return Err(OptimError::DimensionMismatch {
            what: "x",
            expected: n,
            got: x.len(),
        });
    }
    let mut phi = Vec::with_capacity(m);
    let mut jac = SparseMatrix::new(m, n);
    let eval = |nlp: &mut dyn Nlp, x: &[f64], phi: &mut Vec<f64>, jac: &mut SparseMatrix| {
        phi.clear();
        jac.reset(m, n);
        nlp.evaluate(x, phi, jac)?;
        if phi.len() != m {
            return Err(OptimError::DimensionMismatch {
                what: "phi",
                expected: m,
                got: phi.len(),
            });
        }
        Ok::<(), OptimError>(())
    };
    eval(nlp, x, &mut phi, &mut jac)?;
    jac.rows = m;
    jac.cols = n;
    let analytic = jac.to_dense()?;
    let mut xp = x.to_vec();
    let mut phi_p = Vec::with_capacity(m);
    let mut phi_m = Vec::with_capacity(m);
    let mut best = JacobianCheck {
        max_error: 0.0,
        row: 0,
        col: 0,
        analytic: 0.0,
        numeric: 0.0,
        passed: true,
    };
    for j in 0..n {
        let xj = x[j];
        xp[j] = xj + EPS;
        eval(nlp, &xp, &mut phi_p, &mut jac)?;
        xp[j] = xj - EPS;
        eval(nlp, &xp, &mut phi_m, &mut jac)?;
        xp[j] = xj;
        for i in 0..m {
            let numeric = (phi_p[i] - phi_m[i]) / (2.0 * EPS);
            let a = analytic[i * n + j];
            let e = (a - numeric).abs();
            if e > best.max_error || e.is_nan() {
                best = JacobianCheck {
                    max_error: e,
                    row: i,
                    col: j,
                    analytic: a,
                    numeric,
                    passed: true,
                };
            }
        }
    }
    best.passed = best.max_error <= tolerance;
    Ok(best)
}
