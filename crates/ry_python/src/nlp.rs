//! `NLP`: a nonlinear program, from `komo.nlp()` or written in Python, and the
//! problem an `NLP_Solver` solves.

use crate::conv::{arr1, arr2, vec_f64, Vec1, Vec2};
use crate::errors::CoreError;
use crate::komo::PyKomo;
use crate::nlp_factory::PyNlpFactory;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use ry_komo::KomoNlp;
use ry_optim::{Nlp, ObjectiveType, OptimError, SparseJacobian};

/// Where an NLP comes from.
#[derive(Debug)]
pub(crate) enum NlpSource {
    Komo(Py<PyKomo>),
    Python(Py<PyAny>),
}

impl Clone for NlpSource {
    fn clone(&self) -> Self {
        Python::attach(|py| match self {
            NlpSource::Komo(k) => NlpSource::Komo(k.clone_ref(py)),
            NlpSource::Python(p) => NlpSource::Python(p.clone_ref(py)),
        })
    }
}

/// A nonlinear program (`komo.nlp()` or a Python-defined one).
#[pyclass(module = "robotic_rs._native", name = "NLP")]
#[derive(Debug)]
pub struct PyNlp {
    pub(crate) source: NlpSource,
}

/// The most variables of a Python problem: its bounds, start point and every step are
/// vectors of this length, and a mistaken `setDimension(10**12)` must not allocate them.
const MAX_PYTHON_DIMENSION: usize = 1 << 24;

/// An NLP written in Python: `dimension`, `bounds`, `types` and `evaluate(x) -> (phi, J)`.
#[derive(Debug)]
pub(crate) struct PyProblem {
    obj: Py<PyAny>,
    dim: usize,
    bounds: (Vec<f64>, Vec<f64>),
    types: Vec<ObjectiveType>,
    /// The exception of the last failed call into the Python object, to be raised as it
    /// is once the solver has returned (the solver only sees an evaluation error).
    error: Option<PyErr>,
    /// An `NLP_Factory`: its `getFHessian` and `getInitializationSample` are the NLP
    /// calls built on this problem, not hooks of the user's (asking them would recurse).
    factory: bool,
}

impl PyProblem {
    pub(crate) fn from_obj(py: Python<'_>, obj: &Py<PyAny>) -> PyResult<PyProblem> {
        let o = obj.bind(py);
        let get = |name: &str| -> PyResult<Bound<'_, PyAny>> {
            let a = o.getattr(name)?;
            if a.is_callable() {
                a.call0()
            } else {
                Ok(a)
            }
        };
        // A factory's get* calls are NLP calls built on this very reading: read its
        // properties. Other objects may name them either way (robotic's examples use
        // `dimension`, `bounds` and `featureTypes`, or `getDimension()` & co.).
        let factory = o.cast::<PyNlpFactory>().is_ok();
        let pick = |names: &[&'static str]| -> PyResult<&'static str> {
            let names = if factory { &names[1..] } else { names };
            for &n in names {
                if o.hasattr(n)? {
                    return Ok(n);
                }
            }
            Err(pyo3::exceptions::PyAttributeError::new_err(format!(
                "the problem object has none of {}",
                names.join(", ")
            )))
        };
        let dim: usize = get(pick(&["getDimension", "dimension"])?)?.extract()?;
        if dim > MAX_PYTHON_DIMENSION {
            return Err(pyo3::exceptions::PyValueError::new_err(format!(
                "the problem's dimension {dim} is above the {MAX_PYTHON_DIMENSION} variables a Python problem may have"
            )));
        }
        let b = get(pick(&["getBounds", "bounds"])?)?;
        let bounds = problem_bounds(&b, dim)?;
        let types_obj = get(pick(&["getTypes", "types", "featureTypes"])?)?;
        let types = types_obj
            .try_iter()?
            .map(|t| {
                let v: i64 = t?.extract()?;
                ObjectiveType::try_from(v).map_err(|_| {
                    pyo3::exceptions::PyValueError::new_err(format!("unknown objective type {v}"))
                })
            })
            .collect::<PyResult<Vec<_>>>()?;
        Ok(PyProblem {
            obj: obj.clone_ref(py),
            dim,
            bounds,
            types,
            error: None,
            factory,
        })
    }

    /// The exception a call into the Python object raised, if any (see `error`).
    pub(crate) fn take_error(&mut self) -> Option<PyErr> {
        self.error.take()
    }
}

