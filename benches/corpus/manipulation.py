"""Manipulation with mode switches: pick-and-place and a straight push.

* pnp: a box resting on the table is picked at time 1 and placed at a marker on the table at
  time 2: KOMO(C, 2, S, k, True) with S = 1, k = 1 (waypoints, komo_3's sequence) or S = 10,
  k = 2 (a path), control costs of order 0 (0.1) and k (1), accumulatedCollisions eq,
  jointLimits ineq, `addModeSwitch([1, 2], SY.stable, [gripper, box])` and
  `addModeSwitch([2, -1], SY.stableOn, [table, box], False)`; at time 1 the grasp of
  grasps.py (positionDiff, the best-of-k axes, palm distance), at time 2 positionDiff
  box-marker eq and the box's z axis up.  Boxes are 3-6.5 cm wide: no finger contact.
* push: a box on the table is pushed 8-20 cm along a line (its own x axis): KOMO(C, 2, 10, 2,
  True); at time 1 the gripper stands behind the box with the finger faces 1 mm off its back
  face, 1.5 cm under its top (the palm clears it), `addModeSwitch([1, 2], SY.stable,
  [gripper, box])`, over [1, 2] the gripper points down (vectorZ up), its finger axis across
  the line (scalarProductXX with the line frame = 0), its y axis (where the wrist camera
  sits) away from the box (scalarProductYX <= -0.5), and the box stays on the line at its height
  (positionRel box-line, rows y and z); at time 2 the box is L along the line and the arm at
  rest.  Boxes are 13-20 cm across so both fingers meet the face.
"""

import numpy as np

from . import common as cm
from . import grasps


def _marker(name, p, q=None):
    m = {"name": name, "shape": "marker", "size": [0.05], "pos": cm.flist(p)}
    if q is not None:
        m["quat"] = cm.flist(q)
    return m


def _on_table(rng, half_height, rmin=0.35, rmax=0.68):
    p = cm.reachable_point(rng, cm.TABLE_TOP, cm.TABLE_TOP, rmin=rmin, rmax=rmax)
    p[2] = cm.TABLE_TOP + half_height
    return p


# --------------------------------------------------------------------------
# pick and place


def problems_pnp(seed, count=20):
    rng = np.random.default_rng(seed)
    out = []
    for i in range(count):
        size = rng.uniform(0.03, grasps.MAX_SIDE, 3)
        p = _on_table(rng, 0.5 * size[2])
        while True:
            goal = _on_table(rng, 0.5 * size[2])
            if np.linalg.norm(goal[:2] - p[:2]) > 0.15:
                break
        obj = {
            "name": "obj",
            "shape": "box",
            "size": cm.flist(size),
            "pos": cm.flist(p),
            "quat": cm.flist(cm.yaw_quat(rng.uniform(-np.pi, np.pi))),
            "contact": 1,
        }
        kind = "waypoints" if i % 2 == 0 else "path"
        out.append({"id": f"{kind}.{i:02d}", "kind": kind, "obj": obj, "goal": cm.flist(goal)})
    return out


def solve_pnp(ry, spec, emit):
    obj = spec["obj"]
    objs = [obj, _marker("goal", spec["goal"])]
    C = cm.make_scene(ry, objs)
    axes = grasps.grasp_axes(obj, np.asarray(C.getFrame(cm.GRIPPER).getRotationMatrix()))
    S, k = (1, 1) if spec["kind"] == "waypoints" else (10, 2)
    name = obj["name"]

    def build():
        komo = ry.KOMO(C, 2, S, k, True)
        komo.addControlObjective([], 0, 1e-1)
        komo.addControlObjective([], k, 1e0)
        komo.addObjective([], ry.FS.accumulatedCollisions, [], ry.OT.eq)
        komo.addObjective([], ry.FS.jointLimits, [], ry.OT.ineq)
        komo.addModeSwitch([1, 2], ry.SY.stable, [cm.GRIPPER, name], True)
        komo.addModeSwitch([2, -1], ry.SY.stableOn, ["table", name], False)
        komo.addObjective([1], ry.FS.positionDiff, [cm.GRIPPER, name], ry.OT.eq, [1e1])
        for ab in axes:
            komo.addObjective([1], getattr(ry.FS, "scalarProduct" + ab), [cm.GRIPPER, name], ry.OT.eq, [1e1], [0.0])
        komo.addObjective([1], ry.FS.distance, [cm.PALM, name], ry.OT.ineq, [1e1])
        komo.addObjective([2], ry.FS.positionDiff, [name, "goal"], ry.OT.eq, [1e1])
        komo.addObjective([2], ry.FS.vectorZ, [name], ry.OT.eq, [1e1], [0.0, 0.0, 1.0])
        return komo

    build_s, komo = cm.timed(build)
    rec = {"build_s": build_s, "axes": axes}
    rec.update(cm.solve(ry, komo))
    emit(spec["id"], rec, komo)


