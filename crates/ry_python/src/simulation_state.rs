//! `SimulationState`: a saved state of a simulation.

use crate::conv::{arr1, arr2, rows, vec_finite, vel_array};
use numpy::{PyArray1, PyArray2, PyArray3};
use pyo3::prelude::*;

/// A simulation state (robotic's `SimulationState`): `time`, `q`, `qDot`, `freePos`
/// (F × 7 world poses of the free frames), `freeVel` (F × 2 × 3: linear and angular).
#[pyclass(module = "robotic_rs._native", name = "SimulationState")]
#[derive(Debug, Default)]
pub struct PySimulationState {
    pub(crate) inner: ry_sim::SimulationState,
}

#[pymethods]
impl PySimulationState {
    /// An empty state.
    #[new]
    fn new() -> PySimulationState {
        PySimulationState::default()
    }

    /// Simulation time (s).
    #[getter]
    fn get_time(&self) -> f64 {
        self.inner.time
    }

    #[setter]
    fn set_time(&mut self, time: f64) {
        self.inner.time = time;
    }

    /// Joint vector.
    #[getter]
    fn get_q<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        arr1(py, &self.inner.q)
    }

    #[setter]
    fn set_q(&mut self, q: &Bound<'_, PyAny>) -> PyResult<()> {
        self.inner.q = vec_finite(q, "SimulationState.q")?;
        Ok(())
    }

    /// Joint velocity.
    #[getter]
    fn get_qDot<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        arr1(py, &self.inner.q_dot)
    }

    #[setter]
    fn set_qDot(&mut self, q_dot: &Bound<'_, PyAny>) -> PyResult<()> {
        self.inner.q_dot = vec_finite(q_dot, "SimulationState.qDot")?;
        Ok(())
    }

    /// World poses of the free frames (F × 7, `[x y z qw qx qy qz]`).
    #[getter]
    fn get_freePos<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let flat: Vec<f64> = self.inner.free_pos.iter().flatten().copied().collect();
        arr2(py, self.inner.free_pos.len(), 7, &flat)
    }

    #[setter]
    fn set_freePos(&mut self, poses: &Bound<'_, PyAny>) -> PyResult<()> {
        self.inner.free_pos = rows::<7>(poses, "SimulationState.freePos")?;
        Ok(())
    }

    /// Velocities of the free frames (F × 2 × 3: linear, angular; world frame).
    #[getter]
    fn get_freeVel<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray3<f64>>> {
        vel_array(py, &self.inner.free_vel)
    }

    #[setter]
    fn set_freeVel(&mut self, vel: &Bound<'_, PyAny>) -> PyResult<()> {
        self.inner.free_vel = rows::<6>(vel, "SimulationState.freeVel")?;
        Ok(())
    }

    fn __str__(&self) -> String {
        let s = &self.inner;
        format!(
            "time: {}, q: {:?}, qDot: {:?}, freePos: {:?}, freeVel: {:?}",
            s.time, s.q, s.q_dot, s.free_pos, s.free_vel
        )
    }

    fn __repr__(&self) -> String {
        format!(
            "SimulationState(time={}, q: {}, free frames: {})",
            self.inner.time,
            self.inner.q.len(),
            self.inner.free_pos.len()
        )
    }
}
