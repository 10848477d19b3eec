"""Reaching problems: IK to reachable targets, to truly infeasible ones, and into contact.

All use the seed tutorial's IK, KOMO(C, 1, 1, 0, True) with three objectives:
accumulatedCollisions eq, jointState sos to home (scale 0.1), positionDiff gripper-target eq
(scale 10); a target is a marker frame.  Joint-space targets add jointState eq.

* ik: targets are gripper positions of joint vectors drawn around home (normal, 0.5 rad per
  joint, clipped to the limits), kept when above the table (z > 0.75).  Reachable by
  construction; the solver may find another, collision-free, configuration.
* infeasible (expected `feasible = False`):
  - unreachable: 1.1-1.6 m from the shoulder (the arm reaches ~0.95 m);
  - self: targets on the axis of the arm's own base / shoulder capsules, where the fingers
    would have to be inside the robot;
  - self_q: jointState eq to a joint vector in deep self-collision (two of the arm's capsules
    >= 3 cm inside each other by exact segment distances, found by sampling inside the
    limits), with accumulatedCollisions eq: the two cannot both hold;
  - limits: jointState eq to a joint vector outside the limits, with jointLimits ineq.
* contact: a residual that cannot reach 0: targets 0-5 cm below the table top, or inside an
  obstacle box at 0-5 cm under its surface.  The solver should end quickly at the
  least-violation point; the geometric verdict (gripper within 1 cm, nothing deeper than
  1 cm) says whether that point is acceptable.
"""

import numpy as np

from . import common as cm

TARGET = {"name": "target", "shape": "marker", "size": [0.05], "pos": [0.0, 0.0, 1.0]}


def build_ik(ry, C, qHome, extra=()):
    komo = ry.KOMO(C, 1, 1, 0, True)
    komo.addObjective([], ry.FS.accumulatedCollisions, [], ry.OT.eq)
    komo.addObjective([], ry.FS.jointState, [], ry.OT.sos, [1e-1], qHome)
    komo.addObjective([], ry.FS.positionDiff, [cm.GRIPPER, "target"], ry.OT.eq, [1e1])
    for add in extra:
        add(komo)
    return komo


def _objects(spec, rec):
    """The scene objects of a problem (the target marker where there is one)."""
    if "target" in rec:
        return [dict(TARGET, pos=rec["target"])] + spec.get("objects", [])
    return []


def check(ry, spec, rec, X, q):
    """Gripper-target distance (or joint error to a joint target), deepest penetration, limits."""
    g = cm.PathGeometry(cm.make_scene(ry, _objects(spec, rec)), X, q)
    t = g.T - 1
    pen, pair, _ = g.max_penetration([t])
    geom = {"pen": pen, "pen_pair": pair, "limits": g.limit_violation()}
    tols = dict(cm.GEOM_TOL)
    if "target" in rec:
        geom["pos"] = float(np.linalg.norm(g.pos(cm.GRIPPER, t) - g.pos("target", t)))
    else:
        geom["q_err"] = float(np.max(np.abs(g.q[-1] - np.asarray(rec["q_target"]))))
        tols["q_err"] = 1e-2
    return geom, tols


# --------------------------------------------------------------------------
# reachable IK


def problems_ik(count, seed):
    rng = np.random.default_rng(seed)
    # the joint vectors are drawn here; the worker keeps those whose gripper is above z = 0.75
    return [{"id": f"{i:03d}", "q": cm.flist(cm.random_near_home(rng))} for i in range(count)]


def solve_ik(ry, spec, emit):
    C = cm.make_scene(ry, [TARGET])
    qHome = C.getJointState()
    C.setJointState(spec["q"])
    p = np.asarray(C.getFrame(cm.GRIPPER).getPosition(), dtype=float)
    C.setJointState(qHome)
    if p[2] <= 0.75:
        return  # below the table region: not part of the corpus
    C.getFrame("target").setPosition(cm.flist(p))
    build_s, komo = cm.timed(lambda: build_ik(ry, C, qHome))
    rec = {"build_s": build_s, "target": cm.flist(p)}
    rec.update(cm.solve(ry, komo))
    emit(spec["id"], rec, komo)


# --------------------------------------------------------------------------
# truly infeasible


