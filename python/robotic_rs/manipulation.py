"""`KOMO_ManipulationHelper`: typical manipulation constraints as KOMO objectives.

A helper owns one `KOMO` problem (`helper.komo`, free to extend) and offers

* set-ups: one IK slice (`setup_inverse_kinematics`), K waypoints
  (`setup_sequence`), a fine motion (`setup_motion`, `setup_point_to_point_motion`),
  and pick-and-place waypoints (`setup_pick_and_place_waypoints`: a stable free frame
  below the gripper, onto which the object snaps at phase 1);
* constraints at phase times: grasps of boxes and cylinders, placing a box on another,
  straight pushes, pulls, approach/retract motions along the gripper's axis, collision
  margins between pairs, frozen joints or relative poses, target positions and
  orientations, a bias in joint space;
* `solve()`, and from a solved waypoint problem the problems between two waypoints:
  `sub_motion(phase)` (a smooth path, KOMO) and `sub_rrt(phase)` (a path finder).

The constraints are those of robotic 0.4.2's helper, so the same calls pose the same
problems. Where the reference misbehaves the helper does the evident thing instead:
`pull` works (robotic raises AttributeError), `sub_motion` keeps the joint limits
(robotic passes `quaternion_norms` into the `joint_limits` slot) and honours
`fixEnd`, `sub_rrt` builds a working path finder (robotic calls `setProblem` with three
arguments), `bias` applies its scale (robotic's bare float is ignored), `place_box` sizes
cylinders by their diameter, `target_relative_xy_position` does not append to the
caller's list, and `play` raises a clear error when there is no path and only waits
between steps when a viewer is watching.
"""

from __future__ import annotations

import time as _time
from collections.abc import Sequence
from typing import Any

import numpy as np

from . import _native, _viewer
from ._enums import FS, JT, OT, ST, OptMethod
from ._komo import KOMO

# robotic_rs's SQP as a solver method value (not a member of robotic's OptMethod).
_SQP_METHOD = 100

# robotic's feasibility rule (eq and ineq below 0.1): an augmented-Lagrangian result
# inside it but outside our tolerance gets the SQP rescue; one outside it does not.
_RESCUE_WITHIN = 0.1

_AXIS = {"x": 0, "y": 1, "z": 2}

# scalarProduct<A><B>(f1, f2) = e_A(f1) · e_B(f2); FS has no ZX or ZY, which are YX/XY...
# with the frames swapped, so every (A, B) is reachable.
_SCALAR_PRODUCT = {
    ("x", "x"): FS.scalarProductXX,
    ("x", "y"): FS.scalarProductXY,
    ("x", "z"): FS.scalarProductXZ,
    ("y", "x"): FS.scalarProductYX,
    ("y", "y"): FS.scalarProductYY,
    ("y", "z"): FS.scalarProductYZ,
    ("z", "z"): FS.scalarProductZZ,
}

# A centred top grasp "ab" puts the gripper's x axis along the box's a axis and its z
# axis along the box's b axis. Three orthogonalities (box axis ⟂ gripper axis) pin that
# down; these are the ones robotic uses, so the problems coincide.
_TOP_GRASP_ORTHOGONAL = {
    "xz": (("x", "y"), ("x", "z"), ("y", "z")),
    "yz": (("y", "y"), ("x", "z"), ("y", "z")),
    "xy": (("x", "y"), ("x", "z"), ("z", "z")),
    "zy": (("x", "x"), ("x", "z"), ("z", "z")),
    "yx": (("y", "y"), ("y", "z"), ("z", "z")),
    "zx": (("y", "x"), ("y", "z"), ("z", "z")),
}

# place_box directions: the object axis that points up (or down, "Neg").
_PLACE_UP = {"x": ("x", 1.0), "y": ("y", 1.0), "z": ("z", 1.0), "xNeg": ("x", -1.0), "yNeg": ("y", -1.0), "zNeg": ("z", -1.0)}
_VECTOR = {"x": FS.vectorX, "y": FS.vectorY, "z": FS.vectorZ}


