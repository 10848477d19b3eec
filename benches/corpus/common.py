"""What every problem class shares: the scene, seeded inputs, the solve, the geometric checks.

Everything here takes the module object `ry` as an argument, so `robotic_rs` and `robotic`
run the same calls.  Inputs come from `numpy.random.default_rng` with fixed seeds; a problem's
spec is plain data (lists of floats), made before any module is called.

The geometric check re-measures a solution from the returned path: the frame poses of every
slice (`komo.getPathFrames()`) and the joint path (`komo.getPath()`) are set on a fresh copy of
the scene (`setFrameState`), collisions are recomputed there (`computeCollisions` +
`getCollisions`), and the distances and angles the problem asks for are computed in numpy.
A solution is geometrically feasible when every measure is within GEOM_TOL.  The check works
on plain arrays, so the runner can apply one judge to both packages' paths (see
bench_corpus.py: robotic_rs's collision engine, whose penetration depths are exact; robotic's
own report underestimates deep penetrations of rounded boxes).
"""

import os
import time

import numpy as np

# The 7 arm joints of pandaSingle.g: limits and home (as in the model file).
PANDA_LIMITS = (
    np.array([-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, 0.5, -2.8973]),
    np.array([2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.0, 2.8973]),
)
Q_HOME = np.array([0.0, -0.5, 0.0, -2.0, 0.0, 2.0, -0.5])

TABLE_TOP = 0.65  # the table is an ssBox of height 0.1 centred at z = 0.6
SHOULDER = np.array([0.0, -0.2, 0.983])  # joint 2 of the arm: the centre of its reach
FINGER_GAP = 0.08  # free space between the two fingers along the gripper's x axis
GRIPPER = "l_gripper"
PALM = "l_palm"

# robotic's rule for a feasible solve (NLP_Solver's `feasible`): eq < 0.1 and ineq < 0.1.
RAI_RULE = 0.1

# Geometric tolerances: what a user would accept as "the gripper is there and nothing is
# inside anything".  Positions in m, alignment as |cos| of an angle that should be 90 deg
# (0.02 ~ 1.1 deg), penetration depth of the deepest colliding pair in m, joint-limit
# violation in rad.
GEOM_TOL = {"pos": 1e-2, "align": 2e-2, "pen": 1e-2, "limits": 1e-2}


_BASE = {}


def load_scene(ry):
    """A fresh copy of pandaSingle.g (loaded once per module: robotic takes ~0.2-0.5 s to load
    its meshes, a copy takes 0.1 ms)."""
    base = _BASE.get(ry.__name__)
    if base is None:
        base = _BASE[ry.__name__] = ry.Config()
        base.addFile(ry.raiPath("scenarios/pandaSingle.g"))
    C = ry.Config()
    C.addConfigurationCopy(base)
    # robotic's getCollisions raises (array range error) on an unmodified copy that has
    # collisions; adding a frame resets what it indexes.  A marker changes no problem.
    C.addFrame("origin").setShape(ry.ST.marker, [0.05])
    return C


SHAPES = {"box": "ssBox", "cylinder": "ssCylinder", "marker": "marker"}


def add_object(ry, C, obj):
    """Add an object from its spec: name, shape ('box' [sx,sy,sz], 'cylinder' [h,r], 'marker'
    [size]), pos, quat ([w,x,y,z]), optional parent and contact flag."""
    f = C.addFrame(obj["name"], obj.get("parent", ""))
    size = list(obj["size"])
    if obj["shape"] in ("box", "cylinder"):
        size = size + [0.005]  # the rounding radius of ssBox / ssCylinder
    f.setShape(getattr(ry.ST, SHAPES[obj["shape"]]), size)
    if obj.get("parent"):
        f.setRelativePosition(obj["pos"])
        if "quat" in obj:
            f.setRelativeQuaternion(obj["quat"])
    else:
        f.setPosition(obj["pos"])
        if "quat" in obj:
            f.setQuaternion(obj["quat"])
    if obj.get("contact"):
        f.setContact(obj["contact"])
    return f


