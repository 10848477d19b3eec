"""KOMO mode switches (`addModeSwitch`, `addRigidSwitch`, `ry.SY`) against the numbers
recorded from robotic 0.4.2 (tests/reference/switches.json, made by
tests/reference/generate_switches.py: pandaSingle with a box on the table).

Covered: the `SY` enum; the decision-vector layout the switches create (dimension,
`getPath_qAll` rows, bounds, feature names and types, the objectives they add); φ and the
Jacobian against robotic's at the same x; a
pick-and-place solved with `ry.NLP_Solver(komo.nlp()).solve()` (feasible, the box at rest
before the pick, one constant offset to the gripper inside the mode, resting on the table
at the target after; end results loosely against robotic's); the Jacobian with switches
by finite differences; rigid switches; picking again; a switch at time 0; the errors.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
import robotic_rs as ry
from conftest import assert_close, load_reference, quat_mul

# Exact structure (dimensions, bounds, FK of unsolved paths) → 1e-9; solved paths: RAI stops
# at stopTolerance 0.01 from its own noisy start, so only ~1e-3 agreement is meaningful.
EXACT = 1e-9
SOLVED = 5e-3

BOX = [-0.25, 0.1, 0.68]
TARGET = [0.25, 0.2, 0.68]


@pytest.fixture(scope="module")
def ref() -> dict[str, Any]:
    return load_reference("switches")


def scene() -> ry.Config:
    C = ry.Config()
    C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
    C.addFrame("box").setPosition(BOX).setShape(ry.ST.ssBox, size=[0.06, 0.06, 0.06, 0.005]).setContact(1)
    C.addFrame("target").setPosition(TARGET).setShape(ry.ST.marker, size=[0.1])
    return C


def index(C: ry.Config, name: str) -> int:
    return C.getFrameNames().index(name)


def conj(q: np.ndarray) -> np.ndarray:
    return np.r_[q[0], -q[1:]]


def rotate(q: np.ndarray, v: np.ndarray) -> np.ndarray:
    return quat_mul(quat_mul(q, np.r_[0.0, v]), conj(q))[1:]


def relative(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Pose of b in frame a, both as [x, y, z, qw, qx, qy, qz] world poses."""
    qa = a[3:] / np.linalg.norm(a[3:])
    qb = b[3:] / np.linalg.norm(b[3:])
    q = quat_mul(conj(qa), qb)
    return np.r_[rotate(conj(qa), b[:3] - a[:3]), q * np.sign(q[0] or 1.0)]


def pick_and_place(slices: int = 4, place: ry.SY = ry.SY.stableOn, collisions: bool = False) -> ry.KOMO:
    komo = ry.KOMO(scene(), 2.0, slices, 2, collisions)
    komo.addControlObjective([], 0, 1e-1)
    komo.addControlObjective([], 2, 1e0)
    komo.addObjective([1.0], ry.FS.positionDiff, ["l_gripper", "box"], ry.OT.eq, [1e1])
    komo.addModeSwitch([1.0, 2.0], ry.SY.stable, ["l_gripper", "box"], True)
    komo.addObjective([2.0], ry.FS.positionDiff, ["box", "target"], ry.OT.eq, [1e1])
    komo.addModeSwitch([2.0, -1.0], place, ["table", "box"], False)
    return komo


def report_objectives(komo: ry.KOMO) -> list[dict[str, Any]]:
    r = komo.report()
    keys = sorted((k for k in r if k.startswith("o")), key=lambda k: int(k[1:]))
    return [{k: v for k, v in r[key].items() if k != "err"} for key in keys]


def test_sy_enum_matches_robotic(ref: dict[str, Any]) -> None:
    assert {k: int(v) for k, v in ry.SY.__members__.items()} == ref["SY"]
    assert str(ry.SY.stable) == "SY.stable" and repr(ry.SY.stableOn) == "<SY.stableOn: 10>"
    assert ry.SY.end.value == 46 and ry.SY(18) is ry.SY.stableZero


