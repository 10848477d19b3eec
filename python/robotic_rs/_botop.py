"""`BotOp` in simulation, `Simulation`, `SimulationState` and `BSpline`: RAI's
robot-operation interface without a robot, as thin wrappers over the native types of
`ry_sim` (crates/ry_sim; the bindings are crates/ry_python/src/bot_sim.rs and simulation.rs).

Map of the module:

* `BSpline`, `SimulationState` — the native classes themselves (RAI's construction rule
  of B-splines: the control points are the given points with the first and last
  repeated `degree // 2` times, the knots the times clamped at both ends, or their
  midpoints for even degrees).
* `BotOp` — the robot runs in a control loop in a Rust thread (`_native._BotSim`) that
  tracks the reference spline in steps of 1 ms of control time, on physics (default:
  drives pull the joints along the reference, objects fall and are pushed, fingers hold
  by friction; see docs/physics.md) or kinematic (`engine='kinematic'` or the parameter
  `botsim/engine`: the robot follows the reference exactly, a closing gripper attaches
  the object between its fingers, opening drops it straight down). Control time is real
  time multiplied by a time scale (1 = real time; the keyword `timeScale` or the
  environment variable `RY_BOTOP_TIME_SCALE` accelerates it, for tests and data
  generation; a simulation slower than that runs as fast as it can). The state at a
  control time depends only on the commands and the control times they were given at,
  never on thread timing. Moves append to the reference (the old end passed at rest) or
  overwrite it continuing position and velocity. `sync(C)` copies joints, fingers and
  objects into C and updates C's viewer if one is open. Camera images come from the CPU
  renderer (`CameraView`) on a copy of the simulated configuration. `useRealRobot=True`
  says there is no robot driver and runs the simulation. The step interface:
  `stepObservation()` returns a `StepObservation` (control time, position, velocity,
  reference); `stepAction` replaces the reference by a rest-to-rest motion of 3·lmbda
  seconds (robotic 0.4.2's end point and duration).
* `Simulation` — RAI's stepped simulation on the user's `Config` in place
  (`_native._Simulation`): physics for `SimulationEngine.physx`/`bullet`, the kinematic
  engine for `kinematic`: `step(u_control, tau, u_mode)`, `setSplineRef`, the gripper,
  `getState`/`setState`, `getImageAndDepth`, `getScreenshot`.

Timing of `moveTo` (measured on robotic 0.4.2): a rest-to-rest cubic of duration
T = sqrt(6·|Δq| / timeCost), i.e. `timeCost` is the peak acceleration (6·|Δq|/T²);
moveTo(qHome + 0.2 e₂) takes 1.0954 s (RAI: 1.0957 s, its physics lags slightly).
`move(path, [T])` with K > 1 waypoints spaces them T/(K−1) apart, the first T/(K−1) after
the start (robotic 0.4.2 reports a duration of 2, 1.5, 1.25 for T = 1, K = 2, 3, 5).
"""

from __future__ import annotations

import math
import os
from typing import Any

import numpy as np

from . import _native, _params, _viewer
from . import _not_implemented as _ni
from ._native import BSpline, SimulationState

# CameraView is not in the stub of _native
_n: Any = _native

__all__ = ["BSpline", "BotOp", "Simulation", "SimulationState", "StepObservation"]


def _time_scale(explicit: float | None) -> float:
    if explicit is not None:
        s = float(explicit)
    else:
        s = float(os.environ.get("RY_BOTOP_TIME_SCALE", "1") or 1)
    if not (s > 0 and math.isfinite(s)):
        raise ValueError(f"BotOp: the time scale must be positive, given {s}")
    return s


def _botsim_physics(engine: str | None) -> bool:
    """Whether BotOp runs on physics: `engine` ('physx', 'bullet' or 'kinematic'), else
    robotic's parameter `botsim/engine`, else physics."""
    from . import params_get

    name = engine if engine is not None else params_get("botsim/engine", "physx")
    name = str(name)
    if name not in ("physx", "bullet", "kinematic"):
        raise ValueError(f"BotOp: unknown engine '{name}' (physx, bullet or kinematic)")
    return name != "kinematic"


def _value(x: Any) -> int:
    """An enum member (or an int) as its integer value."""
    return int(getattr(x, "value", x))


def _name(x: Any) -> str:
    """A Frame (or a name) as its name."""
    return str(getattr(x, "name", x))