def make_scene(ry, objects):
    C = load_scene(ry)
    for obj in objects:
        add_object(ry, C, obj)
    return C


# --------------------------------------------------------------------------
# rotations (quaternions [w, x, y, z])


def quat_to_R(q):
    w, x, y, z = np.asarray(q, dtype=float) / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def quat_mul(a, b):
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return np.array(
        [
            aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
        ]
    )


def yaw_quat(yaw):
    return np.array([np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2)])


def random_quat(rng):
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    return q if q[0] >= 0 else -q


def flist(a):
    """A JSON-able list of floats."""
    return [float(v) for v in np.asarray(a, dtype=float).ravel()]


def reachable_point(rng, zmin, zmax, rmin=0.35, rmax=0.75, ymin=-0.1, ymax=0.45, xabs=0.5):
    """A point above the table in front of the arm, within [rmin, rmax] of the shoulder."""
    while True:
        p = np.array([rng.uniform(-xabs, xabs), rng.uniform(ymin, ymax), rng.uniform(zmin, zmax)])
        r = np.linalg.norm(p - SHOULDER)
        if rmin <= r <= rmax and np.hypot(p[0], p[1] + 0.2) > 0.25:
            return p


def random_near_home(rng, sdv=0.5):
    return np.clip(Q_HOME + rng.normal(0.0, sdv, 7), PANDA_LIMITS[0], PANDA_LIMITS[1])


# --------------------------------------------------------------------------
# solving and recording


def rs_solver_options(ry):
    """robotic_rs's solver options from RY_CORPUS_RS_OPTIONS ("key=value,...", set by the
    runner's --rs-options; method names are OptMethod members), for comparing variants of
    our solver against robotic's defaults."""
    text = os.environ.get("RY_CORPUS_RS_OPTIONS", "") if ry.__name__ == "robotic_rs" else ""
    opts = {}
    for item in filter(None, (t.strip() for t in text.split(","))):
        key, value = item.split("=", 1)
        if key == "method":
            opts[key] = getattr(ry.OptMethod, value)
        else:
            opts[key] = int(value) if value.lstrip("-").isdigit() else float(value)
    return opts


def solve(ry, komo):
    """Solve with the solver's defaults, as the tutorials do; returns the record fields."""
    t0 = time.perf_counter()
    solver = ry.NLP_Solver(komo.nlp(), verbose=0)
    extra = rs_solver_options(ry)
    if extra:
        solver.setOptions(verbose=0, **extra)
    ret = solver.solve()
    dt = time.perf_counter() - t0
    eq, ineq = float(ret.eq), float(ret.ineq)
    return {
        "solve_s": dt,
        "evals": int(ret.evals),
        "eq": eq,
        "ineq": ineq,
        "sos": float(ret.sos),
        "feasible": bool(ret.feasible),
        "rai_rule": bool(eq < RAI_RULE and ineq < RAI_RULE),
    }


def timed(fn):
    t0 = time.perf_counter()
    out = fn()
    return time.perf_counter() - t0, out


# --------------------------------------------------------------------------
# geometric checks


def path_arrays(komo):
    """(frame poses per slice T x nFrames x 7, joint path T x n) of a solved KOMO."""
    return np.asarray(komo.getPathFrames(), dtype=float), np.asarray(komo.getPath(), dtype=float)