def check_pnp(ry, spec, rec, X, q):
    """Gripper at the box at time 1, box at the goal at time 2, box fixed in the hand between
    (position errors); grasp axes at 1 and the box upright at 2; penetration over the path."""
    obj, axes, name = spec["obj"], rec["axes"], spec["obj"]["name"]
    S = 1 if spec["kind"] == "waypoints" else 10
    g = cm.PathGeometry(cm.make_scene(ry, [obj, _marker("goal", spec["goal"])]), X, q)
    t1, t2 = S - 1, g.T - 1
    Rg, Ro = g.R(cm.GRIPPER, t1), g.R(name, t1)
    align = max(abs(float(Rg[:, "XYZ".index(a)] @ Ro[:, "XYZ".index(b)])) for a, b in axes)
    R2 = g.R(name, t2)
    align = max(align, float(np.hypot(R2[0, 2], R2[1, 2])))
    rel0 = g.R(cm.GRIPPER, t1).T @ (g.pos(name, t1) - g.pos(cm.GRIPPER, t1))
    drift = max(
        float(np.linalg.norm(g.R(cm.GRIPPER, t).T @ (g.pos(name, t) - g.pos(cm.GRIPPER, t)) - rel0))
        for t in range(t1, t2 + 1)
    )
    pen, pair, at = g.max_penetration()
    geom = {
        "pos": max(
            float(np.linalg.norm(g.pos(cm.GRIPPER, t1) - g.pos(name, t1))),
            float(np.linalg.norm(g.pos(name, t2) - g.pos("goal", t2))),
            drift,
        ),
        "align": align,
        "pen": pen,
        "pen_pair": pair,
        "pen_slice": at,
        "limits": g.limit_violation(),
    }
    return geom, cm.GEOM_TOL


# --------------------------------------------------------------------------
# push


def problems_push(seed, count=16):
    rng = np.random.default_rng(seed)
    out = []
    for i in range(count):
        size = np.array([rng.uniform(0.04, 0.08), rng.uniform(0.13, 0.2), rng.uniform(0.05, 0.1)])
        L = rng.uniform(0.08, 0.2)
        while True:
            p = _on_table(rng, 0.5 * size[2] + 0.001, rmin=0.4, rmax=0.65)
            yaw = rng.uniform(-np.pi, np.pi)
            u = np.array([np.cos(yaw), np.sin(yaw), 0.0])
            end = p + L * u
            behind = p - (0.5 * size[0] + 0.05) * u
            if all(
                0.35 <= np.linalg.norm(x - cm.SHOULDER) <= 0.68 and np.hypot(x[0], x[1] + 0.2) > 0.3
                for x in (end, behind)
            ):
                break
        obj = {
            "name": "obj",
            "shape": "box",
            "size": cm.flist(size),
            "pos": cm.flist(p),
            "quat": cm.flist(cm.yaw_quat(yaw)),
            "contact": 1,
        }
        out.append({"id": f"{i:02d}", "obj": obj, "length": float(L)})
    return out


# gripper point to the box's back face: the finger faces are 1 cm off the gripper's y axis
PUSH_OFFSET = 0.011


def push_start(obj):
    """The gripper's position at the start of the push, in the line frame."""
    sx, _sy, sz = obj["size"]
    return [-(0.5 * sx + PUSH_OFFSET), 0.0, 0.5 * sz - 0.015]


