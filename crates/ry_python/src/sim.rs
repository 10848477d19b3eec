//! Robot operation in simulation: `BSpline`, `SimulationState`, and the native parts of
//! `robotic_rs.BotOp` (`_BotSim`, the control loop of `ry_sim` in its thread) and
//! `robotic_rs.Simulation` (`_Simulation`, the stepped kinematic simulation on a `Config`
//! in place). Conversions and error mapping only; `robotic_rs._botop` wraps the last two
//! with robotic's Python API (cameras, viewer, argument forms).

use crate::config::{frame_id, Config};
use crate::conv::{arr1, arr2, mat_f64, vec_f64, vec_finite};
use crate::errors::{guard, CoreError, RyError};
use numpy::{PyArray1, PyArray2, PyArray3, PyArrayMethods};
use pyo3::prelude::*;
use ry_sim::{ClockMode, Command, ControlLoop, ControlMode, SimError};

fn sim_err(e: SimError) -> CoreError {
    match e {
        SimError::Kin(k) => CoreError::Kin(k),
        e @ SimError::Invalid { .. } => CoreError::Value(e.to_string()),
        e => CoreError::Runtime(e.to_string()),
    }
}

/// Runs core simulation code under the panic guard, mapping its errors.
fn run<T>(f: impl FnOnce() -> ry_sim::Result<T>) -> PyResult<T> {
    guard(|| f().map_err(sim_err))
}

fn borrow_err(e: impl std::fmt::Display) -> PyErr {
    RyError::new_err(e.to_string())
}

