//! Looking at a problem and a solution rather than solving: the scalar cost of an
//! unconstrained problem with its gradient and Gauss-Newton Hessian ([`eval_scalar`]),
//! a finite-difference check of the f-Hessian ([`check_hessian`]), the share of every
//! objective in the Lagrangian's gradient at a solution ([`lagrange_gradients`]), and a
//! wrapper that records every evaluation a solver makes ([`Traced`]).

use crate::nlp::{Nlp, ObjectiveType, SparseJacobian, SparseMatrix};
use crate::OptimError;

/// The scalar cost `Σ_f φ + Σ_sos φ²` of a problem without constraints at `x`, its
/// gradient (n) and its Hessian (n × n row-major): `2 JᵀJ` over the sos entries plus
/// the problem's own f-Hessian.
///
/// # Errors
/// [`OptimError::NotUnconstrained`] if the problem has eq/ineq entries; evaluation and
/// shape errors of the problem.
pub fn eval_scalar(nlp: &mut dyn Nlp, x: &[f64]) -> Result<(f64, Vec<f64>, Vec<f64>), OptimError> {
    let types = nlp.feature_types();
    let count = types.iter().filter(|t| t.is_constraint()).count();
    if count > 0 {
        return Err(OptimError::NotUnconstrained { count });
    }
    let n = nlp.dimension();
    let (phi, jac) = evaluate_checked(nlp, x, types.len())?;
    let mut cost = 0.0;
    let mut grad = vec![0.0; n];
    let mut hess = vec![0.0; n * n];
    let dense = jac.to_dense()?;
    for (i, (&t, &p)) in types.iter().zip(&phi).enumerate() {
        let row = &dense[i * n..(i + 1) * n];
        match t {
            ObjectiveType::F => {
                cost += p;
                for (g, j) in grad.iter_mut().zip(row) {
                    *g += j;
                }
            }
            ObjectiveType::Sos => {
                cost += p * p;
                for (g, j) in grad.iter_mut().zip(row) {
                    *g += 2.0 * p * j;
                }
                for (a, ja) in row.iter().enumerate().filter(|(_, v)| **v != 0.0) {
                    for (b, jb) in row.iter().enumerate() {
                        hess[a * n + b] += 2.0 * ja * jb;
                    }
                }
            }
            _ => {}
        }
    }
    if types.contains(&ObjectiveType::F) {
        if let Some(h) = nlp.f_hessian(x) {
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
                hess[r * n + c] += v;
            }
        }
    }
    Ok((cost, grad, hess))
}

/// Result of [`check_hessian`].
#[derive(Clone, Debug, PartialEq)]
pub struct HessianCheck {
    /// Whether the problem has f entries at all (without them there is nothing to check
    /// and the check passes).
    pub has_f: bool,
    /// Largest absolute difference between the problem's f-Hessian and central
    /// differences of the f-gradient.
    pub max_error: f64,
    /// `max_error <= tolerance`.
    pub passed: bool,
}

/// Compares the f-Hessian the problem reports (none: zero) with central differences
/// (step 1e-6) of the gradient of `Σ_f φ`.
///
/// # Errors
/// Evaluation and shape errors of the problem.
pub fn check_hessian(nlp: &mut dyn Nlp, x: &[f64], tolerance: f64) -> Result<HessianCheck, OptimError> {
    const EPS: f64 = 1e-6;
    let types = nlp.feature_types();
    if !types.contains(&ObjectiveType::F) {
        return Ok(HessianCheck {
            has_f: false,
            max_error: 0.0,
            passed: true,
        });
    }
    let n = nlp.dimension();
    let f_grad = |nlp: &mut dyn Nlp, x: &[f64]| -> Result<Vec<f64>, OptimError> {
        let (_, jac) = evaluate_checked(nlp, x, types.len())?;
        let mut g = vec![0.0; n];
        for &(r, c, v) in &jac.triplets {
            if types.get(r) == Some(&ObjectiveType::F) {
                if let Some(e) = g.get_mut(c) {
                    *e += v;
                }
            }
        }
        Ok(g)
    };
    // The problem's f-Hessian is asked right after an evaluation at the same x.
    f_grad(nlp, x)?;
    let analytic = match nlp.f_hessian(x) {
        Some(h) => SparseMatrix {
            rows: n,
            cols: n,
            ..h
        }
        .to_dense()?,
        None => vec![0.0; n * n],
    };
    let mut max_error: f64 = 0.0;
    let mut xp = x.to_vec();
    for c in 0..n {
        xp[c] = x[c] + EPS;
        let gp = f_grad(nlp, &xp)?;
        xp[c] = x[c] - EPS;
        let gm = f_grad(nlp, &xp)?;
        xp[c] = x[c];
        for r in 0..n {
            let numeric = (gp[r] - gm[r]) / (2.0 * EPS);
            max_error = max_error.max((numeric - analytic[r * n + c]).abs());
        }
    }
    Ok(HessianCheck {
        has_f: true,
        max_error,
        passed: max_error <= tolerance,
    })
}

