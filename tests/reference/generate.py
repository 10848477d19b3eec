"""Record reference numbers from the real `robotic` package (RAI) 0.4.2.

How to run (from the repository root; needs the reference venv, never the
system Python):

    apt-get install -y liblapack3 libglu1-mesa freeglut3-dev
    python3 -m venv /opt/rai-venv
    /opt/rai-venv/bin/pip install robotic==0.4.2 numpy scipy
    /opt/rai-venv/bin/python tests/reference/generate.py            # all files
    /opt/rai-venv/bin/python tests/reference/generate.py fk komo    # a subset

Sections: fk, features, tutorial, gformat, komo, timings.  Each writes one
JSON file next to this script (`fk_models.json`, `features.json`, ...).

Everything except wall-clock times is deterministic: random joint vectors
come from seeded `numpy.random.default_rng` generators (seeds stated per file
in its `"protocol"` entry), the tutorial loop uses `np.random.seed(0)` as the
tutorial does, and RAI's own RNG is seeded with `ry.rnd_seed`.

Nothing here opens a window: no `view()`, `watchFile`, `animate*`,
`komo.view*`, `ry.test.*` (headless they abort the process).  The models under
`ry.raiPath('')` are read, never copied.  The only model text written to disk
is our own (the g-format spec example, the tutorial's two-link manipulator,
the transX scenes below).

JSON conventions: floats are Python `repr` (shortest round-trip, full
precision); non-finite floats are the strings "nan", "inf", "-inf"; Jacobians
are nested lists (rows = feature entries, columns = joint dofs); poses are
[x, y, z, qw, qx, qy, qz].  Calls that raise are recorded as
{"error": "<message>"} with memory addresses replaced by "0x?".
"""

import atexit
import json
import math
import os
import re
import shutil
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = "tests/reference/generate.py"

# RAI opens its log file z.log.global in the working directory on import: keep it out of the
# repository (every path below is absolute).
if __name__ == "__main__":
    tempfile.tempdir = tempfile.mkdtemp(prefix="ry_reference_")
    atexit.register(shutil.rmtree, tempfile.tempdir, True)
    os.chdir(tempfile.tempdir)

import robotic as ry  # noqa: E402

# --------------------------------------------------------------------------
# JSON output