def problems_infeasible(seed, n_far=16, n_self=10, n_selfq=8, n_limits=6):
    rng = np.random.default_rng(seed)
    out = []
    for i in range(n_far):
        while True:
            d = rng.normal(size=3)
            d[2] = abs(d[2])
            d /= np.linalg.norm(d)
            p = cm.SHOULDER + rng.uniform(1.1, 1.6) * d
            if p[2] > 0.7:
                break
        out.append({"id": f"unreachable.{i:02d}", "kind": "target", "target": cm.flist(p)})
    for i in range(n_self):
        # on the vertical axis of the base / shoulder (x = 0, y = -0.2), inside their capsules
        p = [rng.uniform(-0.02, 0.02), -0.2 + rng.uniform(-0.02, 0.02), rng.uniform(0.68, 1.0)]
        out.append({"id": f"self.{i:02d}", "kind": "target", "target": cm.flist(p)})
    # joint vectors for self_q: candidates; the worker takes the first ones in deep self-collision
    cands = [cm.flist(rng.uniform(cm.PANDA_LIMITS[0], cm.PANDA_LIMITS[1])) for _ in range(400)]
    for i in range(n_selfq):
        out.append({"id": f"self_q.{i:02d}", "kind": "self_q", "rank": i, "candidates": cands})
    for i in range(n_limits):
        q = cm.random_near_home(rng, 0.3)
        j = rng.integers(7)
        lo, hi = cm.PANDA_LIMITS[0][j], cm.PANDA_LIMITS[1][j]
        q[j] = hi + rng.uniform(0.1, 0.4) if rng.uniform() < 0.5 else lo - rng.uniform(0.1, 0.4)
        out.append({"id": f"limits.{i:02d}", "kind": "limits", "q": cm.flist(q)})
    return out


SELF_PEN = 0.03


def _self_q(ry, spec):
    C = cm.load_scene(ry)
    found = []
    for q in spec["candidates"]:
        C.setJointState(q)
        if cm.capsule_self_penetration(C) >= SELF_PEN:
            found.append(q)
            if len(found) > spec["rank"]:
                return q
    return None


def solve_infeasible(ry, spec, emit):
    kind = spec["kind"]
    if kind == "target":
        C = cm.make_scene(ry, [dict(TARGET, pos=spec["target"])])
        qHome = C.getJointState()
        build_s, komo = cm.timed(lambda: build_ik(ry, C, qHome))
        rec = {"build_s": build_s, "target": spec["target"], "expect": False}
        rec.update(cm.solve(ry, komo))
        emit(spec["id"], rec, komo)
        return
    q = _self_q(ry, spec) if kind == "self_q" else spec["q"]
    if q is None:
        raise RuntimeError("no self-colliding joint vector among the candidates")
    C = cm.load_scene(ry)
    qHome = C.getJointState()

    def build():
        komo = ry.KOMO(C, 1, 1, 0, True)
        komo.addObjective([], ry.FS.accumulatedCollisions, [], ry.OT.eq)
        komo.addObjective([], ry.FS.jointLimits, [], ry.OT.ineq)
        komo.addObjective([], ry.FS.jointState, [], ry.OT.sos, [1e-1], qHome)
        komo.addObjective([], ry.FS.jointState, [], ry.OT.eq, [1e1], q)
        return komo

    build_s, komo = cm.timed(build)
    rec = {"build_s": build_s, "q_target": cm.flist(q), "expect": False}
    rec.update(cm.solve(ry, komo))
    emit(spec["id"], rec, komo)


# --------------------------------------------------------------------------
# contact forced


def problems_contact(seed, n_table=16, n_obstacle=16):
    rng = np.random.default_rng(seed)
    out = []
    for i in range(n_table):
        p = cm.reachable_point(rng, cm.TABLE_TOP, cm.TABLE_TOP, rmin=0.35, rmax=0.75)
        p[2] = cm.TABLE_TOP - rng.uniform(0.0, 0.05)
        out.append({"id": f"table.{i:02d}", "target": cm.flist(p), "objects": []})
    for i in range(n_obstacle):
        size = rng.uniform(0.08, 0.2, 3)
        c = cm.reachable_point(rng, 0.8, 1.15, rmin=0.4, rmax=0.7)
        q = cm.yaw_quat(rng.uniform(-np.pi, np.pi))
        # a point 0-5 cm inside the face that looks towards the shoulder (or the box centre)
        R = cm.quat_to_R(q)
        local = R.T @ (cm.SHOULDER - c)
        k = int(np.argmax(np.abs(local) / size))
        depth = min(rng.uniform(0.0, 0.05), 0.5 * size[k])
        p_local = np.zeros(3)
        p_local[k] = np.sign(local[k]) * (0.5 * size[k] - depth)
        p = c + R @ p_local
        obs = {
            "name": "obstacle",
            "shape": "box",
            "size": cm.flist(size),
            "pos": cm.flist(c),
            "quat": cm.flist(q),
            "contact": 1,
        }
        out.append({"id": f"obstacle.{i:02d}", "target": cm.flist(p), "objects": [obs], "depth": float(depth)})
    return out


def solve_contact(ry, spec, emit):
    objs = [dict(TARGET, pos=spec["target"])] + spec["objects"]
    C = cm.make_scene(ry, objs)
    qHome = C.getJointState()
    build_s, komo = cm.timed(lambda: build_ik(ry, C, qHome))
    rec = {"build_s": build_s, "target": spec["target"]}
    rec.update(cm.solve(ry, komo))
    emit(spec["id"], rec, komo)
