"""Grasp problems: a box or a cylinder held between the fingers, once and after the object moves.

The problem is the komo/botop tutorials' grasp IK, KOMO(C, 1, 1, 0, True) with

* jointState sos to home (scale 0.1),
* accumulatedCollisions eq, jointLimits ineq,
* box: positionDiff gripper-object eq (scale 10), the gripper centred on the box;
  cylinder: positionRel gripper-object eq on x, y (on the axis) and two ineqs holding the
  gripper within one half of the axis, 2 cm from the end face (as robotic's manipulation
  helper poses a cylinder grasp: a centred one collides with the wrist camera or the palm);
* scalarProduct eq (scale 10, target 0) fixing the grasp axes,
* distance palm-object ineq (scale 10): the palm stays off the object.

The fingers sit on the gripper's x axis with FINGER_GAP (8 cm) between them.  Widths across the
grasp run from 3 to 9.5 cm: about half the boxes have one face pair 6.5-9.5 cm apart, so the
fingers may end in contact (a few mm of penetration that the accumulatedCollisions residual
cannot remove; this is the case where robotic stops at eq ~ 0.01).  The other two box sides stay
under 6.5 cm, which the palm and the wrist camera clear.

Grasp axes, best-of-k:
* box: the fingers close across one of its 3 face pairs, i.e. the gripper's x axis is parallel
  to one box axis a_k; the two scalarProducts gripper.x . a_j (j != k) are constrained to 0.
  Among the face pairs that fit (no wider than 9.5 cm, the other two sides no longer than
  6.5 cm), the rule takes the one whose axis is best aligned (largest |cos|) with the gripper's
  x axis at the home pose, so the arm turns the least.
* cylinder (axis = its local z): the fingers close across the diameter (gripper.x . axis = 0);
  of the two halves of the axis the rule holds the one towards the end that points up.

Objects are either resting on the table (rotated about z only) or floating above it in a random
orientation, at reachable positions in front of the arm.

The moving-object class builds the grasp KOMO once and then moves the object ten times
(a random walk of 5 cm and 0.3 rad per step), each time `updateRootObjects(C)` and a new solve
that starts from the last solution.
"""

import numpy as np

from . import common as cm

AXES = "XYZ"
MAX_WIDTH = 0.095  # across the fingers
MAX_SIDE = 0.065  # along the other two axes: under the palm and beside the wrist camera
MARGIN = 0.02  # a cylinder grasp stays this far from the end faces


def _box_spec(rng, name="obj"):
    size = rng.uniform(0.03, MAX_SIDE, 3)
    if rng.uniform() < 0.5:
        size[rng.integers(3)] = rng.uniform(MAX_SIDE, MAX_WIDTH)  # wide: the fingers may touch
    if rng.uniform() < 0.5:
        yaw = rng.uniform(-np.pi, np.pi)
        p = cm.reachable_point(rng, cm.TABLE_TOP, cm.TABLE_TOP, rmin=0.3, rmax=0.72)
        p[2] = cm.TABLE_TOP + 0.5 * size[2] + 0.002
        q = cm.yaw_quat(yaw)
        resting = True
    else:
        p = cm.reachable_point(rng, 0.75, 1.2, rmin=0.3, rmax=0.7)
        q = cm.random_quat(rng)
        resting = False
    return {
        "name": name,
        "shape": "box",
        "size": cm.flist(size),
        "pos": cm.flist(p),
        "quat": cm.flist(q),
        "contact": 1,
        "resting": resting,
    }