def test_layout_matches_robotic(ref: dict[str, Any]) -> None:
    r = ref["layout"]
    komo = ry.KOMO(scene(), 2.0, 4, 2, False)
    dims = [komo.nlp().getDimension()]
    komo.addModeSwitch([1.0, 2.0], ry.SY.stable, ["l_gripper", "box"], True)
    dims.append(komo.nlp().getDimension())
    komo.addModeSwitch([2.0, -1.0], ry.SY.stableOn, ["table", "box"], False)
    dims.append(komo.nlp().getDimension())
    assert dims == r["dims"]
    assert [len(q) for q in komo.getPath_qAll()] == r["qAll_rows"]
    assert komo.getPath().shape == (8, 7)
    assert_close(komo.nlp().getBounds(), r["bounds"], EXACT, "bounds")
    assert komo.getFeatureNames() == r["feature_names"]
    assert [str(t) for t in komo.nlp().getTypes()] == r["types"]
    ours = report_objectives(komo)
    assert ours == r["report"]["objectives"]
    assert list(komo.getPathFrames().shape) == r["pathFrames_shape"]
    # Unsolved: the switches keep the box where it is (stableOn projects it onto the table
    # top, where it already sits).
    assert_close(komo.getPathFrames()[:, index(scene(), "box")], r["box_poses"], EXACT, "box poses")


def test_pick_and_place_solves(ref: dict[str, Any]) -> None:
    komo = pick_and_place(4, ry.SY.stableOn, collisions=True)
    ret = ry.NLP_Solver(komo.nlp()).solve()
    assert ret.feasible, str(ret)
    assert ret.eq <= 1e-3 and ret.ineq <= 1e-3, str(ret)
    C = scene()
    frames = komo.getPathFrames()
    box, grip, target = (frames[:, index(C, n)] for n in ("box", "l_gripper", "target"))
    # Before the pick (slices 0–2) the box has not moved.
    assert_close(box[:3, :3], [BOX] * 3, 1e-12, "box before the pick")
    # The grasp at slice 3: gripper at the box, the box still where it was (no jump).
    assert_close(grip[3, :3], BOX, 2e-3, "gripper at the box")
    assert_close(box[3, :3], BOX, 2e-3, "box at the pick")
    # Inside the mode (slices 3–6) the box keeps one pose relative to the gripper.
    rel = np.array([relative(grip[t], box[t]) for t in range(3, 7)])
    assert_close(rel - rel[0], np.zeros_like(rel), 1e-9, "offset to the gripper")
    assert np.linalg.norm(rel[0, :3]) < 2e-3
    # Placed: on the table top (0.6 + 0.05 + 0.03) at the target, at rest.
    assert abs(box[7, 2] - 0.68) < 1e-12
    assert_close(box[7, :3], target[7, :3], 2e-3, "box at the target")
    # getFrameState(t) is the same slice.
    for t in (2, 4, 7):
        assert_close(komo.getFrameState(t), frames[t], 0.0, f"getFrameState({t})")
    # The path has the original joints; qAll shows the switch coordinates where a mode starts.
    assert komo.getPath().shape == (8, 7)
    assert [len(q) for q in komo.getPath_qAll()] == [7, 7, 7, 14, 7, 7, 7, 10]
    # Loosely as robotic's solution of the same problem.
    r = ref["pick_and_place"][0]
    assert r["ret"]["feasible"]
    assert abs(ret.sos - r["ret"]["sos"]) < 1e-2 * r["ret"]["sos"], (ret.sos, r["ret"]["sos"])
    assert_close(box[:, :3], np.asarray(r["box"])[:, :3], SOLVED, "box path vs robotic")
    assert_close(grip[:, :3], np.asarray(r["l_gripper"])[:, :3], SOLVED, "gripper path vs robotic")


