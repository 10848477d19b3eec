//! `NLP_Factory`: an NLP built from Python callbacks. As robotic's (derived from `NLP`)
//! it has all of `NLP`'s calls; they run on the factory as a Python problem.

use crate::conv::{arr2, vec_f64, Vec1, Vec2};
use crate::nlp::{NlpSource, PyNlp};
use numpy::PyArray1;
use pyo3::prelude::*;

/// Builds an NLP from Python callbacks.
#[pyclass(module = "robotic_rs._native", name = "NLP_Factory")]
#[derive(Debug, Default)]
pub struct PyNlpFactory {
    dim: usize,
    lo: Vec<f64>,
    hi: Vec<f64>,
    types: Vec<i64>,
    callback: Option<Py<PyAny>>,
}

#[pymethods]
impl PyNlpFactory {
    #[new]
    fn new() -> Self {
        PyNlpFactory::default()
    }
    /// Sets the dimension of x.
    fn setDimension(&mut self, dim: usize) {
        self.dim = dim;
    }
    /// Sets the box bounds.
    fn setBounds(&mut self, bounds_lo: &Bound<'_, PyAny>, bounds_up: &Bound<'_, PyAny>) -> PyResult<()> {
        self.lo = vec_f64(bounds_lo, "setBounds: lo")?;
        self.hi = vec_f64(bounds_up, "setBounds: up")?;
        Ok(())
    }
    /// Sets the φ entry types.
    fn setFeatureTypes(&mut self, types: Vec<i64>) {
        self.types = types;
    }
    /// Sets the φ entry types.
    fn setTypes(&mut self, types: Vec<i64>) {
        self.types = types;
    }
    /// Sets `f(x) -> (phi, J)`.
    fn setEvalCallback(&mut self, callback: Py<PyAny>) {
        self.callback = Some(callback);
    }
    /// Calls the callback once.
    fn testCallingEvalCallback<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let cb = self
            .callback
            .as_ref()
            .ok_or_else(|| crate::errors::RyError::new_err("no eval callback set"))?;
        cb.bind(py).call1((x,))
    }
    #[getter]
    fn dimension(&self) -> usize {
        self.dim
    }
    #[getter]
    fn bounds(&self) -> Vec<f64> {
        let mut b = self.lo.clone();
        b.extend(&self.hi);
        b
    }
    #[getter]
    fn types(&self) -> Vec<i64> {
        self.types.clone()
    }
    /// Evaluates the callback.
    fn evaluate<'py>(&self, py: Python<'py>, x: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        self.testCallingEvalCallback(py, x)
    }
    /// Dimension of x.
    fn getDimension(&self) -> usize {
        self.dim
    }
    /// Bounds as 2 × n (row 0 lower, row 1 upper).
    fn getBounds<'py>(&self, py: Python<'py>) -> PyResult<Vec2<'py>> {
        let mut b = self.lo.clone();
        b.extend(&self.hi);
        arr2(py, 2, self.lo.len(), &b)
    }
    /// The types (as `ry.OT`).
    fn getTypes(slf: &Bound<'_, Self>) -> PyResult<Vec<Py<PyAny>>> {
        as_nlp(slf).getTypes(slf.py())
    }
    /// A start point (the midpoint of the bounds).
    fn getInitializationSample<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        as_nlp(slf).getInitializationSample(slf.py())
    }
    /// A point uniform within the bounds.
    fn getUniformSample<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        crate::nlp_tools::uniform_sample(slf.py(), &source(slf))
    }
    /// [f, sos, ineq, eq] of a φ vector.
    fn summarizeErrors<'py>(slf: &Bound<'py, Self>, phi: &Bound<'_, PyAny>) -> PyResult<Vec1<'py>> {
        as_nlp(slf).summarizeErrors(slf.py(), phi)
    }
    /// Whether the Jacobian agrees with finite differences within the tolerance.
    #[pyo3(signature = (x, tolerance = 1e-4, featureNames = None))]
    fn checkJacobian(
        slf: &Bound<'_, Self>,
        x: &Bound<'_, PyAny>,
        tolerance: f64,
        featureNames: Option<Vec<String>>,
    ) -> PyResult<bool> {
        as_nlp(slf).checkJacobian(slf.py(), x, tolerance, featureNames)
    }
    /// Whether the f-Hessian (none: zero) agrees with finite differences.
    fn checkHessian(slf: &Bound<'_, Self>, x: &Bound<'_, PyAny>, tolerance: f64) -> PyResult<bool> {
        crate::nlp_tools::check_hessian(slf.py(), &source(slf), vec_f64(x, "checkHessian: x")?, tolerance)
    }
    /// `(cost, gradient, Hessian)` of a problem with only f and sos entries.
    fn eval_scalar<'py>(
        slf: &Bound<'py, Self>,
        x: &Bound<'_, PyAny>,
    ) -> PyResult<(f64, Vec1<'py>, Vec2<'py>)> {
        crate::nlp_tools::eval_scalar(slf.py(), &source(slf), vec_f64(x, "eval_scalar: x")?)
    }
    /// The Hessian of the f entries' sum (empty: none).
    fn getFHessian<'py>(slf: &Bound<'py, Self>, x: &Bound<'_, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        crate::nlp_tools::f_hessian(slf.py(), &source(slf), vec_f64(x, "getFHessian: x")?)
    }
    /// A description of the problem.
    #[pyo3(signature = (verbose = 0))]
    fn report(slf: &Bound<'_, Self>, verbose: i32) -> PyResult<String> {
        crate::nlp_tools::report(slf.py(), &source(slf), verbose)
    }
    /// None: a factory is no KOMO.
    fn as_KOMO(&self) -> Option<Py<PyAny>> {
        None
    }
    /// The augmented Lagrangian as a problem of its own: not implemented.
    #[pyo3(signature = (muSquaredPenalty = -1.0, muLogBarrier = -1.0))]
    fn aug_lag(&self, muSquaredPenalty: f64, muLogBarrier: f64) -> PyResult<()> {
        let _ = (muSquaredPenalty, muLogBarrier);
        Err(crate::not_implemented::error("NLP_Factory.aug_lag"))
    }
}

fn source(slf: &Bound<'_, PyNlpFactory>) -> NlpSource {
    NlpSource::Python(slf.clone().into_any().unbind())
}

fn as_nlp(slf: &Bound<'_, PyNlpFactory>) -> PyNlp {
    PyNlp { source: source(slf) }
}