class BotOp:
    """Robot operation in simulation (`useRealRobot=False`): the robot tracks a reference
    spline, stepped by a control loop in its own thread; on physics (default; `engine=
    'kinematic'` or `ry.params_add({'botsim/engine': 'kinematic'})` for the kinematic
    robot that follows the reference exactly); see the module doc for the time model."""

    def __init__(self, C: Any, useRealRobot: bool = False, auto_launch: bool = True, timeScale: float | None = None, engine: str | None = None) -> None:
        del auto_launch
        params = _params.defaults(_params.BOTSIM)
        if useRealRobot and not params["bot/blockRealRobot"]:
            # No robot driver exists here (robotic's pip build has none either and raises);
            # the tutorials' pattern `if bot.get_t()==0: use a sim` then carries on.
            print("-- robotic_rs BotOp: no real-robot interface (no Franka driver); running the robot in simulation")
        if str(params["botsim/engine"]) == "physx":
            _params.defaults(_params.PHYSX)
        if float(params["botsim/verbose"]) > 1:
            _params.query("sim/displayVisualsOnly", True)
        _params.defaults(_params.BOT_AFTER_SIM)
        if timeScale is None and not os.environ.get("RY_BOTOP_TIME_SCALE"):
            timeScale = float(params["botsim/hyperSpeed"])
        self._scale = _time_scale(timeScale)
        if float(params["botsim/verbose"]) >= 1 and _botsim_physics(engine):
            # robotic's physx engine logs how it builds its scene at this level
            print(_native._describe_physics(C), end="")
        self._bot = _native._BotSim(C, self._scale, _botsim_physics(engine), _physx_params())
        self._n = int(np.asarray(C.getJointState()).size)
        self._camera_config: Any = None
        self._cameras: dict[str, Any] = {}

    # --- time and state -------------------------------------------------------------

    def get_t(self) -> float:
        """The control time in seconds since construction (scaled by the time scale)."""
        return float(self._bot.get_t())

    def get_q(self) -> np.ndarray:
        """The robot's joint state now."""
        return self._bot.get_q()

    def get_qDot(self) -> np.ndarray:
        """The robot's joint velocity now."""
        return self._bot.get_qDot()

    def get_qHome(self) -> np.ndarray:
        """The joint state of the configuration at construction."""
        return self._bot.get_qHome()

    def stepObservation(self) -> StepObservation:
        """The observation the step interface acts on: control time, joint position and
        velocity, and the reference position now (the kinematic robot is on it)."""
        obs = StepObservation()
        obs.ctrlTime = self.get_t()
        obs.qpos = self.get_q()
        obs.qvel = self.get_qDot()
        obs.qref = obs.qpos.copy()
        return obs

    def stepAction(self, delta: Any, obs: StepObservation, lmbda: float, maxAccel: float = 5.0, xi: float = 1.0) -> None:
        """Acts on an observation: replaces the reference (continuing the current motion)
        by a spline that comes to rest after `3·lmbda` seconds at
        `qref + 2·(delta + (1 − 2·xi)·lmbda·qvel)`, `delta` clipped to ±maxAccel·lmbda²
        per joint: robotic 0.4.2's end point and duration (the path between them is our
        cubic)."""
        lmbda = float(lmbda)
        if not (lmbda > 0 and math.isfinite(lmbda)):
            raise ValueError(f"BotOp.stepAction: lmbda must be positive, given {lmbda}")
        d = np.asarray(delta, dtype=np.float64).ravel()
        if d.shape != (self._n,) or not np.all(np.isfinite(d)):
            raise ValueError(f"BotOp.stepAction: delta must be {self._n} finite numbers, given shape {d.shape}")
        bound = abs(float(maxAccel)) * lmbda * lmbda
        d = np.clip(d, -bound, bound)
        target = np.asarray(obs.qref, dtype=np.float64) + 2.0 * (d + (1.0 - 2.0 * float(xi)) * lmbda * np.asarray(obs.qvel, dtype=np.float64))
        self._bot.move(target[None, :], [3.0 * lmbda], True, -1.0)

    def get_tauExternal(self) -> np.ndarray:
        """External torques (not simulated: 0)."""
        return np.zeros(self._n)

    def getTimeToEnd(self) -> float:
        """Remaining time of the reference (≤ 0: it has ended)."""
        return float(self._bot.getTimeToEnd())

    # --- reference ------------------------------------------------------------------

    def move(self, path: Any, times: Any, overwrite: bool = False, overwriteCtrlTime: float = -1.0) -> None:
        """Appends (or, with `overwrite`, replaces from `overwriteCtrlTime` or now on,
        continuing the current position and velocity) a cubic spline through the
        waypoints at the times relative to its start; a single time T for K waypoints
        spaces them T/(K−1) apart."""
        self._bot.move(path, times, bool(overwrite), float(overwriteCtrlTime))

    def moveTo(self, q_target: Any, timeCost: float = 1.0, overwrite: bool = False) -> None:
        """Moves to q_target in a rest-to-rest cubic of duration sqrt(6·|Δq|/timeCost),
        appended to the reference (or replacing it, with `overwrite`: a reactive target
        controller that blends from the current motion)."""
        self._bot.moveTo(q_target, float(timeCost), bool(overwrite))

    def moveAutoTimed(self, path: Any, maxVel: float = 1.0, maxAcc: float = 1.0) -> None:
        """Appends a fine path (at least 16 waypoints, as robotic requires) with equal
        time spacing, chosen so that its finite-difference velocities and accelerations
        stay within maxVel and maxAcc (robotic's timing)."""
        self._bot.moveAutoTimed(path, float(maxVel), float(maxAcc))

    def hold(self, floating: bool = False, damping: bool = True) -> None:
        """Stops the reference where the robot is now."""
        del floating, damping
        self._bot.hold()

    def floating(self) -> None:
        """Same as `hold` in the kinematic simulation."""
        self.hold()

    def stop(self, C: Any) -> None:
        """Stops the robot where it is and syncs C."""
        self.hold()
        self.sync(C, 0.0)

    def setCompliance(self, J: Any, compliance: float = 0.5) -> None:
        """Accepted; the kinematic robot is never compliant."""
        del J, compliance

    def home(self, C: Any) -> None:
        """Drives the robot home (robotic: `moveTo(qHome, 1., True); wait(C)`)."""
        self.moveTo(self.get_qHome(), 1.0, True)
        self.wait(C, forKeyPressed=False, forTimeToEnd=True)

    # --- sync and wait --------------------------------------------------------------

    def _sync(self, C: Any, waitTime: float, viewMsg: str) -> tuple[float, float, bool]:
        _params.query("bot/raiseWindow", False)
        self._bot.sleep(float(waitTime))
        state = self._bot.syncInto(C)
        # an open viewer shows C soon, from its display thread: the caller's loop never
        # waits for it (and sync never starts a viewer)
        _viewer.show_later(C, viewMsg or None)
        return state

    def sync(self, C: Any, waitTime: float = 0.1, viewMsg: str = "") -> int:
        """Waits `waitTime` (control time), copies the robot state (joints, gripper, moved
        objects) into C, updates its display, and returns the last key (0: none)."""
        self._sync(C, waitTime, viewMsg)
        return 0

    def wait(self, C: Any, forKeyPressed: bool = True, forTimeToEnd: bool = True, forGripper: bool = False, syncFrequency: float = 0.05) -> int:
        """Syncs until the reference ended (`forTimeToEnd`) or the grippers are done
        (`forGripper`); a key press never comes headless, so `forKeyPressed` alone returns
        after one sync."""
        del forKeyPressed
        while True:
            # decided on the state C was synced to, so that C holds the state that ended it
            _, time_to_end, grippers_done = self._sync(C, syncFrequency, "")
            if forTimeToEnd and time_to_end <= 0:
                return 0
            if forGripper and grippers_done:
                return 0
            if not forTimeToEnd and not forGripper:
                return 0

    def getKeyPressed(self) -> int:
        """The last key pressed in a viewer (0: none; headless always 0)."""
        return 0

    # --- gripper --------------------------------------------------------------------

    def gripperMove(self, leftRight: Any, width: float = 0.075, speed: float = 0.2) -> None:
        """Moves the gripper to the opening `width` (m) at `speed` (m/s). On physics a
        finger that meets an object squeezes it (10 N) and friction holds it; opening lets
        it go. Kinematic: opening drops a held object onto what is below it."""
        self._bot.gripperMove(_value(leftRight), float(width), float(speed))

    def gripperClose(self, leftRight: Any, force: float = 10.0, width: float = 0.05, speed: float = 0.1) -> None:
        """Closes the gripper: on physics squeezing what it meets with `force` (N);
        kinematic: the object between the fingers (if any) is attached."""
        del width
        self._bot.gripperClose(_value(leftRight), float(speed), None, float(force))

    def gripperCloseGrasp(self, leftRight: Any, objName: str, force: float = 10.0, width: float = 0.05, speed: float = 0.1) -> None:
        """Closes the gripper on `objName` (physics: as `gripperClose`; kinematic: attaches
        it when closed)."""
        del width
        self._bot.gripperClose(_value(leftRight), float(speed), _name(objName), float(force))

    def gripperDone(self, leftRight: Any) -> bool:
        """Whether the last gripper command has completed."""
        return bool(self._bot.gripperDone(_value(leftRight)))

    def getGripperPos(self, leftRight: Any) -> float:
        """The gripper opening width now (m)."""
        return float(self._bot.getGripperPos(_value(leftRight)))

    def attach(self, gripper: Any, obj: Any) -> None:
        """Attaches `obj` to the frame `gripper` in the simulation."""
        self._bot.attach(_name(gripper), _name(obj))

    def detach(self, gripper: Any, obj: Any) -> None:
        """Releases `obj` from `gripper`: it stays where it is, attached to the world."""
        del gripper
        self._bot.detach(_name(obj))

    def cheat_setFramePose(self, frame: Any, pose: Any) -> None:
        """Sets a frame's pose in the simulation."""
        self._bot.setFramePose(_name(frame), pose)

    # --- cameras --------------------------------------------------------------------

    def _scene(self) -> Any:
        """The configuration camera images are rendered from, synced to the robot now."""
        if self._camera_config is None:
            self._camera_config = self._bot.configCopy()
        self._bot.syncInto(self._camera_config)
        return self._camera_config

    def _camera(self, name: str) -> Any:
        cam = self._cameras.get(name)
        if cam is None:
            scene = self._scene()
            frame = scene.getFrame(name, False)
            if frame is None:
                raise ValueError(f"BotOp: no camera frame '{name}'")
            cam = _n.CameraView(scene)
            # given as a Frame, the camera's intrinsics are known before the first image
            cam.setCamera(frame)
            self._cameras[name] = cam
        return cam

    def getImageAndDepth(self, sensorName: str) -> tuple[np.ndarray, np.ndarray]:
        """(rgb H × W × 3 uint8, depth H × W float32 metres) of the camera frame now."""
        cam = self._camera(sensorName)
        rgb, depth = cam.computeImageAndDepth(self._scene())
        return rgb, depth

    def getImage(self, sensorName: str) -> np.ndarray:
        """The rgb image of the camera frame now."""
        return self.getImageAndDepth(sensorName)[0]

    def getCameraFxycxy(self, sensorName: str) -> np.ndarray:
        """[fx, fy, cx, cy] of the camera in pixels."""
        return np.asarray(self._camera(sensorName).getFxycxy(), dtype=np.float64)

    def getImageDepthPcl(self, sensorName: str, globalCoordinates: bool = False) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(rgb, depth, points H × W × 3): the points in the camera's optical coordinates
        (x right, y down, z forward, as `depthImage2PointCloud`) or, with
        `globalCoordinates`, in the world frame."""
        from . import depthImage2PointCloud

        rgb, depth = self.getImageAndDepth(sensorName)
        cam = self._camera(sensorName)
        pts = depthImage2PointCloud(depth, cam.getFxycxy())
        if globalCoordinates:
            # robotic 0.4.2 maps these camera coordinates to the world by the camera
            # frame's pose as they are (checked against it on cameraWrist)
            f = self._camera_config.getFrame(sensorName)
            R = np.asarray(f.getRotationMatrix())
            p = np.asarray(f.getPosition())
            pts = pts @ R.T + p
        return rgb, depth, pts

    # Hardware launchers and extras of robotic's BotOp that need a real robot or devices.
    launch_arucoObjTracker = _ni.method("BotOp.launch_arucoObjTracker")
    launch_arucos = _ni.method("BotOp.launch_arucos")
    launch_baslers = _ni.method("BotOp.launch_baslers")
    launch_camera = _ni.method("BotOp.launch_camera")
    launch_franka = _ni.method("BotOp.launch_franka")
    launch_simulation = _ni.method("BotOp.launch_simulation")
    launch_trossen = _ni.method("BotOp.launch_trossen")
    setControllerWriteData = _ni.method("BotOp.setControllerWriteData")
    sound = _ni.method("BotOp.sound")


_PHYSX_PARAMS = ("defaultFriction", "defaultRestitution", "angularDamping", "motorKp", "motorKd", "motorLimit", "gravity", "contactFrequency", "solverIterations")


class StepObservation:
    """What `BotOp.stepObservation()` returns and `stepAction` acts on."""

    def __init__(self) -> None:
        self.ctrlTime: float = 0.0
        self.qpos: np.ndarray = np.zeros(0)
        self.qref: np.ndarray = np.zeros(0)
        self.qvel: np.ndarray = np.zeros(0)


def _physx_params() -> list[tuple[str, float]]:
    """The `physx/*` parameters set by `ry.params_add` (not the defaults registered for
    `params_print`), as (name, value)."""
    user = _params.user_set("physx/")
    out = []
    for name in _PHYSX_PARAMS:
        v = user.get(name)
        if isinstance(v, (int, float)) and not isinstance(v, bool):
            out.append(("physx/" + name, float(v)))
    return out


class Simulation:
    """RAI's `Simulation` on the given `Config` in place: time advances only by
    `step(u_control, tau, u_mode)`, so runs are deterministic. `SimulationEngine.physx`
    (and `bullet`) run rigid-body physics (crate `ry_sim::physics`, on rapier): frames with
    a mass fall, tip, slide and are pushed by the robot, whose joints are PD-driven to the
    references; `physx/*` parameters of `ry.params_add` (defaultFriction,
    defaultRestitution, angularDamping, motorKp, motorKd, motorLimit) apply.
    `SimulationEngine.kinematic` sets the joints exactly and moves nothing else."""

    def __init__(self, C: Any, engine: Any = 1, verbose: int = 2) -> None:
        # robotic's simulation with verbose > 1 has a display thread showing C
        self._display = int(verbose) > 1
        self._engine_name = "kinematic" if _value(engine) == 3 else "physx"
        if _value(engine) != 3:
            _params.defaults(_params.PHYSX)
        self._C = C
        if int(verbose) >= 1 and _value(engine) != 3:
            # robotic's physx engine logs how it builds its scene from verbose 1 on
            print(_native._describe_physics(C), end="")
        self._sim = _native._Simulation(C, _value(engine) != 3, _physx_params())
        self._camera_view: Any = None
        self._camera_name: str | None = None

    def step(self, u_control: Any = (), tau: float = 0.01, u_mode: Any = 2) -> None:
        """Advances time by tau: `spline` (5) follows the reference, `position` (1) sets
        q = u, `velocity` (2) integrates q += u·tau, `acceleration` (3) integrates qDot,
        `none` (0) keeps q."""
        self._sim.step(u_control, float(tau), _value(u_mode))
        if self._display and _viewer._SERVER is not None:
            self._show()

    def multi_step(self, tau_step: float, tau_sim: float) -> None:
        """Steps with the spline reference for `tau_step` in steps of `tau_sim`."""
        self._sim.multi_step(float(tau_step), float(tau_sim))
        if self._display and _viewer._SERVER is not None:
            self._show()

    def _show(self) -> None:
        """Has the viewer's display thread show C (at its rate; the step never waits)."""
        _viewer.show_later(self._C, f"Kin/Simulation [{self._engine_name}] - time: {self._sim.get_t():.3f}")

    def setSplineRef(self, path: Any, times: Any, append: bool = True) -> None:
        """Sets the reference: waypoints at times after the end of the current reference
        (`append`, passing its end at rest) or from now on, smoothly continuing position
        and velocity (`append=False`); a reference that has ended starts at the current
        state."""
        self._sim.setSplineRef(path, times, bool(append))

    def resetSplineRef(self, ctrl_time: float = -1.0) -> None:
        """Ends the reference at the current state (from `ctrl_time`; −1: now)."""
        self._sim.resetSplineRef(float(ctrl_time))

    def getTimeToSplineEnd(self) -> float:
        """Remaining time of the reference."""
        return float(self._sim.getTimeToSplineEnd())

    def get_t(self) -> float:
        """The simulation time."""
        return float(self._sim.get_t())

    def resetTime(self, t: float = 0.0) -> None:
        """Sets the simulation time (the reference keeps its absolute times)."""
        self._sim.resetTime(float(t))

    def get_q(self) -> np.ndarray:
        """The joint state."""
        return self._sim.get_q()

    def get_qDot(self) -> np.ndarray:
        """The joint velocity of the last step."""
        return self._sim.get_qDot()

    def getScreenshot(self) -> np.ndarray:
        """An RGB image (H × W × 3 uint8) of the scene from the viewer's default camera
        (robotic: its simulation window), rendered on the CPU."""
        view = _n.CameraView(self._C)
        rgb, _ = view.computeImageAndDepth(self._C)
        return rgb

    def getState(self) -> Any:
        """The state: `SimulationState` with `time`, `q`, `qDot`, `freePos` (F × 7 world
        poses of the free frames, `getFreeFrames()`), `freeVel` (F × 2 × 3)."""
        return self._sim.getState()

    def setState(self, state: Any) -> None:
        """Restores a state from `getState`; the reference then rests at its q."""
        self._sim.setState(state)

    def getFreeFrames(self) -> list[Any]:
        """The frames whose poses the state holds besides the joints: the objects (frames
        with a shape that no joint moves and that carry no joint)."""
        return list(self._sim.getFreeFrames())

    def get_frameVelocities(self) -> np.ndarray:
        """Velocities of the free frames over the last step (F × 2 × 3: linear, angular)."""
        return self._sim.get_frameVelocities()

    def pushConfigToSim(self, frameVelocities: Any = None, jointVelocities: Any = None) -> None:
        """Takes C's joint state as the simulated one (with these velocities; none: 0)."""
        self._sim.pushConfigToSim(frameVelocities, jointVelocities)

    def moveGripper(self, gripperFrameName: Any, width: float, speed: float = 0.3) -> None:
        """Opens or closes the gripper to `width` (finger distance, m). On physics the
        finger reference leads the finger by 0.01·speed, so a finger that closes on an
        object squeezes it with motorKp·0.01·speed and friction holds it (robotic's rule);
        kinematic: closing grasps the object between the fingers, opening releases it."""
        self._sim.moveGripper(_name(gripperFrameName), float(width), float(speed))

    def gripperIsDone(self, gripperFrameName: Any) -> bool:
        """Whether the gripper reached its target."""
        return bool(self._sim.gripperIsDone(_name(gripperFrameName)))

    def getGripperWidth(self, gripperFrameName: Any) -> float:
        """The finger joint position (half the finger distance, as robotic 0.4.2 reports)."""
        return float(self._sim.getGripperWidth(_name(gripperFrameName)))

    def attach(self, from_: Any, to: Any) -> None:
        """Attaches frame `to` to frame `from_` where it is (on physics: glues their bodies
        with a fixed joint, as robotic's physx engine does; the frame tree stays)."""
        self._sim.attach(_name(from_), _name(to))

    def detach(self, from_or_to: Any, to: Any = None) -> None:
        """Releases frame `to` where it is (`detach(to)`, or robotic's `detach(from, to)`:
        on physics only from `from`)."""
        if to is None:
            self._sim.detach(_name(from_or_to))
        else:
            self._sim.detach(_name(to), _name(from_or_to))

    def setCamera(self, frame: Any) -> None:
        """The camera frame of `getImageAndDepth` (a Frame or its name)."""
        self._camera_name = _name(frame)
        self._camera_view = None

    def getImageAndDepth(self) -> tuple[np.ndarray, np.ndarray]:
        """(rgb, depth) of the camera frame (`setCamera`; the viewer camera otherwise)."""
        if self._camera_view is None:
            self._camera_view = _n.CameraView(self._C)
            if self._camera_name is not None:
                frame = self._C.getFrame(self._camera_name, False)
                if frame is None:
                    raise ValueError(f"Simulation: no camera frame '{self._camera_name}'")
                self._camera_view.setCamera(frame)
        rgb, depth = self._camera_view.computeImageAndDepth(self._C)
        return rgb, depth

    def depthData2pointCloud(self, depth: Any, fxycxy: Any) -> np.ndarray:
        """The points of a depth image in camera coordinates (`depthImage2PointCloud`)."""
        from . import depthImage2PointCloud

        return depthImage2PointCloud(depth, fxycxy)

    def setSimulateDepthNoise(self, on: bool) -> None:
        """Accepted; depth is noise-free."""
        del on

    def setVerbose(self, verbose: int) -> None:
        """verbose > 1 shows C in an open viewer as it steps (the scene is printed, from
        verbose 1 on, only when the simulation starts)."""
        self._display = int(verbose) > 1
