"""Record the forward kinematics of robotic 0.4.2's own UR10, PR2, G1 and Panda (URDF
conversion) models, to check the models robotic-rs converts from the same robots.

How to run (from the repository root, with the reference venv):

    /opt/rai-venv/bin/python tests/reference/generate_robot_models.py

Writes `robot_models.json` next to this script. For each model file of robotic's
`rai-robotModels` (read in place, never copied) it records: the frame names, the joint
frames (`C.getJoints()`: name, type, `getJointState()`, the declared limits), and at the
home joint state and at 4 random ones, the world pose `[x, y, z, qw, qx, qy, qz]` of
every frame (`getFrameState()`, quaternion sign as robotic chooses it). Random states are drawn per joint frame
from `numpy.random.default_rng(seed)` (seed 0, 1, ...), uniform inside the joint's limits
where both are finite and at most 2π apart, else uniform in [-π, π] (hinges) or [-1, 1]
(translations); they are applied per joint frame, `f.setJointState(v)`, so that a model
with another joint order can apply the same values by name. Models robotic cannot load
are recorded as {"error": message}.
"""

import atexit
import json
import math
import os
import shutil
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))

# RAI writes z.log.global into the working directory: keep it out of the repository.
tempfile.tempdir = tempfile.mkdtemp(prefix="ry_reference_")
atexit.register(shutil.rmtree, tempfile.tempdir, True)
os.chdir(tempfile.tempdir)

import robotic as ry  # noqa: E402

MODELS = ["ur10/ur10.g", "pr2/pr2.g", "g1/g1.yml", "panda/panda_arm_hand_conv.yml", "robotiq/robotiq.g"]
N_RANDOM = 4


def floats(a):
    return [float(x) for x in np.asarray(a, dtype=float).ravel()]


def joint_table(C):
    """Each joint frame with its dofs' values and the limits it declares (`limits:` holds
    the dim lower bounds, then the dim upper bounds)."""
    table = []
    for f in C.getJoints():
        q = floats(f.getJointState())
        declared = f.getAttributes().get("limits")
        limits = floats(declared) if declared is not None else []
        lo, hi = (limits[: len(q)], limits[len(q) : 2 * len(q)]) if len(limits) >= 2 * len(q) else ([], [])
        table.append(
            {"name": f.name, "type": str(f.getJointType()).split(".")[-1], "q": q, "lo": lo, "hi": hi}
        )
    return table


def sample(table, rng):
    out = {}
    for j in table:
        values = []
        for k in range(len(j["q"])):
            lo, hi = (j["lo"][k], j["hi"][k]) if k < len(j["lo"]) else (math.nan, math.nan)
            if math.isfinite(lo) and math.isfinite(hi) and lo < hi <= lo + 2 * math.pi:
                values.append(float(rng.uniform(lo, hi)))
            elif j["type"].startswith("trans") and not (j["type"] == "transXYPhi" and k == 2):
                values.append(float(rng.uniform(-1, 1)))
            else:
                values.append(float(rng.uniform(-math.pi, math.pi)))
        out[j["name"]] = values
    return out


def poses(C):
    # getFrameState() computes every frame's pose first (a single frame's getPosition() may
    # return a pose not yet updated after loading).
    X = np.asarray(C.getFrameState(), dtype=float)
    return {name: floats(x) for name, x in zip(C.getFrameNames(), X, strict=True)}


def record(rel):
    C = ry.Config()
    try:
        C.addFile(ry.raiPath(rel))
    except Exception as e:  # recorded: robotic itself fails on some of its files
        return {"error": str(e).splitlines()[0]}
    table = joint_table(C)
    samples = [{"q": {j["name"]: j["q"] for j in table}, "poses": poses(C)}]
    for seed in range(N_RANDOM):
        q = sample(table, np.random.default_rng(seed))
        for name, values in q.items():
            C.getFrame(name).setJointState(values)
        samples.append({"q": {n: floats(C.getFrame(n).getJointState()) for n in q}, "poses": poses(C)})
    return {
        "frame_names": C.getFrameNames(),
        "joint_names": C.getJointNames(),
        "joint_dimension": int(C.getJointDimension()),
        "joints": table,
        "samples": samples,
    }


def main():
    out = {
        "protocol": __doc__.strip().splitlines()[0]
        + f" robotic {ry.__version__ if hasattr(ry, '__version__') else '0.4.2'}; {N_RANDOM} random states, seeds 0..{N_RANDOM - 1}.",
        "models": {rel: record(rel) for rel in MODELS},
    }
    path = os.path.join(HERE, "robot_models.json")
    with open(path, "w", encoding="utf-8") as fh:
        json.dump(out, fh, indent=None, separators=(",", ":"))
        fh.write("\n")
    for rel, r in out["models"].items():
        print(rel, r.get("error") or f"{len(r['frame_names'])} frames, {r['joint_dimension']} dofs")
    return 0


if __name__ == "__main__":
    sys.exit(main())