def _cylinder_spec(rng, name="obj"):
    h = rng.uniform(0.05, 0.25)
    r = 0.5 * rng.uniform(0.04, MAX_WIDTH)
    if rng.uniform() < 0.5:
        p = cm.reachable_point(rng, cm.TABLE_TOP, cm.TABLE_TOP, rmin=0.3, rmax=0.72)
        p[2] = cm.TABLE_TOP + 0.5 * h + 0.002
        q = cm.yaw_quat(rng.uniform(-np.pi, np.pi))
        resting = True
    else:
        p = cm.reachable_point(rng, 0.75, 1.2, rmin=0.3, rmax=0.7)
        q = cm.random_quat(rng)
        resting = False
    return {
        "name": name,
        "shape": "cylinder",
        "size": [float(h), float(r)],
        "pos": cm.flist(p),
        "quat": cm.flist(q),
        "contact": 1,
        "resting": resting,
    }


def grasp_axes(obj, gripper_R_home):
    """The scalarProduct features (as 'XY'-style pairs gripper axis, object axis) of the grasp,
    by the best-of-k rule of the module doc; for a cylinder also the half to hold (+1 / -1)."""
    R = cm.quat_to_R(obj["quat"])
    if obj["shape"] == "box":
        gx = gripper_R_home[:, 0]
        size = obj["size"]
        cand = [k for k in range(3) if size[k] <= MAX_WIDTH and all(size[j] <= MAX_SIDE for j in range(3) if j != k)]
        k = max(cand, key=lambda i: abs(float(R[:, i] @ gx)))
        return [f"X{AXES[j]}" for j in range(3) if j != k]
    return ["XZ", "+" if R[2, 2] >= 0 else "-"]


def add_grasp(ry, komo, times, obj, axes, scale_align=1e1):
    """The grasp objectives at `times` (see the module doc)."""
    name = obj["name"]
    if obj["shape"] == "box":
        komo.addObjective(times, ry.FS.positionDiff, [cm.GRIPPER, name], ry.OT.eq, [1e1])
        pairs = axes
    else:
        zmax = 0.5 * obj["size"][0] - MARGIN
        s = 1.0 if axes[1] == "+" else -1.0
        komo.addObjective(
            times, ry.FS.positionRel, [cm.GRIPPER, name], ry.OT.eq, 1e1 * np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
        )
        # the half towards the chosen end: 0 <= s z <= zmax
        komo.addObjective(
            times,
            ry.FS.positionRel,
            [cm.GRIPPER, name],
            ry.OT.ineq,
            s * 1e1 * np.array([[0.0, 0.0, 1.0]]),
            [0.0, 0.0, s * max(zmax, 0.0)],
        )
        komo.addObjective(
            times,
            ry.FS.positionRel,
            [cm.GRIPPER, name],
            ry.OT.ineq,
            -s * 1e1 * np.array([[0.0, 0.0, 1.0]]),
            [0.0, 0.0, 0.0],
        )
        pairs = axes[:1]
    for ab in pairs:
        komo.addObjective(
            times, getattr(ry.FS, "scalarProduct" + ab), [cm.GRIPPER, name], ry.OT.eq, [scale_align], [0.0]
        )
    komo.addObjective(times, ry.FS.distance, [cm.PALM, name], ry.OT.ineq, [1e1])


def build_grasp(ry, C, obj, axes, qHome):
    komo = ry.KOMO(C, 1, 1, 0, True)
    komo.addObjective([], ry.FS.jointState, [], ry.OT.sos, [1e-1], qHome)
    komo.addObjective([], ry.FS.accumulatedCollisions, [], ry.OT.eq)
    komo.addObjective([], ry.FS.jointLimits, [], ry.OT.ineq)
    add_grasp(ry, komo, [], obj, axes)
    return komo


def grasp_measures(g, t, obj, axes):
    """Position error (box: to the centre; cylinder: off the axis or outside the held half) and
    the worst axis misalignment, at slice t."""
    name = obj["name"]
    Rg, Ro = g.R(cm.GRIPPER, t), g.R(name, t)
    if obj["shape"] == "box":
        pos = float(np.linalg.norm(g.pos(cm.GRIPPER, t) - g.pos(name, t)))
        pairs = axes
    else:
        rel = Ro.T @ (g.pos(cm.GRIPPER, t) - g.pos(name, t))
        z = rel[2] if axes[1] == "+" else -rel[2]
        zmax = max(0.5 * obj["size"][0] - MARGIN, 0.0)
        pos = max(float(np.hypot(rel[0], rel[1])), max(0.0, -z, z - zmax))
        pairs = axes[:1]
    align = max(abs(float(Rg[:, AXES.index(a)] @ Ro[:, AXES.index(b)])) for a, b in pairs)
    return pos, align


