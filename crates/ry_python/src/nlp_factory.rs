//! `NLP_Factory`: an NLP built from Python callbacks.

use crate::conv::vec_f64;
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
}