/// One objective's part of the Lagrangian at a point ([`lagrange_gradients`]).
#[derive(Clone, Debug, PartialEq)]
pub struct LagrangeTerm {
    /// The objective's name (the entries sharing it form the objective).
    pub name: String,
    /// Its error: `Σ φ` (f), `Σ φ²` (sos), `Σ max(0, φ)` (ineq), `Σ |φ|` (eq).
    pub err: f64,
    /// The size of its pull on x: `Σ_i ‖w_i ∇φ_i‖₂` over its entries, with the weight
    /// `w_i` = 1 (f), `2 φ_i` (sos), the multiplier `λ_i` (eq, ineq).
    pub grad: f64,
    /// The type of its entries.
    pub kind: ObjectiveType,
}

/// How much each objective pulls on the solution: the entries of `phi` are grouped by
/// `names` (one per entry; the first type of a group is its type), and each group's
/// error and gradient weight are summed ([`LagrangeTerm`]). At a constrained optimum the
/// large `grad` entries name the objectives that compete. Sorted by `grad`, largest
/// first. `dual` holds one multiplier per entry (missing ones count as 0).
///
/// # Errors
/// [`OptimError::DimensionMismatch`] if `names`, `types` and `phi` differ in length;
/// [`OptimError::SparseIndex`] for Jacobian triplets outside the matrix.
pub fn lagrange_gradients(
    names: &[String],
    types: &[ObjectiveType],
    phi: &[f64],
    jac: &SparseJacobian,
    dual: &[f64],
) -> Result<Vec<LagrangeTerm>, OptimError> {
    for (what, len) in [("feature names", names.len()), ("feature types", types.len())] {
        if len != phi.len() {
            return Err(OptimError::DimensionMismatch {
                what,
                expected: phi.len(),
                got: len,
            });
        }
    }
    let mut row_sq = vec![0.0; phi.len()];
    for &(r, c, v) in &jac.triplets {
        if r >= phi.len() || c >= jac.cols {
            return Err(OptimError::SparseIndex {
                what: "Jacobian",
                row: r,
                col: c,
                rows: phi.len(),
                cols: jac.cols,
            });
        }
        row_sq[r] += v * v;
    }
    // Duplicate triplets of one entry add up before the norm: sum them per (row, col).
    if has_duplicates(jac) {
        let dense = jac.to_dense()?;
        for (r, sq) in row_sq.iter_mut().enumerate() {
            *sq = dense[r * jac.cols..(r + 1) * jac.cols]
                .iter()
                .map(|v| v * v)
                .sum();
        }
    }
    let mut terms: Vec<LagrangeTerm> = Vec::new();
    for (i, name) in names.iter().enumerate() {
        let (t, p) = (types[i], phi[i]);
        let (err, weight) = match t {
            ObjectiveType::F => (p, 1.0),
            ObjectiveType::Sos => (p * p, 2.0 * p),
            ObjectiveType::Eq => (p.abs(), dual.get(i).copied().unwrap_or(0.0)),
            ObjectiveType::Ineq | ObjectiveType::IneqB | ObjectiveType::IneqP => {
                (p.max(0.0), dual.get(i).copied().unwrap_or(0.0))
            }
            ObjectiveType::None => (0.0, 0.0),
        };
        let grad = weight.abs() * row_sq[i].sqrt();
        match terms.iter_mut().find(|term| &term.name == name) {
            Some(term) => {
                term.err += err;
                term.grad += grad;
            }
            None => terms.push(LagrangeTerm {
                name: name.clone(),
                err,
                grad,
                kind: t,
            }),
        }
    }
    terms.sort_by(|a, b| b.grad.total_cmp(&a.grad));
    Ok(terms)
}