class PathGeometry:
    """A returned path (frame poses per slice, joint path), re-measured on a scene copy C."""

    def __init__(self, C, X, q):
        self.C = C
        self.names = C.getFrameNames()
        X = np.asarray(X, dtype=float)
        if X.ndim != 3 or X.shape[1] != len(self.names) or X.shape[2] != 7:
            raise RuntimeError(f"getPathFrames() shape {X.shape}, scene has {len(self.names)} frames")
        self.X = X
        self.T = X.shape[0]
        self.index = {n: i for i, n in enumerate(self.names)}
        self.q = np.asarray(q, dtype=float)

    def pos(self, name, t):
        return self.X[t, self.index[name], :3]

    def R(self, name, t):
        return quat_to_R(self.X[t, self.index[name], 3:])

    def collisions(self, t):
        """(deepest penetration >= 0, its pair) at slice t."""
        self.C.setFrameState(self.X[t])
        self.C.computeCollisions()
        worst, pair = 0.0, None
        for a, b, d in self.C.getCollisions(0.0):
            if -d > worst:
                worst, pair = -float(d), f"{a}-{b}"
        return worst, pair

    def max_penetration(self, slices=None):
        worst, pair, at = 0.0, None, None
        for t in range(self.T) if slices is None else slices:
            p, pr = self.collisions(t)
            if p > worst:
                worst, pair, at = p, pr, t
        return worst, pair, at

    def limit_violation(self):
        q = self.q.reshape(-1, self.q.shape[-1])[:, :7]
        return float(max(0.0, np.max(PANDA_LIMITS[0] - q), np.max(q - PANDA_LIMITS[1])))


def verdict(measures, tolerances):
    """geom_ok: every measure (name -> value) that has a tolerance (name -> bound) within it."""
    return all(measures[k] <= tol for k, tol in tolerances.items() if k in measures)


def judge(record, geom, tols):
    """Attach the geometric measures, their verdict, and whether the package's own flag agrees."""
    record["geom"] = {k: (float(v) if isinstance(v, (int, float, np.floating)) else v) for k, v in geom.items()}
    record["geom_ok"] = bool(verdict(geom, tols))
    record["agree"] = bool(record["feasible"] == record["geom_ok"])
    return record


# --------------------------------------------------------------------------
# exact capsule-capsule distances (the arm's collision shapes are capsules), computed in numpy
# so that a choice made from them does not depend on either package's collision engine


def segment_distance(p0, p1, q0, q1):
    """Closest distance between the segments p0-p1 and q0-q1."""
    d1, d2, r = p1 - p0, q1 - q0, p0 - q0
    a, e, f = d1 @ d1, d2 @ d2, d2 @ r
    c, b = d1 @ r, d1 @ d2
    denom = a * e - b * b
    s = np.clip((b * f - c * e) / denom, 0.0, 1.0) if denom > 1e-12 else 0.0
    t = (b * s + f) / e if e > 1e-12 else 0.0
    if t < 0.0:
        t, s = 0.0, np.clip(-c / a, 0.0, 1.0) if a > 1e-12 else 0.0
    elif t > 1.0:
        t, s = 1.0, np.clip((b - c) / a, 0.0, 1.0) if a > 1e-12 else 0.0
    return float(np.linalg.norm(p0 + s * d1 - (q0 + t * d2)))


def capsule_segment(C, name):
    """World end points and radius of a capsule frame (size [length, radius], axis local z)."""
    f = C.getFrame(name)
    length, radius = [float(v) for v in f.getSize()[:2]]
    p = np.asarray(f.getPosition(), dtype=float)
    z = np.asarray(f.getRotationMatrix(), dtype=float)[:, 2]
    return p - 0.5 * length * z, p + 0.5 * length * z, radius


def capsule_self_penetration(C):
    """Deepest penetration between two of the arm's capsules that may collide (by the scene's
    collidable pairs), from exact segment distances."""
    pairs = C.getCollidablePairs()
    caps = {}
    worst = 0.0
    for a, b in zip(pairs[0::2], pairs[1::2]):
        if not all(n.startswith(("l_panda_coll", "l_palm", "panda_collCameraWrist")) for n in (a, b)):
            continue
        for n in (a, b):
            if n not in caps:
                caps[n] = capsule_segment(C, n)
        (p0, p1, ra), (q0, q1, rb) = caps[a], caps[b]
        worst = max(worst, ra + rb - segment_distance(p0, p1, q0, q1))
    return worst
