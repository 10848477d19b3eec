"""`Skeleton`: a symbolic plan — entries `(time interval, SY symbol, frames)` — turned into
KOMO problems (RAI's skeletons).

Mode symbols (`SY.stable`, `stableOn`, `stableZero`, `stableYPhi`, `stableOnX`,
`stableOnY`) become `KOMO.addModeSwitch` calls: an object changes its parent over the
interval (an end of −1: until the object's next mode); the first mode of an object starts
with the no-jump objectives, later ones continue from the previous one. The other symbols
become objectives over their interval, as RAI poses them:

| symbol | objective |
|---|---|
| `touch` | distance(a, b) = 0 (eq, 1e2) |
| `above`, `inside` | aboveBox / insideBox (ineq, 1e1) |
| `oppose` | oppose(a, b, c) (eq, 1e1) |
| `poseEq`, `positionEq` | poseDiff / positionDiff (eq, 1e2) |
| `stableRelPose`, `stablePose` | poseRel / pose velocity zero over [t0, t1 + 1] (eq, 1e2) |
| `relPosY` | y of positionRel(a, b) (eq, 1e2) |
| `restingOn` | a capsule lying on a box: its height and z ⟂ the box's z |
| `topBoxGrasp`, `topBoxPlace` | gripper centred above / box placed 8 cm above, upright (kOrder ≥ 2: slow down and up) |
| `touchBoxNormalX/Y/Z` | the point on the box face along that axis, inside the face |
| `boxGraspX/Y/Z` | RAI's box pick objectives (palm `r_palm`, as RAI has it) |
| `lift` | (kOrder ≥ 2) height ≥ 0.4 over [t0 + .3, t0 + .7] |
| `downUp` | (kOrder ≥ 2) vertical acceleration 0.1 |
| `dampMotion` | linAngVel costs |
| `alignByInt` | scalarProductXX cost |
| `end` | nothing (marks the end) |

Physics modes and interactions (dynamic…, quasiStatic…, contact…, push, bounce, magic…,
makeFree, forceBalance, pushAndPlace, identical) need RAI's force model or its
configuration editing, which robotic_rs does not provide: they raise a ValueError naming
the symbol.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from ._enums import FS, OT, ST, SY
from ._komo import KOMO

# RAI's F_LinAngVel: a symbol of the catalog that ry.FS does not list.
_LIN_ANG_VEL = 50

_MODES = {SY.stable, SY.stableOn, SY.stableZero, SY.stableYPhi, SY.stableOnX, SY.stableOnY}
# RAI's mode symbols that robotic_rs cannot switch into (no physics model).
_PHYSICS_MODES = {SY.dynamic, SY.dynamicOn, SY.dynamicTrans, SY.quasiStatic, SY.quasiStaticOn}
_UNSUPPORTED = {
    SY.contact,
    SY.contactStick,
    SY.contactComplementary,
    SY.bounce,
    SY.push,
    SY.magic,
    SY.magicTrans,
    SY.pushAndPlace,
    SY.makeFree,
    SY.forceBalance,
    SY.identical,
}


class _Entry:
    __slots__ = ("t0", "t1", "symbol", "frames")

    def __init__(self, t0: float, t1: float, symbol: SY, frames: list[str]):
        self.t0, self.t1, self.symbol, self.frames = t0, t1, symbol, frames


def _symbol(v: Any) -> SY:
    try:
        return SY(int(v))
    except (ValueError, TypeError):
        raise ValueError(f"Skeleton: {v!r} is not an ry.SY symbol") from None


def _size(C: Any, name: str) -> np.ndarray:
    f = C.getFrame(name, False)
    if f is None:
        raise ValueError(f"Skeleton: no frame '{name}'")
    return np.asarray(f.getSize(), dtype=float)


class Skeleton:
    """A symbolic plan; `getKomo_waypoints`, `getKomo_path` and `getKomo_finalSlice` pose
    it as KOMO problems (see the module doc)."""

    def __init__(self) -> None:
        self._entries: list[_Entry] = []
        self._collisions: list[str] = []
        self._lift: list[str] = []
        self._broad = False

    # ------------------------------------------------------------------ building

    def add(self, arg0: list) -> None:
        """Entries as a flat list: `[times, symbol, frames, times, symbol, frames, ...]`;
        `times` has 0 (the whole plan), 1 (an instant) or 2 (an interval) entries."""
        if len(arg0) % 3:
            raise ValueError(f"Skeleton.add: the list holds triples (times, symbol, frames), given {len(arg0)} items")
        for i in range(0, len(arg0), 3):
            self.addEntry(arg0[i], arg0[i + 1], arg0[i + 2])

    def addEntry(self, timeInterval: Any, symbol: Any, frames: Sequence[str]) -> None:
        """One entry (times as in `add`)."""
        t = [float(v) for v in np.atleast_1d(np.asarray(timeInterval, dtype=float))]
        if len(t) > 2:
            raise ValueError(f"Skeleton: a time interval has 0, 1 or 2 entries, given {t}")
        t0, t1 = (0.0, -1.0) if not t else (t[0], t[-1])
        frames = [str(f) for f in frames]
        sym = _symbol(symbol)
        if sym in _MODES and len(frames) < 2:
            raise ValueError(f"Skeleton: the mode {sym.name} needs [parent, object], given {frames}")
        self._entries.append(_Entry(t0, t1, sym, frames))

    def addExplicitCollisions(self, collisions: Sequence[str]) -> None:
        """Pairs (flat list) that keep a positive distance in the problems posed later."""
        if len(collisions) % 2:
            raise ValueError(f"Skeleton.addExplicitCollisions: frame names come in pairs, given {len(collisions)}")
        self._collisions = [str(c) for c in collisions]

    def addLiftPriors(self, lift: Sequence[str]) -> None:
        """Frames that should be lifted (height ≥ 0.6) in the middle of every phase of
        path problems posed later."""
        self._lift = [str(f) for f in lift]

    def useBroadCollisions(self, enable: bool = True) -> None:
        """Whether posed problems avoid all collisions (accumulatedCollisions)."""
        self._broad = bool(enable)

    def getMaxPhase(self) -> float:
        """The latest time any entry mentions."""
        return max([0.0] + [max(e.t0, e.t1) for e in self._entries])

    # ------------------------------------------------------------------ posing

    def _switches(self, entries: list[_Entry]) -> list[tuple[_Entry, bool]]:
        """Each mode entry with whether it is the object's first mode."""
        out = []
        seen: set[str] = set()
        for e in entries:
            if e.symbol in _PHYSICS_MODES:
                raise ValueError(f"Skeleton: the mode SY.{e.symbol.name} needs RAI's physics model, which robotic_rs does not provide")
            if e.symbol in _MODES:
                obj = e.frames[-1]
                out.append((e, obj not in seen))
                seen.add(obj)
        return out

    def _objective(self, komo: Any, C: Any, e: _Entry, k: int, spp: int) -> None:
        s, f, t = e.symbol, e.frames, [e.t0, e.t1]
        add = komo.addObjective
        if s in _MODES or s == SY.end:
            return
        if s in _UNSUPPORTED:
            raise ValueError(f"Skeleton: SY.{s.name} needs RAI's force model or configuration editing, which robotic_rs does not provide")
        if s == SY.touch:
            add(t, FS.negDistance, f[:2], OT.eq, [1e2])
        elif s == SY.above:
            add(t, FS.aboveBox, f[:2], OT.ineq, [1e1])
        elif s == SY.inside:
            add(t, FS.insideBox, f[:2], OT.ineq, [1e1])
        elif s == SY.oppose:
            add(t, FS.oppose, f, OT.eq, [1e1])
        elif s == SY.lift:
            if k >= 2:
                add([e.t0 + 0.3, e.t0 + 0.7], FS.position, f[:1], OT.ineqP, np.array([[0.0, 0.0, -1e1]]), [0.0, 0.0, 0.4])
        elif s == SY.relPosY:
            add(t, FS.positionRel, f[:2], OT.eq, np.array([[0.0, 1e2, 0.0]]))
        elif s == SY.restingOn:
            table, obj = f[0], f[1]
            if C.getFrame(obj).getShapeType() != ST.capsule:
                raise ValueError(f"Skeleton: restingOn is defined for capsules on boxes ('{obj}' is not a capsule)")
            height = 0.5 * _size(C, table)[2] + _size(C, obj)[1]
            add(t, FS.positionRel, [obj, table], OT.eq, np.array([[0.0, 0.0, 1e1]]), [0.0, 0.0, height])
            add(t, FS.scalarProductZZ, f[:2], OT.eq, [1e1])
        elif s == SY.topBoxGrasp:
            add([e.t0], FS.positionDiff, f[:2], OT.eq, [1e2])
            add([e.t0], FS.scalarProductXY, f[:2], OT.eq, [1e2], [0.0])
            add([e.t0], FS.vectorZDiff, f[:2], OT.eq, [1e2], [0.0, 0.0, 1.0])
            self._slow_down_up(komo, e, k)
        elif s == SY.topBoxPlace:
            add([e.t0], FS.positionDiff, [f[1], f[2]], OT.eq, [1e2], [0.0, 0.0, 0.08])
            add([e.t0], FS.vectorZ, f[:1], OT.eq, [1e2], [0.0, 0.0, 1.0])
            self._slow_down_up(komo, e, k)
        elif s in (SY.touchBoxNormalX, SY.touchBoxNormalY, SY.touchBoxNormalZ):
            self._touch_box_normal(komo, C, e)
        elif s in (SY.boxGraspX, SY.boxGraspY, SY.boxGraspZ):
            self._box_grasp(komo, C, e, k)
        elif s == SY.stableRelPose:
            add([e.t0, e.t1 + 1.0], FS.poseRel, f, OT.eq, [1e2], None, 1)
        elif s == SY.stablePose:
            add([e.t0, e.t1 + 1.0], FS.pose, f, OT.eq, [1e2], None, 1)
        elif s == SY.poseEq:
            add(t, FS.poseDiff, f, OT.eq, [1e2])
        elif s == SY.positionEq:
            add(t, FS.positionDiff, f, OT.eq, [1e2])
        elif s == SY.downUp:
            if k >= 2:
                # RAI shifts both ends one step later (deltaFromStep = deltaToStep = +1).
                step = 1.0 / spp
                komo.addObjective([e.t0 + step, e.t1 + step], FS.position, f[:1], OT.eq, None, [0.0, 0.0, 0.1], 2)
        elif s == SY.dampMotion:
            if k >= 1:
                add(t, _LIN_ANG_VEL, f[:1], OT.sos, [1e-2], None, 1)
            if k >= 2:
                add(t, _LIN_ANG_VEL, f[:1], OT.sos, [1e-2], None, 2)
        elif s == SY.alignByInt:
            add(t, FS.scalarProductXX, f[:2], OT.sos)
        else:
            raise ValueError(f"Skeleton: SY.{s.name} is not provided by robotic_rs")

    @staticmethod
    def _slow_down_up(komo: Any, e: _Entry, k: int) -> None:
        if k >= 2:
            komo.addObjective([e.t0], FS.qItself, [], OT.eq, None, None, 1)
            komo.addObjective([e.t0 - 0.1, e.t0 + 0.1], FS.position, e.frames[:1], OT.eq, None, [0.0, 0.0, 0.1], 2)

    @staticmethod
    def _touch_box_normal(komo: Any, C: Any, e: _Entry) -> None:
        axis = {SY.touchBoxNormalX: 0, SY.touchBoxNormalY: 1, SY.touchBoxNormalZ: 2}[e.symbol]
        a, box = e.frames[0], e.frames[1]
        size = _size(C, box)
        # RAI: a cylinder's z extent is its second size entry.
        extent = size[1] if (axis == 2 and C.getFrame(box).getShapeType() == ST.cylinder) else size[axis]
        row = np.zeros((1, 3))
        row[0, axis] = 1e2
        target = np.zeros(3)
        target[axis] = 0.5 * extent
        komo.addObjective([e.t0], FS.positionDiff, [a, box], OT.eq, row, target)
        sp = {0: FS.scalarProductXZ, 1: FS.scalarProductYZ, 2: FS.scalarProductZZ}[axis]
        komo.addObjective([e.t0], sp, [box, a], OT.eq, [1e2], [1.0])
        inside = [1e1] * 6
        inside[axis] = inside[axis + 3] = 0.0
        komo.addObjective([e.t0, e.t1], FS.insideBox, [a, box], OT.ineq, inside)

    @staticmethod
    def _box_grasp(komo: Any, C: Any, e: _Entry, k: int) -> None:
        axis = {SY.boxGraspX: 0, SY.boxGraspY: 1, SY.boxGraspZ: 2}[e.symbol]
        gripper, box, palm = e.frames[0], e.frames[1], "r_palm"
        half = 0.5 * _size(C, box)[:3] - 0.02
        line = np.zeros((1, 3))
        line[0, axis] = 1e1
        plane = np.array([[1.0 if j == i else 0.0 for j in range(3)] for i in range(3) if i != axis])
        t = [e.t0]
        komo.addObjective(t, FS.positionRel, [gripper, box], OT.eq, line)
        komo.addObjective(t, FS.positionRel, [gripper, box], OT.ineq, plane, half)
        komo.addObjective(t, FS.positionRel, [gripper, box], OT.ineq, -plane, -half)
        sps = {0: (FS.scalarProductXY, FS.scalarProductXZ), 1: (FS.scalarProductXX, FS.scalarProductXZ), 2: (FS.scalarProductXX, FS.scalarProductXY)}[axis]
        for sp in sps:
            komo.addObjective([e.t0 - 0.2, e.t0], sp, [gripper, box], OT.eq, [1e0])
        komo.addObjective([e.t0 - 0.3, e.t0], FS.negDistance, [palm, box], OT.ineq, [1e1], [-0.001])
        if k > 1:
            komo.addObjective([e.t0 - 0.3, e.t0], FS.positionRel, [box, gripper], OT.eq, np.array([[1e2, 0, 0], [0, 1e2, 0]]), None, 1)
            komo.addObjective([e.t0 - 0.5, e.t0 - 0.3], FS.negDistance, [palm, box], OT.ineq, [1e1], [-0.1])
            komo.addObjective([e.t0], FS.qItself, [], OT.eq, None, None, 1)

    def _komo(self, C: Any, phases: float, slices: int, duration: float, k: int) -> Any:
        komo = KOMO()
        komo.setTiming(phases, slices, duration, k)
        komo.setConfig(C, self._broad)
        return komo

    def _finish(self, komo: Any, C: Any, entries: list[_Entry], k: int, spp: int, collScale: float) -> Any:
        if self._broad:
            komo.addObjective([], FS.accumulatedCollisions, [], OT.eq, [1e1])
        for e, first in self._switches(entries):
            komo.addModeSwitch([e.t0, e.t1], e.symbol, e.frames, first)
        for e in entries:
            self._objective(komo, C, e, k, spp)
        for a, b in zip(self._collisions[0::2], self._collisions[1::2]):
            komo.addObjective([], FS.negDistance, [a, b], OT.ineq, [collScale])
        return komo

    def getKomo_waypoints(self, Configuration: Any, lenScale: float, homingScale: float, collScale: float) -> Any:
        """One slice per phase (kOrder 1): velocity costs `lenScale`, homing `homingScale`,
        explicit collision pairs at `collScale`."""
        C = Configuration
        komo = self._komo(C, self.getMaxPhase(), 1, 5.0, 1)
        if lenScale > 0:
            komo.addControlObjective([], 1, lenScale)
        if homingScale > 0:
            komo.addControlObjective([], 0, homingScale)
        komo.addQuaternionNorms()
        return self._finish(komo, C, self._entries, 1, 1, collScale)

    def getKomo_path(self, Configuration: Any, stepsPerPhase: int, accScale: float, lenScale: float, homingScale: float, collScale: float) -> Any:
        """`stepsPerPhase` slices per phase (kOrder 2): acceleration costs `accScale`,
        homing `homingScale`, explicit collision pairs, lift priors."""
        C = Configuration
        phases = self.getMaxPhase()
        komo = self._komo(C, phases, stepsPerPhase, 5.0, 2)
        if accScale > 0:
            komo.addControlObjective([], 2, accScale)
        if homingScale > 0:
            komo.addControlObjective([], 0, homingScale)
        komo.addQuaternionNorms()
        self._finish(komo, C, self._entries, 2, int(stepsPerPhase), collScale)
        for name in self._lift:
            if C.getFrame(name, False) is not None:
                for t in range(int(np.ceil(phases))):
                    komo.addObjective([0.3 + t, 0.7 + t], FS.position, [name], OT.ineqP, np.array([[0.0, 0.0, -1e1]]), [0.0, 0.0, 0.6])
        return komo

    def getKomo_finalSlice(self, Configuration: Any, lenScale: float, homingScale: float, collScale: float) -> Any:
        """The plan's end state alone: the modes and the entries at the last time, shifted
        into a two-phase problem (one phase when the plan is shorter than one), without
        velocity objectives except the no-jump ones."""
        C = Configuration
        max_phase = self.getMaxPhase()
        horizon = 2.0
        if max_phase < 1.0:
            horizon = max_phase = 1.0
        shift = max_phase - horizon
        final = []
        for e in self._entries:
            if e.symbol in _MODES or e.t0 >= max_phase:
                t0 = max(e.t0 - shift, 0.0)
                t1 = e.t1 if e.t1 == -1.0 else max(e.t1 - shift, 0.0)
                final.append(_Entry(t0, t1, e.symbol, e.frames))
        komo = self._komo(C, horizon, 1, 10.0, 1)
        if lenScale > 0:
            komo.addControlObjective([], 1, lenScale)
        if homingScale > 0:
            komo.addControlObjective([], 0, homingScale)
        komo.addQuaternionNorms()
        return self._finish(komo, C, final, 1, 1, collScale)

    def getTwoWaypointProblem(self, t2: int, komoWays: Any) -> tuple:
        """`(C, q1, q2)` between waypoints t2 − 1 and t2 of a solved waypoint problem (as
        `KOMO.getSubProblem`)."""
        return komoWays.getSubProblem(int(t2))

