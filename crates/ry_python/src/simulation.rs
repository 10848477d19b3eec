//! `_Simulation`: the stepped simulation (physics or kinematic, `ry_sim::Simulation`) on
//! a `Config` in place; `robotic_rs.Simulation` wraps it with robotic's Python API.

use crate::config::{frame_id, PyConfig};
use crate::conv::{arr1, path_arg, rows, vec_f64, vec_finite, vel_array};
use crate::errors::{guard_sim, read, write};
use crate::simulation_state::PySimulationState;
use numpy::{PyArray1, PyArray3};
use pyo3::prelude::*;
use ry_sim::ControlMode;

/// The stepped simulation of a `Config`, in place (robotic's `Simulation`;
/// `robotic_rs.Simulation` wraps it).
#[pyclass(module = "robotic_rs._native", name = "_Simulation")]
#[derive(Debug)]
pub struct PySimulation {
    config: Py<PyConfig>,
    sim: ry_sim::Simulation,
}

impl PySimulation {
    fn with<T>(
        &mut self,
        py: Python<'_>,
        f: impl FnOnce(&mut ry_sim::Simulation, &mut ry_kin::Config) -> ry_sim::Result<T>,
    ) -> PyResult<T> {
        let cfg = self.config.bind(py);
        let mut c = write(cfg, "the Config of this simulation")?;
        let sim = &mut self.sim;
        guard_sim(|| f(sim, &mut c.inner))
    }

    fn frame(&self, py: Python<'_>, obj: &Bound<'_, PyAny>) -> PyResult<ry_kin::FrameId> {
        frame_id(
            &read(self.config.bind(py), "the Config of this simulation")?.inner,
            obj,
        )
    }
}

#[pymethods]
impl PySimulation {
    /// The simulation of `config` (acted on in place) at time 0: on physics with these
    /// `physx/*` parameters (`physics=True`), or kinematic.
    #[new]
    #[pyo3(signature = (config, physics = false, params = None))]
    fn new(
        config: &Bound<'_, PyConfig>,
        physics: bool,
        params: Option<Vec<(String, f64)>>,
    ) -> PyResult<PySimulation> {
        let engine = if physics {
            let mut p = ry_sim::physics::PhysicsParams::default();
            for (k, v) in params.unwrap_or_default() {
                p.set(&k, v);
            }
            ry_sim::Engine::Physics(p)
        } else {
            ry_sim::Engine::Kinematic(ry_sim::Release::InPlace)
        };
        let sim = {
            let mut c = write(config, "the Config")?;
            guard_sim(|| ry_sim::Simulation::with_engine(&mut c.inner, engine))?
        };
        Ok(PySimulation {
            config: config.clone().unbind(),
            sim,
        })
    }

    /// Advances time by tau: mode 5 (spline) follows the reference, 1 sets q = u, 2
    /// integrates q += u·tau, 3 integrates qDot += u·tau, 0 keeps q.
    fn step(&mut self, py: Python<'_>, u_control: &Bound<'_, PyAny>, tau: f64, u_mode: i32) -> PyResult<()> {
        let mode = ControlMode::try_from(u_mode).map_err(|_| {
            pyo3::exceptions::PyValueError::new_err(format!("Simulation.step: unknown control mode {u_mode}"))
        })?;
        let u = vec_f64(u_control, "Simulation.step: u_control")?;
        self.with(py, |s, c| s.step(c, &u, tau, mode))
    }

    /// Steps with the spline reference for `tau_step` in steps of `tau_sim`.
    fn multi_step(&mut self, py: Python<'_>, tau_step: f64, tau_sim: f64) -> PyResult<()> {
        self.with(py, |s, c| s.multi_step(c, tau_step, tau_sim))
    }

    /// Sets (appends to, or smoothly overwrites) the spline reference.
    fn setSplineRef(
        &mut self,
        path: &Bound<'_, PyAny>,
        times: &Bound<'_, PyAny>,
        append: bool,
    ) -> PyResult<()> {
        let p = path_arg(path, self.sim.q().len(), "Simulation.setSplineRef")?;
        let t = vec_f64(times, "Simulation.setSplineRef: times")?;
        guard_sim(|| self.sim.set_spline_ref(&p, &t, append))
    }

    /// Ends the reference at the current state from `ctrl_time` (−1: now).
    fn resetSplineRef(&mut self, ctrl_time: f64) -> PyResult<()> {
        guard_sim(|| self.sim.reset_spline_ref(ctrl_time))
    }

    /// Remaining time of the reference.
    fn getTimeToSplineEnd(&self) -> f64 {
        self.sim.time_to_spline_end()
    }