fn has_duplicates(jac: &SparseJacobian) -> bool {
    let mut seen: Vec<(usize, usize)> = jac.triplets.iter().map(|&(r, c, _)| (r, c)).collect();
    seen.sort_unstable();
    seen.windows(2).any(|w| w[0] == w[1])
}

/// Evaluates with the shape checks every caller here needs.
fn evaluate_checked(
    nlp: &mut dyn Nlp,
    x: &[f64],
    m: usize,
) -> Result<(Vec<f64>, SparseJacobian), OptimError> {
    let n = nlp.dimension();
    if x.len() != n {
        return Err(OptimError::DimensionMismatch {
            what: "x",
            expected: n,
            got: x.len(),
        });
    }
    let mut phi = Vec::with_capacity(m);
    let mut jac = SparseMatrix::new(m, n);
    nlp.evaluate(x, &mut phi, &mut jac)?;
    if phi.len() != m {
        return Err(OptimError::DimensionMismatch {
            what: "phi",
            expected: m,
            got: phi.len(),
        });
    }
    jac.rows = m;
    jac.cols = n;
    Ok((phi, jac))
}

/// A problem that records the `phi` and the Jacobian of every evaluation made through
/// it (RAI's `getTrace_phi`, `getTrace_J`), each only when asked for.
pub struct Traced<'a> {
    inner: &'a mut dyn Nlp,
    /// Record `phi`.
    pub trace_phi: bool,
    /// Record the Jacobian.
    pub trace_jac: bool,
    /// `phi` of every evaluation, in order.
    pub phi: Vec<Vec<f64>>,
    /// The Jacobian of every evaluation, in order.
    pub jac: Vec<SparseJacobian>,
}

impl std::fmt::Debug for Traced<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Traced")
            .field("trace_phi", &self.trace_phi)
            .field("trace_jac", &self.trace_jac)
            .field("evaluations", &self.phi.len().max(self.jac.len()))
            .finish_non_exhaustive()
    }
}

impl<'a> Traced<'a> {
    /// Wraps `inner`; records as the two flags say.
    pub fn new(inner: &'a mut dyn Nlp, trace_phi: bool, trace_jac: bool) -> Self {
        Traced {
            inner,
            trace_phi,
            trace_jac,
            phi: Vec::new(),
            jac: Vec::new(),
        }
    }
}

