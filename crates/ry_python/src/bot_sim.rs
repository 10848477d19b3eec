//! `_BotSim`: the simulated robot of `robotic_rs.BotOp` (the control loop of `ry_sim` in
//! its thread); `robotic_rs._botop` wraps it with robotic's Python API (cameras, viewer,
//! argument forms).

use crate::config::PyConfig;
use crate::conv::{arr1, path_arg, vec_f64};
use crate::errors::{guard_sim, write};
use numpy::PyArray1;
use pyo3::prelude::*;
use ry_sim::{ClockMode, Command, ControlLoop};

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
        guard_sim(|| self.control.with_robot(f))
    }

    fn send(&self, command: Command) -> PyResult<()> {
        guard_sim(|| self.control.send(command))
    }
}

#[pymethods]
impl PyBotSim {
    /// Starts the simulated robot on a copy of `config` (its active joints, at rest): on
    /// physics with these `physx/*` parameters (`physics=True`), or kinematic.
    #[new]
    #[pyo3(signature = (config, timeScale, physics = true, params = None))]
    fn new(
        config: &Bound<'_, PyConfig>,
        timeScale: f64,
        physics: bool,
        params: Option<Vec<(String, f64)>>,
    ) -> PyResult<PyBotSim> {
        let physics = physics.then(|| {
            let mut p = ry_sim::physics::PhysicsParams::default();
            for (k, v) in params.unwrap_or_default() {
                p.set(&k, v);
            }
            p
        });
        let inner = {
            let mut c = write(config, "the Config")?;
            c.inner.ensure_kinematics();
            c.inner.clone()
        };
        let n = inner.joint_dim();
        let control =
            guard_sim(|| ControlLoop::spawn_with(inner, ClockMode::RealTime { scale: timeScale }, physics))?;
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

    /// Appends a fine path (≥ 16 waypoints), equally spaced in time within maxVel and
    /// maxAcc (`ry_sim::auto_timed_times`).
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

    /// Closes gripper `id` on `objName` (None: the object between the fingers),
    /// squeezing with `force` (N) on physics.
    #[pyo3(signature = (id, speed, objName = None, force = ry_sim::GRIP_FORCE))]
    fn gripperClose(&self, id: usize, speed: f64, objName: Option<String>, force: f64) -> PyResult<()> {
        self.send(Command::GripperClose {
            gripper: id,
            object: objName,
            speed,
            force,
        })
    }

    /// Whether the robot runs on physics.
    fn isPhysics(&self) -> PyResult<bool> {
        self.robot(|r| Ok(r.is_physics()))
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
        guard_sim(|| py.detach(|| control.sleep(secs)))
    }

    /// Copies the robot state (joints, fingers, moved objects) into `config`, by name;
    /// returns `(t, timeToEnd, grippersDone)` of the state copied.
    fn syncInto(&self, config: &Bound<'_, PyConfig>) -> PyResult<(f64, f64, bool)> {
        let mut c = write(config, "the Config")?;
        self.robot(|r| {
            r.sync_into(&mut c.inner)?;
            Ok((r.time(), r.time_to_end(), r.grippers_done()))
        })
    }

    /// A new configuration holding a copy of the simulated one (for camera images).
    fn configCopy(&self, py: Python<'_>) -> PyResult<Py<PyConfig>> {
        let inner = self.robot(|r| Ok(r.config().clone()))?;
        Py::new(py, PyConfig { inner })
    }

    /// Stops and joins the control thread (the state stays readable).
    fn stop(&mut self, py: Python<'_>) -> PyResult<()> {
        let control = &mut self.control;
        guard_sim(|| py.detach(|| control.stop()))
    }

    /// Whether the control thread runs.
    fn isRunning(&self) -> bool {
        self.control.is_running()
    }
}