    /// The simulation time.
    fn get_t(&self) -> f64 {
        self.sim.time()
    }

    /// Sets the simulation time.
    fn resetTime(&mut self, time: f64) {
        self.sim.reset_time(time);
    }

    /// The joint state.
    fn get_q<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        arr1(py, self.sim.q())
    }

    /// The joint velocity of the last step.
    fn get_qDot<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        arr1(py, self.sim.q_dot())
    }

    /// Opens or closes a gripper (by its centre frame name).
    fn moveGripper(
        &mut self,
        py: Python<'_>,
        gripperFrameName: &str,
        width: f64,
        speed: f64,
    ) -> PyResult<()> {
        self.with(py, |s, c| s.move_gripper(c, gripperFrameName, width, speed))
    }

    /// Whether the gripper reached its target.
    fn gripperIsDone(&mut self, py: Python<'_>, gripperFrameName: &str) -> PyResult<bool> {
        self.with(py, |s, c| s.gripper_is_done(c, gripperFrameName))
    }

    /// The finger joint position (half the opening width).
    fn getGripperWidth(&mut self, py: Python<'_>, gripperFrameName: &str) -> PyResult<f64> {
        self.with(py, |s, c| s.gripper_width(c, gripperFrameName))
    }

    /// Attaches frame `to` to frame `from_` where it is.
    fn attach(&mut self, py: Python<'_>, from_: &Bound<'_, PyAny>, to: &Bound<'_, PyAny>) -> PyResult<()> {
        let (a, b) = (self.frame(py, from_)?, self.frame(py, to)?);
        self.with(py, |s, c| s.attach(c, a, b))
    }

    /// Releases frame `to` where it is (from `from_`, or from everything).
    #[pyo3(signature = (to, from_ = None))]
    fn detach(
        &mut self,
        py: Python<'_>,
        to: &Bound<'_, PyAny>,
        from_: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        let b = self.frame(py, to)?;
        let a = from_.map(|f| self.frame(py, f)).transpose()?;
        self.with(py, |s, c| s.detach(c, a, b))
    }

    /// Whether the simulation runs on physics.
    fn isPhysics(&self) -> bool {
        self.sim.is_physics()
    }

    /// The state: time, q, qDot, free frame poses and velocities.
    fn getState(&mut self, py: Python<'_>) -> PyResult<PySimulationState> {
        let inner = self.with(py, |s, c| s.state(c))?;
        Ok(PySimulationState { inner })
    }

    /// Restores a state (the reference then rests at its q).
    fn setState(&mut self, py: Python<'_>, state: PyRef<'_, PySimulationState>) -> PyResult<()> {
        let st = state.inner.clone();
        drop(state);
        self.with(py, |s, c| s.set_state(c, &st))
    }

    /// The frames whose poses the state holds besides the joints.
    fn getFreeFrames(&self, py: Python<'_>) -> PyResult<Vec<Py<crate::frame::PyFrame>>> {
        let cfg = self.config.bind(py);
        let c = read(cfg, "the Config of this simulation")?;
        let ids = guard_sim(|| self.sim.free_frames(&c.inner))?;
        ids.into_iter().map(|id| PyConfig::frame_obj(cfg, id)).collect()
    }

    /// The free frames' velocities over the last step (F × 2 × 3).
    fn get_frameVelocities<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray3<f64>>> {
        vel_array(py, self.sim.frame_velocities())
    }

    /// Takes the configuration's joint state as the simulated one.
    fn pushConfigToSim(
        &mut self,
        py: Python<'_>,
        frameVelocities: &Bound<'_, PyAny>,
        jointVelocities: &Bound<'_, PyAny>,
    ) -> PyResult<()> {
        let fv = if frameVelocities.is_none() {
            Vec::new()
        } else {
            rows::<6>(frameVelocities, "pushConfigToSim: frameVelocities")?
        };
        let jv = if jointVelocities.is_none() {
            Vec::new()
        } else {
            vec_finite(jointVelocities, "pushConfigToSim: jointVelocities")?
        };
        self.with(py, |s, c| s.push_config(c, &jv, &fv))
    }
}

/// The physics scene the engine builds from `config`, as text (`ry_sim`'s
/// `Scene::describe`): what `Simulation(C, physx, verbose=1)` and a simulated `BotOp` with
/// `botsim/verbose` ≥ 1 print. Analyses a copy; `config` is not touched.
#[pyfunction]
pub(crate) fn _describe_physics(config: &Bound<'_, PyConfig>) -> PyResult<String> {
    let mut c = read(config, "the Config")?.inner.clone();
    guard_sim(|| {
        let scene = ry_sim::physics::Scene::new(&mut c)?;
        Ok(scene.describe(&c))
    })
}
