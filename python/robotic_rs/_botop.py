"""`BotOp` in simulation, `Simulation` and `BSpline`: RAI's robot-operation interface
without a robot (pure Python on the native `Config` and `CameraView`).

Map of the module:

* `BSpline` — a B-spline with RAI's construction rule (`set(degree, points, times)`):
  the control points are the given points with the first and last repeated
  `degree // 2` times, the knots are the times clamped at both ends (odd degree) or the
  midpoints between them (even degree); `eval(times, derivative)` by Cox–de Boor.
* `BotOp` — the robot follows a reference spline exactly (a kinematic simulation,
  deterministic). The controller is *evaluated lazily*: the robot state at control time
  t is the reference spline at t, so no background thread is needed; time is the wall
  clock since construction multiplied by a time scale (1 = real time; the keyword
  `timeScale` or the environment variable `RY_BOTOP_TIME_SCALE` accelerates it, for tests
  and data generation). The gripper width moves linearly at the commanded speed; a
  closing gripper grasps (attaches, in the simulation's own `Config`) the object between
  its fingers when it is done, opening releases it where it is. Camera images come from
  the CPU renderer (`CameraView`) on the simulation's `Config`.
* `Simulation` — RAI's stepped simulation with the kinematic engine, on the user's
  `Config` in place: `step(u_control, tau, u_mode)` advances time (spline, position,
  velocity, acceleration modes), `setSplineRef`, the gripper, `getImageAndDepth`.
* Shared parts: `_Reference` (the reference spline in absolute time, appending and
  overwriting with velocity continuity), `_Gripper` (linear width), `_KinematicScene`
  (grasp by attaching the object nearest to the gripper centre, release by re-parenting).

Timing of `moveTo` (measured on robotic 0.4.2): a rest-to-rest cubic of duration
T = sqrt(6·|Δq| / timeCost), i.e. `timeCost` is the peak acceleration (6·|Δq|/T²);
moveTo(qHome + 0.2 e₂) takes 1.0954 s (RAI: 1.0957 s, its physics lags slightly).
`move(path, [T])` with K > 1 waypoints spaces them T/(K−1) apart, the first T/(K−1) after
the start (robotic 0.4.2 reports a duration of 2, 1.5, 1.25 for T = 1, K = 2, 3, 5).
"""

from __future__ import annotations

import math
import os
import time as _time
from typing import Any

import numpy as np


def _points2d(points: Any) -> np.ndarray:
    p = np.asarray(points, dtype=np.float64)
    if p.ndim == 1:
        p = p.reshape(-1, 1)
    if p.ndim != 2 or p.shape[0] == 0:
        raise ValueError(f"BSpline: points must be a non-empty K × n array, given shape {p.shape}")
    return p


