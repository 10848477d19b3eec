//! `SolverReturn`: the results of a solve.

use crate::conv::{arr1, arr2};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Results of a solve.
#[pyclass(module = "robotic_rs._native", name = "SolverReturn", skip_from_py_object)]
#[derive(Debug, Clone)]
pub struct PySolverReturn {
    pub(crate) inner: ry_optim::SolverReturn,
    /// `x` as a matrix (a path finder's path, rows × cols), else a vector.
    pub(crate) shape: Option<(usize, usize)>,
}

impl PySolverReturn {
    /// A result whose `x` is a vector.
    pub(crate) fn new(inner: ry_optim::SolverReturn) -> Self {
        PySolverReturn { inner, shape: None }
    }

    /// A result whose `x` is a `rows × cols` matrix (row-major in `inner.x`).
    pub(crate) fn with_rows(inner: ry_optim::SolverReturn, rows: usize, cols: usize) -> Self {
        PySolverReturn {
            inner,
            shape: Some((rows, cols)),
        }
    }
}

#[pymethods]
impl PySolverReturn {
    /// An empty result (as robotic's `SolverReturn()`: nothing solved, not feasible).
    #[new]
    fn empty() -> PySolverReturn {
        PySolverReturn::new(ry_optim::SolverReturn {
            x: Vec::new(),
            dual: Vec::new(),
            f: 0.0,
            sos: 0.0,
            eq: 0.0,
            ineq: 0.0,
            feasible: false,
            done: false,
            evals: 0,
            time_secs: 0.0,
            iterations: 0,
            stop_reason: ry_optim::StopReason::Trivial,
        })
    }

    /// Pickling: `(type(self), (), state)` with every field.
    fn __reduce__<'py>(slf: &Bound<'py, PySolverReturn>) -> PyResult<Bound<'py, pyo3::types::PyTuple>> {
        let me = slf.borrow();
        let state = crate::pickle::solver_return_state(slf.py(), &me.inner, me.shape)?;
        drop(me);
        crate::pickle::reduce(slf.as_any(), state.into_any())
    }

    /// Sets every field from a `__reduce__` state.
    fn __setstate__(&mut self, state: &Bound<'_, PyAny>) -> PyResult<()> {
        (self.inner, self.shape) = crate::pickle::solver_return_from_state(state)?;
        Ok(())
    }

    /// The solution: a vector, or for a path finder the path (rows × n).
    #[getter]
    fn x<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        match self.shape {
            Some((r, c)) => Ok(arr2(py, r, c, &self.inner.x)?.into_any()),
            None => Ok(arr1(py, &self.inner.x).into_any()),
        }
    }
    #[getter]
    fn dual<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        arr1(py, &self.inner.dual)
    }
    #[getter]
    fn f(&self) -> f64 {
        self.inner.f
    }
    #[getter]
    fn sos(&self) -> f64 {
        self.inner.sos
    }
    #[getter]
    fn eq(&self) -> f64 {
        self.inner.eq
    }
    #[getter]
    fn ineq(&self) -> f64 {
        self.inner.ineq
    }
    #[getter]
    fn feasible(&self) -> bool {
        self.inner.feasible
    }
    #[getter]
    fn done(&self) -> bool {
        self.inner.done
    }
    #[getter]
    fn evals(&self) -> usize {
        self.inner.evals
    }
    #[getter]
    fn time(&self) -> f64 {
        self.inner.time_secs
    }
    /// `{evals, time, done, feasible, f, sos, ineq, eq}`.
    fn dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("evals", self.inner.evals)?;
        d.set_item("time", self.inner.time_secs)?;
        d.set_item("done", self.inner.done)?;
        d.set_item("feasible", self.inner.feasible)?;
        d.set_item("f", self.inner.f)?;
        d.set_item("sos", self.inner.sos)?;
        d.set_item("ineq", self.inner.ineq)?;
        d.set_item("eq", self.inner.eq)?;
        Ok(d)
    }
    fn __str__(&self) -> String {
        let s = self.inner.to_string();
        match self.shape {
            Some((r, c)) => s.replace(
                &format!("x-dim: [{}]", self.inner.x.len()),
                &format!("x-dim: [{r}, {c}]"),
            ),
            None => s,
        }
    }
}