@pytest.mark.parametrize("case", [1, 2])
def test_finer_pick_and_place_as_robotic(ref: dict[str, Any], case: int) -> None:
    """10 slices per phase, placing with stableOn and with stable: feasible, and the box
    path as robotic's."""
    r = ref["pick_and_place"][case]
    komo = pick_and_place(r["slicesPerPhase"], getattr(ry.SY, r["place"].split(".")[1]))
    ret = ry.NLP_Solver(komo.nlp()).solve()
    assert ret.feasible and ret.eq <= 1e-2, str(ret)
    assert len(ret.x) == r["x_dim"]
    assert abs(ret.sos - r["ret"]["sos"]) < 1e-2 * r["ret"]["sos"], (ret.sos, r["ret"]["sos"])
    box = komo.getPathFrames()[:, index(scene(), "box")]
    assert_close(box[:, :3], np.asarray(r["box"])[:, :3], SOLVED, "box path vs robotic")


def test_phi_and_jacobian_match_robotic(ref: dict[str, Any]) -> None:
    """The 4-slice pick-and-place NLP evaluated at robotic's initial x and at a perturbed x
    (non-unit quaternion of the free joint): the same φ and Jacobian, column for column.
    Also the initial x itself (the switch joints' coordinates from the relative poses)."""
    r = ref["evaluation"]
    komo = pick_and_place(4, ry.SY.stableOn)
    assert komo.getFeatureNames() == r["feature_names"]
    assert_close(np.concatenate(komo.getPath_qAll()), r["x0"], EXACT, "initial x")
    nlp = komo.nlp()
    for key, x in (("at_x0", r["x0"]), ("at_x1", r["x1"])):
        phi, J = nlp.evaluateDense(np.asarray(x))
        # FK chains through 10 slices and scales up to 1e1/τ²: 1e-8 absolute.
        assert_close(phi, r[key]["phi"], 1e-8, f"phi {key}")
        assert_close(J, r[key]["J"], 1e-8, f"J {key}")


@pytest.mark.parametrize("mode", ["stable", "stableOn", "stableZero", "stableYPhi", "stableOnX", "stableOnY"])
def test_each_mode_as_robotic(ref: dict[str, Any], mode: str) -> None:
    """Every stable-family mode switching the box onto the table: the joint (dimension,
    qAll rows, bounds), where it puts the box (the `_origin` offsets of stableOn/X/Y, the
    projection onto the joint's coordinates), and φ / Jacobian at the same x."""
    r = ref["modes"][mode]
    C = scene()
    komo = ry.KOMO(C, 2.0, 2, 2, False)
    komo.addModeSwitch([1.0, -1.0], getattr(ry.SY, mode), ["table", "box"], True)
    komo.addObjective([2.0], ry.FS.positionDiff, ["box", "target"], ry.OT.sos, [1e0])
    nlp = komo.nlp()
    assert nlp.getDimension() == r["dim"]
    assert [len(q) for q in komo.getPath_qAll()] == r["qAll_rows"]
    assert_close(nlp.getBounds(), r["bounds"], EXACT, "bounds")
    box = komo.getPathFrames()[:, index(C, "box")]
    assert_close(box[:, :3], np.asarray(r["box"])[:, :3], EXACT, "box positions")
    for t in range(len(box)):
        assert abs(abs(np.dot(box[t, 3:], r["box"][t][3:])) - 1.0) < EXACT, f"box rotation at {t}"
    assert komo.getFeatureNames() == r["feature_names"]
    assert_close(np.concatenate(komo.getPath_qAll()), r["x0"], EXACT, "initial x")
    for key, x in (("at_x0", r["x0"]), ("at_x1", r["x1"])):
        phi, J = nlp.evaluateDense(np.asarray(x))
        assert_close(phi, r[key]["phi"], 1e-8, f"phi {key}")
        assert_close(J, r[key]["J"], 1e-8, f"J {key}")