impl Nlp for Traced<'_> {
    fn dimension(&self) -> usize {
        self.inner.dimension()
    }
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        self.inner.bounds()
    }
    fn feature_types(&self) -> Vec<ObjectiveType> {
        self.inner.feature_types()
    }
    fn evaluate(
        &mut self,
        x: &[f64],
        phi: &mut Vec<f64>,
        jac: &mut SparseJacobian,
    ) -> Result<(), OptimError> {
        self.inner.evaluate(x, phi, jac)?;
        if self.trace_phi {
            self.phi.push(phi.clone());
        }
        if self.trace_jac {
            self.jac.push(jac.clone());
        }
        Ok(())
    }
    fn initialization(&mut self) -> Vec<f64> {
        self.inner.initialization()
    }
    fn f_hessian(&mut self, x: &[f64]) -> Option<SparseMatrix> {
        self.inner.f_hessian(x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// φ = [x0 − 1 (sos), x0 + x1 − 1 (eq), x0² (f)].
    struct Small;
    impl Nlp for Small {
        fn dimension(&self) -> usize {
            2
        }
        fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
            (vec![], vec![])
        }
        fn feature_types(&self) -> Vec<ObjectiveType> {
            vec![ObjectiveType::Sos, ObjectiveType::Eq, ObjectiveType::F]
        }
        fn evaluate(
            &mut self,
            x: &[f64],
            phi: &mut Vec<f64>,
            jac: &mut SparseJacobian,
        ) -> Result<(), OptimError> {
            phi.extend([x[0] - 1.0, x[0] + x[1] - 1.0, x[0] * x[0]]);
            jac.push(0, 0, 1.0);
            jac.push(1, 0, 1.0);
            jac.push(1, 1, 1.0);
            jac.push(2, 0, 2.0 * x[0]);
            Ok(())
        }
        fn initialization(&mut self) -> Vec<f64> {
            vec![0.0, 0.0]
        }
        fn f_hessian(&mut self, _x: &[f64]) -> Option<SparseMatrix> {
            Some(SparseMatrix {
                rows: 2,
                cols: 2,
                triplets: vec![(0, 0, 2.0)],
            })
        }
    }

    #[test]
    fn lagrange_terms_weigh_each_entry_by_its_multiplier_or_residual() {
        let names: Vec<String> = ["a", "b", "c"].iter().map(|s| s.to_string()).collect();
        let mut jac = SparseMatrix::new(3, 2);
        Small.evaluate(&[0.5, 0.25], &mut Vec::new(), &mut jac).unwrap();
        let phi = [-0.5, -0.25, 0.25];
        let terms = lagrange_gradients(&names, &Small.feature_types(), &phi, &jac, &[0.0, 3.0, 0.0]).unwrap();
        // eq: |λ| ‖(1, 1)‖ = 3√2; sos: |2φ| ‖(1, 0)‖ = 1; f: ‖(1, 0)‖ = 1.
        assert_eq!(terms[0].name, "b");
        assert!((terms[0].grad - 3.0 * 2f64.sqrt()).abs() < 1e-12);
        assert!((terms[0].err - 0.25).abs() < 1e-12);
        assert!(terms
            .iter()
            .any(|t| t.name == "a" && (t.grad - 1.0).abs() < 1e-12 && (t.err - 0.25).abs() < 1e-12));
    }

    #[test]
    fn entries_of_one_objective_pull_each_on_their_own() {
        // Two sos entries of "acc": |2·0.5| ‖(1, 0)‖ + |2·(−0.25)| ‖(1, 3)‖ = 1 + √10/2,
        // although their pulls on x0 cancel (robotic's komo_2_reporting numbers are
        // nearer this sum than the norm of the summed gradient: docs/behaviour.md §O6).
        let names: Vec<String> = ["acc", "acc"].iter().map(|s| s.to_string()).collect();
        let mut jac = SparseMatrix::new(2, 2);
        jac.push(0, 0, 1.0);
        jac.push(1, 0, 1.0);
        jac.push(1, 1, 3.0);
        let types = [ObjectiveType::Sos; 2];
        let terms = lagrange_gradients(&names, &types, &[0.5, -0.25], &jac, &[]).unwrap();
        assert_eq!(terms.len(), 1);
        assert!(
            (terms[0].grad - (1.0 + 10f64.sqrt() / 2.0)).abs() < 1e-12,
            "{terms:?}"
        );
        assert!((terms[0].err - 0.3125).abs() < 1e-12);
    }

    #[test]
    fn scalar_evaluation_refuses_constraints_and_checks_the_f_hessian() {
        assert!(matches!(
            eval_scalar(&mut Small, &[0.0, 0.0]),
            Err(OptimError::NotUnconstrained { count: 1 })
        ));
        let h = check_hessian(&mut Small, &[0.3, -0.2], 1e-5).unwrap();
        assert!(h.has_f && h.passed, "{h:?}");
    }

    #[test]
    fn traced_problem_records_every_evaluation() {
        let mut inner = Small;
        let mut t = Traced::new(&mut inner, true, true);
        for x in [[0.0, 0.0], [1.0, 2.0]] {
            t.evaluate(&x, &mut Vec::new(), &mut SparseMatrix::new(3, 2))
                .unwrap();
        }
        assert_eq!(t.phi, vec![vec![-1.0, -1.0, 0.0], vec![0.0, 2.0, 1.0]]);
        assert_eq!(t.jac.len(), 2);
    }
}