/// A points argument of a spline: 2-D `K × n`, or 1-D (K points of dimension 1).
fn spline_points(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<(usize, usize, Vec<f64>)> {
    let np = obj.py().import("numpy")?;
    let arr = np.call_method1("asarray", (obj, "float64"))?;
    let ndim: usize = arr.getattr("ndim")?.extract()?;
    match ndim {
        1 => {
            let v = vec_f64(&arr, what)?;
            Ok((v.len(), 1, v))
        }
        2 => mat_f64(&arr, what),
        d => Err(pyo3::exceptions::PyValueError::new_err(format!(
            "{what}: points must be a K × n array, given {d} dimensions"
        ))),
    }
}

/// An optional velocity argument (None or empty: not given).
fn opt_vec(obj: Option<&Bound<'_, PyAny>>, what: &str) -> PyResult<Option<Vec<f64>>> {
    match obj {
        Some(o) if !o.is_none() => Ok(Some(vec_finite(o, what)?).filter(|v| !v.is_empty())),
        _ => Ok(None),
    }
}

/// A path argument: `K × n` (a 1-D array is one waypoint), checked against n.
fn path_arg(obj: &Bound<'_, PyAny>, n: usize, what: &str) -> PyResult<Vec<f64>> {
    let (rows, cols, data) = mat_f64(obj, what)?;
    if cols != n || rows == 0 {
        return Err(pyo3::exceptions::PyValueError::new_err(format!(
            "{what}: path must be K × {n}, given shape ({rows}, {cols})"
        )));
    }
    Ok(data)
}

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
        run(|| {
            slf.inner
                .set(degree, &data, dim, &t, sv.as_deref(), ev.as_deref())
                .map(|_| ())
        })?;
        Ok(slf)
    }

    /// Sets degree and knots from times; set the control points after.
    fn setKnots(&mut self, degree: usize, times: &Bound<'_, PyAny>) -> PyResult<()> {
        let t = vec_f64(times, "BSpline.setKnots: times")?;
        run(|| self.inner.set_knots(degree, &t))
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
        run(|| {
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
        run(|| self.inner.append(&data, dim, &t, inside))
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
        run(|| self.inner.overwrite_smooth(&data, dim, &t, time_cut))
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
        let out = run(|| self.inner.eval_many(&t, derivative))?;
        if scalar {
            return Ok(arr1(py, &out).into_any());
        }
        Ok(arr2(py, t.len(), self.inner.dim(), &out)?.into_any())
    }

    /// Position, velocity and acceleration at time t: a 3 × n array.
    fn eval3<'py>(&self, py: Python<'py>, time: f64) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let out = run(|| self.inner.eval3(time))?;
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
        let (r, c, data) = run(|| self.inner.bmatrix(&t, startDuplicates, endDuplicates))?;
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

/// A simulation state (robotic's `SimulationState`): `time`, `q`, `qDot`, `freePos`
/// (F × 7 world poses of the free frames), `freeVel` (F × 2 × 3: linear and angular).
#[pyclass(module = "robotic_rs._native", name = "SimulationState")]
#[derive(Debug, Default)]
pub struct PySimulationState {
    inner: ry_sim::SimulationState,
}

fn rows<const K: usize>(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<[f64; K]>> {
    let v = vec_finite(obj, what)?;
    if v.len() % K != 0 {
        return Err(pyo3::exceptions::PyValueError::new_err(format!(
            "{what}: expected rows of {K} values, given {} values",
            v.len()
        )));
    }
    Ok(v.chunks(K).map(|c| std::array::from_fn(|k| c[k])).collect())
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

fn vel_array<'py>(py: Python<'py>, v: &[[f64; 6]]) -> PyResult<Bound<'py, PyArray3<f64>>> {
    let flat: Vec<f64> = v.iter().flatten().copied().collect();
    PyArray1::from_vec(py, flat).reshape([v.len(), 2, 3])
}

/// The stepped kinematic simulation of a `Config`, in place (robotic's `Simulation`
/// with the kinematic engine; `robotic_rs.Simulation` wraps it).
#[pyclass(module = "robotic_rs._native", name = "_Simulation")]
#[derive(Debug)]
pub struct PySimulation {
    config: Py<Config>,
    sim: ry_sim::Simulation,
}

impl PySimulation {
    fn with<T>(
        &mut self,
        py: Python<'_>,
        f: impl FnOnce(&mut ry_sim::Simulation, &mut ry_kin::Config) -> ry_sim::Result<T>,
    ) -> PyResult<T> {
        let cfg = self.config.bind(py);
        let mut c = cfg.try_borrow_mut().map_err(borrow_err)?;
        let sim = &mut self.sim;
        run(|| f(sim, &mut c.inner))
    }

    fn frame(&self, py: Python<'_>, obj: &Bound<'_, PyAny>) -> PyResult<ry_kin::FrameId> {
        frame_id(&self.config.bind(py).borrow().inner, obj)
    }
}

#[pymethods]
impl PySimulation {
    /// The simulation of `config` (acted on in place) at time 0.
    #[new]
    fn new(config: &Bound<'_, Config>) -> PyResult<PySimulation> {
        let sim = {
            let mut c = config.try_borrow_mut().map_err(borrow_err)?;
            run(|| ry_sim::Simulation::new(&mut c.inner))?
        };
        Ok(PySimulation {
            config: config.clone().unbind(),
            sim,
        })
    }

    /// Advances time by tau: mode 5 (spline) follows the reference, 1 sets q = u, 2
    /// integrates q += u·tau, 3 integrates qDot += u·tau, 0 keeps q.
    fn step(&mut self, py: Python<'_>, u_control: &Bound<'_, PyAny>, tau: f64, u_mode: i32) -> PyResult<()> {
        let mode = ControlMode::from_value(u_mode).ok_or_else(|| {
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
        run(|| self.sim.set_spline_ref(&p, &t, append))
    }

    /// Ends the reference at the current state from `ctrl_time` (−1: now).
    fn resetSplineRef(&mut self, ctrl_time: f64) -> PyResult<()> {
        run(|| self.sim.reset_spline_ref(ctrl_time))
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
    fn gripperIsDone(&self, gripperFrameName: &str) -> PyResult<bool> {
        run(|| self.sim.gripper_is_done(gripperFrameName))
    }

    /// The finger joint position (half the opening width).
    fn getGripperWidth(&self, gripperFrameName: &str) -> PyResult<f64> {
        run(|| self.sim.gripper_width(gripperFrameName))
    }

    /// Attaches frame `to` to frame `from_` where it is.
    fn attach(&mut self, py: Python<'_>, from_: &Bound<'_, PyAny>, to: &Bound<'_, PyAny>) -> PyResult<()> {
        let (a, b) = (self.frame(py, from_)?, self.frame(py, to)?);
        self.with(py, |s, c| s.attach(c, a, b))
    }

    /// Releases frame `to` to the world where it is.
    fn detach(&mut self, py: Python<'_>, to: &Bound<'_, PyAny>) -> PyResult<()> {
        let b = self.frame(py, to)?;
        self.with(py, |s, c| s.detach(c, b))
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
    fn getFreeFrames(&self, py: Python<'_>) -> PyResult<Vec<Py<crate::frame::Frame>>> {
        let cfg = self.config.bind(py);
        let ids = run(|| self.sim.free_frames(&cfg.borrow().inner))?;
        ids.into_iter().map(|id| Config::frame_obj(cfg, id)).collect()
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

/// The simulated robot of `robotic_rs.BotOp`: a control loop in a Rust thread that
/// tracks the reference spline at a fixed control period (1 ms), its clock real time
/// multiplied by `timeScale` (see `ry_sim::control`). The thread is joined when this
/// object is deleted (or on `stop()`).
#[pyclass(module = "robotic_rs._native", name = "_BotSim")]
#[derive(Debug)]
pub struct PyBotSim {
    control: ControlLoop,
    n: usize,
}

impl PyBotSim {
    fn robot<T>(&self, f: impl FnOnce(&mut ry_sim::SimRobot) -> ry_sim::Result<T>) -> PyResult<T> {
        run(|| self.control.with_robot(f))
    }

    fn send(&self, command: Command) -> PyResult<()> {
        run(|| self.control.send(command))
    }
}

#[pymethods]
impl PyBotSim {
    /// Starts the simulated robot on a copy of `config` (its active joints, at rest).
    #[new]
    fn new(config: &Bound<'_, Config>, timeScale: f64) -> PyResult<PyBotSim> {
        let inner = {
            let mut c = config.try_borrow_mut().map_err(borrow_err)?;
            c.inner.ensure_kinematics();
            c.inner.clone()
        };
        let n = inner.joint_dim();
        let control = run(|| ControlLoop::spawn(inner, ClockMode::RealTime { scale: timeScale }))?;
        Ok(PyBotSim { control, n })
    }

    /// The control time.
    fn get_t(&self) -> PyResult<f64> {
        self.robot(|r| Ok(r.time()))
    }

    /// The joint state now.
    fn get_q<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        Ok(arr1(py, &self.robot(|r| Ok(r.q().to_vec()))?))
    }

    /// The joint velocity now.
    fn get_qDot<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        Ok(arr1(py, &self.robot(|r| Ok(r.q_dot().to_vec()))?))
    }

    /// The joint state at construction.
    fn get_qHome<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        Ok(arr1(py, &self.robot(|r| Ok(r.q_home().to_vec()))?))
    }

    /// Remaining time of the reference (≤ 0: it has ended).
    fn getTimeToEnd(&self) -> PyResult<f64> {
        self.robot(|r| Ok(r.time_to_end()))
    }

    /// Appends (or overwrites from `overwriteCtrlTime`, −1: now) a spline through the
    /// waypoints.
    #[pyo3(name = "move")]
    fn move_path(
        &self,
        path: &Bound<'_, PyAny>,
        times: &Bound<'_, PyAny>,
        overwrite: bool,
        overwriteCtrlTime: f64,
    ) -> PyResult<()> {
        let path = path_arg(path, self.n, "BotOp.move")?;
        let times = vec_f64(times, "BotOp.move: times")?;
        let cut_time = (overwriteCtrlTime >= 0.0).then_some(overwriteCtrlTime);
        self.send(Command::Move {
            path,
            times,
            overwrite,
            cut_time,
        })
    }

    /// Moves to q in a rest-to-rest cubic of duration sqrt(6·|Δq|/timeCost).
    fn moveTo(&self, q_target: &Bound<'_, PyAny>, timeCost: f64, overwrite: bool) -> PyResult<()> {
        let q = vec_f64(q_target, "BotOp.moveTo: q_target")?;
        self.send(Command::MoveTo {
            q,
            time_cost: timeCost,
            overwrite,
        })
    }

    /// Appends the waypoints, each segment timed by maxVel and maxAcc.
    fn moveAutoTimed(&self, path: &Bound<'_, PyAny>, maxVel: f64, maxAcc: f64) -> PyResult<()> {
        let path = path_arg(path, self.n, "BotOp.moveAutoTimed")?;
        self.send(Command::MoveAutoTimed {
            path,
            max_vel: maxVel,
            max_acc: maxAcc,
        })
    }

    /// Stops the reference where the robot is now.
    fn hold(&self) -> PyResult<()> {
        self.send(Command::Hold)
    }

    /// Moves gripper `id` to `width` at `speed`; opening releases what it holds.
    fn gripperMove(&self, id: usize, width: f64, speed: f64) -> PyResult<()> {
        self.send(Command::GripperMove {
            gripper: id,
            width,
            speed,
        })
    }

    /// Closes gripper `id` on `objName` (None: the object between the fingers).
    #[pyo3(signature = (id, speed, objName = None))]
    fn gripperClose(&self, id: usize, speed: f64, objName: Option<String>) -> PyResult<()> {
        self.send(Command::GripperClose {
            gripper: id,
            object: objName,
            speed,
        })
    }

    /// Whether gripper `id` completed its command.
    fn gripperDone(&self, id: usize) -> PyResult<bool> {
        self.robot(|r| r.gripper_done(id))
    }

    /// The opening width of gripper `id` now.
    fn getGripperPos(&self, id: usize) -> PyResult<f64> {
        self.robot(|r| r.gripper_pos(id))
    }

    /// Attaches frame `obj` to frame `parent` in the simulation.
    fn attach(&self, parent: String, obj: String) -> PyResult<()> {
        self.send(Command::Attach { parent, object: obj })
    }

    /// Releases frame `obj` to the world where it is.
    fn detach(&self, obj: String) -> PyResult<()> {
        self.send(Command::Detach { object: obj })
    }

    /// Sets a frame's world pose `[x y z qw qx qy qz]` in the simulation.
    fn setFramePose(&self, frame: String, pose: &Bound<'_, PyAny>) -> PyResult<()> {
        let p = crate::conv::vec_n(pose, "BotOp.cheat_setFramePose: pose", 7)?;
        let pose = [p[0], p[1], p[2], p[3], p[4], p[5], p[6]];
        self.send(Command::SetFramePose { frame, pose })
    }

    /// Lets `secs` of control time pass (the GIL is released meanwhile).
    fn sleep(&self, py: Python<'_>, secs: f64) -> PyResult<()> {
        let control = &self.control;
        run(|| py.detach(|| control.sleep(secs)))
    }

    /// Copies the robot state (joints, fingers, moved objects) into `config`, by name;
    /// returns `(t, timeToEnd, grippersDone)` of the state copied.
    fn syncInto(&self, config: &Bound<'_, Config>) -> PyResult<(f64, f64, bool)> {
        let mut c = config.try_borrow_mut().map_err(borrow_err)?;
        self.robot(|r| {
            r.sync_into(&mut c.inner)?;
            Ok((r.time(), r.time_to_end(), r.grippers_done()))
        })
    }

    /// A new configuration holding a copy of the simulated one (for camera images).
    fn configCopy(&self, py: Python<'_>) -> PyResult<Py<Config>> {
        let inner = self.robot(|r| Ok(r.config().clone()))?;
        Py::new(py, Config { inner })
    }

    /// Stops and joins the control thread (the state stays readable).
    fn stop(&mut self, py: Python<'_>) -> PyResult<()> {
        let control = &mut self.control;
        run(|| py.detach(|| control.stop()))
    }

    /// Whether the control thread runs.
    fn isRunning(&self) -> bool {
        self.control.is_running()
    }
}

/// Registers the classes of this module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyBSpline>()?;
    m.add_class::<PySimulationState>()?;
    m.add_class::<PySimulation>()?;
    m.add_class::<PyBotSim>()?;
    Ok(())
}