/// A Python problem's bounds: `[lower, upper]` as a 2 × n array (or 2n numbers, lower
/// first), or empty for none (RAI's convention lower > upper). Anything else is an error,
/// not silently no bounds.
fn problem_bounds(b: &Bound<'_, PyAny>, dim: usize) -> PyResult<(Vec<f64>, Vec<f64>)> {
    let values = vec_f64(b, "bounds")?;
    if values.is_empty() {
        return Ok((vec![0.0; dim], vec![-1.0; dim]));
    }
    if values.len() != 2 * dim {
        return Err(pyo3::exceptions::PyValueError::new_err(format!(
            "bounds must be 2 × {dim} (a lower row and an upper row for the {dim} variables) or empty, given {} values",
            values.len()
        )));
    }
    if let Some(i) = values.iter().position(|v| v.is_nan()) {
        return Err(pyo3::exceptions::PyValueError::new_err(format!(
            "bounds: entry {i} is NaN (use ±inf for an open side)"
        )));
    }
    let (lo, hi) = values.split_at(dim);
    Ok((lo.to_vec(), hi.to_vec()))
}

/// One `(row, col, value)` Jacobian triplet of a Python problem, checked: the indices
/// are integers inside the `m × n` matrix (a row of -1 or NaN used to become row 0).
fn jacobian_triplet(t: &[f64], index: usize, m: usize, n: usize) -> PyResult<(usize, usize, f64)> {
    let [r, c, v] = *t else {
        return Err(pyo3::exceptions::PyValueError::new_err(
            "evaluate: J triplets have 3 entries",
        ));
    };
    let as_index =
        |x: f64, len: usize| (x >= 0.0 && x.fract() == 0.0 && x < len as f64).then_some(x as usize);
    match (as_index(r, m), as_index(c, n)) {
        (Some(row), Some(col)) => Ok((row, col, v)),
        _ => Err(pyo3::exceptions::PyValueError::new_err(format!(
            "evaluate: J triplet {index} is ({r}, {c}, {v}): the row must be an integer in 0..{m} and the column one in 0..{n}"
        ))),
    }
}

impl Nlp for PyProblem {
    fn dimension(&self) -> usize {
        self.dim
    }
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        self.bounds.clone()
    }
    fn feature_types(&self) -> Vec<ObjectiveType> {
        self.types.clone()
    }
    fn evaluate(
        &mut self,
        x: &[f64],
        phi: &mut Vec<f64>,
        jac: &mut SparseJacobian,
    ) -> Result<(), OptimError> {
        Python::attach(|py| {
            let r = (|| -> PyResult<()> {
                let res = self.obj.bind(py).call_method1("evaluate", (arr1(py, x),))?;
                let (p, j): (Bound<'_, PyAny>, Bound<'_, PyAny>) = res.extract()?;
                *phi = vec_f64(&p, "evaluate: phi")?;
                let m = phi.len();
                let (rows, cols, data) = crate::conv::mat_f64(&j, "evaluate: J")?;
                jac.reset(m, self.dim);
                if cols == 3 && rows != m {
                    for (i, t) in data.chunks_exact(3).enumerate() {
                        let (r, c, v) = jacobian_triplet(t, i, m, self.dim)?;
                        jac.push(r, c, v);
                    }
                } else if rows == m && cols == self.dim {
                    jac.push_dense_block(0, 0, cols, &data);
                } else {
                    return Err(pyo3::exceptions::PyValueError::new_err(format!(
                        "evaluate: J must be {m} × {} (or triplets), given {rows} × {cols}",
                        self.dim
                    )));
                }
                Ok(())
            })();
            r.map_err(|e| {
                let message = e.to_string();
                self.error = Some(e);
                OptimError::Evaluation { message }
            })
        })
    }
    fn f_hessian(&mut self, x: &[f64]) -> Option<ry_optim::SparseMatrix> {
        // A Python problem may give the Hessian of its f terms (`getFHessian(x)`, n × n).
        Python::attach(|py| {
            let o = self.obj.bind(py);
            if self.factory || !o.hasattr("getFHessian").unwrap_or(false) {
                return None;
            }
            let r = o
                .call_method1("getFHessian", (arr1(py, x),))
                .and_then(|h| crate::conv::mat_f64(&h, "getFHessian"));
            match r {
                Ok((rows, cols, values)) if rows == self.dim && cols == self.dim => {
                    ry_optim::SparseMatrix::from_dense(rows, cols, &values).ok()
                }
                Ok((0, _, _)) | Ok((_, 0, _)) => None,
                Ok((rows, cols, _)) => {
                    self.error = Some(pyo3::exceptions::PyValueError::new_err(format!(
                        "getFHessian: must be {0} × {0}, given {rows} × {cols}",
                        self.dim
                    )));
                    None
                }
                Err(e) => {
                    self.error = Some(e);
                    None
                }
            }
        })
    }
    fn initialization(&mut self) -> Vec<f64> {
        Python::attach(|py| {
            let o = self.obj.bind(py);
            if !self.factory && o.hasattr("getInitializationSample").unwrap_or(false) {
                if let Ok(v) = o
                    .call_method0("getInitializationSample")
                    .and_then(|v| vec_f64(&v, "init"))
                {
                    if v.len() == self.dim {
                        return v;
                    }
                }
            }
            (0..self.dim)
                .map(|i| {
                    if self.bounds.0[i] <= self.bounds.1[i] {
                        0.5 * (self.bounds.0[i] + self.bounds.1[i])
                    } else {
                        0.0
                    }
                })
                .collect()
        })
    }
}

