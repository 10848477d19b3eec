"""Record KOMO mode switches (addModeSwitch, addRigidSwitch) from the real `robotic` 0.4.2.

How to run (from the repository root, in the reference venv; see README.md):

    /opt/rai-venv/bin/python tests/reference/generate_switches.py

Writes `switches.json` next to this script. The scene is `scenarios/pandaSingle.g` plus a
root frame `box` (ssBox [.06, .06, .06, .005] at [-.25, .1, .68], on the table top; contact 1)
and a marker `target` at [.25, .2, .68]. Sections:

* `layout`: KOMO(C, 2, 4, 2, False) before and after `addModeSwitch([1, 2], SY.stable,
  ['l_gripper', 'box'], True)` and `addModeSwitch([2, -1], SY.stableOn, ['table', 'box'],
  False)`: NLP dimension, getPath_qAll row lengths, bounds, feature names, report.
* `pick_and_place`: the same switches with control costs (order 0 [1e-1], order 2 [1e0]),
  positionDiff(l_gripper, box) eq [1e1] at [1] and positionDiff(box, target) eq [1e1] at
  [2], solved by NLP_Solver(komo.nlp()).solve() after rnd_seed(0), for (slicesPerPhase,
  placing mode) = (4, stableOn), (10, stableOn), (10, stable): SolverReturn, the path and
  the box / l_gripper world poses per slice.
* `evaluation`: phi and the dense Jacobian (from the sparse triplets) of the 4-slice
  pick-and-place NLP at its initial x (getPath_qAll concatenated) and at x + 0.05·sin(1 … n).
* `modes`: every stable-family mode (stable, stableOn, stableZero, stableYPhi, stableOnX,
  stableOnY) once, the box switched onto the table at [1, -1] on KOMO(C, 2, 2, 2) with a
  positionDiff(box, target) sos at [2]: dimension, qAll rows, bounds, box poses, phi and
  the dense Jacobian at the initial x and at x + 0.05·sin(1 … n).
* `rigid`: addRigidSwitch(1., ['l_gripper', 'box']) on KOMO(C, 2, 4, 2): dimension,
  report, box and gripper poses per slice.
* `repick`: KOMO(C, 3, 2, 2) with stable gripper [1, 2], stable table [2, 3] (False),
  stable gripper [3, -1] (True): report, qAll rows. `repick_from_stableOn`: the same with
  stableOn on the table (RAI raises).
* `time_zero`: KOMO(C, 1, 4, 2) with addModeSwitch([0, -1], SY.stable, ...): dimension,
  qAll rows, bounds of the first 7 columns.
* `kOrder0`: the error of addModeSwitch on KOMO(C, 2, 2, 0).

Not called: any other SY mode (e.g. SY.touch) — RAI's addModeSwitch then ends the process
("not implemented yet - HARD EXIT(2)"). Deterministic except solve times; no window is
opened; the model files are only read. The JSON helpers are generate.py's.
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

G.SCRIPT = "tests/reference/generate_switches.py"

BOX = {"position": [-0.25, 0.1, 0.68], "size": [0.06, 0.06, 0.06, 0.005]}
TARGET = [0.25, 0.2, 0.68]


def scene():
    C = ry.Config()
    C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
    C.addFrame("box").setPosition(BOX["position"]).setShape(ry.ST.ssBox, size=BOX["size"]).setContact(1)
    C.addFrame("target").setPosition(TARGET).setShape(ry.ST.marker, size=[0.1])
    return C


def report(komo):
    r = komo.report()
    return {"objectives": [r[k] for k in sorted((k for k in r if k.startswith("o")), key=lambda k: int(k[1:]))], "totals": r.get("totals")}


def dense_jacobian(J, m, n):
    """The (nnz × 3) triplets as a dense m × n matrix, duplicates summed (RAI's triplets
    repeat entries; with no non-zeros it returns shape (0,))."""
    dense = np.zeros((m, n))
    J = np.asarray(J).reshape(-1, 3)
    np.add.at(dense, (J[:, 0].astype(int), J[:, 1].astype(int)), J[:, 2])
    return dense


def qall_rows(komo):
    return [len(q) for q in komo.getPath_qAll()]


def poses(komo, C, frame):
    i = C.getFrameNames().index(frame)
    return komo.getPathFrames()[:, i, :]


def gen_layout():
    C = scene()
    komo = ry.KOMO(C, 2.0, 4, 2, False)
    dims = [komo.nlp().getDimension()]
    komo.addModeSwitch([1.0, 2.0], ry.SY.stable, ["l_gripper", "box"], True)
    dims.append(komo.nlp().getDimension())
    komo.addModeSwitch([2.0, -1.0], ry.SY.stableOn, ["table", "box"], False)
    dims.append(komo.nlp().getDimension())
    nlp = komo.nlp()
    return {
        "dims": dims,
        "qAll_rows": qall_rows(komo),
        "bounds": nlp.getBounds(),
        "feature_names": komo.getFeatureNames(),
        "types": [str(t) for t in nlp.getTypes()],
        "report": report(komo),
        "box_poses": poses(komo, C, "box"),
        "pathFrames_shape": list(komo.getPathFrames().shape),
    }


def pick_and_place_komo(slices, place):
    C = scene()
    komo = ry.KOMO(C, 2.0, slices, 2, False)
    komo.addControlObjective([], 0, 1e-1)
    komo.addControlObjective([], 2, 1e0)
    komo.addObjective([1.0], ry.FS.positionDiff, ["l_gripper", "box"], ry.OT.eq, [1e1])
    komo.addModeSwitch([1.0, 2.0], ry.SY.stable, ["l_gripper", "box"], True)
    komo.addObjective([2.0], ry.FS.positionDiff, ["box", "target"], ry.OT.eq, [1e1])
    komo.addModeSwitch([2.0, -1.0], place, ["table", "box"], False)
    return C, komo


def gen_evaluation():
    """phi and the dense Jacobian of the 4-slice pick-and-place NLP at its initial x and at
    x + 0.05·sin(1 … n) (the switch joints' coordinates move with it)."""
    _, komo = pick_and_place_komo(4, ry.SY.stableOn)
    nlp = komo.nlp()
    x0 = np.concatenate(komo.getPath_qAll())
    x1 = x0 + 0.05 * np.sin(np.arange(1, x0.size + 1))
    out = {"x0": x0, "x1": x1, "feature_names": komo.getFeatureNames()}
    for key, x in (("at_x0", x0), ("at_x1", x1)):
        phi, J = nlp.evaluate(x)
        dense = dense_jacobian(J, phi.size, x.size)
        out[key] = {"phi": phi, "J": dense}
    return out


def gen_modes():
    """Each stable-family mode once: KOMO(C, 2, 2, 2) with addModeSwitch([1, -1], mode,
    [table, box], True) and positionDiff(box, target) sos at [2]: dimension, qAll rows,
    bounds, box poses, and phi / dense J at the initial x and at x + 0.05·sin(1 … n)."""
    out = {}
    for mode in (ry.SY.stable, ry.SY.stableOn, ry.SY.stableZero, ry.SY.stableYPhi, ry.SY.stableOnX, ry.SY.stableOnY):
        C = scene()
        komo = ry.KOMO(C, 2.0, 2, 2, False)
        komo.addModeSwitch([1.0, -1.0], mode, ["table", "box"], True)
        komo.addObjective([2.0], ry.FS.positionDiff, ["box", "target"], ry.OT.sos, [1e0])
        nlp = komo.nlp()
        x0 = np.concatenate(komo.getPath_qAll())
        x1 = x0 + 0.05 * np.sin(np.arange(1, x0.size + 1))
        entry = {
            "dim": nlp.getDimension(),
            "qAll_rows": qall_rows(komo),
            "bounds": nlp.getBounds(),
            "box": poses(komo, C, "box"),
            "feature_names": komo.getFeatureNames(),
            "x0": x0,
            "x1": x1,
        }
        for key, x in (("at_x0", x0), ("at_x1", x1)):
            phi, J = nlp.evaluate(x)
            dense = dense_jacobian(J, phi.size, x.size)
            entry[key] = {"phi": phi, "J": dense}
        out[mode.name] = entry
    return out


def pick_and_place(slices, place):
    C, komo = pick_and_place_komo(slices, place)
    ry.rnd_seed(0)
    ret = ry.NLP_Solver(komo.nlp()).solve()
    d = ret.dict()
    d.pop("time", None)
    return {
        "slicesPerPhase": slices,
        "place": str(place),
        "ret": d,
        "x_dim": len(ret.x),
        "path": komo.getPath(),
        "qAll_rows": qall_rows(komo),
        "box": poses(komo, C, "box"),
        "l_gripper": poses(komo, C, "l_gripper"),
        "report": report(komo),
    }


def gen_rigid():
    C = scene()
    komo = ry.KOMO(C, 2.0, 4, 2, False)
    komo.addRigidSwitch(1.0, ["l_gripper", "box"])
    return {
        "dim": komo.nlp().getDimension(),
        "report": report(komo),
        "box": poses(komo, C, "box"),
        "l_gripper": poses(komo, C, "l_gripper"),
    }


def repick(middle):
    C = scene()
    komo = ry.KOMO(C, 3.0, 2, 2, False)
    komo.addModeSwitch([1.0, 2.0], ry.SY.stable, ["l_gripper", "box"], True)
    komo.addModeSwitch([2.0, 3.0], middle, ["table", "box"], False)
    komo.addModeSwitch([3.0, -1.0], ry.SY.stable, ["l_gripper", "box"], True)
    return {"dim": komo.nlp().getDimension(), "qAll_rows": qall_rows(komo), "report": report(komo)}


def gen_time_zero():
    C = scene()
    komo = ry.KOMO(C, 1.0, 4, 2, False)
    komo.addModeSwitch([0.0, -1.0], ry.SY.stable, ["l_gripper", "box"], True)
    return {
        "dim": komo.nlp().getDimension(),
        "qAll_rows": qall_rows(komo),
        "bounds_first7": komo.nlp().getBounds()[:, :7],
        "report": report(komo),
    }


def gen_korder0():
    def call():
        komo = ry.KOMO(scene(), 2.0, 2, 0, False)
        komo.addModeSwitch([1.0, 2.0], ry.SY.stable, ["l_gripper", "box"], True)

    return G.try_call(call)


def main():
    data = G.header(
        "KOMO mode switches on pandaSingle with a box on the table (addModeSwitch, addRigidSwitch).",
        {
            "scene": "C.addFile(raiPath('scenarios/pandaSingle.g')); C.addFrame('box').setPosition("
            f"{BOX['position']}).setShape(ST.ssBox, size={BOX['size']}).setContact(1); "
            f"C.addFrame('target').setPosition({TARGET}).setShape(ST.marker, size=[.1])",
            "sections": "see the docstring of generate_switches.py",
            "seed": "ry.rnd_seed(0) before every solve",
            "not_called": "addModeSwitch with SY modes other than the stable family ends the process in RAI",
        },
    )
    data["SY"] = {name: int(v) for name, v in ry.SY.__members__.items()}
    data["layout"] = gen_layout()
    data["pick_and_place"] = [
        pick_and_place(4, ry.SY.stableOn),
        pick_and_place(10, ry.SY.stableOn),
        pick_and_place(10, ry.SY.stable),
    ]
    data["evaluation"] = gen_evaluation()
    data["modes"] = gen_modes()
    data["rigid"] = gen_rigid()
    data["repick"] = repick(ry.SY.stable)
    data["repick_from_stableOn"] = G.try_call(lambda: repick(ry.SY.stableOn))
    data["time_zero"] = gen_time_zero()
    data["kOrder0"] = gen_korder0()
    G.write_json("switches.json", data)


if __name__ == "__main__":
    main()