def test_jacobian_with_switches() -> None:
    komo = pick_and_place(3, ry.SY.stableOn)
    komo.addObjective([], ry.FS.jointLimits, [], ry.OT.ineq)
    komo.addQuaternionNorms()
    komo.addObjective([], ry.FS.quaternion, ["box"], ry.OT.sos, [1.0], [], 1)
    nlp = komo.nlp()
    lo, hi = nlp.getBounds()
    rng = np.random.default_rng(3)
    x = lo + (hi - lo) * (0.05 + 0.9 * rng.random(lo.size))
    assert nlp.checkJacobian(x, 1e-5)
    phi, J = nlp.evaluate(x)
    _, Jd = nlp.evaluateDense(x)
    dense = np.zeros((phi.size, x.size))
    np.add.at(dense, (J[:, 0].astype(int), J[:, 1].astype(int)), J[:, 2])
    assert_close(dense, Jd, 1e-12, "triplets vs dense")
    assert len({(int(a), int(b)) for a, b in J[:, :2]}) == len(J), "one triplet per entry"


def test_rigid_switch(ref: dict[str, Any]) -> None:
    r = ref["rigid"]
    komo = ry.KOMO(scene(), 2.0, 4, 2, False)
    komo.addRigidSwitch(1.0, ["l_gripper", "box"])
    assert komo.nlp().getDimension() == r["dim"]
    assert report_objectives(komo) == r["report"]["objectives"]
    frames = komo.getPathFrames()
    C = scene()
    assert_close(frames[:, index(C, "box")], r["box"], EXACT, "box")
    assert_close(frames[:, index(C, "l_gripper")], r["l_gripper"], EXACT, "gripper")


def test_repick_and_time_zero(ref: dict[str, Any]) -> None:
    r = ref["repick"]
    komo = ry.KOMO(scene(), 3.0, 2, 2, False)
    komo.addModeSwitch([1.0, 2.0], ry.SY.stable, ["l_gripper", "box"], True)
    komo.addModeSwitch([2.0, 3.0], ry.SY.stable, ["table", "box"], False)
    komo.addModeSwitch([3.0, -1.0], ry.SY.stable, ["l_gripper", "box"], True)
    assert komo.nlp().getDimension() == r["dim"]
    assert [len(q) for q in komo.getPath_qAll()] == r["qAll_rows"]
    assert report_objectives(komo) == r["report"]["objectives"]
    z = ref["time_zero"]
    komo = ry.KOMO(scene(), 1.0, 4, 2, False)
    komo.addModeSwitch([0.0, -1.0], ry.SY.stable, ["l_gripper", "box"], True)
    assert komo.nlp().getDimension() == z["dim"]
    assert [len(q) for q in komo.getPath_qAll()] == z["qAll_rows"]
    assert_close(komo.nlp().getBounds()[:, :7], z["bounds_first7"], EXACT, "prefix-owned bounds")
    assert report_objectives(komo) == z["report"]["objectives"]


def test_errors(ref: dict[str, Any]) -> None:
    komo = ry.KOMO(scene(), 2.0, 2, 0, False)
    with pytest.raises(RuntimeError, match="k-order|kOrder"):
        komo.addModeSwitch([1.0, 2.0], ry.SY.stable, ["l_gripper", "box"], True)
    assert "k-order" in ref["kOrder0"]["error"]
    komo = ry.KOMO(scene(), 2.0, 2, 2, False)
    # robotic ends the process for these modes; robotic_rs raises.
    with pytest.raises(RuntimeError, match="SY.touch"):
        komo.addModeSwitch([1.0, 2.0], ry.SY.touch, ["l_gripper", "box"], True)
    with pytest.raises(RuntimeError):
        komo.addModeSwitch([1.0, 2.0], ry.SY.stable, ["l_gripper", "nobox"], True)
    with pytest.raises(RuntimeError, match="active joint"):
        komo.addModeSwitch([1.0, 2.0], ry.SY.stable, ["table", "l_panda_joint1"], True)
    with pytest.raises(RuntimeError, match="ssBox"):
        komo.addModeSwitch([1.0, 2.0], ry.SY.stableOn, ["target", "box"], True)
    assert komo.nlp().getDimension() == 4 * 7, "a failed switch changes nothing"
    assert komo.getFeatureNames() == []
