"""Waypoint problems and order-2 paths with collisions (komo_1_intro's style, plus obstacles).

* waypoints: KOMO(C, 4, 1, 1, True), control costs of order 0 (0.1) and 1 (1), accumulated
  collisions eq, positionDiff eq to waypoint k at time k (k = 1..4).
* path: KOMO(C, 1, T, 2, True) with T = 20 or 40, control costs of order 0 (0.1) and 2 (1),
  accumulatedCollisions eq, positionDiff eq to the goal at time 1, zero final velocity.  A box
  obstacle stands between the start and the goal (at the midpoint of the straight line,
  shifted sideways by up to 5 cm), so the straight motion collides.
* phases: KOMO(C, 4, 10, 2, True) through four waypoints with zero final velocity, and an
  obstacle near the line between two of them.

Waypoints and goals are gripper positions of joint vectors drawn around home (0.5 rad),
kept when above the table (z > 0.8) and at least 8 cm from every obstacle's surface box.
"""

import numpy as np

from . import common as cm


def _marker(name, p):
    return {"name": name, "shape": "marker", "size": [0.05], "pos": cm.flist(p)}


def _obstacle(rng, a, b):
    """A box obstacle across the line a-b, shrunk until both points are >= 8 cm outside it."""
    m = 0.5 * (a + b)
    side = np.cross(b - a, [0.0, 0.0, 1.0])
    if np.linalg.norm(side) > 1e-9:
        m = m + rng.uniform(-0.05, 0.05) * side / np.linalg.norm(side)
    q = cm.yaw_quat(rng.uniform(-np.pi, np.pi))
    size = rng.uniform(0.06, 0.16, 3)
    obs = {"name": "obstacle", "shape": "box", "pos": m, "quat": cm.flist(q), "contact": 1}
    for _ in range(20):
        obs["size"] = cm.flist(size)
        if _clear(a, obs) and _clear(b, obs):
            break
        size = np.maximum(0.8 * size, 0.02)
    m[2] = max(m[2], cm.TABLE_TOP + 0.5 * size[2] + 0.05)
    obs["pos"] = cm.flist(m)
    return obs


def _clear(p, obs, margin=0.08):
    R = cm.quat_to_R(obs["quat"])
    local = np.abs(R.T @ (np.asarray(p) - obs["pos"]))
    return bool(np.any(local > 0.5 * np.asarray(obs["size"]) + margin))


def problems(seed, n_way=12, n_path=24, n_phases=8):
    """Specs carry joint vectors; the worker turns them into gripper positions (FK)."""
    rng = np.random.default_rng(seed)
    out = []
    for i in range(n_way):
        out.append(
            {
                "id": f"waypoints.{i:02d}",
                "kind": "waypoints",
                "qs": [cm.flist(cm.random_near_home(rng)) for _ in range(12)],
                "seed": int(rng.integers(1 << 30)),
            }
        )
    for i in range(n_path):
        out.append(
            {
                "id": f"path{20 if i % 2 == 0 else 40}.{i:02d}",
                "kind": "path",
                "T": 20 if i % 2 == 0 else 40,
                "qs": [cm.flist(cm.random_near_home(rng)) for _ in range(6)],
                "seed": int(rng.integers(1 << 30)),
            }
        )
    for i in range(n_phases):
        out.append(
            {
                "id": f"phases.{i:02d}",
                "kind": "phases",
                "qs": [cm.flist(cm.random_near_home(rng)) for _ in range(12)],
                "seed": int(rng.integers(1 << 30)),
            }
        )
    return out


def _points(ry, qs, count, zmin=0.8):
    """Gripper positions of the first `count` joint vectors whose gripper is above zmin."""
    C = cm.load_scene(ry)
    g = C.getFrame(cm.GRIPPER)
    out = []
    for q in qs:
        C.setJointState(q)
        p = np.asarray(g.getPosition(), dtype=float)
        if p[2] > zmin:
            out.append(p)
            if len(out) == count:
                return out
    return None


def check(ry, spec, rec, X, q):
    """Worst gripper error over the goals (slice, marker), deepest penetration over all
    slices, joint limits."""
    g = cm.PathGeometry(cm.make_scene(ry, rec["objects"]), X, q)
    err = max(float(np.linalg.norm(g.pos(cm.GRIPPER, t) - g.pos(n, t))) for t, n in rec["goals"])
    pen, pair, at = g.max_penetration()
    geom = {"pos": err, "pen": pen, "pen_pair": pair, "pen_slice": at, "limits": g.limit_violation()}
    return geom, cm.GEOM_TOL


def solve(ry, spec, emit):
    kind = spec["kind"]
    rng = np.random.default_rng(spec["seed"])
    start = np.asarray(cm.load_scene(ry).getFrame(cm.GRIPPER).getPosition(), dtype=float)
    if kind == "path":
        pts = _points(ry, spec["qs"], 1)
        if pts is None:
            raise RuntimeError("no goal above the table among the joint vectors")
        goal = pts[0]
        obs = _obstacle(rng, start, goal)
        objs = [_marker("goal", goal), obs]
        T = spec["T"]

        def build():
            komo = ry.KOMO(C, 1, T, 2, True)
            komo.addControlObjective([], 0, 1e-1)
            komo.addControlObjective([], 2, 1e0)
            komo.addObjective([], ry.FS.accumulatedCollisions, [], ry.OT.eq)
            komo.addObjective([1], ry.FS.positionDiff, [cm.GRIPPER, "goal"], ry.OT.eq, [1e1])
            komo.addObjective([1], ry.FS.jointState, [], ry.OT.eq, [1e1], [], order=1)
            return komo

        goals = [(T - 1, "goal")]
    else:
        phases = 4
        slices = 1 if kind == "waypoints" else 10
        order = 1 if kind == "waypoints" else 2
        pts = _points(ry, spec["qs"], phases)
        if pts is None:
            raise RuntimeError("not enough waypoints above the table among the joint vectors")
        k = int(rng.integers(phases - 1))
        obs = _obstacle(rng, pts[k], pts[k + 1])
        objs = [_marker(f"way{i + 1}", p) for i, p in enumerate(pts)] + [obs]

        def build():
            komo = ry.KOMO(C, phases, slices, order, True)
            komo.addControlObjective([], 0, 1e-1)
            komo.addControlObjective([], order, 1e0)
            komo.addObjective([], ry.FS.accumulatedCollisions, [], ry.OT.eq)
            for i in range(phases):
                komo.addObjective([i + 1], ry.FS.positionDiff, [cm.GRIPPER, f"way{i + 1}"], ry.OT.eq, [1e1])
            if order == 2:
                komo.addObjective([phases], ry.FS.jointState, [], ry.OT.eq, [1e1], [], order=1)
            return komo

        goals = [((i + 1) * slices - 1, f"way{i + 1}") for i in range(phases)]
    C = cm.make_scene(ry, objs)
    build_s, komo = cm.timed(build)
    rec = {"build_s": build_s, "objects": objs, "goals": goals, "obstacle_clear": all(_clear(p, obs) for p in pts)}
    rec.update(cm.solve(ry, komo))
    emit(spec["id"], rec, komo)
