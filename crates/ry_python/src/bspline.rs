//! `BSpline`: a B-spline of vectors over time (the core is `ry_sim::bspline`).

use crate::conv::{arr1, arr2, opt_vec, spline_points, vec_f64};
use crate::errors::guard_sim;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;

/// A B-spline of vectors over time (RAI's `BSpline`; see `ry_sim::bspline` for the
/// construction rule): `set(degree, points, times)`, `eval(times, derivative)`.
#[pyclass(module = "robotic_rs._native", name = "BSpline")]
#[derive(Debug, Default)]
pub struct PyBSpline {
    inner: ry_sim::BSpline,
}

#[pymethods]
impl PyBSpline {
    /// An empty spline (degree 3).
    #[new]
    fn new() -> PyBSpline {
        PyBSpline::default()
    }

    /// Sets the spline from K points (K × n, or K values) at K non-decreasing times;
    /// `startVel`/`endVel` (`setStartVel`/`setEndVel`, degree ≥ 2) set the boundary
    /// velocities. Returns the spline.
    #[pyo3(signature = (degree, points, times, startVel = None, endVel = None, *, setStartVel = None, setEndVel = None))]
    #[allow(clippy::too_many_arguments, reason = "robotic's keywords and their aliases")]
    fn set<'py>(
        mut slf: PyRefMut<'py, Self>,
        degree: usize,
        points: &Bound<'py, PyAny>,
        times: &Bound<'py, PyAny>,
        startVel: Option<&Bound<'py, PyAny>>,
        endVel: Option<&Bound<'py, PyAny>>,
        setStartVel: Option<&Bound<'py, PyAny>>,
        setEndVel: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<PyRefMut<'py, Self>> {
        let (_, dim, data) = spline_points(points, "BSpline.set")?;
        let t = vec_f64(times, "BSpline.set: times")?;
        let sv = opt_vec(startVel.or(setStartVel), "BSpline.set: startVel")?;
        let ev = opt_vec(endVel.or(setEndVel), "BSpline.set: endVel")?;
        guard_sim(|| {
            slf.inner
                .set(degree, &data, dim, &t, sv.as_deref(), ev.as_deref())
                .map(|_| ())
        })?;
        Ok(slf)
    }

    /// Sets degree and knots from times; set the control points after.
    fn setKnots(&mut self, degree: usize, times: &Bound<'_, PyAny>) -> PyResult<()> {
        let t = vec_f64(times, "BSpline.setKnots: times")?;
        guard_sim(|| self.inner.set_knots(degree, &t))
    }

    /// Sets the control points (with the boundary duplicates of RAI's rule unless told
    /// otherwise; their number must fit the knots).
    #[pyo3(signature = (points, addStartDuplicates = true, addEndDuplicates = true, setStartVel = None, setEndVel = None))]
    fn setCtrlPoints(
        &mut self,
        points: &Bound<'_, PyAny>,
        addStartDuplicates: bool,
        addEndDuplicates: bool,
        setStartVel: Option<&Bound<'_, PyAny>>,
        setEndVel: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        let (_, dim, data) = spline_points(points, "BSpline.setCtrlPoints")?;
        let sv = opt_vec(setStartVel, "BSpline.setCtrlPoints: setStartVel")?;
        let ev = opt_vec(setEndVel, "BSpline.setCtrlPoints: setEndVel")?;
        guard_sim(|| {
            self.inner.set_ctrl_points(
                &data,
                dim,
                addStartDuplicates,
                addEndDuplicates,
                sv.as_deref(),
                ev.as_deref(),
            )
        })
    }

    /// Appends points at times relative to the current end (`inside`: blend through the
    /// old end instead of passing it at rest).
    #[pyo3(signature = (points, times_rel, inside = false))]
    fn append(
        &mut self,
        points: &Bound<'_, PyAny>,
        times_rel: &Bound<'_, PyAny>,
        inside: bool,
    ) -> PyResult<()> {
        let (_, dim, data) = spline_points(points, "BSpline.append")?;
        let t = vec_f64(times_rel, "BSpline.append: times_rel")?;
        guard_sim(|| self.inner.append(&data, dim, &t, inside))
    }

    /// Replaces the spline from `time_cut` on, continuing its position and velocity
    /// there, through the points at `time_cut + times_rel`.
    fn overwriteSmooth(
        &mut self,
        points: &Bound<'_, PyAny>,
        times_rel: &Bound<'_, PyAny>,
        time_cut: f64,
    ) -> PyResult<()> {
        let (_, dim, data) = spline_points(points, "BSpline.overwriteSmooth")?;
        let t = vec_f64(times_rel, "BSpline.overwriteSmooth: times_rel")?;
        guard_sim(|| self.inner.overwrite_smooth(&data, dim, &t, time_cut))
    }

    /// The spline (or its `derivative`-th derivative) at the times: len(times) × n for a
    /// vector of times, n for a scalar time. Outside its range the spline stays at its
    /// end points; derivatives are 0 there (and at the end time).
    #[pyo3(signature = (sampleTimes, derivative = 0))]
    fn eval<'py>(
        &self,
        py: Python<'py>,
        sampleTimes: &Bound<'py, PyAny>,
        derivative: usize,
    ) -> PyResult<Bound<'py, PyAny>> {
        let ndim: usize = py
            .import("numpy")?
            .call_method1("ndim", (sampleTimes,))?
            .extract()?;
        let scalar = ndim == 0;
        let t = vec_f64(sampleTimes, "BSpline.eval: times")?;
        let out = guard_sim(|| self.inner.eval_many(&t, derivative))?;
        if scalar {
            return Ok(arr1(py, &out).into_any());
        }
        Ok(arr2(py, t.len(), self.inner.dim(), &out)?.into_any())
    }

    /// Position, velocity and acceleration at time t: a 3 × n array.
    fn eval3<'py>(&self, py: Python<'py>, time: f64) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let out = guard_sim(|| self.inner.eval3(time))?;
        arr2(py, 3, self.inner.dim(), &out)
    }

    /// The B-matrix: `eval(sampleTimes) = B @ getCtrlPoints()`; with `startDuplicates` /
    /// `endDuplicates` the duplicate control points' columns are merged.
    #[pyo3(signature = (sampleTimes, startDuplicates = false, endDuplicates = false))]
    fn getBmatrix<'py>(
        &self,
        py: Python<'py>,
        sampleTimes: &Bound<'py, PyAny>,
        startDuplicates: bool,
        endDuplicates: bool,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let t = vec_f64(sampleTimes, "BSpline.getBmatrix: times")?;
        let (r, c, data) = guard_sim(|| self.inner.bmatrix(&t, startDuplicates, endDuplicates))?;
        arr2(py, r, c, &data)
    }

    /// The knot vector.
    fn getKnots<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        arr1(py, self.inner.knots())
    }

    /// The control points (one per row).
    fn getCtrlPoints<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        arr2(
            py,
            self.inner.ctrl_count(),
            self.inner.dim(),
            self.inner.ctrl_points(),
        )
    }

    /// The first time of the spline.
    fn begin(&self) -> f64 {
        self.inner.begin()
    }

    /// The last time of the spline.
    fn end(&self) -> f64 {
        self.inner.end()
    }

    /// The degree.
    #[getter]
    fn degree(&self) -> usize {
        self.inner.degree()
    }

    /// The knot vector (a copy).
    #[getter]
    fn knots<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.getKnots(py)
    }

    /// The control points (a copy).
    #[getter]
    fn ctrlPoints<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.getCtrlPoints(py)
    }

    /// Pickling: `(type(self), (), state)` with degree, knots and control points.
    fn __reduce__<'py>(slf: &Bound<'py, PyBSpline>) -> PyResult<Bound<'py, pyo3::types::PyTuple>> {
        let state = crate::pickle::bspline_state(slf.py(), &slf.borrow().inner)?;
        crate::pickle::reduce(slf.as_any(), state.into_any())
    }

    /// Sets the spline from a `__reduce__` state.
    fn __setstate__(&mut self, state: &Bound<'_, PyAny>) -> PyResult<()> {
        self.inner = crate::pickle::bspline_from_state(state)?;
        Ok(())
    }

    fn __repr__(&self) -> String {
        format!(
            "BSpline(degree={}, knots={}, ctrlPoints={}×{})",
            self.inner.degree(),
            self.inner.knots().len(),
            self.inner.ctrl_count(),
            self.inner.dim()
        )
    }
}