def solve_push(ry, spec, emit):
    obj = spec["obj"]
    L = spec["length"]
    objs = [obj, _marker("line", obj["pos"], obj["quat"])]
    C = cm.make_scene(ry, objs)
    name = obj["name"]
    start = push_start(obj)

    def build():
        komo = ry.KOMO(C, 2, 10, 2, True)
        komo.addControlObjective([], 0, 1e-1)
        komo.addControlObjective([], 2, 1e0)
        komo.addObjective([], ry.FS.accumulatedCollisions, [], ry.OT.eq)
        komo.addObjective([], ry.FS.jointLimits, [], ry.OT.ineq)
        komo.addModeSwitch([1, 2], ry.SY.stable, [cm.GRIPPER, name], True)
        komo.addObjective([1], ry.FS.positionRel, [cm.GRIPPER, "line"], ry.OT.eq, [1e1], start)
        komo.addObjective([1, 2], ry.FS.vectorZ, [cm.GRIPPER], ry.OT.eq, [1e1], [0.0, 0.0, 1.0])
        komo.addObjective([1, 2], ry.FS.scalarProductXX, [cm.GRIPPER, "line"], ry.OT.eq, [1e1], [0.0])
        komo.addObjective([1, 2], ry.FS.scalarProductYX, [cm.GRIPPER, "line"], ry.OT.ineq, [1e0], [-0.5])
        komo.addObjective(
            [1, 2], ry.FS.positionRel, [name, "line"], ry.OT.eq, 1e1 * np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
        )
        komo.addObjective(
            [2], ry.FS.positionRel, [name, "line"], ry.OT.eq, 1e1 * np.array([[1.0, 0.0, 0.0]]), [L, 0.0, 0.0]
        )
        komo.addObjective([2], ry.FS.jointState, [], ry.OT.eq, [1e1], [], order=1)
        return komo

    build_s, komo = cm.timed(build)
    rec = {"build_s": build_s}
    rec.update(cm.solve(ry, komo))
    emit(spec["id"], rec, komo)


def check_push(ry, spec, rec, X, q):
    """Box at the end of the line, off the line at most, gripper at its start point (position
    errors); gripper orientation over the push; finger-box gap at the start; penetration."""
    obj, name, L = spec["obj"], spec["obj"]["name"], spec["length"]
    start = push_start(obj)
    g = cm.PathGeometry(cm.make_scene(ry, [obj, _marker("line", obj["pos"], obj["quat"])]), X, q)
    t1, t2 = 9, g.T - 1
    p0 = np.asarray(obj["pos"])
    R = cm.quat_to_R(obj["quat"])
    end = p0 + L * R[:, 0]
    lateral = max(float(np.linalg.norm((R.T @ (g.pos(name, t) - p0))[1:])) for t in range(g.T))
    # contact at the start of the push: the fingers' distance to the box (capped at 2 cm)
    g.C.setFrameState(g.X[t1])
    g.C.computeCollisions()
    gap = 0.02
    for a, b, d in g.C.getCollisions(0.02):
        if name in (a, b) and ({a, b} & {"l_finger1", "l_finger2"}):
            gap = min(gap, max(0.0, float(d)))
    pen, pair, at = g.max_penetration()
    start_err = float(np.linalg.norm(R.T @ (g.pos(cm.GRIPPER, t1) - p0) - start))
    align = 0.0
    for t in range(t1, t2 + 1):
        Rg = g.R(cm.GRIPPER, t)
        align = max(
            align, float(np.hypot(Rg[0, 2], Rg[1, 2])), abs(float(Rg[:, 0] @ R[:, 0])), float(Rg[:, 1] @ R[:, 0]) + 0.5
        )
    geom = {
        "pos": max(float(np.linalg.norm(g.pos(name, t2) - end)), lateral, start_err),
        "align": align,
        "gap": gap,
        "pen": pen,
        "pen_pair": pair,
        "pen_slice": at,
        "limits": g.limit_violation(),
    }
    return geom, dict(cm.GEOM_TOL, gap=1e-2)