class BSpline:
    """A B-spline of vectors over time (RAI's `BSpline`)."""

    def __init__(self) -> None:
        self.degree = 3
        self.knots = np.zeros(0)
        self.ctrlPoints = np.zeros((0, 0))

    def set(self, degree: int, points: Any, times: Any, startVel: Any = None, endVel: Any = None) -> BSpline:
        """Sets the spline from K points at K increasing times (RAI's rule, see the module
        doc); `startVel`/`endVel` (odd degree ≥ 3) set the boundary velocities."""
        p = _points2d(points)
        t = np.asarray(times, dtype=np.float64).ravel()
        if t.size != p.shape[0]:
            raise ValueError(f"BSpline.set: {p.shape[0]} points but {t.size} times")
        if np.any(np.diff(t) < 0):
            raise ValueError("BSpline.set: times must be non-decreasing")
        degree = int(degree)
        if degree < 0:
            raise ValueError("BSpline.set: degree must be ≥ 0")
        pad = degree // 2
        self.degree = degree
        self.ctrlPoints = np.vstack([np.repeat(p[:1], pad, axis=0), p, np.repeat(p[-1:], pad, axis=0)])
        if degree % 2 == 1:
            inner = t
            ends = degree
        else:
            inner = 0.5 * (t[:-1] + t[1:])
            ends = degree + 1
        self.knots = np.concatenate([np.full(ends, t[0]), inner, np.full(ends, t[-1])])
        if degree >= 3 and degree % 2 == 1 and p.shape[0] >= 2:
            # the derivative of a clamped spline at its start is degree·(c1 − c0)/(k[degree+1] − k[1])
            if startVel is not None and np.size(startVel) > 0:
                span = self.knots[degree + 1] - self.knots[1]
                self.ctrlPoints[1] = self.ctrlPoints[0] + np.asarray(startVel, dtype=np.float64).ravel() * span / degree
            if endVel is not None and np.size(endVel) > 0:
                span = self.knots[-2] - self.knots[-degree - 2]
                self.ctrlPoints[-2] = self.ctrlPoints[-1] - np.asarray(endVel, dtype=np.float64).ravel() * span / degree
        return self

    def setKnots(self, degree: int, times: Any) -> None:
        """Sets degree and knots from times (control points must be set after)."""
        t = np.asarray(times, dtype=np.float64).ravel()
        dummy = np.zeros((t.size, 1))
        self.set(degree, dummy, t)

    def setCtrlPoints(self, points: Any, addStartDuplicates: bool = True, addEndDuplicates: bool = True) -> None:
        """Sets the control points (with the boundary duplicates of RAI's rule)."""
        p = _points2d(points)
        pad = self.degree // 2
        parts = [np.repeat(p[:1], pad, axis=0)] if addStartDuplicates else []
        parts.append(p)
        if addEndDuplicates:
            parts.append(np.repeat(p[-1:], pad, axis=0))
        self.ctrlPoints = np.vstack(parts)

    def getKnots(self) -> np.ndarray:
        """The knot vector."""
        return self.knots.copy()

    def getCtrlPoints(self) -> np.ndarray:
        """The control points (one per row)."""
        return self.ctrlPoints.copy()

    def begin(self) -> float:
        """The first time of the spline."""
        return float(self.knots[0]) if self.knots.size else 0.0

    def end(self) -> float:
        """The last time of the spline."""
        return float(self.knots[-1]) if self.knots.size else 0.0

    def _basis(self, t: np.ndarray, p: int, k: int) -> np.ndarray:
        """Basis functions of degree p (k-th derivative) at times t: len(t) × (len(knots) − p − 1)."""
        kn = self.knots
        m = kn.size
        if p == 0:
            if k > 0:
                return np.zeros((t.size, m - 1))
            b = ((kn[:-1][None, :] <= t[:, None]) & (t[:, None] < kn[1:][None, :])).astype(np.float64)
            # the closed right end belongs to the last non-empty interval
            last = np.nonzero(kn[:-1] < kn[1:])[0]
            if last.size:
                j = last[-1]
                at_end = t >= kn[j + 1]
                b[at_end, :] = 0.0
                b[at_end, j] = 1.0
            return b
        lower = self._basis(t, p - 1, k - 1 if k > 0 else 0)
        n = m - p - 1
        d1 = kn[p : p + n] - kn[:n]
        d2 = kn[p + 1 : p + 1 + n] - kn[1 : 1 + n]
        with np.errstate(divide="ignore", invalid="ignore"):
            a1 = np.where(d1 > 0, 1.0 / d1, 0.0)
            a2 = np.where(d2 > 0, 1.0 / d2, 0.0)
        if k > 0:
            return p * (lower[:, :n] * a1 - lower[:, 1 : n + 1] * a2)
        w1 = (t[:, None] - kn[:n][None, :]) * a1
        w2 = (kn[p + 1 : p + 1 + n][None, :] - t[:, None]) * a2
        return w1 * lower[:, :n] + w2 * lower[:, 1 : n + 1]

    def eval(self, times: Any, derivative: int = 0) -> np.ndarray:
        """The spline (or its `derivative`-th derivative) at the times: len(times) × n for a
        vector of times, n for a scalar time. Outside its range the spline stays at its end
        points (derivatives 0)."""
        scalar = np.ndim(times) == 0
        t = np.atleast_1d(np.asarray(times, dtype=np.float64)).ravel()
        if self.knots.size == 0:
            raise ValueError("BSpline.eval: the spline is not set")
        lo, hi = self.begin(), self.end()
        outside = (t < lo) | (t > hi)
        tc = np.clip(t, lo, hi)
        if derivative > self.degree:
            out = np.zeros((t.size, self.ctrlPoints.shape[1]))
        else:
            out = self._basis(tc, self.degree, int(derivative)) @ self.ctrlPoints
        if derivative > 0:
            out[outside] = 0.0
        return out[0] if scalar else out

    def eval3(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Position, velocity and acceleration at time t."""
        return self.eval(t, 0), self.eval(t, 1), self.eval(t, 2)


def _time_scale(explicit: float | None) -> float:
    if explicit is not None:
        s = float(explicit)
    else:
        s = float(os.environ.get("RY_BOTOP_TIME_SCALE", "1") or 1)
    if not (s > 0 and math.isfinite(s)):
        raise ValueError(f"BotOp: the time scale must be positive, given {s}")
    return s


class _Gripper:
    """A gripper whose width moves linearly: from w0 at t0 to target at speed."""

    def __init__(self, finger: str, center: str, width: float, max_width: float) -> None:
        self.finger = finger
        self.center = center
        self.w0 = width
        self.target = width
        self.t0 = 0.0
        self.speed = 1.0
        self.max_width = max_width
        self.grasp: str | None = None  # object to attach once closed
        self.held: str | None = None  # attached object
        self.held_parent: str | None = None

    def width(self, t: float) -> float:
        dist = abs(self.target - self.w0)
        moved = min(dist, self.speed * max(0.0, t - self.t0))
        return self.w0 + math.copysign(moved, self.target - self.w0)

    def t_done(self) -> float:
        return self.t0 + abs(self.target - self.w0) / self.speed


class _Reference:
    """A reference spline in absolute control time: waypoints `points` at `times`, a cubic
    B-spline through them (RAI's rule), and rest at the last point after `t_end`."""

    def __init__(self, q: np.ndarray, t: float) -> None:
        self.spline: BSpline | None = None
        self.times = np.array([t])
        self.points = q.reshape(1, -1).copy()
        self.t_end = t
        self.q_rest = q.copy()

    def q(self, t: float) -> np.ndarray:
        if self.spline is None or t >= self.t_end:
            return self.q_rest.copy()
        return self.spline.eval(t)

    def qdot(self, t: float) -> np.ndarray:
        if self.spline is None or t >= self.t_end:
            return np.zeros_like(self.q_rest)
        return self.spline.eval(t, 1)

    def _set(self, times: np.ndarray, points: np.ndarray, start_vel: np.ndarray | None) -> None:
        self.times = times
        self.points = points
        self.t_end = float(times[-1])
        self.q_rest = points[-1].copy()
        self.spline = BSpline().set(3, points, times, startVel=start_vel) if times.size >= 2 else None

    def overwrite(self, path: np.ndarray, times: np.ndarray, t_start: float) -> None:
        """From t_start on: the waypoints at t_start + times, continuing the velocity."""
        q0 = self.q(t_start)
        v0 = self.qdot(t_start)
        self._set(np.concatenate([[t_start], t_start + times]), np.vstack([q0, path]), v0)

    def append(self, path: np.ndarray, times: np.ndarray, now: float) -> None:
        """The waypoints at t_end + times (from now, at rest, if the reference has ended)."""
        if now >= self.t_end:
            self.overwrite(path, times, now)
            return
        v0 = self.qdot(float(self.times[0]))
        self._set(np.concatenate([self.times, self.t_end + times]), np.vstack([self.points, path]), v0)

    def hold(self, t: float) -> None:
        q = self.q(t)
        self._set(np.array([t]), q.reshape(1, -1), None)


def _path_and_times(path: Any, times: Any, n: int, who: str) -> tuple[np.ndarray, np.ndarray]:
    p = np.asarray(path, dtype=np.float64)
    if p.ndim == 1:
        p = p.reshape(1, -1)
    if p.ndim != 2 or p.shape[1] != n or p.shape[0] == 0:
        raise ValueError(f"{who}: path must be K × {n}, given shape {p.shape}")
    t = np.asarray(times, dtype=np.float64).ravel()
    if t.size == 1 and p.shape[0] > 1:
        # robotic 0.4.2: K waypoints spaced T/(K−1), the first one T/(K−1) after the start
        t = t[0] / (p.shape[0] - 1) * np.arange(1, p.shape[0] + 1)
    if t.size != p.shape[0]:
        raise ValueError(f"{who}: {p.shape[0]} waypoints but {t.size} times")
    if not np.all(np.isfinite(p)) or not np.all(np.isfinite(t)) or t[0] <= 0 or np.any(np.diff(t) <= 0):
        raise ValueError(f"{who}: times must be positive and increasing, values finite")
    return p, t


class _KinematicScene:
    """What BotOp and Simulation share: a `Config` whose frames the kinematic simulation
    moves (`_sim`), the grippers in it, and grasping by attaching frames."""

    _sim: Any
    _moved_objects: set[str]

    def _frame(self, name: Any) -> Any:
        f = self._sim.getFrame(name)
        if f is None:
            raise ValueError(f"BotOp: the simulation has no frame '{name}'")
        return f

    def _update_grippers(self, t: float) -> None:
        """Sets the finger joints to the gripper widths at t and attaches a grasped object
        once its gripper has closed."""
        for g in self._grippers_all():
            self._frame(g.finger).setJointState([min(max(g.width(t), 0.0), g.max_width) / 2.0])
            if g.grasp is not None and t >= g.t_done():
                self._attach(g, g.grasp)
                g.grasp = None

    def _grippers_all(self) -> list[_Gripper]:
        return []

    def _command(self, g: _Gripper, width: float, speed: float, t: float) -> None:
        if not speed > 0:
            raise ValueError("gripper speed must be positive")
        g.w0 = g.width(t)
        g.t0 = t
        g.target = min(max(float(width), 0.0), g.max_width)
        g.speed = float(speed)

    def _open_or_close(self, g: _Gripper, width: float, speed: float, t: float) -> None:
        """Opening releases a held object; closing grasps the object between the fingers."""
        if width < g.width(t) and g.held is None:
            self._close_on(g, self._object_between(g), speed, t, width)
            return
        self._command(g, width, speed, t)
        g.grasp = None
        if g.held is not None and g.target > g.w0:
            self._release(g)

    def _close_on(self, g: _Gripper, obj: str | None, speed: float, t: float, width: float = 0.0) -> None:
        target = width if obj is None else max(width, self._object_width(obj))
        self._command(g, target, speed, t)
        g.grasp = obj if g.held is None else None

    def _object_width(self, obj: str) -> float:
        size = np.asarray(self._frame(obj).getSize(), dtype=np.float64).ravel()
        if size.size >= 3:
            return float(min(size[:3]))
        if size.size >= 1:
            return float(2.0 * size[-1])
        return 0.0

    def _object_between(self, g: _Gripper, radius: float = 0.06) -> str | None:
        center = np.asarray(self._frame(g.center).getPosition())
        prefix = g.finger.split("panda_")[0]
        best, best_d = None, radius
        for name in self._sim.getFrameNames():
            if name.startswith(prefix) or name in ("world",):
                continue
            f = self._frame(name)
            st = f.getShapeType()
            if st is None or int(getattr(st, "value", -1)) < 0 or f.getSize().size == 0:
                continue
            if "marker" in str(st).lower() or "camera" in str(st).lower():
                continue
            d = float(np.linalg.norm(np.asarray(f.getPosition()) - center))
            if d < best_d:
                best, best_d = name, d
        return best

    def _attach(self, g: _Gripper, obj: str) -> None:
        parent = self._frame(obj).getParent()
        g.held_parent = parent.name if parent is not None else None
        self._sim.attach(g.center, obj)
        g.held = obj
        self._moved_objects.add(obj)

    def _release(self, g: _Gripper) -> None:
        if g.held is None:
            return
        if g.held_parent is not None:
            self._sim.attach(g.held_parent, g.held)
        else:
            self._frame(g.held).unLink()
        g.held = None
        g.held_parent = None


def _find_gripper(C: Any, prefix: str) -> _Gripper | None:
    names = set(C.getFrameNames())
    finger = prefix + "panda_finger_joint1"
    center = prefix + "gripper"
    if finger not in names or center not in names:
        return None
    q = float(np.asarray(C.getFrame(finger).getJointState()).ravel()[0])
    return _Gripper(finger, center, 2.0 * q, 0.08)


class BotOp(_KinematicScene):
    """Robot operation in simulation (`useRealRobot=False`): a kinematic robot that follows
    a reference spline exactly; see the module doc for the time model."""

    def __init__(self, C: Any, useRealRobot: bool = False, auto_launch: bool = True, timeScale: float | None = None) -> None:
        from ._config import Config

        if useRealRobot:
            raise RuntimeError("BotOp: robotic_rs has no real-robot interface; use useRealRobot=False")
        del auto_launch
        self._scale = _time_scale(timeScale)
        self._sim: Any = Config()
        self._sim.addConfigurationCopy(C)
        self._joints = list(C.getJointNames())
        self._qHome = np.asarray(C.getJointState(), dtype=np.float64).copy()
        self._wall0 = _time.monotonic()
        self._ref = _Reference(self._qHome, 0.0)
        self._grippers: dict[int, _Gripper] = {}
        self._moved_objects: set[str] = set()
        self._cameras: dict[str, Any] = {}
        self._synced_t = 0.0
        for gid, prefix in ((0, "l_"), (1, "r_")):
            g = _find_gripper(self._sim, prefix)
            if g is not None:
                self._grippers[gid] = g

    def _grippers_all(self) -> list[_Gripper]:
        return list(self._grippers.values())

    # --- time and state -------------------------------------------------------------

    def get_t(self) -> float:
        """The control time in seconds since construction (scaled by the time scale)."""
        return (_time.monotonic() - self._wall0) * self._scale

    def _sleep(self, seconds: float) -> None:
        if seconds > 0:
            _time.sleep(seconds / self._scale)

    def _q_at(self, t: float) -> np.ndarray:
        return self._ref.q(t)

    def get_q(self) -> np.ndarray:
        """The robot's joint state now."""
        return self._q_at(self.get_t())

    def get_qDot(self) -> np.ndarray:
        """The robot's joint velocity now."""
        return self._ref.qdot(self.get_t())

    def get_qHome(self) -> np.ndarray:
        """The joint state of the configuration at construction."""
        return self._qHome.copy()

    def get_tauExternal(self) -> np.ndarray:
        """External torques (always 0 in the kinematic simulation)."""
        return np.zeros_like(self._qHome)

    def getTimeToEnd(self) -> float:
        """Remaining time of the reference (≤ 0: it has ended)."""
        return self._ref.t_end - self.get_t()

    # --- reference ------------------------------------------------------------------

    def move(self, path: Any, times: Any, overwrite: bool = False, overwriteCtrlTime: float = -1.0) -> None:
        """Appends (or, with `overwrite`, replaces from now on, continuing the current
        velocity) a cubic spline through the waypoints at the times relative to its start."""
        p, t = _path_and_times(path, times, self._qHome.size, "BotOp.move")
        now = self.get_t()
        if overwrite:
            self._ref.overwrite(p, t, overwriteCtrlTime if overwriteCtrlTime >= 0 else now)
        else:
            self._ref.append(p, t, now)

    def moveTo(self, q_target: Any, timeCost: float = 1.0, overwrite: bool = False) -> None:
        """Moves to q_target in a rest-to-rest cubic of duration sqrt(6·|Δq|/timeCost),
        appended to the reference (or replacing it, with `overwrite`)."""
        q = np.asarray(q_target, dtype=np.float64).ravel()
        if q.size != self._qHome.size or not np.all(np.isfinite(q)):
            raise ValueError(f"BotOp.moveTo: q_target must have {self._qHome.size} finite values")
        if not timeCost > 0:
            raise ValueError("BotOp.moveTo: timeCost must be positive")
        now = self.get_t()
        start = self._q_at(now) if (overwrite or now >= self._ref.t_end) else self._ref.q_rest
        dist = float(np.linalg.norm(q - start))
        T = math.sqrt(6.0 * dist / timeCost)
        if T < 1e-6:
            return
        self.move(q.reshape(1, -1), [T], overwrite)

    def moveAutoTimed(self, path: Any, maxVel: float = 1.0, maxAcc: float = 1.0) -> None:
        """Appends the waypoints, each segment timed by the larger of |Δq|/maxVel and
        sqrt(6·|Δq|/maxAcc)."""
        p = np.asarray(path, dtype=np.float64)
        if p.ndim == 1:
            p = p.reshape(1, -1)
        prev = self._ref.q_rest if self.get_t() < self._ref.t_end else self.get_q()
        steps = []
        for row in p:
            d = float(np.linalg.norm(row - prev))
            steps.append(max(d / maxVel, math.sqrt(6.0 * d / maxAcc), 1e-3))
            prev = row
        self.move(p, np.cumsum(steps), False)

    def hold(self, floating: bool = False, damping: bool = True) -> None:
        """Stops the reference where the robot is now."""
        del floating, damping
        self._ref.hold(self.get_t())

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
        """Moves to the home state and waits until there."""
        self.moveTo(self._qHome, 1.0, False)
        self.wait(C, forKeyPressed=False, forTimeToEnd=True)

    # --- sync and wait --------------------------------------------------------------

    def _update_sim(self) -> float:
        t = self.get_t()
        self._sim.setJointState(self._q_at(t))
        self._update_grippers(t)
        return t

    def sync(self, C: Any, waitTime: float = 0.1, viewMsg: str = "") -> int:
        """Waits `waitTime` (control time), copies the robot state (joints, gripper, moved
        objects) into C, updates its display, and returns the last key (0: none)."""
        self._sleep(waitTime)
        t = self._update_sim()
        self._synced_t = t
        C.setJointState(self._q_at(t), self._joints)
        names = set(C.getFrameNames())
        for g in self._grippers.values():
            if g.finger in names:
                C.getFrame(g.finger).setJointState(self._frame(g.finger).getJointState())
        for obj in self._moved_objects:
            if obj in names:
                C.getFrame(obj).setPose(self._frame(obj).getPose())
        from . import _viewer

        # only a viewer that is already open is updated: sync never starts a server
        if _viewer._SERVER is not None and hasattr(C, "view"):
            C.view(False, viewMsg or None)
        return 0

    def wait(self, C: Any, forKeyPressed: bool = True, forTimeToEnd: bool = True, forGripper: bool = False, syncFrequency: float = 0.05) -> int:
        """Syncs until the reference ended (`forTimeToEnd`) or the grippers are done
        (`forGripper`); a key press never comes headless, so `forKeyPressed` alone returns
        after one sync."""
        del forKeyPressed
        while True:
            self.sync(C, syncFrequency)
            # decided at the synced time, so that C holds the state that ended the wait
            t = self._synced_t
            if forTimeToEnd and self._ref.t_end - t <= 0:
                return 0
            if forGripper and all(t >= g.t_done() for g in self._grippers.values()):
                return 0
            if not forTimeToEnd and not forGripper:
                return 0

    def getKeyPressed(self) -> int:
        """The last key pressed in a viewer (0: none; headless always 0)."""
        return 0

    # --- gripper --------------------------------------------------------------------

    def _gripper(self, leftRight: Any) -> _Gripper:
        gid = int(getattr(leftRight, "value", leftRight))
        g = self._grippers.get(gid)
        if g is None:
            raise RuntimeError(f"BotOp: gripper {gid} was not launched (this scene has no such gripper)")
        return g

    def gripperMove(self, leftRight: Any, width: float = 0.075, speed: float = 0.2) -> None:
        """Moves the gripper to the opening `width` (m) at `speed` (m/s); opening releases
        a held object where it is."""
        g = self._gripper(leftRight)
        t = self._update_sim()
        self._command(g, width, speed, t)
        g.grasp = None
        if g.held is not None and g.target > g.w0:
            self._release(g)

    def gripperClose(self, leftRight: Any, force: float = 10.0, width: float = 0.05, speed: float = 0.1) -> None:
        """Closes the gripper; the object between the fingers (if any) is grasped."""
        del force, width
        g = self._gripper(leftRight)
        t = self._update_sim()
        self._close_on(g, self._object_between(g), speed, t)

    def gripperCloseGrasp(self, leftRight: Any, objName: str, force: float = 10.0, width: float = 0.05, speed: float = 0.1) -> None:
        """Closes the gripper on `objName` and grasps it when closed."""
        del force, width
        g = self._gripper(leftRight)
        if objName not in set(self._sim.getFrameNames()):
            raise ValueError(f"BotOp.gripperCloseGrasp: no frame '{objName}'")
        self._close_on(g, objName, speed, self._update_sim())

    def gripperDone(self, leftRight: Any) -> bool:
        """Whether the last gripper command has completed."""
        g = self._gripper(leftRight)
        t = self._update_sim()
        return t >= g.t_done()

    def getGripperPos(self, leftRight: Any) -> float:
        """The gripper opening width now (m)."""
        return float(self._gripper(leftRight).width(self.get_t()))

    def attach(self, gripper: str, obj: str) -> None:
        """Attaches `obj` to the frame `gripper` in the simulation."""
        self._sim.attach(gripper, obj)
        self._moved_objects.add(obj)

    def detach(self, gripper: str, obj: str) -> None:
        """Releases `obj` from `gripper`: it stays where it is, attached to the world."""
        del gripper
        root = self._sim.getRoots()
        parent = root[0] if root else None
        if parent is not None and parent.name != obj:
            self._sim.attach(parent, obj)
        else:
            self._frame(obj).unLink()

    def cheat_setFramePose(self, frame: str, pose: Any) -> None:
        """Sets a frame's pose in the simulation."""
        self._frame(frame).setPose(pose)
        self._moved_objects.add(frame)

    # --- cameras --------------------------------------------------------------------

    def _camera(self, name: str) -> Any:
        from . import _native

        native: Any = _native
        cam = self._cameras.get(name)
        if cam is None:
            if name not in set(self._sim.getFrameNames()):
                raise ValueError(f"BotOp: no camera frame '{name}'")
            cam = native.CameraView(self._sim)
            # given as a Frame, the camera's intrinsics are known before the first image
            cam.setCamera(self._frame(name))
            self._cameras[name] = cam
        return cam

    def getImageAndDepth(self, sensorName: str) -> tuple[np.ndarray, np.ndarray]:
        """(rgb H × W × 3 uint8, depth H × W float32 metres) of the camera frame now."""
        self._update_sim()
        rgb, depth = self._camera(sensorName).computeImageAndDepth(self._sim)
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
            f = self._frame(sensorName)
            R = np.asarray(f.getRotationMatrix())
            p = np.asarray(f.getPosition())
            pts = pts @ R.T + p
        return rgb, depth, pts


class Simulation(_KinematicScene):
    """RAI's `Simulation` with the kinematic engine, on the given `Config` in place: time
    advances only by `step(u_control, tau, u_mode)`, so runs are deterministic. Other
    engines (physx, bullet) are simulated kinematically too (a warning says so once)."""

    def __init__(self, C: Any, engine: Any = 3, verbose: int = 2) -> None:
        del verbose
        if int(getattr(engine, "value", engine)) != 3:
            import warnings

            warnings.warn("Simulation: only the kinematic engine exists in robotic_rs; simulating kinematically", stacklevel=2)
        self._sim = C
        self._moved_objects = set()
        self._t = 0.0
        self._q = np.asarray(C.getJointState(), dtype=np.float64).copy()
        self._qdot = np.zeros_like(self._q)
        self._ref = _Reference(self._q, 0.0)
        self._spline_active = False
        self._grippers: dict[str, _Gripper] = {}
        for prefix in ("l_", "r_", ""):
            g = _find_gripper(C, prefix)
            if g is not None and g.center not in self._grippers:
                self._grippers[g.center] = g
        self._camera_view: Any = None
        self._camera_name: str | None = None

    def _grippers_all(self) -> list[_Gripper]:
        return list(self._grippers.values())

    def step(self, u_control: Any = (), tau: float = 0.01, u_mode: Any = 2) -> None:
        """Advances time by tau: `spline` (5) follows the reference, `position` (1) sets
        q = u, `velocity` (2) integrates q += u·tau, `acceleration` (3) integrates qDot,
        `none` (0) keeps q."""
        mode = int(getattr(u_mode, "value", u_mode))
        u = np.asarray(u_control, dtype=np.float64).ravel()
        n = self._q.size
        if u.size not in (0, n) or not np.all(np.isfinite(u)):
            raise ValueError(f"Simulation.step: u_control must have 0 or {n} finite values")
        if not tau >= 0:
            raise ValueError("Simulation.step: tau must be ≥ 0")
        self._t += tau
        if mode == 5:
            self._q = self._ref.q(self._t)
            self._qdot = self._ref.qdot(self._t)
        elif mode == 1 and u.size:
            self._qdot = (u - self._q) / tau if tau > 0 else np.zeros(n)
            self._q = u.copy()
        elif mode == 2:
            self._qdot = u.copy() if u.size else np.zeros(n)
            self._q = self._q + self._qdot * tau
        elif mode == 3 and u.size:
            self._qdot = self._qdot + u * tau
            self._q = self._q + self._qdot * tau
        else:
            self._qdot = np.zeros(n)
        self._sim.setJointState(self._q)
        self._update_grippers(self._t)

    def setSplineRef(self, path: Any, times: Any, append: bool = True) -> None:
        """Sets (or appends to) the reference: waypoints at times relative to now (or to
        the end of the current reference, when appending)."""
        p, t = _path_and_times(path, times, self._q.size, "Simulation.setSplineRef")
        if append and self._t < self._ref.t_end:
            self._ref.append(p, t, self._t)
        else:
            self._ref = _Reference(self._q, self._t)
            self._ref.append(p, t, self._t)

    def resetSplineRef(self) -> None:
        """Ends the reference at the current state."""
        self._ref = _Reference(self._q, self._t)

    def getTimeToSplineEnd(self) -> float:
        """Remaining time of the reference."""
        return self._ref.t_end - self._t

    def get_t(self) -> float:
        """The simulation time."""
        return self._t

    def resetTime(self, t: float = 0.0) -> None:
        """Sets the simulation time (the reference keeps its absolute times)."""
        self._t = float(t)

    def get_q(self) -> np.ndarray:
        """The joint state."""
        return self._q.copy()

    def get_qDot(self) -> np.ndarray:
        """The joint velocity of the last step."""
        return self._qdot.copy()

    def _gripper(self, name: Any) -> _Gripper:
        key = str(getattr(name, "name", name))
        g = self._grippers.get(key)
        if g is None:
            raise ValueError(f"Simulation: no gripper '{key}' (known: {sorted(self._grippers)})")
        return g

    def moveGripper(self, gripperFrameName: Any, width: float, speed: float = 0.3) -> None:
        """Opens or closes the gripper to `width` (finger distance, m) at `speed`;
        closing grasps the object between the fingers, opening releases it."""
        self._open_or_close(self._gripper(gripperFrameName), width, speed, self._t)

    def gripperIsDone(self, gripperFrameName: Any) -> bool:
        """Whether the gripper reached its target."""
        return self._t >= self._gripper(gripperFrameName).t_done()

    def getGripperWidth(self, gripperFrameName: Any) -> float:
        """The finger joint position (half the finger distance, as robotic 0.4.2 reports)."""
        return float(self._gripper(gripperFrameName).width(self._t)) / 2.0

    def attach(self, from_: Any, to: Any) -> None:
        """Attaches frame `to` to frame `from_` (keeping its world pose)."""
        self._sim.attach(from_, to)
        self._moved_objects.add(str(getattr(to, "name", to)))

    def detach(self, to: Any) -> None:
        """Releases frame `to` to the world, where it is."""
        roots = self._sim.getRoots()
        name = str(getattr(to, "name", to))
        if roots and roots[0].name != name:
            self._sim.attach(roots[0], name)
        else:
            self._frame(name).unLink()

    def setCamera(self, frame: Any) -> None:
        """The camera frame of `getImageAndDepth` (a Frame or its name)."""
        self._camera_name = str(getattr(frame, "name", frame))
        self._camera_view = None

    def getImageAndDepth(self) -> tuple[np.ndarray, np.ndarray]:
        """(rgb, depth) of the camera frame (`setCamera`; the viewer camera otherwise)."""
        from . import _native

        if self._camera_view is None:
            native: Any = _native
            self._camera_view = native.CameraView(self._sim)
            if self._camera_name is not None:
                self._camera_view.setCamera(self._frame(self._camera_name))
        rgb, depth = self._camera_view.computeImageAndDepth(self._sim)
        return rgb, depth

    def depthData2pointCloud(self, depth: Any, fxycxy: Any) -> np.ndarray:
        """The points of a depth image in camera coordinates (`depthImage2PointCloud`)."""
        from . import depthImage2PointCloud

        return depthImage2PointCloud(depth, fxycxy)

    def setSimulateDepthNoise(self, on: bool) -> None:
        """Accepted; depth is noise-free."""
        del on

    def setVerbose(self, verbose: int) -> None:
        """Accepted; the simulation prints nothing."""
        del verbose
