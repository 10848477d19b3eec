"""Two more ways to pose a box grasp, on the same scene and IK frame as grasps.py.

* offset: the fingers close across face pair k, but the gripper may sit anywhere on the
  mid-plane between those faces, 2 cm inside the box's outline (positionRel gripper-box: eq on
  the a_k coordinate, four ineqs on the other two), as robotic's manipulation helper poses
  a general box grasp.  Inequality-heavy, and the boxes may be large (4-15 cm sides) since the
  gripper can hold them near an edge.  Axes: gripper.x . a_j = 0 for j != k, k by the
  best-of-k rule of grasps.py (best aligned with the home gripper's x axis among the face
  pairs no wider than 9.5 cm).
* top: the gripper centred on the box with all three axes aligned (three scalarProduct eqs):
  its z axis (the approach; the palm sits on +z) along the box axis nearest to world-vertical,
  its x axis (across the fingers) along the one of the two others best aligned with the home
  gripper's x axis among those no wider than 9.5 cm that leave a third side <= 6.5 cm.  Boxes rest on the table, small enough
  (height and length <= 6.5 cm) for the palm and the wrist camera.

Both: KOMO(C, 1, 1, 0, True), jointState sos to home (0.1), accumulatedCollisions eq,
jointLimits ineq, palm-box distance ineq (scale 10).
"""

import numpy as np

from . import common as cm
from .grasps import AXES, MAX_SIDE, MAX_WIDTH

EDGE = 0.02  # an offset grasp stays this far inside the box's outline


def problems(style, count, seed):
    rng = np.random.default_rng(seed)
    out = []
    for i in range(count):
        if style == "offset":
            size = rng.uniform(0.04, 0.15, 3)
            size[rng.integers(3)] = rng.uniform(0.04, MAX_WIDTH)
            if rng.uniform() < 0.5:
                p = cm.reachable_point(rng, cm.TABLE_TOP, cm.TABLE_TOP, rmin=0.3, rmax=0.7)
                p[2] = cm.TABLE_TOP + 0.5 * size[2] + 0.002
                q = cm.yaw_quat(rng.uniform(-np.pi, np.pi))
            else:
                p = cm.reachable_point(rng, 0.8, 1.2, rmin=0.3, rmax=0.68)
                q = cm.random_quat(rng)
        else:
            size = np.array([rng.uniform(0.04, MAX_WIDTH), rng.uniform(0.03, MAX_SIDE), rng.uniform(0.03, MAX_SIDE)])
            size = size[rng.permutation(2).tolist() + [2]]  # the wide side along x or y
            p = cm.reachable_point(rng, cm.TABLE_TOP, cm.TABLE_TOP, rmin=0.3, rmax=0.7)
            p[2] = cm.TABLE_TOP + 0.5 * size[2] + 0.002
            q = cm.yaw_quat(rng.uniform(-np.pi, np.pi))
        obj = {
            "name": "obj",
            "shape": "box",
            "size": cm.flist(size),
            "pos": cm.flist(p),
            "quat": cm.flist(q),
            "contact": 1,
        }
        out.append({"id": f"{i:03d}", "style": style, "obj": obj})
    return out


def choose_axes(spec, gripper_R_home):
    """(finger axis k, approach axis m or None) of the box, by the rules of the module doc."""
    obj = spec["obj"]
    R = cm.quat_to_R(obj["quat"])
    size = obj["size"]
    gx = gripper_R_home[:, 0]
    m = None
    cand = [k for k in range(3) if size[k] <= MAX_WIDTH]
    if spec["style"] == "top":
        m = int(np.argmax(np.abs(R[2, :])))
        cand = [k for k in cand if k != m and size[3 - k - m] <= MAX_SIDE] or [k for k in range(3) if k != m]
    k = max(cand, key=lambda i: abs(float(R[:, i] @ gx)))
    return k, m