def check(ry, spec, rec, X, q):
    """Grasp position and alignment errors, deepest penetration, joint limits at the solution."""
    obj = spec["obj"]
    g = cm.PathGeometry(cm.make_scene(ry, [obj]), X, q)
    t = g.T - 1
    pos, align = grasp_measures(g, t, obj, rec["axes"])
    pen, pair, _ = g.max_penetration([t])
    geom = {"pos": pos, "align": align, "pen": pen, "pen_pair": pair, "limits": g.limit_violation()}
    return geom, cm.GEOM_TOL


def problems_grasp(shape, count, seed):
    rng = np.random.default_rng(seed)
    make = _box_spec if shape == "box" else _cylinder_spec
    return [{"id": f"{i:03d}", "obj": make(rng)} for i in range(count)]


def solve_grasp(ry, spec, emit):
    obj = spec["obj"]
    C = cm.make_scene(ry, [obj])
    qHome = C.getJointState()
    axes = grasp_axes(obj, np.asarray(C.getFrame(cm.GRIPPER).getRotationMatrix()))
    build_s, komo = cm.timed(lambda: build_grasp(ry, C, obj, axes, qHome))
    rec = {"build_s": build_s, "axes": axes}
    rec.update(cm.solve(ry, komo))
    emit(spec["id"], rec, komo)


# --------------------------------------------------------------------------
# the same grasp after the object moves


def problems_moving(count, seed, moves=10):
    rng = np.random.default_rng(seed)
    out = []
    for i in range(count):
        obj = _box_spec(rng) if i % 3 != 2 else _cylinder_spec(rng)
        p = np.array(obj["pos"])
        q = np.array(obj["quat"])
        poses = []
        for _ in range(moves):
            lo = cm.TABLE_TOP + 0.5 * max(obj["size"]) + 0.01
            while True:
                p1 = p + rng.normal(0.0, 0.05, 3)
                if obj["resting"]:
                    p1[2] = p[2]  # a resting object slides on the table
                elif not lo <= p1[2] <= 1.25:
                    continue
                r = np.linalg.norm(p1 - cm.SHOULDER)
                if 0.3 <= r <= 0.72 and np.hypot(p1[0], p1[1] + 0.2) > 0.25:
                    break
            q = cm.quat_mul(cm.yaw_quat(rng.normal(0.0, 0.3)), q)
            p = p1
            poses.append({"pos": cm.flist(p), "quat": cm.flist(q)})
        out.append({"id": f"{i:03d}", "obj": obj, "moves": poses})
    return out


def solve_moving(ry, spec, emit):
    """Emits one record per solve: k=0 the first grasp, k=1..10 after each move."""
    obj = spec["obj"]
    C = cm.make_scene(ry, [obj])
    qHome = C.getJointState()
    axes = grasp_axes(obj, np.asarray(C.getFrame(cm.GRIPPER).getRotationMatrix()))
    build_s, komo = cm.timed(lambda: build_grasp(ry, C, obj, axes, qHome))
    f = C.getFrame(obj["name"])
    for k in range(len(spec["moves"]) + 1):
        if k > 0:
            pose = spec["moves"][k - 1]

            def update(pose=pose):
                f.setPosition(pose["pos"])
                f.setQuaternion(pose["quat"])
                komo.updateRootObjects(C)

            build_s, _ = cm.timed(update)
        rec = {"build_s": build_s, "axes": axes, "move": k}
        rec.update(cm.solve(ry, komo))
        emit(f"{spec['id']}.{k:02d}", rec, komo)