def clean(obj):
    """Convert numpy values and robotic enums into plain JSON values."""
    if isinstance(obj, dict):
        return {str(k): clean(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [clean(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return clean(obj.tolist())
    if isinstance(obj, (bool, np.bool_)):
        return bool(obj)
    if isinstance(obj, (int, np.integer)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        f = float(obj)
        if math.isnan(f):
            return "nan"
        if math.isinf(f):
            return "inf" if f > 0 else "-inf"
        return f
    if obj is None or isinstance(obj, str):
        return obj
    if hasattr(obj, "name") and hasattr(obj, "value"):
        return str(obj.name)
    return str(obj)


def _is_scalar(v):
    return not isinstance(v, (list, dict))


def _scalar(v):
    if isinstance(v, float):
        return repr(v)
    return json.dumps(v)


def render(obj, indent=0):
    """Indented JSON in which number vectors and matrix rows stay on one line."""
    pad = "  " * indent
    pad1 = "  " * (indent + 1)
    if isinstance(obj, dict):
        if not obj:
            return "{}"
        items = [f"{pad1}{json.dumps(k)}: {render(v, indent + 1)}" for k, v in obj.items()]
        return "{\n" + ",\n".join(items) + "\n" + pad + "}"
    if isinstance(obj, list):
        if all(_is_scalar(v) for v in obj):
            return "[" + ", ".join(_scalar(v) for v in obj) + "]"
        if all(isinstance(v, list) and all(_is_scalar(w) for w in v) for v in obj):
            rows = [pad1 + render(v, indent + 1) for v in obj]
            return "[\n" + ",\n".join(rows) + "\n" + pad + "]"
        rows = [pad1 + render(v, indent + 1) for v in obj]
        return "[\n" + ",\n".join(rows) + "\n" + pad + "]"
    return _scalar(obj)


def header(description, protocol):
    return {
        "generator": {
            "script": SCRIPT,
            "robotic_version": ry.version(),
            "robotic_compiled": ry.compiled(),
            "numpy_version": np.__version__,
            "python_version": sys.version.split()[0],
        },
        "description": description,
        "protocol": protocol,
    }


def write_json(name, data, digits=None):
    data = clean(data)
    if digits is not None:
        data = _round(data, digits)
    text = render(data) + "\n"
    path = os.path.join(HERE, name)
    with open(path, "w") as f:
        f.write(text)
    print(f"wrote {path} ({len(text) / 1e6:.2f} MB)")


def _round(obj, digits):
    if isinstance(obj, dict):
        return {k: _round(v, digits) for k, v in obj.items()}
    if isinstance(obj, list):
        return [_round(v, digits) for v in obj]
    if isinstance(obj, float):
        return float(f"{obj:.{digits}g}")
    return obj


_ADDR = re.compile(r"0x[0-9a-fA-F]+")


def err_text(e):
    return _ADDR.sub("0x?", str(e)).strip()


def try_call(fn):
    """Run fn(); return its (cleaned) value, or {"error": message}."""
    try:
        return {"value": fn()}
    except Exception as e:  # RAI raises plain RuntimeError / TypeError
        return {"error": err_text(e), "exception": type(e).__name__}


def eval_case(C, fs, frames, scale=None, target=None, order=None):
    kwargs = {}
    if scale is not None:
        kwargs["scale"] = scale
    if target is not None:
        kwargs["target"] = target
    if order is not None:
        kwargs["order"] = order
    try:
        y, J = C.eval(fs, frames, **kwargs)
        return {"y": np.asarray(y), "J": np.asarray(J), "J_shape": list(np.shape(J))}
    except Exception as e:
        return {"error": err_text(e), "exception": type(e).__name__}


def median_time(fn, reps, setup=None):
    """Median wall time (seconds) of fn() over reps runs; setup() runs untimed before each."""
    ts = []
    for i in range(reps):
        if setup is not None:
            setup(i)
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return {"median_s": float(np.median(ts)), "min_s": float(np.min(ts)), "reps": reps}


def ret_fields(ret):
    return {
        "str": str(ret),
        "dict": ret.dict(),
        "x": np.asarray(ret.x),
        "done": ret.done,
        "feasible": ret.feasible,
        "eq": ret.eq,
        "ineq": ret.ineq,
        "sos": ret.sos,
        "f": ret.f,
        "evals": ret.evals,
        "time": ret.time,
    }


def parent_name(f):
    p = f.getParent()
    return p.name if p is not None else None


def sample_q(rng, limits):
    lo, hi = np.asarray(limits[0], float), np.asarray(limits[1], float)
    unbounded = hi < lo  # RAI encodes "no limits" as [0, -1]
    lo = np.where(unbounded, -math.pi, lo)
    hi = np.where(unbounded, math.pi, hi)
    return rng.uniform(lo, hi)


# --------------------------------------------------------------------------
# a. forward kinematics on the shipped models


FK_MODELS = {
    "panda/panda.g": ["gripper"],
    "scenarios/pandaSingle.g": ["l_gripper"],
    "scenarios/pandasTable.g": ["l_gripper", "r_gripper"],
}
FK_SAMPLES = 100


def gen_fk():
    models = {}
    for model, grippers in FK_MODELS.items():
        C = ry.Config()
        C.addFile(ry.raiPath(model))
        frames = C.getFrames()
        names = C.getFrameNames()
        qHome = C.getJointState()
        limits = C.getJointLimits()
        rng = np.random.default_rng(0)
        qs = [qHome] + [sample_q(rng, limits) for _ in range(FK_SAMPLES)]
        samples = []
        for q in qs:
            C.setJointState(q)
            s = {
                "q": np.asarray(q),
                "frame_state": C.getFrameState(),
                "quaternion_raw": np.array([f.getQuaternion() for f in frames]),
                "grippers": {},
            }
            for g in grippers:
                y, J = C.eval(ry.FS.position, [g])
                s["grippers"][g] = {"position": y, "J": J}
            samples.append(s)
        C.setJointState(qHome)
        models[model] = {
            "frame_names": names,
            "frame_parents": [parent_name(f) for f in frames],
            "frame_joint_types": [str(f.getJointType().name) for f in frames],
            "frame_shape_types": [str(f.getShapeType().name) for f in frames],
            "joint_names": C.getJointNames(),
            "joint_dimension": C.getJointDimension(),
            "home_q": qHome,
            "joint_limits": limits,
            "grippers": grippers,
            "samples": samples,
        }
    data = header(
        "World poses of every frame of three shipped models at the home q and random q.",
        {
            "models": list(FK_MODELS),
            "samples": "samples[0] = home q (C.getJointState() after addFile); samples[1..100] = "
            "rng.uniform(limits[0], limits[1]) with rng = numpy.random.default_rng(0), one call per sample",
            "frame_state": "C.getFrameState() after C.setJointState(q): nFrames x 7 [x y z qw qx qy qz], "
            "quaternion sign canonicalized by RAI",
            "quaternion_raw": "f.getQuaternion() per frame in ID order (RAI's stored sign)",
            "grippers": "C.eval(ry.FS.position, [g]) -> position (3,) and J (3 x n)",
        },
    )
    data["models"] = models
    write_json("fk_models.json", data)


# --------------------------------------------------------------------------
# b. features


def feature_config(box_contact=False):
    C = ry.Config()
    C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
    box = C.addFrame("box")
    box.setPosition([0.4, 0.1, 0.5])
    box.setQuaternion([1, 0.2, 0.3, 0.1])
    box.setShape(ry.ST.ssBox, [0.2, 0.3, 0.1, 0.02])
    if box_contact:
        box.setContact(1)
    target = C.addFrame("target", "table")
    target.setShape(ry.ST.marker, [0.1])
    target.setRelativePosition([0.0, 0.3, 0.3])
    return C


ONE_FRAME = ["l_gripper", "box", "target", "l_panda_joint4"]
TWO_FRAMES = [
    ["l_gripper", "box"],
    ["box", "l_gripper"],
    ["l_gripper", "target"],
    ["l_panda_joint7", "l_panda_joint2"],
    ["target", "table"],
]
POSE_FS_1 = ["position", "quaternion", "pose", "vectorX", "vectorY", "vectorZ"]
POSE_FS_2 = [
    "positionDiff",
    "positionRel",
    "quaternionDiff",
    "quaternionRel",
    "poseDiff",
    "poseRel",
    "vectorXDiff",
    "vectorXRel",
    "vectorYDiff",
    "vectorYRel",
    "vectorZDiff",
    "vectorZRel",
    "scalarProductXX",
    "scalarProductXY",
    "scalarProductXZ",
    "scalarProductYX",
    "scalarProductYY",
    "scalarProductYZ",
    "scalarProductZZ",
    "gazeAt",
]
COLL_PAIRS = [
    ["l_panda_coll7", "box"],
    ["l_finger1", "table"],
    ["l_panda_coll0", "table"],
    ["l_panda_coll7", "l_panda_coll7"],
    ["l_palm", "box"],
    ["box", "table"],
    ["l_panda_coll1", "l_panda_coll5"],
    ["l_panda_coll3", "l_panda_coll7"],
    ["l_finger1", "l_finger2"],
    ["l_gripper", "box"],
    ["target", "box"],
    ["l_palm", "table"],
]
COLL_FS = [
    "negDistance",
    "pairCollision_negScalar",
    "pairCollision_vector",
    "pairCollision_normal",
    "pairCollision_p1",
    "pairCollision_p2",
]
BOX_PAIRS = [["l_gripper", "box"], ["target", "box"], ["l_gripper", "table"], ["target", "table"]]

# FS members that terminate the process in RAI 0.4.2 (HARD EXIT): never called.
FS_HARD_EXIT = {
    "standingAbove (any frames)": "featureSymbols.cpp:symbols2feature:144(-2) not implemented yet - HARD EXIT(2)",
    "gazeAt with a scale of length 2 (['box','cameraWrist'], scale=[1,2])": (
        "featureSymbols.cpp:symbols2feature:260(-2) not implemented yet - HARD EXIT(2)"
    ),
}

# Features that need KOMO (velocities), several frames, or masses: record what C.eval does.
FS_OTHER = [
    ("angularVel", ["l_gripper"]),
    ("angularVel", ["l_gripper", "box"]),
    ("linangVel", ["l_gripper"]),
    ("AlignXWithDiff", ["l_gripper", "box"]),
    ("AlignYWithDiff", ["l_gripper", "box"]),
    ("qItself", []),
    ("qItself", ["l_panda_joint1"]),
    ("jointState", []),
    ("qQuaternionNorms", []),
    ("oppose", ["l_finger1", "l_finger2", "box"]),
    ("opposeCentral", ["l_finger1", "l_finger2", "box"]),
    ("oppose", ["l_gripper", "box"]),
    ("totalForce", ["l_gripper"]),
    ("physics", ["l_gripper"]),
    ("contactConstraints", ["l_gripper", "box"]),
    ("energy", ["l_gripper"]),
    ("EqCenterOfMass", ["l_gripper"]),
    ("transAccelerations", ["l_gripper"]),
    ("transVelocities", ["l_gripper"]),
    ("position", ["no_such_frame"]),
    ("positionDiff", ["l_gripper"]),
]

S23 = [[1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]
SCALE_TARGET_CASES = [
    ("position", ["l_gripper"], [2.0], [1.0, 1.0, 1.0], None),
    ("position", ["l_gripper"], [1.0, 2.0, 3.0], None, None),
    ("position", ["l_gripper"], S23, None, None),
    ("position", ["l_gripper"], None, [1.0], None),
    ("position", ["l_gripper"], 2.0, None, None),  # bare float: ignored by RAI
    ("position", ["l_gripper"], None, 1.0, None),  # bare float: ignored by RAI
    ("position", ["l_gripper"], [1.0, 2.0], None, None),  # wrong length: raises
    ("position", ["l_gripper"], None, None, 1),  # order 1 in C.eval: raises
    ("position", ["l_gripper"], None, None, 0),
    (
        "positionDiff",
        ["l_gripper", "box"],
        [[1.0, 2.0, 3.0], [0.0, 1.0, 0.0], [1.0, 0.0, 1.0], [0.5, 0.5, 0.5]],
        [0.1, 0.2, 0.3],
        None,
    ),
    ("positionRel", ["l_gripper", "box"], [10.0], [0.0, 0.0, 0.1], None),
    ("quaternion", ["l_gripper"], None, [1.0, 0.0, 0.0, 0.0], None),
    ("quaternion", ["l_gripper"], None, [-1.0, 0.0, 0.0, 0.0], None),
    ("quaternion", ["l_gripper"], [3.0], [0.0, 0.0, 0.0, 1.0], None),
    ("quaternionRel", ["l_gripper", "box"], None, [1.0, 0.0, 0.0, 0.0], None),
    ("quaternionRel", ["l_gripper", "box"], None, [-1.0, 0.0, 0.0, 0.0], None),
    ("quaternionDiff", ["l_gripper", "box"], None, [0.1, 0.0, 0.0, 0.0], None),
    ("pose", ["l_gripper"], None, [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0], None),
    ("poseRel", ["l_gripper", "box"], [1.0, 1.0, 1.0, 2.0, 2.0, 2.0, 2.0], [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0], None),
    ("vectorZ", ["l_gripper"], [1e1], [0.0, 0.0, -1.0], None),
    ("scalarProductXZ", ["l_gripper", "box"], [1e1], [0.0], None),
    ("gazeAt", ["box", "cameraWrist"], None, None, None),
    ("gazeAt", ["box", "cameraWrist"], [2.0], None, None),
    ("jointLimits", [], [2.0], None, None),
    ("negDistance", ["l_panda_coll7", "box"], [1e1], [0.05], None),
    ("insideBox", ["l_gripper", "box"], [1.0, 2.0, 3.0, 4.0, 5.0, 6.0], None, None),
]


def feature_state(C, q):
    C.setJointState(q)
    out = {"q": np.asarray(q), "features": [], "scale_target_cases": [], "other_calls": []}
    feats = out["features"]

    def add(fs_name, frames):
        rec = {"fs": fs_name, "frames": frames}
        rec.update(eval_case(C, getattr(ry.FS, fs_name), frames))
        feats.append(rec)

    for fs in POSE_FS_1:
        for a in ONE_FRAME:
            add(fs, [a])
    for fs in POSE_FS_2:
        for pair in TWO_FRAMES:
            add(fs, pair)
    add("gazeAt", ["box", "cameraWrist"])
    add("jointLimits", [])
    for fs in COLL_FS:
        for pair in COLL_PAIRS:
            add(fs, pair)
    for fs in ("insideBox", "aboveBox"):
        for pair in BOX_PAIRS:
            add(fs, pair)
    for fs, frames in FS_OTHER:
        add(fs, frames)

    for fs, frames, scale, target, order in SCALE_TARGET_CASES:
        rec = {"fs": fs, "frames": frames, "scale": scale, "target": target, "order": order}
        rec.update(eval_case(C, getattr(ry.FS, fs), frames, scale, target, order))
        out["scale_target_cases"].append(rec)

    # Collision queries: proxies are cached between the calls, so the order matters.
    coll = {}
    C.setJointState(q)
    coll["accumulatedCollisions_after_setJointState"] = eval_case(C, ry.FS.accumulatedCollisions, [])
    C.computeCollisions()
    coll["accumulatedCollisions_after_computeCollisions"] = eval_case(C, ry.FS.accumulatedCollisions, [])
    coll["getCollisions"] = [list(c) for c in C.getCollisions()]
    coll["getCollisions_belowMargin_0.1"] = [list(c) for c in C.getCollisions(0.1)]
    coll["coll_totalViolation"] = C.coll_totalViolation()
    coll["coll_totalViolation_return_maximal"] = try_call(lambda: C.coll_totalViolation(True))
    coll["accumulatedCollisions_after_coll_totalViolation"] = eval_case(C, ry.FS.accumulatedCollisions, [])
    pairs_found = []
    for a, b, _d in C.getCollisions(0.05):
        rec = {"frames": [a, b]}
        rec["negDistance"] = eval_case(C, ry.FS.negDistance, [a, b])
        rec["pairCollision_normal"] = eval_case(C, ry.FS.pairCollision_normal, [a, b])
        pairs_found.append(rec)
    coll["negDistance_of_reported_pairs"] = pairs_found
    out["collisions"] = coll
    return out


def collision_summary(C, q):
    C.setJointState(q)
    C.computeCollisions()
    return {
        "q": np.asarray(q),
        "getCollisions": [list(c) for c in C.getCollisions()],
        "coll_totalViolation": C.coll_totalViolation(),
        "accumulatedCollisions": eval_case(C, ry.FS.accumulatedCollisions, []),
    }


def spec_examples():
    """The worked examples of behaviour.md §F (panda.g + frame B; sphere vs ssBox/capsule/cylinder)."""
    out = {}
    C = ry.Config()
    C.addFile(ry.raiPath("panda/panda.g"))
    B = C.addFrame("B")
    B.setPosition([0.4, 0.1, 0.5])
    B.setQuaternion([1, 0.2, 0.3, 0.1])
    B.setShape(ry.ST.ssBox, [0.2, 0.3, 0.1, 0.02])
    rec = {
        "q": C.getJointState(),
        "B_quaternion": B.getQuaternion(),
        "gripper_quaternion": C.getFrame("gripper").getQuaternion(),
        "features": [],
    }
    for fs in POSE_FS_1:
        rec["features"].append(dict(fs=fs, frames=["gripper"], **eval_case(C, getattr(ry.FS, fs), ["gripper"])))
    for fs in POSE_FS_2:
        rec["features"].append(
            dict(fs=fs, frames=["gripper", "B"], **eval_case(C, getattr(ry.FS, fs), ["gripper", "B"]))
        )
    rec["features"].append(dict(fs="jointLimits", frames=[], **eval_case(C, ry.FS.jointLimits, [])))
    rec["scale_target_cases"] = []
    for fs, frames, scale, target in [
        ("position", ["gripper"], [2.0], [1.0, 1.0, 1.0]),
        ("position", ["gripper"], [1.0, 2.0, 3.0], None),
        ("position", ["gripper"], S23, None),
        ("position", ["gripper"], None, [1.0]),
        ("quaternion", ["gripper"], None, [1.0, 0.0, 0.0, 0.0]),
        ("pose", ["gripper"], None, [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0]),
    ]:
        r = {"fs": fs, "frames": frames, "scale": scale, "target": target}
        r.update(eval_case(C, getattr(ry.FS, fs), frames, scale, target))
        rec["scale_target_cases"].append(r)
    out["panda_gripper_B"] = rec

    D = ry.Config()
    D.addFrame("base")
    sph = D.addFrame("sphere", "base")
    sph.setJoint(ry.JT.trans3)
    sph.setShape(ry.ST.sphere, [0.05])
    D.addFrame("box").setShape(ry.ST.ssBox, [0.4, 0.2, 0.1, 0.02])
    D.addFrame("capsule").setShape(ry.ST.capsule, [0.4, 0.05])
    D.addFrame("cylinder").setShape(ry.ST.cylinder, [0.4, 0.05])
    geo = []
    for p, others in [
        ([0.3, 0, 0], ["box"]),
        ([0, 0, 0.3], ["box"]),
        ([0.05, 0.02, 0.01], ["box"]),
        ([0.5, 0, 0], ["capsule", "cylinder"]),
        ([0, 0.5, 0.1], ["capsule", "cylinder"]),
    ]:
        D.setJointState(p)
        for o in others:
            r = {"sphere_at": p, "other": o}
            for fs in COLL_FS:
                r[fs] = eval_case(D, getattr(ry.FS, fs), ["sphere", o])
            if o == "box":
                r["insideBox"] = eval_case(D, ry.FS.insideBox, ["sphere", "box"])
                r["aboveBox"] = eval_case(D, ry.FS.aboveBox, ["sphere", "box"])
            geo.append(r)
    out["sphere_on_trans3"] = {
        "config": "frame base; sphere (child of base, trans3 joint, sphere r .05); roots box ssBox [.4,.2,.1,.02], "
        "capsule [.4,.05], cylinder [.4,.05], all at the origin; q = sphere position",
        "cases": geo,
    }
    return out


def gen_features():
    C = feature_config()
    qHome = C.getJointState()
    rng = np.random.default_rng(1)
    limits = C.getJointLimits()
    qs = [qHome] + [sample_q(rng, limits) for _ in range(5)]
    states = [feature_state(C, q) for q in qs]
    C.setJointState(qHome)
    Cb = feature_config(box_contact=True)
    data = header(
        "C.eval of the FS features on pandaSingle + box + target, with collision queries.",
        {
            "config": "C.addFile(raiPath('scenarios/pandaSingle.g')); box = C.addFrame('box') "
            "(root) .setPosition([.4,.1,.5]) .setQuaternion([1,.2,.3,.1]) .setShape(ST.ssBox, [.2,.3,.1,.02]) "
            "(contact 0 = default); target = C.addFrame('target','table') .setShape(ST.marker,[.1]) "
            ".setRelativePosition([0,.3,.3])",
            "states": "states[0] = home q; states[1..5] = rng.uniform(limits) with numpy.random.default_rng(1)",
            "eval": "C.eval(FS.<fs>, frames[, scale=..., target=..., order=...]) -> y, J (J as rows); "
            "J_shape is np.shape(J) (RAI returns shape (0,) when n or d is 0)",
            "collisions": "per state, in this order: setJointState(q); eval(accumulatedCollisions); "
            "computeCollisions(); eval(accumulatedCollisions); getCollisions(); getCollisions(0.1); "
            "coll_totalViolation(); coll_totalViolation(True); eval(accumulatedCollisions); "
            "negDistance/normal of pairs from getCollisions(0.05)",
            "box_contact_1": "same config but box.setContact(1): collision queries only",
            "spec_examples": "behaviour.md §F worked examples: panda.g + root frame B (pos [.4,.1,.5], quat "
            "[1,.2,.3,.1], ssBox [.2,.3,.1,.02]) at home q with A = gripper; and a sphere on a trans3 joint "
            "vs ssBox / capsule / cylinder",
            "not_called": FS_HARD_EXIT,
        },
    )
    data["frame_names"] = C.getFrameNames()
    data["getCollidablePairs"] = C.getCollidablePairs()
    data["states"] = states
    data["spec_examples"] = spec_examples()
    data["box_contact_1"] = {
        "getCollidablePairs": Cb.getCollidablePairs(),
        "states": [collision_summary(Cb, q) for q in qs],
    }
    write_json("features.json", data)


# --------------------------------------------------------------------------
# c. the seed tutorial, sections 2-8

TWO_LINK_G = """world: {}
zero (world): {
    shape: sphere, size: [0.05],
    mass: 1.0,
    X:"T t(0 0 0) d(180 0 0 1)"
}

joint1(zero):{
    joint: hingeX,
    pre:"T t(0 0 0)"
}

link1 (joint1): {
    shape: capsule, size: [0.3, 0.05],
    color: [0.0, 0.0, 1.0],
    Q: [0.0, 0.0, 0.2]
}

joint2(link1):{
    joint: hingeX,
    pre:"T t(0 0.0 .15)"
}
link2 (joint2): {
    shape: capsule, size: [0.2, 0.05],
    color: [1.0, 0.0, 0.0],
    Q: [0.0, 0.0, 0.15]
}

joint3 (link2): {
    joint: hingeX,
    pre:"T t(0 0.0 .12)",
}
end-effector (joint3): {
    shape: sphere, size: [0.05],
    color: [0.0, 1.0, 0.0],
    Q: [0.0, 0.0, 0.03]
}
"""


def tutorial_IK(C, target, qHome):
    """The IK() of the tutorial's section 7, as its text describes it."""
    q0 = C.getJointState()
    komo = ry.KOMO(C, 1, 1, 0, True)
    komo.addObjective([], ry.FS.accumulatedCollisions, [], ry.OT.eq)
    komo.addObjective([], ry.FS.jointState, [], ry.OT.sos, [1e-1], q0)
    komo.addObjective([], ry.FS.jointState, [], ry.OT.sos, [1e-1], qHome)
    komo.addObjective([], ry.FS.positionDiff, ["l_gripper", target], ry.OT.eq, [1e1])
    ret = ry.NLP_Solver(komo.nlp(), verbose=0).solve()
    return [komo.getPath()[0], ret]


def frames_dump(C):
    return [
        {
            "name": f.name,
            "parent": parent_name(f),
            "pose": f.getPose(),
            "quaternion_raw": f.getQuaternion(),
            "relative_pose": f.getRelativePose(),
            "joint_type": str(f.getJointType().name),
        }
        for f in C.getFrames()
    ]


def gen_tutorial():
    out = {}

    # -- section 2
    C = ry.Config()
    f = C.addFrame(name="first")
    f.setShape(type=ry.ST.marker, size=[0.3])
    f.setPosition([0.0, 0.0, 0.5])
    f.setQuaternion([1.0, 0.3, 0.0, 0.0])
    out["section2_first_frame"] = {"name": f.name, "pos": f.getPosition(), "quat": f.getQuaternion()}

    # -- sections 3-4
    C.clear()
    box1 = (
        C.addFrame("box1")
        .setShape(ry.ST.ssBox, size=[0.5, 0.5, 0.5, 0.05])
        .setPosition([0, 0, 0.5])
        .setQuaternion([1, 0.3, 0, 0])
        .setColor([1, 0, 0])
    )
    box2 = C.addFrame(name="box2", parent="box1")
    box2.setShape(ry.ST.ssBox, size=[0.5, 0.5, 0.5, 0.05])
    box2.setRelativePosition([0, 0, 1])
    box2.setColor([0, 0, 1])
    out["section3_4_boxes"] = {
        "box1": {"pos": box1.getPosition(), "quat": box1.getQuaternion()},
        "box2": {
            "pos": box2.getPosition(),
            "quat": box2.getQuaternion(),
            "relative_pos": box2.getRelativePosition(),
            "relative_quat": box2.getRelativeQuaternion(),
        },
        "frame_names": C.getFrameNames(),
    }

    # -- section 5
    tmp = tempfile.mkdtemp(prefix="ry_tutorial_")
    two_link = os.path.join(tmp, "two_link_manipulator.g")
    with open(two_link, "w") as fil:
        fil.write(TWO_LINK_G)
    K = ry.Config()
    K.addFile(two_link)
    out["section5_two_link"] = {
        "g_text": TWO_LINK_G,
        "frame_names": K.getFrameNames(),
        "joint_names": K.getJointNames(),
        "joint_dimension": K.getJointDimension(),
        "q": K.getJointState(),
        "frames": frames_dump(K),
    }

    # -- section 6
    C.clear()
    C = ry.Config()
    C.addFile(ry.raiPath("panda/panda.g"))
    q = C.getJointState()
    [y, J] = C.eval(ry.FS.position, ["gripper"])
    out["section6_panda_gripper"] = {"q": q, "y": y, "J": J}

    # -- section 7
    ry.rnd_seed(1)
    C = ry.Config()
    C.addFile(ry.raiPath("../rai-robotModels/scenarios/pandaSingle.g"))
    target = C.addFrame("target", "table")
    target.setShape(ry.ST.marker, [0.1])
    target.setRelativePosition([0.0, 0.3, 0.3])
    pos = target.getPosition()
    cen = pos.copy()
    qHome = C.getJointState()
    q_target, ret = tutorial_IK(C, "target", qHome)
    C.setJointState(q_target)
    sec7 = {
        "qHome": qHome,
        "target_pos": pos,
        "first_IK": {
            "q_target": q_target,
            "ret": ret_fields(ret),
            "l_gripper_pos_after": C.getFrame("l_gripper").getPosition(),
            "accumulatedCollisions_after": C.coll_totalViolation(),
        },
        "loop": [],
    }
    np.random.seed(0)
    for t in range(20):
        pos = cen + 0.98 * (pos - cen) + 0.02 * np.random.randn(3)
        target.setPosition(pos)
        q_target, ret = tutorial_IK(C, "target", qHome)
        C.setJointState(q_target)
        sec7["loop"].append(
            {
                "t": t,
                "target_pos": pos,
                "q_target": q_target,
                "ret": ret_fields(ret),
                "l_gripper_pos_after": C.getFrame("l_gripper").getPosition(),
            }
        )
    out["section7_IK"] = sec7

    # -- section 8
    K = ry.Config()
    K.addFile(two_link)
    n = K.getJointDimension()
    q = K.getJointState()
    w = 1e-1
    W = w * np.identity(n)
    y_target = [0.0, 0.7, 0.7]
    y0, J0 = K.eval(ry.FS.position, ["end-effector"])
    sec8 = {"n": n, "q0": q.copy(), "y_at_q0": y0, "J_at_q0": J0, "y_target": y_target, "steps": []}
    for i in range(10):
        y, J = K.eval(ry.FS.position, ["end-effector"])
        q += np.linalg.inv(J.T @ J + W) @ J.T @ (y_target - y)
        K.setJointState(q)
        y_after, J_after = K.eval(ry.FS.position, ["end-effector"])
        sec8["steps"].append({"i": i, "y_before": y, "J_before": J, "q": q.copy(), "y_after": y_after})
    out["section8_pseudo_inverse_IK"] = sec8

    data = header(
        "Everything the seed tutorial rai-tutorial-1.txt prints in sections 2-8, run with its own code.",
        {
            "views": "all C.view()/K.view() calls and time.sleep(.1) omitted",
            "section3_box1": "the tutorial text lacks the box1 code; config_1_intro.ipynb has no box1 either, so "
            "box1 = C.addFrame('box1').setShape(ST.ssBox, size=[.5,.5,.5,.05]).setPosition([0,0,.5])"
            ".setQuaternion([1,.3,0,0]).setColor([1,0,0]) after C.clear() of the section-2 config",
            "section5": "the tutorial's .g text (g_text) written to a temp file two_link_manipulator.g",
            "section6": "C.clear(); C = ry.Config(); C.addFile(raiPath('panda/panda.g')); eval(position, ['gripper'])",
            "section7": "ry.rnd_seed(1) before C = ry.Config(); raiPath('../rai-robotModels/scenarios/pandaSingle.g'); "
            "IK = KOMO(C,1,1,0,True) with accumulatedCollisions eq; jointState sos [1e-1] target q0 (current "
            "state); jointState sos [1e-1] target qHome; positionDiff(l_gripper,target) eq [1e1]; "
            "NLP_Solver(komo.nlp(), verbose=0).solve(); C.setJointState(q_target) after each IK; "
            "np.random.seed(0) right before the 20-step loop (no reseeding of ry inside). "
            "RAI's init noise (sigma .01) matters: a fresh process, rnd_seed(0) and rnd_seed(1) give the same "
            "first IK (eq 0.00180398), rnd_seed(5/42/12345) give eq 0.00107/0.00128/0.00117 (6 evals each); "
            "so solver outputs are reproducible only to ~1e-3 by another implementation.",
            "section8": "y_before/J_before = the eval at the start of each iteration (the tutorial's y); "
            "q after the update; y_after = eval after setJointState(q)",
            "ret": "ret fields: str(ret), ret.dict(), and the attributes; 'time' is wall time, not for comparison",
        },
    )
    data.update(out)
    write_json("tutorial.json", data)


# --------------------------------------------------------------------------
# d. the g-format worked example and transformation strings

GF_DIR = os.path.join(HERE, "fixtures", "gformat_example")
POSE_TEXTS = [
    "t(1 2 3)",
    "d(90 0 0 1)",
    "t(1 0 0) d(90 0 0 1)",
    "d(90 0 0 1) t(1 0 0)",
    "T t(1 0 0) d(90 0 0 1) t(1 0 0)",
    "r(1.5707963 0 0 1)",
    "d(90 1 1 0)",
    "d(180 1 0 0)",
    "E(0.1 0.2 0.3)",
    "E(90 0 0)",
    "1 2 3 1 0 0 0",
    "[1, 2, 3, 0, 1, 0, 0]",
    "t(1 0 0) | d(90 0 0 1)",
    "t(1 0 0) > d(90 0 0 1)",
    "q(1 0 0 1)",
    "q(0.7071067811865476 0 0 0.7071067811865476)",
    "p(1 2 3 0 1 0 0)",
    "",
    "<T t(1 2 3)>",
    "T t(0 0 0) d(180 0 0 1)",
    "t(0 0 .5) d(30 1 0 0) t(0 0 .5) d(30 1 0 0)",
    "d(0 0 0 1)",
    "d(45 0 0 0)",
    "t(1 2)",
    "foo(1 2 3)",
]


def gen_gformat():
    scene = os.path.join(GF_DIR, "scene.g")
    C = ry.Config()
    C.addFile(scene)
    loaded = {
        "frame_names": C.getFrameNames(),
        "frame_parents": [parent_name(f) for f in C.getFrames()],
        "joint_names": C.getJointNames(),
        "q": C.getJointState(),
        "joint_limits": C.getJointLimits(),
        "frames": frames_dump(C),
        "frame_state": C.getFrameState(),
        "ee_rotation_matrix": C.getFrame("ee").getRotationMatrix(),
        "obj_mass": C.getFrame("obj").getMass(),
        "obj_inertia": try_call(lambda: C.getFrame("obj").getInertia()),
    }
    C.setJointState([0, 0, 0])
    zeroed = {"q": C.getJointState(), "frames": frames_dump(C), "frame_state": C.getFrameState()}

    texts = []
    for s in POSE_TEXTS:
        D = ry.Config()
        f = D.addFrame("f")
        rec = {"text": s}
        try:
            f.setPoseByText(s)
            rec["pose"] = f.getPose()
            rec["quaternion_raw"] = f.getQuaternion()
            rec["rotation_matrix"] = f.getRotationMatrix()
        except Exception as e:
            rec["error"] = err_text(e)
        texts.append(rec)

    data = header(
        "The worked example of behaviour.md §G7 and Frame.setPoseByText strings.",
        {
            "files": "tests/reference/fixtures/gformat_example/scene.g and parts/gripper.g (text of our spec)",
            "loaded": "C = ry.Config(); C.addFile(scene.g)",
            "after_setJointState_zero": "then C.setJointState([0,0,0])",
            "pose_texts": "each string on a fresh frame of a fresh Config via f.setPoseByText(s); "
            "f.getPose(), f.getQuaternion(), f.getRotationMatrix()",
        },
    )
    data["loaded"] = loaded
    data["after_setJointState_zero"] = zeroed
    data["pose_texts"] = texts
    write_json("gformat.json", data)


# --------------------------------------------------------------------------
# e. KOMO

TRANSX_G = """base: {}
slider (base): { joint: transX, limits: [-10, 10] }
e (slider): { shape: sphere, size: [.05] }
"""
TRANSX_Q_G = """base: {}
slider (base): { joint: transX, limits: [-10, 10], q: .5 }
e (slider): { shape: sphere, size: [.05] }
"""
TRANSX_H3_G = """base: {}
slider (base): { joint: transX, limits: [-10, 10], q: .5, ctrl_H: 3 }
e (slider): { shape: sphere, size: [.05] }
"""


def load_text(text):
    tmp = tempfile.mkdtemp(prefix="ry_komo_")
    path = os.path.join(tmp, "scene.g")
    with open(path, "w") as f:
        f.write(text)
    C = ry.Config()
    C.addFile(path)
    return C


def dense_from_triplets(trip, m, n):
    J = np.zeros((m, n))
    trip = np.asarray(trip)
    if trip.size:
        for r, c, v in trip.reshape(-1, 3):
            J[int(r), int(c)] += v
    return J


def nlp_dump(komo, x):
    nlp = komo.nlp()
    phi, Jt = nlp.evaluate(np.asarray(x, float))
    n = nlp.getDimension()
    trip = np.asarray(Jt)
    return {
        "x": np.asarray(x, float),
        "dimension": n,
        "bounds": nlp.getBounds(),
        "types": [t.name for t in nlp.getTypes()],
        "phi": phi,
        "J_triplets_shape": list(trip.shape),
        "J_dense": dense_from_triplets(trip, len(phi), n),
        "feature_names": try_call(lambda: komo.getFeatureNames()),
    }


def komo_phi_example(text, set_q):
    C = load_text(text)
    if set_q:
        C.setJointState([0.5])
    komo = ry.KOMO(C, 2, 2, 2, False)
    komo.addControlObjective([], 0, 1.0)
    komo.addControlObjective([], 2, 1.0)
    komo.addObjective([1], ry.FS.position, ["e"], ry.OT.eq, [1.0], [1, 0, 0])
    komo.addObjective([0.5, 1.5], ry.FS.position, ["e"], ry.OT.ineq, [1.0], [3, 0, 0])
    komo.addObjective([2], ry.FS.position, ["e"], ry.OT.sos, [1.0], [], order=1)
    out = nlp_dump(komo, [1, 2, 3, 4])
    out["T"] = komo.getT()
    out["tau"] = komo.getPathTau()
    out["q_before"] = C.getJointState()
    return out


def komo_control_example(text, order, scale, set_q=True):
    C = load_text(text)
    if set_q:
        C.setJointState([0.5])
    komo = ry.KOMO(C, 1, 2, 1, False)
    komo.addControlObjective([], order, scale)
    out = nlp_dump(komo, [1, 2])
    out["order"] = order
    out["scale"] = scale
    return out


def textbook_problem(method):
    p = ry.NLP_Factory()
    p.setDimension(2)
    p.setBounds([-2.0, -2.0], [2.0, 2.0])
    p.setTypes([ry.OT.sos, ry.OT.sos, ry.OT.ineq, ry.OT.eq])

    def evaluate(x):
        x = np.asarray(x, float)
        phi = np.array([x[0] - 1.0, x[1] - 1.0, x[0] + x[1] - 1.0, x[0] - x[1] - 0.2])
        J = np.array([[1.0, 0.0], [0.0, 1.0], [1.0, 1.0], [1.0, -1.0]])
        return phi, J

    p.setEvalCallback(evaluate)
    S = ry.NLP_Solver()
    S.setProblem(p)
    S.setOptions(verbose=0)
    S.setSolver(getattr(ry.OptMethod, method))
    S.setInitialization([0.0, 0.0])
    t0 = time.perf_counter()
    ret = S.solve()
    wall = time.perf_counter() - t0
    return {
        "method": method,
        "ret": ret_fields(ret),
        "solver_x": np.asarray(S.x),
        "dual": np.asarray(S.dual),
        "wall_s": wall,
    }


WAYPOINTS = {"way1": [0.4, 0.2, 1.0], "way2": [0.4, 0.2, 1.4], "way3": [-0.4, 0.2, 1.0], "way4": [-0.4, 0.2, 1.4]}


def waypoint_config():
    C = ry.Config()
    C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
    for name, p in WAYPOINTS.items():
        C.addFrame(name).setShape(ry.ST.marker, [0.1]).setPosition(p)
    return C


def waypoint_komo(C):
    komo = ry.KOMO(C, 4, 10, 2, False)
    komo.addControlObjective([], 0, 1e-1)
    komo.addControlObjective([], 2, 1e0)
    komo.addObjective([1], ry.FS.positionDiff, ["l_gripper", "way1"], ry.OT.eq, [1e1])
    komo.addObjective([2], ry.FS.positionDiff, ["l_gripper", "way2"], ry.OT.eq, [1e1])
    komo.addObjective([3], ry.FS.positionDiff, ["l_gripper", "way3"], ry.OT.eq, [1e1])
    komo.addObjective([4], ry.FS.positionDiff, ["l_gripper", "way4"], ry.OT.eq, [1e1])
    komo.addObjective([4], ry.FS.jointState, [], ry.OT.eq, [1e1], [], order=1)
    return komo


def gen_komo():
    data = header(
        "KOMO / NLP reference values: the behaviour.md §O5 phi layout, the section 4 textbook NLP, "
        "the komo_1_intro waypoint problem.",
        {
            "transX_scene": TRANSX_G,
            "transX_scene_q_in_file": TRANSX_Q_G,
            "phi_layout": "KOMO(C,2,2,2,False); addControlObjective([],0,1.); addControlObjective([],2,1.); "
            "addObjective([1],position,['e'],eq,[1.],[1,0,0]); "
            "addObjective([0.5,1.5],position,['e'],ineq,[1.],[3,0,0]); "
            "addObjective([2],position,['e'],sos,[1.],[],order=1); nlp.evaluate([1,2,3,4]); J_dense from the "
            "(row,col,value) triplets. Variant 'setJointState': .g without q, then C.setJointState([.5]); variant "
            "'q_in_file': the .g has q: .5",
            "control": "KOMO(C,1,2,1,False) with one addControlObjective([], order, scale), evaluate([1,2]); "
            "q = .5 via setJointState (default coordinate 0) or via q: .5 in the file; ctrl_H: 3 variant "
            "(q: .5 in the file): " + json.dumps(TRANSX_H3_G),
            "textbook": "NLP_Factory: min (x-1)^2+(y-1)^2 s.t. x+y-1<=0, x-y-0.2=0, bounds [-2,2]^2; types "
            "[sos,sos,ineq,eq]; NLP_Solver().setProblem(p).setOptions(verbose=0).setSolver(m)"
            ".setInitialization([0,0]).solve()",
            "ik_transX": "transX joint at .5 (setJointState); KOMO(C,1,1,0,False); addObjective([],position,['e'],"
            "sos,[1.],[2,0,0]); addObjective([],jointState,[],sos,[1.]); solve -> x ~ 1",
            "waypoints": "komo_1_intro: pandaSingle + markers way1..4 at " + json.dumps(WAYPOINTS) + "; "
            "KOMO(C,4,10,2,False); addControlObjective([],0,1e-1); addControlObjective([],2,1e0); "
            "positionDiff(l_gripper,way_i) eq [1e1] at [i]; jointState eq [1e1] order=1 at [4]; "
            "ry.rnd_seed(0) before; NLP_Solver(komo.nlp(), verbose=0).solve()",
        },
    )
    data["phi_layout"] = {
        "setJointState": komo_phi_example(TRANSX_G, True),
        "q_in_file": komo_phi_example(TRANSX_Q_G, False),
    }
    data["control"] = {
        "order0_scale1_setJointState": komo_control_example(TRANSX_G, 0, 1.0),
        "order1_scale2_setJointState": komo_control_example(TRANSX_G, 1, 2.0),
        "order0_scale1_q_in_file": komo_control_example(TRANSX_Q_G, 0, 1.0, set_q=False),
        "order1_scale2_q_in_file": komo_control_example(TRANSX_Q_G, 1, 2.0, set_q=False),
        "order0_scale1_ctrlH3_q_in_file": komo_control_example(TRANSX_H3_G, 0, 1.0, set_q=False),
        "order1_scale1_ctrlH3_q_in_file": komo_control_example(TRANSX_H3_G, 1, 1.0, set_q=False),
    }

    # KOMO IK on the transX joint
    C = load_text(TRANSX_G)
    C.setJointState([0.5])
    komo = ry.KOMO(C, 1, 1, 0, False)
    komo.addObjective([], ry.FS.position, ["e"], ry.OT.sos, [1.0], [2, 0, 0])
    komo.addObjective([], ry.FS.jointState, [], ry.OT.sos, [1.0])
    ry.rnd_seed(0)
    ret = ry.NLP_Solver(komo.nlp(), verbose=0).solve()
    data["ik_transX"] = {"ret": ret_fields(ret), "path": komo.getPath()}

    data["textbook"] = {m: textbook_problem(m) for m in ("AugmentedLag", "LogBarrier", "SquaredPenalty")}

    # komo_1_intro waypoints
    C = waypoint_config()
    qHome = C.getJointState()
    komo = waypoint_komo(C)
    ry.rnd_seed(0)
    t0 = time.perf_counter()
    ret = ry.NLP_Solver(komo.nlp(), verbose=0).solve()
    wall = time.perf_counter() - t0
    path = komo.getPath()
    grip = {}
    for t in (9, 19, 29, 39):
        C.setJointState(path[t])
        grip[str(t)] = C.getFrame("l_gripper").getPosition()
    C.setJointState(qHome)
    rep = {
        "report(True)": try_call(lambda: komo.report(True)),
        "report(True, False)": try_call(lambda: komo.report(True, False)),
        "report(False)": try_call(lambda: komo.report(False)),
        "report_before_solve(True)": try_call(lambda: waypoint_komo(C).report(True)),
    }
    nlp = komo.nlp()
    data["waypoints"] = {
        "ret": ret_fields(ret),
        "solve_wall_s": wall,
        "T": komo.getT(),
        "path": path,
        "l_gripper_at_slice": grip,
        "nlp_dimension": nlp.getDimension(),
        "n_features": len(nlp.getTypes()),
        "report": rep,
    }
    # repeated solves, for the timing entry
    walls = []
    for _ in range(5):
        komo = waypoint_komo(C)
        t0 = time.perf_counter()
        ry.NLP_Solver(komo.nlp(), verbose=0).solve()
        walls.append(time.perf_counter() - t0)
    data["waypoints"]["solve_wall_s_median_of_5"] = float(np.median(walls))
    write_json("komo.json", data)


# --------------------------------------------------------------------------
# f. timings


def komo_path_problem(C, slices):
    """KOMO(C, 1, slices, 2, True) reaching the 'goal' marker with zero final velocity."""
    komo = ry.KOMO(C, 1, slices, 2, True)
    komo.addControlObjective([], 0, 1e-1)
    komo.addControlObjective([], 2, 1e0)
    komo.addObjective([], ry.FS.accumulatedCollisions, [], ry.OT.eq)
    komo.addObjective([1], ry.FS.positionDiff, ["l_gripper", "goal"], ry.OT.eq, [1e1])
    komo.addObjective([1], ry.FS.jointState, [], ry.OT.eq, [1e1], [], order=1)
    return komo


GOAL = [0.4, 0.0, 0.9]


def gen_timings():
    path = ry.raiPath("scenarios/pandaSingle.g")
    res = {}

    def load():
        C = ry.Config()
        C.addFile(path)

    res["load_pandaSingle"] = median_time(load, 30)

    C = ry.Config()
    C.addFile(path)
    qHome = C.getJointState()
    rng = np.random.default_rng(2)
    qs = [sample_q(rng, C.getJointLimits()) for _ in range(200)]
    grip = C.getFrame("l_gripper")
    state = {"i": 0}

    def next_q():
        state["i"] = (state["i"] + 1) % len(qs)
        return qs[state["i"]]

    def fk_pos():
        C.setJointState(next_q())
        grip.getPosition()

    def fk_eval():
        C.setJointState(next_q())
        C.eval(ry.FS.position, ["l_gripper"])

    res["setJointState_getPosition"] = median_time(fk_pos, 5000)
    res["setJointState_eval_position"] = median_time(fk_eval, 5000)

    def coll():
        C.computeCollisions()
        C.eval(ry.FS.accumulatedCollisions, [])

    res["computeCollisions_eval_accumulatedCollisions"] = median_time(
        coll, 2000, setup=lambda i: C.setJointState(qs[i % len(qs)])
    )
    C.setJointState(qHome)

    target = C.addFrame("target", "table")
    target.setShape(ry.ST.marker, [0.1])
    target.setRelativePosition([0.0, 0.3, 0.3])
    ry.rnd_seed(1)
    res["tutorial_IK_solve"] = median_time(
        lambda: tutorial_IK(C, "target", qHome), 50, setup=lambda i: C.setJointState(qHome)
    )
    ry.rnd_seed(1)
    C.setJointState(qHome)
    _q, ret = tutorial_IK(C, "target", qHome)
    res["tutorial_IK_solve"]["ret"] = ret_fields(ret)

    C.setJointState(qHome)
    C.addFrame("goal").setShape(ry.ST.marker, [0.1]).setPosition(GOAL)
    for slices in (20, 40):

        def solve(slices=slices):
            komo = komo_path_problem(C, slices)
            return ry.NLP_Solver(komo.nlp(), verbose=0).solve(), komo

        res[f"komo_{slices}_slices_order2_collisions"] = median_time(solve, 5)
        ret, komo = solve()
        pq = komo.getPath()
        C.setJointState(pq[-1])
        res[f"komo_{slices}_slices_order2_collisions"]["ret"] = ret_fields(ret)
        res[f"komo_{slices}_slices_order2_collisions"]["l_gripper_final"] = C.getFrame("l_gripper").getPosition()
        C.setJointState(qHome)

    data = header(
        "Median wall times of typical calls in robotic 0.4.2 (for issue notes; the live comparison is "
        "benches/bench_python.py).",
        {
            "machine": os.uname().machine + ", " + str(os.cpu_count()) + " cpus (shared)",
            "load_pandaSingle": "ry.Config(); C.addFile(raiPath('scenarios/pandaSingle.g'))",
            "setJointState_getPosition": "C.setJointState(q) with q cycling over 200 random q "
            "(default_rng(2)); C.getFrame('l_gripper') looked up once, then f.getPosition()",
            "setJointState_eval_position": "C.setJointState(q); C.eval(FS.position, ['l_gripper'])",
            "computeCollisions_eval_accumulatedCollisions": "setJointState(random q) untimed, then timed "
            "C.computeCollisions(); C.eval(FS.accumulatedCollisions, [])",
            "tutorial_IK_solve": "tutorial_IK(C, 'target', qHome) from qHome (KOMO construction + solve), "
            "target world (0, .3, .9)",
            "komo_N_slices_order2_collisions": "KOMO(C,1,N,2,True); control order 0 [1e-1], order 2 [1e0]; "
            "accumulatedCollisions eq on all slices; positionDiff(l_gripper, goal) eq [1e1] at [1]; jointState "
            "order 1 eq [1e1] at [1]; goal marker at " + json.dumps(GOAL) + "; construction + solve",
        },
    )
    data["timings"] = res
    write_json("timings.json", data)


SECTIONS = {
    "fk": gen_fk,
    "features": gen_features,
    "tutorial": gen_tutorial,
    "gformat": gen_gformat,
    "komo": gen_komo,
    "timings": gen_timings,
}


def main(argv):
    chosen = argv or list(SECTIONS)
    unknown = [s for s in chosen if s not in SECTIONS]
    if unknown:
        sys.exit(f"unknown section(s) {unknown}; choose from {list(SECTIONS)}")
    for s in chosen:
        print(f"-- {s}")
        SECTIONS[s]()


if __name__ == "__main__":
    main(sys.argv[1:])