/// Runs `f` on the problem behind `src`: a KOMO's NLP, or a Python problem read afresh
/// (its dimension, bounds and types may have changed since the last call).
pub(crate) fn with_nlp<T>(
    py: Python<'_>,
    src: &NlpSource,
    f: impl FnOnce(&mut dyn Nlp) -> PyResult<T>,
) -> PyResult<T> {
    match src {
        NlpSource::Komo(k) => {
            let mut k = crate::errors::write(k.bind(py), "the KOMO of this NLP")?;
            let komo = k.get()?;
            let mut nlp = KomoNlp::new(komo);
            f(&mut nlp)
        }
        NlpSource::Python(obj) => {
            let mut p = PyProblem::from_obj(py, obj)?;
            let r = f(&mut p);
            // The Python code's own exception wins over the evaluation error about it.
            match p.take_error() {
                Some(e) => Err(e),
                None => r,
            }
        }
    }
}

#[pymethods]
impl PyNlp {
    /// Dimension of x.
    fn getDimension(&self, py: Python<'_>) -> PyResult<usize> {
        with_nlp(py, &self.source, |n| Ok(n.dimension()))
    }
    /// Dimension of x.
    #[getter]
    fn dimension(&self, py: Python<'_>) -> PyResult<usize> {
        self.getDimension(py)
    }
    /// Bounds as 2 × n (row 0 lower, row 1 upper).
    fn getBounds<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let (mut lo, hi) = with_nlp(py, &self.source, |n| Ok(n.bounds()))?;
        let d = lo.len();
        lo.extend(hi);
        arr2(py, 2, d, &lo)
    }
    /// Bounds as 2 × n.
    #[getter]
    fn bounds<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.getBounds(py)
    }
    /// The type of every φ entry (as `ry.OT` integers).
    pub(crate) fn getTypes(&self, py: Python<'_>) -> PyResult<Vec<Py<PyAny>>> {
        let types = with_nlp(py, &self.source, |n| Ok(n.feature_types()))?;
        types
            .into_iter()
            .map(|t| Ok(crate::python_types::enum_member(py, "OT", t.value())?.unbind()))
            .collect()
    }
    /// The types.
    #[getter]
    fn types(&self, py: Python<'_>) -> PyResult<Vec<Py<PyAny>>> {
        self.getTypes(py)
    }
    /// `(phi, J)`; J as (nnz × 3) triplets (row, col, value), as robotic returns it.
    fn evaluate<'py>(&self, py: Python<'py>, x: &Bound<'_, PyAny>) -> PyResult<(Vec1<'py>, Vec2<'py>)> {
        let x = vec_f64(x, "evaluate: x")?;
        let (phi, jac) = with_nlp(py, &self.source, |n| {
            if x.len() != n.dimension() {
                return Err(pyo3::exceptions::PyValueError::new_err(format!(
                    "evaluate: x must have {} entries, given {}",
                    n.dimension(),
                    x.len()
                )));
            }
            let mut phi = Vec::new();
            let mut jac = SparseJacobian::default();
            n.evaluate(&x, &mut phi, &mut jac).map_err(CoreError::from)?;
            Ok((phi, jac))
        })?;
        let flat: Vec<f64> = jac
            .triplets
            .iter()
            .flat_map(|&(r, c, v)| [r as f64, c as f64, v])
            .collect();
        Ok((arr1(py, &phi), arr2(py, jac.triplets.len(), 3, &flat)?))
    }
    /// The dense Jacobian at x (m × n), for checks.
    fn evaluateDense<'py>(&self, py: Python<'py>, x: &Bound<'_, PyAny>) -> PyResult<(Vec1<'py>, Vec2<'py>)> {
        let x = vec_f64(x, "evaluate: x")?;
        let (phi, dense, m, n) = with_nlp(py, &self.source, |nlp| {
            let mut phi = Vec::new();
            let mut jac = SparseJacobian::default();
            nlp.evaluate(&x, &mut phi, &mut jac).map_err(CoreError::from)?;
            let d = jac.to_dense().map_err(CoreError::from)?;
            Ok((phi, d, jac.rows, jac.cols))
        })?;
        Ok((arr1(py, &phi), arr2(py, m, n, &dense)?))
    }
    /// The start point with initialization noise.
    pub(crate) fn getInitializationSample<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let x = with_nlp(py, &self.source, |n| Ok(n.initialization()))?;
        Ok(arr1(py, &x))
    }
    /// [f, sos, ineq, eq] of a φ vector.
    pub(crate) fn summarizeErrors<'py>(
        &self,
        py: Python<'py>,
        phi: &Bound<'_, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let phi = vec_f64(phi, "phi")?;
        let types = with_nlp(py, &self.source, |n| Ok(n.feature_types()))?;
        Ok(arr1(py, &ry_optim::summarize_errors(&types, &phi)))
    }
    /// Max finite-difference error of the Jacobian at x.
    #[pyo3(signature = (x, tolerance = 1e-4, featureNames = None))]
    pub(crate) fn checkJacobian(
        &self,
        py: Python<'_>,
        x: &Bound<'_, PyAny>,
        tolerance: f64,
        featureNames: Option<Vec<String>>,
    ) -> PyResult<bool> {
        let _ = featureNames;
        let x = vec_f64(x, "x")?;
        with_nlp(py, &self.source, |n| {
            let r = ry_optim::check_jacobian(n, &x, tolerance).map_err(CoreError::from)?;
            Ok(r.max_error <= tolerance)
        })
    }
    /// A description of the problem: kind, dimension, entry types, bounds.
    #[pyo3(signature = (verbose = 0))]
    fn report(&self, py: Python<'_>, verbose: i32) -> PyResult<String> {
        crate::nlp_tools::report(py, &self.source, verbose)
    }
    /// A point uniform within the bounds (not necessarily feasible).
    fn getUniformSample<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        crate::nlp_tools::uniform_sample(py, &self.source)
    }
    /// `(cost, gradient, Hessian)` of a problem with only f and sos entries (else an error).
    fn eval_scalar<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'_, PyAny>,
    ) -> PyResult<(f64, Vec1<'py>, Vec2<'py>)> {
        crate::nlp_tools::eval_scalar(py, &self.source, vec_f64(x, "eval_scalar: x")?)
    }
    /// The Hessian of the sum of the f entries at x (empty without f entries).
    fn getFHessian<'py>(&self, py: Python<'py>, x: &Bound<'_, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        crate::nlp_tools::f_hessian(py, &self.source, vec_f64(x, "getFHessian: x")?)
    }
    /// Whether the f-Hessian agrees with finite differences of the f-gradient.
    fn checkHessian(&self, py: Python<'_>, x: &Bound<'_, PyAny>, tolerance: f64) -> PyResult<bool> {
        crate::nlp_tools::check_hessian(py, &self.source, vec_f64(x, "checkHessian: x")?, tolerance)
    }
    /// The KOMO of a `komo.nlp()`; None for other problems.
    fn as_KOMO(&self, py: Python<'_>) -> Option<Py<PyKomo>> {
        match &self.source {
            NlpSource::Komo(k) => Some(k.clone_ref(py)),
            NlpSource::Python(_) => None,
        }
    }
    /// The augmented Lagrangian as a problem of its own: not implemented.
    #[pyo3(signature = (muSquaredPenalty = -1.0, muLogBarrier = -1.0))]
    fn aug_lag(&self, muSquaredPenalty: f64, muLogBarrier: f64) -> PyResult<()> {
        let _ = (muSquaredPenalty, muLogBarrier);
        Err(crate::not_implemented::error("NLP.aug_lag"))
    }
    /// An `NLP` around a Python problem object (`make_NLP_Problem`).
    #[staticmethod]
    fn _wrap(problem: Py<PyAny>) -> PyNlp {
        PyNlp {
            source: NlpSource::Python(problem),
        }
    }
}

/// The problem behind an `NLP` (KOMO or Python) or an `NLP_Factory` (which RAI derives from
/// `NLP`: its `dimension`, `bounds`, `types` and `evaluate` make it a Python problem).
pub(crate) fn nlp_source(problem: &Bound<'_, PyAny>) -> PyResult<NlpSource> {
    if let Ok(n) = problem.cast::<PyNlp>() {
        return Ok(crate::errors::read(n, "the NLP")?.source.clone());
    }
    if problem.cast::<PyNlpFactory>().is_ok() {
        return Ok(NlpSource::Python(problem.clone().unbind()));
    }
    Err(pyo3::exceptions::PyTypeError::new_err("NLP_Solver: the problem must be an NLP (komo.nlp()) or an NLP_Factory; use setPyProblem for other Python objects"))
}
