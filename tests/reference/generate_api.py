"""Record the smaller parts of robotic 0.4.2's API (quaternions, parameters, NLP tooling,
output formats, configuration and frame utilities) from the real package.

How to run (from the repository root, in the reference venv; see README.md):

    /opt/rai-venv/bin/python tests/reference/generate_api.py [section ...]

Writes `api.json` next to this script; with section names, re-records only those and keeps
the others. Each section records its inputs next to the outputs, so the tests replay
exactly the recorded calls. Sections:

* `quaternion`: `ry.Quaternion` on fixed inputs: set/normalize/str/asArr, getMatrix,
  getRad, getLog, getRollPitchYaw, getJacobian, setMatrix (incl. the ties of its branch
  choice), setRollPitchYaw (both orders), setEuler, setDiff (incl. opposite directions),
  setRad, setExp, both interpolations, products, inverse, append, multiply(f), sqrNorm.

Deterministic (no random calls are recorded); no window is opened.
"""

import atexit
import os
import shutil
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))

if __name__ == "__main__":
    tempfile.tempdir = tempfile.mkdtemp(prefix="ry_reference_")
    atexit.register(shutil.rmtree, tempfile.tempdir, True)
    os.chdir(tempfile.tempdir)

sys.path.insert(0, HERE)
import json  # noqa: E402

import generate as G  # noqa: E402
import numpy as np  # noqa: E402
import robotic as ry  # noqa: E402

G.SCRIPT = "tests/reference/generate_api.py"
OUT = "api.json"

QUATS = [
    [1, 0, 0, 0],
    [1, 1, 0, 0],
    [0.5, 0.5, 0.5, 0.5],
    [-0.5, 0.5, 0.5, 0.5],
    [0.1, 0.9, 0.3, 0.2],
    [-0.9, -0.1, 0.3, 0.2],
    [0.208265, -0.204328, -0.0267409, -0.956117],
    [0, 1, -1, 0],
    [0, 1, 0, -1],
    [0, 0, 1, -1],
    [0, 1, 1, 1],
    [0.5, 0.5, 0.5, -0.5],
    [0.0001, 0, 0, 1],
    [1e-9, 1, 0, 0],
    [0.3, -0.2, 0.8, -0.1],
]
VECTORS = [[1, 0, 0], [0, 1, 0], [-1, 0, 0], [0, -1, 0], [0.3, -0.4, 1.2], [1, 1, 1], [-2, 0.5, 0.1]]
ANGLES = [[0.1, 0.2, 0.3], [1.2, -0.7, 2.9], [0, 0, 0], [-3.0, 1.5, 0.4], [0.5, 1.5707963267948966, 0.2]]


def Q(v, normalize=True):
    q = ry.Quaternion().set(v)
    return q.normalize() if normalize else q


def quat_out(q):
    return {"str": str(q), "arr": q.asArr()}


def gen_quaternion():
    cases = []
    for v in QUATS:
        raw = ry.Quaternion().set(v)
        q = Q(v)
        cases.append(
            {
                "q": v,
                "raw_str": str(raw),
                "raw_sqrNorm": raw.sqrNorm(),
                "normalized": quat_out(q),
                "wxyz": [q.w, q.x, q.y, q.z],
                "matrix": q.getMatrix(),
                "rad": q.getRad(),
                "log": q.getLog(),
                "rpy": q.getRollPitchYaw(),
                "jacobian": q.getJacobian(),
                "from_matrix": quat_out(ry.Quaternion().setMatrix(q.getMatrix())),
                "neg": quat_out(-q),
                "flipSign": quat_out(Q(v).flipSign()),
                "invert": quat_out(Q(v).invert()),
                "raw_matrix": raw.getMatrix(),
            }
        )
    multiply = []
    for v in QUATS:
        for f in [0.5, 2.0, 1.0, -0.3]:
            for normalize in [True, False]:
                q = Q(v, normalize)
                q.multiply(f)
                multiply.append({"q": v, "normalize": normalize, "f": f, "out": quat_out(q)})
    products = []
    for a in QUATS[:8]:
        for b in QUATS[4:12]:
            for normalize in [True, False]:
                p = Q(a, normalize) * Q(b, normalize)
                ap = Q(a, normalize).append(Q(b, normalize))
                products.append({"a": a, "b": b, "normalize": normalize, "mul": quat_out(p), "append": quat_out(ap)})
    euler = []
    for e in ANGLES:
        euler.append(
            {
                "angles": e,
                "rpy": quat_out(ry.Quaternion().setRollPitchYaw(e)),
                "rpy_reverse": quat_out(ry.Quaternion().setRollPitchYaw(e, True)),
                "zxz": quat_out(ry.Quaternion().setEuler(e)),
                "exp": quat_out(ry.Quaternion().setExp(e)),
                "rad_about": [quat_out(ry.Quaternion().setRad(e[0], a)) for a in VECTORS],
            }
        )
    diffs = []
    for a in VECTORS:
        for b in VECTORS:
            diffs.append({"from": a, "to": b, "out": quat_out(ry.Quaternion().setDiff(a, b))})
    interp = []
    for a in QUATS[1:7]:
        for b in QUATS[6:11]:
            for t in [0.0, 0.25, 0.5, 0.9, 1.0]:
                interp.append(
                    {
                        "from": a,
                        "to": b,
                        "t": t,
                        "embedded": quat_out(ry.Quaternion().setInterpolateEmbedded(t, Q(a), Q(b))),
                        "proper": quat_out(ry.Quaternion().setInterpolateProper(t, Q(a), Q(b))),
                    }
                )
    special = {
        "setZero": quat_out(ry.Quaternion().setZero()),
        "setRad_zero_angle": quat_out(ry.Quaternion().setRad(0.0, [1, 0, 0])),
        "setRad_zero_axis": quat_out(ry.Quaternion().setRad(1.0, [0, 0, 0])),
        "setExp_zero": quat_out(ry.Quaternion().setExp([0, 0, 0])),
        "setMatrix_2I": quat_out(ry.Quaternion().setMatrix(2 * np.eye(3))),
        "setMatrix_zero": quat_out(ry.Quaternion().setMatrix(np.zeros((3, 3)))),
        "neg_identity_product": quat_out(Q([-1, 0, 0, 0], False) * Q([0, 1, 0, 0], False)),
        "set_wrong_length": G.try_call(lambda: ry.Quaternion().set([1, 2, 3])),
        "setMatrix_wrong_size": G.try_call(lambda: ry.Quaternion().setMatrix([1, 2, 3])),
    }
    return {
        "description": "ry.Quaternion on fixed inputs (inputs recorded next to outputs)",
        "cases": cases,
        "multiply": multiply,
        "products": products,
        "euler": euler,
        "diffs": diffs,
        "interpolation": interp,
        "special": special,
    }


SECTIONS = {"quaternion": gen_quaternion}


def main(argv):
    path = os.path.join(HERE, OUT)
    data = {}
    if argv and os.path.exists(path):
        with open(path) as f:
            data = json.load(f)
    data.update(G.header("smaller parts of robotic's API, by section", "see generate_api.py"))
    for name, fn in SECTIONS.items():
        if not argv or name in argv:
            data[name] = fn()
    G.write_json(OUT, data)


if __name__ == "__main__":
    main(sys.argv[1:])