def _rows(axes: str, scale: float = 1.0) -> np.ndarray:
    """The scale matrix that selects the given coordinates (`"xz"`: rows x and z) of a
    3-vector feature, times `scale`."""
    m = np.zeros((len(axes), 3))
    for i, a in enumerate(axes):
        m[i, _AXIS[a]] = scale
    return m


def _interval(times: Sequence[float]) -> list[float]:
    return [float(t) for t in times]


def _extent(frame: Any) -> np.ndarray:
    """The extent of a frame's shape along its x, y, z axes (boxes: their sizes;
    cylinders and capsules: the diameter across, the length along z)."""
    st, size = frame.getShapeType(), np.asarray(frame.getSize(), dtype=float)
    if st in (ST.box, ST.ssBox):
        return size[:3].copy()
    if st in (ST.cylinder, ST.ssCylinder):
        return np.array([2 * size[1], 2 * size[1], size[0]])
    if st == ST.capsule:
        return np.array([2 * size[1], 2 * size[1], size[0] + 2 * size[1]])
    if st == ST.sphere:
        return np.full(3, 2 * size[0])
    raise ValueError(f"frame '{frame.name}': a {st} shape has no box extent (use a box, cylinder or capsule)")


class KOMO_ManipulationHelper:
    """Builds manipulation problems on `self.komo` (see the module doc)."""

    def __init__(self, info: str = "") -> None:
        self.info = info
        self.komo = KOMO()
        self.ret: Any = None
        self.path: np.ndarray | None = None
        # A motion (many slices per phase) rather than waypoints: see solve().
        self._motion = False

    # ------------------------------------------------------------------ objectives

    def _eq(self, times: Sequence[float], feature: int, frames: Sequence[str], scale: Any, target: Any = None, order: int = -1) -> None:
        self.komo.addObjective(_interval(times), feature, list(frames), OT.eq, scale, target, order)

    def _ineq(self, times: Sequence[float], feature: int, frames: Sequence[str], scale: Any, target: Any = None, order: int = -1) -> None:
        self.komo.addObjective(_interval(times), feature, list(frames), OT.ineq, scale, target, order)

    def _orthogonal(self, times: Sequence[float], f1: str, a: str, f2: str, b: str, scale: float = 1.0) -> None:
        """Axis a of f1 ⟂ axis b of f2 (a scalar product equal to zero)."""
        if (a, b) in _SCALAR_PRODUCT:
            self._eq(times, _SCALAR_PRODUCT[(a, b)], [f1, f2], [scale])
        else:
            self._eq(times, _SCALAR_PRODUCT[(b, a)], [f2, f1], [scale])

    def _within(self, time: float, feature: int, frames: Sequence[str], axes: str, half: np.ndarray, scale: float = 1e1) -> None:
        """−half ≤ coordinate ≤ half on the given axes of a 3-vector feature at `time`."""
        self._ineq([time], feature, frames, _rows(axes, scale), half)
        self._ineq([time], feature, frames, _rows(axes, -scale), -half)

    def _config_frame(self, name: str) -> Any:
        f = self.komo.getConfig().getFrame(name, False)
        if f is None:
            raise ValueError(f"KOMO_ManipulationHelper: no frame '{name}' in the problem's configuration")
        return f

    # ------------------------------------------------------------------ set-ups

    def _common(self, homing_scale: float, accumulated_collisions: bool, joint_limits: bool, quaternion_norms: bool) -> None:
        if homing_scale > 0.0:
            self.komo.addControlObjective([], 0, homing_scale)
        if accumulated_collisions:
            self._eq([], FS.accumulatedCollisions, [], [1e0])
        if joint_limits:
            self._ineq([], FS.jointLimits, [], [1e0])
        if quaternion_norms:
            self.komo.addQuaternionNorms()

    def setup_inverse_kinematics(self, C: Any, homing_scale: float = 1e-1, accumulated_collisions: bool = True, joint_limits: bool = True, quaternion_norms: bool = True) -> None:
        """One phase, one slice, no motion costs: an IK problem."""
        self.komo.setTiming(1.0, 1, 1.0, 0)
        self.komo.setConfig(C, accumulated_collisions)
        self.komo.addControlObjective([], 0, homing_scale)
        self._common(0.0, accumulated_collisions, joint_limits, quaternion_norms)

    def setup_sequence(self, C: Any, K: int, homing_scale: float = 1e-2, velocity_scale: float = 1e-1, accumulated_collisions: bool = True, joint_limits: bool = True, quaternion_norms: bool = True) -> None:
        """K waypoints (one slice per phase) with homing and velocity costs."""
        self.komo.setTiming(float(K), 1, 1.0, 1)
        self.komo.setConfig(C, accumulated_collisions)
        self.komo.addControlObjective([], 0, homing_scale)
        self.komo.addControlObjective([], 1, velocity_scale)
        self._common(0.0, accumulated_collisions, joint_limits, quaternion_norms)

    def setup_motion(self, C: Any, K: int, steps_per_phase: int, homing_scale: float = 0.0, acceleration_scale: float = 1e-1, accumulated_collisions: bool = True, joint_limits: bool = True, quaternion_norms: bool = True) -> None:
        """K phases of `steps_per_phase` slices, acceleration costs, at rest at the end."""
        self.komo.setTiming(float(K), int(steps_per_phase), 1.0, 2)
        self._motion = int(steps_per_phase) > 1
        # Collisions are computed either way (robotic does the same).
        self.komo.setConfig(C, True)
        if homing_scale > 0.0:
            self.komo.addControlObjective([], 0, homing_scale)
        self.komo.addControlObjective([], 2, acceleration_scale)
        self._common(0.0, accumulated_collisions, joint_limits, quaternion_norms)
        self._eq([float(K)], FS.qItself, [], [1e0], None, 1)

    def setup_pick_and_place_waypoints(self, C: Any, gripper: str, obj: str, homing_scale: float = 1e-2, velocity_scale: float = 1e-1, accumulated_collisions: bool = True, joint_limits: bool = True, quaternion_norms: bool = False) -> None:
        """Two waypoints: the grasp at phase 1, the placement at phase 2. A stable free frame
        `obj_grasp` below the gripper (its relative pose one set of variables) starts at
        the object; the object snaps onto it at phase 1 and is carried to phase 2."""
        self.setup_sequence(C, 2, homing_scale, velocity_scale, accumulated_collisions, joint_limits, quaternion_norms)
        self.add_stable_frame(JT.free, gripper, "obj_grasp", initFrame=obj)
        self.snap_switch(1.0, "obj_grasp", obj)

    def setup_point_to_point_motion(self, C: Any, q1: Any, homing_scale: float = 1e-2, acceleration_scale: float = 1e-1, accumulated_collisions: bool = True, joint_limits: bool = True, quaternion_norms: bool = False) -> None:
        """One phase of 50 slices from C's state to q1 (an equality at the end),
        initialized along a smooth (cosine-profile) interpolation."""
        self._point_to_point(C, q1, homing_scale, acceleration_scale, accumulated_collisions, joint_limits, quaternion_norms, True)

    def _point_to_point(self, C: Any, q1: Any, homing_scale: float, acceleration_scale: float, accumulated_collisions: bool, joint_limits: bool, quaternion_norms: bool, fix_end: bool) -> None:
        self.setup_motion(C, 1, 50, homing_scale, acceleration_scale, accumulated_collisions, joint_limits, quaternion_norms)
        q0 = np.asarray(C.getJointState(), dtype=float)
        q1 = np.asarray(q1, dtype=float).reshape(-1)
        if q1.shape != q0.shape:
            raise ValueError(f"setup_point_to_point_motion: q1 has {q1.size} entries, the configuration {q0.size} joints")
        T = self.komo.getT()
        # Slice t = 0 … T − 1 ends phase time (t + 1)/T; the profile is RAI's waypoint
        # interpolation: q0 + ½(1 − cos(π s))(q1 − q0), s running from 0 to 1.
        s = np.arange(T, dtype=float) / max(T - 1, 1)
        w = 0.5 * (1.0 - np.cos(np.pi * s))
        self.komo.initWithPath(q0[None, :] + w[:, None] * (q1 - q0)[None, :])
        if fix_end:
            self._eq([1.0], FS.qItself, [], [1e0], q1)

    def add_stable_frame(self, jointType: int, parent: str, name: str, initFrame: Any = None, markerSize: float = -1.0) -> Any:
        """A frame in every slice below `parent` whose joint's coordinates are one set for
        the whole path, starting at `initFrame` (a name or a Frame). Returns the frame (of
        a copy of slice 0: editing it does not change the problem)."""
        if isinstance(initFrame, str):
            f = self.komo.addFrameDof(name, parent, jointType, True, initFrame, None)
        else:
            f = self.komo.addFrameDof(name, parent, jointType, True, None, initFrame)
        if markerSize > 0.0:
            f.setShape(ST.marker, [markerSize]).setColor([1.0, 0.0, 1.0])
        return f

    # ------------------------------------------------------------------ grasps and placements

    def grasp_top_box(self, time: float, gripper: str, obj: str, grasp_direction: str = "xz") -> None:
        """A centred top grasp with all axes aligned; `grasp_direction` "ab" (xz, yz, xy,
        zy, yx, zx) puts the gripper's x along the box's a and its z along the box's b."""
        if grasp_direction not in _TOP_GRASP_ORTHOGONAL:
            raise ValueError(f"grasp_top_box: grasp_direction must be one of {sorted(_TOP_GRASP_ORTHOGONAL)}, given '{grasp_direction}'")
        self._eq([time], FS.positionDiff, [gripper, obj], [1e1])
        for a, b in _TOP_GRASP_ORTHOGONAL[grasp_direction]:
            self._eq([time - 0.2, time], _SCALAR_PRODUCT[(a, b)], [obj, gripper], [1e0])

    def grasp_box(self, time: float, gripper: str, obj: str, palm: str, grasp_direction: str = "x", margin: float = 0.02) -> None:
        """The fingers squeeze the box along its `grasp_direction` axis: centred along that
        axis, anywhere within `margin` of the faces across it, the gripper's x axis along
        it, and the palm clear of the box."""
        if grasp_direction not in _AXIS:
            raise ValueError(f"grasp_box: grasp_direction must be 'x', 'y' or 'z', given '{grasp_direction}'")
        across = "".join(a for a in "xyz" if a != grasp_direction)
        half = 0.5 * _extent(self._config_frame(obj)) - margin
        self._eq([time], FS.positionRel, [gripper, obj], _rows(grasp_direction, 1e1))
        self._within(time, FS.positionRel, [gripper, obj], across, half)
        for a in across:
            self._orthogonal([time - 0.2, time], gripper, "x", obj, a)
        self._ineq([time - 0.3, time], FS.negDistance, [palm, obj], [1e1], [-0.001])

    def grasp_cylinder(self, time: float, gripper: str, obj: str, palm: str, margin: float = 0.02) -> None:
        """The fingers squeeze a cylinder (or capsule) across its axis: on the axis, within
        `margin` of its ends, the gripper's x axis normal to it, the palm clear."""
        length = float(np.asarray(self._config_frame(obj).getSize())[0])
        self._eq([time], FS.positionRel, [gripper, obj], _rows("xy", 1e1))
        self._within(time, FS.positionRel, [gripper, obj], "z", np.array([0.0, 0.0, 0.5 * length - margin]))
        self._eq([time - 0.2, time], FS.scalarProductXZ, [gripper, obj], [1e0])
        self._ineq([time - 0.3, time], FS.negDistance, [palm, obj], [1e1], [-0.001])

    def place_box(self, time: float, obj: str, table: str, palm: str | None, place_direction: str = "z", margin: float = 0.02) -> None:
        """The object rests on the top face of `table` with its `place_direction` axis up
        (x, y, z) or down (xNeg, yNeg, zNeg), within `margin` of the table's edges; the
        palm stays clear of the table (unless `palm` is None)."""
        if place_direction not in _PLACE_UP:
            raise ValueError(f"place_box: place_direction must be one of {sorted(_PLACE_UP)}, given '{place_direction}'")
        up, sign = _PLACE_UP[place_direction]
        size = _extent(self._config_frame(obj))
        table_size = _extent(self._config_frame(table))
        height = 0.5 * (size[_AXIS[up]] + table_size[2])
        self._eq([time], FS.positionDiff, [obj, table], _rows("z", 1e1), [0.0, 0.0, height])
        self._within(time, FS.positionRel, [obj, table], "xy", 0.5 * table_size - margin)
        self._eq([time - 0.2, time], _VECTOR[up], [obj], [0.5], [0.0, 0.0, sign])
        for a in "xy":
            self._orthogonal([time - 0.2, time], table, a, obj, up)
        if palm is not None:
            self._ineq([time - 0.3, time], FS.negDistance, [palm, table], [1e1], [-0.001])

    # ------------------------------------------------------------------ pushing and pulling

    def straight_push(self, time_interval: Sequence[float], obj: str, gripper: str, table: str) -> str:
        """A straight push over [t0, t1]: at t0 the gripper touches the object from the side
        of a helper frame on the object (a stable hinge about z, its y axis the push
        direction); the object then moves along that axis, and at t1 gripper and object
        move together. Returns the helper frame's name."""
        t0, t1 = float(time_interval[0]), float(time_interval[1])
        helper = f"_straight_pushStart_{gripper}_{obj}_{time_interval[0]}"
        if self.komo.getConfig().getFrame(helper, False) is None:
            self.komo.addFrameDof(helper, obj, JT.hingeZ, True)
        self._eq([t1], FS.AlignYWithDiff, [helper, obj], [1e0], None, 1)
        self._eq([t0], FS.negDistance, [gripper, obj], [1e1], [-0.025])
        self._eq([t0], FS.positionRel, [gripper, helper], _rows("xz", 1e1))
        self._ineq([t0], FS.positionRel, [gripper, helper], _rows("y", 1e1), [0.0, -0.02, 0.0])
        self._ineq([t0], FS.scalarProductYY, [gripper, helper], [-1e0], [0.2])
        self._ineq([t0], FS.scalarProductYZ, [gripper, helper], [-1e0], [0.2])
        self._eq([t0], FS.vectorXDiff, [gripper, helper], [1e0])
        self.freeze_relativePose([t1], gripper, obj)
        return helper

    def pull(self, times: Sequence[float], obj: str, gripper: str, table: str) -> None:
        """A pull from times[0] to times[1]: the gripper (upright) on top of the upright
        object at times[0], the object at a planar end pose on `table` at times[1] (a
        stable transXYPhi frame `_pull_end`)."""
        t0, t1 = float(times[0]), float(times[1])
        self.add_stable_frame(JT.transXYPhi, table, "_pull_end", obj)
        up = [0.0, 0.0, 1.0]
        for t in (t0, t1):
            self._eq([t], FS.vectorZ, [gripper], [1e1], up)
        for t in (t0, t1):
            self._eq([t], FS.vectorZ, [obj], [1e1], up)
        self._eq([t1], FS.positionDiff, [obj, "_pull_end"], [1e1])
        self._eq([t0], FS.positionRel, [gripper, obj], _rows("xy", 1e1), [0.0, 0.0, 0.0])
        self._eq([t0], FS.negDistance, [gripper, obj], [1e1], [-0.005])

    # ------------------------------------------------------------------ motion constraints

    def no_collisions(self, time_interval: Sequence[float], objs: Sequence[str], margin: float = 0.001, scale: float = 1e1) -> None:
        """Distance ≥ `margin` between each consecutive pair (objs[0], objs[1]), (objs[2],
        objs[3]), … over the interval."""
        if len(objs) % 2:
            raise ValueError(f"no_collisions: frames come in pairs, given {len(objs)} names")
        for a, b in zip(objs[0::2], objs[1::2]):
            self._ineq(time_interval, FS.negDistance, [a, b], [scale], [-margin])

    def freeze_joint(self, time_interval: Sequence[float], joints: Sequence[str]) -> None:
        """Zero velocity of the listed joints over the interval."""
        self._eq(time_interval, FS.qItself, joints, [1e1], None, 1)

    def freeze_relativePose(self, time_interval: Sequence[float], obj: str, relFrom: str) -> None:
        """Zero velocity of the pose of `obj` relative to `relFrom` over the interval."""
        self._eq(time_interval, FS.poseRel, [obj, relFrom], [1e1], None, 1)

    def snap_switch(self, time: float, parent: str, obj: str) -> None:
        """From `time` on, `obj` is rigidly attached to `parent` with zero relative pose
        (typically a stable frame, whose relative pose is optimized)."""
        self.komo.addRigidSwitch(float(time), [parent, obj])

    def target_relative_xy_position(self, time: float, obj: str, relativeTo: str, pos: Sequence[float]) -> None:
        """The x, y position of `obj` in the frame of `relativeTo` at `time`."""
        p = [float(v) for v in pos]
        if len(p) == 2:
            p.append(0.0)
        self._eq([time], FS.positionRel, [obj, relativeTo], _rows("xy", 1e1), p)

    def target_x_orientation(self, time: float, obj: str, x_vector: Sequence[float]) -> None:
        """The world direction of `obj`'s x axis at `time`."""
        self._eq([time], FS.vectorX, [obj], [1e1], list(x_vector))

    def bias(self, time: float, qBias: Any, scale: float = 1e0) -> None:
        """A square cost pulling the joint vector towards `qBias` at `time`."""
        self.komo.addObjective([float(time)], FS.qItself, [], OT.sos, [scale], qBias)

    def _line_helper(self, time: float, gripper: str, tag: str) -> str:
        """A fixed world frame at the gripper's pose in the slice of `time`."""
        name = f"_{gripper}_{tag}_{time}"
        self.add_stable_frame(JT.none, "", name, self.komo.getFrame(gripper, float(time)))
        return name

    def _along_gripper(self, time_interval: Sequence[float], gripper: str, helper: str) -> None:
        """No offset along the helper's x axis and its orientation over the interval."""
        self._eq(time_interval, FS.positionRel, [gripper, helper], _rows("x", 1e2))
        self._eq(time_interval, FS.quaternionDiff, [gripper, helper], [1e2])

    def retract(self, time_interval: Sequence[float], gripper: str, dist: float = 0.03) -> None:
        """Leave the pose at time_interval[0] straight back along the gripper's z axis,
        keeping its orientation, at least `dist` by time_interval[1]."""
        helper = self._line_helper(time_interval[0], gripper, "retract")
        self._along_gripper(time_interval, gripper, helper)
        self._ineq([time_interval[1]], FS.positionRel, [gripper, helper], _rows("z", -1e2), [0.0, 0.0, dist])

    def approach(self, time_interval: Sequence[float], gripper: str, dist: float = 0.03) -> None:
        """Arrive at the pose of time_interval[1] straight along the gripper's z axis,
        keeping its orientation, from at least `dist` away at time_interval[0]."""
        helper = self._line_helper(time_interval[1], gripper, "approach")
        self._along_gripper(time_interval, gripper, helper)
        self._ineq([time_interval[0]], FS.positionRel, [gripper, helper], _rows("z", -1e2), [0.0, 0.0, dist])

    def retractPush(self, time_interval: Sequence[float], gripper: str, dist: float) -> None:
        """After a push: back off by `dist` against the push (−y) and up (z) by
        time_interval[1], without sideways (x) offset."""
        helper = self._line_helper(time_interval[0], gripper, "retractPush")
        # Entry-wise scales (three rows, two of them zero), as robotic poses these.
        self._eq(time_interval, FS.positionRel, [gripper, helper], [1.0, 0.0, 0.0])
        self._ineq([time_interval[1]], FS.positionRel, [gripper, helper], [0.0, 1.0, 0.0], [0.0, -dist, 0.0])
        self._ineq([time_interval[1]], FS.positionRel, [gripper, helper], _rows("z", -1e2), [0.0, 0.0, dist])

    def approachPush(self, time_interval: Sequence[float], gripper: str, dist: float) -> None:
        """Before a push: come from `dist` behind (−y) and above (z) the pose of
        time_interval[1], without sideways (x) offset."""
        helper = self._line_helper(time_interval[1], gripper, "approachPush")
        self._eq(time_interval, FS.positionRel, [gripper, helper], [1.0, 0.0, 0.0])
        self._ineq([time_interval[0]], FS.positionRel, [gripper, helper], [0.0, 1.0, 0.0], [0.0, -dist, 0.0])
        self._ineq([time_interval[0]], FS.positionRel, [gripper, helper], _rows("z", -1e2), [0.0, 0.0, dist])

    # ------------------------------------------------------------------ solving and using

    def solve(self, verbose: int = 1) -> Any:
        """Solves the problem; `self.path` is the path when feasible (else None).

        As robotic's helper: RAI's augmented Lagrangian with its options (damping 0.1,
        stopTolerance 1e-3, lambdaMax 100, 20 inner and 200 evaluations). When that ends
        infeasible but within robotic's rule (eq, ineq < 0.1), the SQP solves from the same
        start (200 evaluations for waypoints, 50 for a motion); when a waypoint problem ends feasible with errors above 1e-3, a few
        SQP steps polish its solution; the better result is kept."""
        nlp = self.komo.nlp()
        x0 = nlp.getInitializationSample()
        solver = _native.NLP_Solver(nlp, verbose=verbose - 1)
        # setOptions starts from the defaults (verbose 1 included, as in robotic): the
        # helper's verbosity is passed again.
        solver.setOptions(
            verbose=verbose - 1, method=OptMethod.AugmentedLag, damping=1e-1, stopTolerance=1e-3, lambdaMax=100.0, stopInners=20, stopEvals=200
        )
        solver.setInitialization(x0)
        ret = solver.solve(0)
        if not ret.feasible:
            if ret.eq < _RESCUE_WITHIN and ret.ineq < _RESCUE_WITHIN:
                # The augmented Lagrangian can settle just outside the tolerance in a basin (a
                # self-collision, a wrong side of an object) that the SQP, from the same start,
                # avoids. Far outside (robotic's helper reports that as infeasible too) the
                # rescue costs tens of QPs and, on the benchmark's helper problems and 96
                # endless-box placements, never found a feasible point: it is not run.
                # On a motion (hundreds of variables, a QP per step costing tens of ms) that
                # rescue either works within a few dozen steps or not at all, so it gets fewer.
                ret = self._better(nlp, ret, x0, verbose, 50 if self._motion else 200)
        elif not self._motion and (ret.eq > 1e-3 or ret.ineq > 1e-3):
            # It stops with errors up to 1e-2 (millimetres of penetration in a grasp): a
            # few SQP steps from there polish them to the SQP's precision. A motion's
            # errors of that size are its endpoints' contacts (a placed object touching
            # the table), which the SQP cannot remove either, at seconds per polish.
            ret = self._better(nlp, ret, ret.x, verbose, 50)
        self.ret = ret
        self.path = self.komo.getPath() if ret.feasible else None
        if verbose > 0:
            state = "feasible" if ret.feasible else "infeasible"
            print(f"  -- {state}:{self.info}\n     {ret}")
            if verbose > 1 and not ret.feasible:
                for key, value in self.komo.report().items():
                    print(f"objective {key}: {value}")
                self.komo.view(True, f"failed: {self.info}\n{ret}")
            elif verbose > 2:
                self.komo.view(True, f"success: {self.info}\n{ret}")
        return ret

    def _better(self, nlp: Any, ret: Any, x: Any, verbose: int, evals: int) -> Any:
        """An SQP solve from x; the better of it and `ret` (the path left at that one)."""
        sqp = _native.NLP_Solver(nlp, verbose=verbose - 1)
        sqp.setInitialization(x)
        # The SQP itself: the binding's default method is RAI's augmented Lagrangian with
        # an SQP finish, which is what failed before this rescue.
        sqp.setOptions(verbose=verbose - 1, method=_SQP_METHOD, stopEvals=evals)
        other = sqp.solve(0)
        better = (other.feasible and not ret.feasible) or (other.feasible == ret.feasible and other.eq + other.ineq < ret.eq + ret.ineq)
        if better:
            return other
        nlp.evaluate(ret.x)
        return ret

    @property
    def feasible(self) -> bool:
        """Whether the last solve was feasible (False before any solve)."""
        return bool(self.ret is not None and self.ret.feasible)

    def debug(self, listObjectives: bool, plotOverTime: bool) -> None:
        """Prints the solver result and the objectives' errors, and shows the path."""
        print(f"  -- DEBUG: {self.info}\n  == solver return: {self.ret}")
        report = self.komo.report(False, listObjectives, plotOverTime)
        for key, value in report.items():
            print(f"  {key}: {value}")
        self.komo.view(True, f"debug: {self.info}\n{self.ret}")

    def play(self, C: Any, duration: float = 1.0, savePngs: bool = False) -> None:
        """Steps `C` through the solved path (its own joints' columns) in `duration`
        seconds, showing each step; with `savePngs` the viewer saves each as a PNG."""
        if self.path is None:
            raise RuntimeError(f"KOMO_ManipulationHelper.play: no path to play ({self.info or 'unnamed'}): solve() first, and it must be feasible")
        path = self.komo.getPath(C.getJointIDs())
        server = _viewer.get_server()
        watched = server is not None and bool(server.server.get_clients())
        for t in range(path.shape[0]):
            C.setJointState(path[t])
            C.view(False, f"step {t}\n{self.info}")
            if watched:
                _time.sleep(duration / path.shape[0])
            if savePngs:
                C.get_viewer().savePng()

    def sub_motion(self, phase: int, fixEnd: bool = True, homing_scale: float = 1e-2, acceleration_scale: float = 1e-1, accumulated_collisions: bool = True, quaternion_norms: bool = False) -> KOMO_ManipulationHelper:
        """A smooth motion problem between waypoints `phase − 1` and `phase` of this (solved)
        waypoint problem, in the configuration of that phase (a grasped object moves with
        the gripper). `fixEnd=False` leaves the end free (initialized at the waypoint)."""
        C, q0, q1 = self.komo.getSubProblem(phase)
        sub = KOMO_ManipulationHelper(f"sub_motion_{phase}--{self.info}")
        sub._point_to_point(C, q1, homing_scale, acceleration_scale, accumulated_collisions, True, quaternion_norms, fixEnd)
        return sub

    def sub_rrt(self, phase: int, explicitCollisionPairs: Sequence[str] = []) -> Any:  # noqa: B006 (robotic's signature; never mutated)
        """A path finder between waypoints `phase − 1` and `phase` (see `sub_motion`)."""
        C, q0, q1 = self.komo.getSubProblem(phase)
        rrt = _native.RRT_PathFinder()
        rrt.setProblem(C)
        rrt.setStartGoal([q0], [q1])
        if len(explicitCollisionPairs):
            rrt.setExplicitCollisionPairs(list(explicitCollisionPairs))
        return rrt
