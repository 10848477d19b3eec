"""Record behaviour.md §F2.3's two-pandas collision example from the real `robotic` 0.4.2.

How to run (from the repository root, in the reference venv; see README.md):

    /opt/rai-venv/bin/python tests/reference/generate_two_pandas.py

Writes `two_pandas.json` next to this script. The scene is built as behaviour.md §F2.3
describes it: `panda/panda.g` twice, the second with `addFile(file, 'r_')`, the second
base moved to y = 0.5 with `setPosition`, then `setJointState([1, -.8, -1, -.8],
['panda_joint1', 'panda_joint2', 'r_panda_joint1', 'r_panda_joint2'])` (all other joints at
their home values). Deterministic; no window is opened; the model files are only read.
The JSON helpers (`clean`, `render`, `header`, `eval_case`) are generate.py's.
"""

import atexit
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

G.SCRIPT = "tests/reference/generate_two_pandas.py"

JOINTS = ["panda_joint1", "panda_joint2", "r_panda_joint1", "r_panda_joint2"]
Q_SET = [1.0, -0.8, -1.0, -0.8]
PAIRS = [
    ["palm", "r_palm"],
    ["panda_coll7", "r_panda_coll7"],
    ["panda_coll6", "r_panda_coll6"],
    ["panda_coll7", "panda_coll7"],
    ["gripper", "r_gripper"],
]


def two_pandas():
    C = ry.Config()
    C.addFile(ry.raiPath("panda/panda.g"))
    C.addFile(ry.raiPath("panda/panda.g"), "r_")
    C.getFrame("r_panda_base").setPosition([0, 0.5, 0])
    return C


def collision_calls(C):
    """computeCollisions, then the queries in this order (features.json's protocol)."""
    C.computeCollisions()
    out = {
        "accumulatedCollisions_after_computeCollisions": G.eval_case(C, ry.FS.accumulatedCollisions, []),
        "getCollisions": [list(c) for c in C.getCollisions()],
        "coll_totalViolation": C.coll_totalViolation(),
        "coll_totalViolation_return_maximal": C.coll_totalViolation(True),
    }
    out["negDistance_of_reported_pairs"] = [
        {"frames": list(c[:2]), "negDistance": G.eval_case(C, ry.FS.negDistance, list(c[:2]))} for c in C.getCollisions()
    ]
    return out


def main():
    C = two_pandas()
    home = {"q": np.asarray(C.getJointState())}
    # A capsule with itself: 0.14 = 2r at home, but RAI's answer for this degenerate query
    # changes with the pose (0.2172 at the state below on a fresh config, 0.2055 after the
    # calls below): recorded for information.
    home["negDistance"] = [{"frames": p, **G.eval_case(C, ry.FS.negDistance, p)} for p in PAIRS]
    home.update(collision_calls(C))
    C.setJointState(Q_SET, JOINTS)
    state = {"q": np.asarray(C.getJointState())}
    state["negDistance"] = [{"frames": p, **G.eval_case(C, ry.FS.negDistance, p)} for p in PAIRS]
    state.update(collision_calls(C))
    data = G.header(
        "behaviour.md §F2.3: two pandas, negDistance of hand pairs and the collision queries.",
        {
            "config": "C.addFile(raiPath('panda/panda.g')); C.addFile(raiPath('panda/panda.g'), 'r_'); "
            "C.getFrame('r_panda_base').setPosition([0, .5, 0])",
            "home": "both arms at the home q: eval(FS.negDistance, pair) for each pair, then computeCollisions() "
            "and the queries",
            "state": f"C.setJointState({Q_SET}, {JOINTS}); C.eval(FS.negDistance, pair) for each pair; "
            "then computeCollisions(); eval(accumulatedCollisions); getCollisions(); coll_totalViolation(); "
            "coll_totalViolation(True); negDistance of every reported pair",
        },
    )
    data["frame_names"] = C.getFrameNames()
    data["joint_names"] = C.getJointNames()
    data["getCollidablePairs"] = C.getCollidablePairs()
    data["home"] = home
    data["state"] = state
    G.write_json("two_pandas.json", data)


if __name__ == "__main__":
    main()