def _pairs(k, m):
    """(gripper axis, box axis) pairs whose scalar product is constrained to 0."""
    pairs = [("X", AXES[j]) for j in range(3) if j != k]
    if m is not None:
        third = ({0, 1, 2} - {k, m}).pop()
        pairs.append(("Z", AXES[third]))
    return pairs


def solve(ry, spec, emit):
    obj = spec["obj"]
    C = cm.make_scene(ry, [obj])
    qHome = C.getJointState()
    k, m = choose_axes(spec, np.asarray(C.getFrame(cm.GRIPPER).getRotationMatrix()))
    half = 0.5 * np.asarray(obj["size"])

    def build():
        komo = ry.KOMO(C, 1, 1, 0, True)
        komo.addObjective([], ry.FS.jointState, [], ry.OT.sos, [1e-1], qHome)
        komo.addObjective([], ry.FS.accumulatedCollisions, [], ry.OT.eq)
        komo.addObjective([], ry.FS.jointLimits, [], ry.OT.ineq)
        if spec["style"] == "top":
            komo.addObjective([], ry.FS.positionDiff, [cm.GRIPPER, "obj"], ry.OT.eq, [1e1])
        else:
            line = np.zeros((1, 3))
            line[0, k] = 1.0
            plane = np.array([np.eye(3)[j] for j in range(3) if j != k])
            inner = np.maximum(half - EDGE, 0.0)
            komo.addObjective([], ry.FS.positionRel, [cm.GRIPPER, "obj"], ry.OT.eq, 1e1 * line)
            komo.addObjective([], ry.FS.positionRel, [cm.GRIPPER, "obj"], ry.OT.ineq, 1e1 * plane, inner)
            komo.addObjective([], ry.FS.positionRel, [cm.GRIPPER, "obj"], ry.OT.ineq, -1e1 * plane, -inner)
        for a, b in _pairs(k, m):
            # the API has scalarProductZZ but no ZX / ZY: those are XZ / YZ with the frames swapped
            frames = [cm.GRIPPER, "obj"] if hasattr(ry.FS, f"scalarProduct{a}{b}") else ["obj", cm.GRIPPER]
            name = f"scalarProduct{a}{b}" if frames[0] == cm.GRIPPER else f"scalarProduct{b}{a}"
            komo.addObjective([], getattr(ry.FS, name), frames, ry.OT.eq, [1e1], [0.0])
        komo.addObjective([], ry.FS.distance, [cm.PALM, "obj"], ry.OT.ineq, [1e1])
        return komo

    build_s, komo = cm.timed(build)
    rec = {"build_s": build_s, "axes": [k, m]}
    rec.update(cm.solve(ry, komo))
    emit(spec["id"], rec, komo)


def check(ry, spec, rec, X, q):
    """Position error (top: to the centre; offset: off the mid-plane or outside the inner
    outline), worst axis misalignment, deepest penetration, joint limits at the solution."""
    obj = spec["obj"]
    k, m = rec["axes"]
    g = cm.PathGeometry(cm.make_scene(ry, [obj]), X, q)
    t = g.T - 1
    Rg, Ro = g.R(cm.GRIPPER, t), g.R("obj", t)
    rel = Ro.T @ (g.pos(cm.GRIPPER, t) - g.pos("obj", t))
    if spec["style"] == "top":
        pos = float(np.linalg.norm(rel))
    else:
        inner = np.maximum(0.5 * np.asarray(obj["size"]) - EDGE, 0.0)
        out = [max(0.0, abs(rel[j]) - inner[j]) for j in range(3) if j != k]
        pos = max(abs(float(rel[k])), *out)
    align = max(abs(float(Rg[:, AXES.index(a)] @ Ro[:, AXES.index(b)])) for a, b in _pairs(k, m))
    pen, pair, _ = g.max_penetration([t])
    geom = {"pos": pos, "align": align, "pen": pen, "pen_pair": pair, "limits": g.limit_violation()}
    return geom, cm.GEOM_TOL
