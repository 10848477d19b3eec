"""Record KOMO_ManipulationHelper problems from the real `robotic` 0.4.2.

How to run (from the repository root, in the reference venv; see README.md):

    /opt/rai-venv/bin/python tests/reference/generate_manipulation.py

Writes `manipulation.json` next to this script:

* `signatures`: every public method of `ry.KOMO_ManipulationHelper` with its parameter
  names and defaults (`inspect.signature`).
* `problems`: the helper problems of the komo_3_manipulation tutorial and the two
  endless-box demos, each built on a fresh configuration and evaluated — not solved (a
  solve starts from seeded noise that an independent implementation cannot reproduce):
  the NLP dimension, the feature names, the report without errors (names, orders,
  types, scales, targets, times, slices per objective), and phi at two decision vectors
  `x_a` (the start state: every slice at C's joints, frame dofs at their start value)
  and `x_b = x_a + 0.05·sin(1 … n)`; `unused` lists entries of x that RAI optimizes but
  that nothing depends on (see push_waypoints), which robotic_rs's x does not have.

Scenes: `komo3` is pandaSingle + root `box` (ssBox [.06, .06, .06, .005] at [-.25, .1,
1]) + `capsule` ([.2, .02] at [.25, .1, 1]); `endless` is pandaSingle + `box` below the
table (ssBox [.15, .06, .06, .005] at relative [0, .245, .095], rigid joint) without
`panda_collCameraWrist`. Biases in joint space are fixed vectors (the tutorial draws
them at random). Frame-dof coordinates: a stable free frame starts at the identity
relative to its origin frame ([0,0,0, 1,0,0,0]), a hinge or planar joint at 0.

The problems themselves are defined in manipulation_problems.py, which the tests import
too. robotic 0.4.2's `KOMO.initWithWaypoints` ends the process (a segmentation fault in its
argument conversion), and its helper calls it in `setup_point_to_point_motion`: here it is
replaced by the interpolation RAI's C++ performs for one waypoint (q0 + ½(1 − cos πs)(q1 −
q0) over the slices, through `initWithPath`), which is also what robotic_rs's helper does.

Deterministic; no window is opened; the model files are only read. The JSON helpers are
generate.py's.
"""

import atexit
import inspect
import os
import shutil
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))

# RAI writes z.log.global into the working directory on import: keep it out of the repository.
if __name__ == "__main__":
    tempfile.tempdir = tempfile.mkdtemp(prefix="ry_reference_")
    atexit.register(shutil.rmtree, tempfile.tempdir, True)
    os.chdir(tempfile.tempdir)

sys.path.insert(0, HERE)
import generate as G  # noqa: E402
import numpy as np  # noqa: E402
import robotic as ry  # noqa: E402

G.SCRIPT = "tests/reference/generate_manipulation.py"

import manipulation_problems as P  # noqa: E402

P.patch_init_with_waypoints(ry)
PROBLEMS, UNUSED = P.problems()


def report_specs(komo):
    r = komo.report()
    objs = [r[k] for k in sorted((k for k in r if k.startswith("o")), key=lambda k: int(k[1:]))]
    return [{k: v for k, v in o.items() if k != "err"} for o in objs]


def gen_problem(name, scene, layout, build):
    C = scene(ry)
    M = build(ry, C)
    nlp = M.komo.nlp()
    n = nlp.getDimension()
    xa = P.x_start(C, M, layout)
    assert xa.size == n, (name, xa.size, n)
    xb = xa + 0.05 * np.sin(np.arange(1, n + 1))
    out = {
        "name": name,
        "dimension": n,
        "feature_names": M.komo.getFeatureNames(),
        "objectives": report_specs(M.komo),
        "x_a": xa,
        "x_b": xb,
        "unused": UNUSED.get(name, []),
    }
    for key, x in (("phi_a", xa), ("phi_b", xb)):
        phi, _ = nlp.evaluate(x)
        out[key] = phi
    return out


def gen_signatures():
    H = ry.KOMO_ManipulationHelper
    out = {}
    for name, fn in inspect.getmembers(H, inspect.isfunction):
        if name.startswith("_") and name != "__init__":
            continue
        params = []
        for p in list(inspect.signature(fn).parameters.values())[1:]:
            d = None if p.default is inspect.Parameter.empty else repr(p.default)
            params.append({"name": p.name, "default": d})
        out[name] = params
    out["feasible"] = "property"
    return out


def main():
    data = G.header(
        "KOMO_ManipulationHelper: method signatures and the tutorial's helper problems evaluated at fixed decision vectors.",
        {
            "scenes": "see the docstring of generate_manipulation.py (komo3, endless)",
            "x": "x_a: the start state (C's joints in every slice; stable free frame dofs [0,0,0,1,0,0,0], hinge/planar 0; "
            "motions: the cosine interpolation to q1 = q + Q1_OFFSET); x_b = x_a + 0.05*sin(1..n)",
            "Q1_OFFSET": P.Q1_OFFSET,
            "BIAS_OFFSET": P.BIAS_OFFSET,
            "problems": "tests/reference/manipulation_problems.py (shared with the tests)",
            "initWithWaypoints": "replaced (robotic 0.4.2 segfaults there); see the docstring",
        },
    )
    data["signatures"] = gen_signatures()
    data["problems"] = [gen_problem(*p) for p in PROBLEMS]
    G.write_json("manipulation.json", data)


if __name__ == "__main__":
    main()
