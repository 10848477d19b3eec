"""Pickling of `Config`, `KOMO`, `SolverReturn` and `BSpline` (crates/ry_python/src/pickle.rs).

Covered: a configuration comes back bit for bit (frame names, world poses, joint vector,
joint defaults, limits, features with their Jacobians, collisions, meshes set from arrays,
reparented frames, inactive joints, names that need quoting); a KOMO comes back as the
same problem (φ and J at the same x, the same solve from the same seed, the same path after
a solve and the same next solve), including mode switches, matrix scales, targets and
moved root objects; a KOMO crosses a real process boundary (a spawned worker solves it and
returns the SolverReturn); splines and solver results keep every field; states that do not
fit raise RyError.
"""

from __future__ import annotations

import multiprocessing
import pickle
from typing import Any

import numpy as np
import pytest
import robotic_rs as ry


def scene() -> ry.Config:
    C = ry.Config()
    C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
    C.addFrame("box", "table", "shape: ssBox, size: [.06 .06 .06 .005], pose: [-.2 .1 .08], contact: 1")
    C.addFrame("target").setPosition([0.25, 0.2, 0.68]).setShape(ry.ST.marker, size=[0.1])
    return C


def roundtrip(obj: Any) -> Any:
    return pickle.loads(pickle.dumps(obj))


def assert_same_config(A: ry.Config, B: ry.Config) -> None:
    assert type(B) is type(A)
    assert B.getFrameNames() == A.getFrameNames()
    assert B.getJointNames() == A.getJointNames()
    np.testing.assert_array_equal(B.getJointState(), A.getJointState())
    np.testing.assert_array_equal(B.getFrameState(), A.getFrameState())
    np.testing.assert_array_equal(B.getJointLimits(), A.getJointLimits())
    assert B.write() == A.write()
    assert [f.getParent().name if f.getParent() else None for f in B.getFrames()] == [
        f.getParent().name if f.getParent() else None for f in A.getFrames()
    ]


def test_config_roundtrip_is_exact() -> None:
    C = scene()
    rng = np.random.default_rng(3)
    q = C.getJointState() + rng.uniform(-0.3, 0.3, C.getJointDimension())
    C.setJointState(q)
    # a pose set directly, with a quaternion whose normalization would move its last bits
    C.getFrame("target").setQuaternion([0.3, 0.1, -0.7, 0.2])
    C.attach("l_gripper", "box")
    D = roundtrip(C)
    assert_same_config(C, D)
    # features and their Jacobians at the same state
    for fs, frames in [
        (ry.FS.position, ["l_gripper"]),
        (ry.FS.positionDiff, ["l_gripper", "target"]),
        (ry.FS.quaternion, ["box"]),
        (ry.FS.jointState, []),
    ]:
        y1, J1 = C.eval(fs, frames)
        y2, J2 = D.eval(fs, frames)
        np.testing.assert_array_equal(y2, y1)
        np.testing.assert_array_equal(J2, J1)
    assert D.getCollisions(0.1) == C.getCollisions(0.1)
    # the copy is independent of the original
    D.setJointState(np.zeros(D.getJointDimension()))
    np.testing.assert_array_equal(C.getJointState(), q)


def test_config_keeps_meshes_inactive_joints_and_odd_names() -> None:
    C = ry.Config()
    C.addFile(ry.raiPath("panda/panda.g"))
    C.selectJoints(["panda_joint1", "panda_joint3"], notThose=True)
    pts = np.random.default_rng(1).normal(size=(50, 3))
    C.addFrame("cloud of points").setPointCloud(pts)
    V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1.0]]) * 0.1
    T = np.array([[0, 1, 2], [0, 1, 3], [0, 2, 3], [1, 2, 3]])
    C.addFrame('mesh "quoted"/1', "gripper").setMesh(V, T).setRelativePosition([0, 0, 0.2]).setContact(1)
    D = roundtrip(C)
    assert_same_config(C, D)
    np.testing.assert_array_equal(D.getFrame("cloud of points").getMeshPoints(), pts)
    m = D.getFrame('mesh "quoted"/1')
    np.testing.assert_array_equal(m.getMeshPoints(), V)
    np.testing.assert_array_equal(m.getMeshTriangles(), T)
    assert D.getJointDimension() == C.getJointDimension() == 6


def test_config_keeps_joint_defaults() -> None:
    """The joints' defaults (targets of order-0 control costs) are not the current state,
    which the .g text holds as `q`."""
    C = scene()
    C.setJointState(C.getJointState() + 0.25)
    D = roundtrip(C)
    for X in (C, D):
        komo = ry.KOMO(X, 1, 1, 0, False)
        komo.addControlObjective([], 0, 1.0)
        phi, _ = komo.nlp().evaluate(X.getJointState())
        X.__dict__["phi"] = phi
    np.testing.assert_array_equal(D.__dict__["phi"], C.__dict__["phi"])
    np.testing.assert_allclose(C.__dict__["phi"], 0.25, rtol=0, atol=1e-12)


def pick_and_place() -> ry.KOMO:
    komo = ry.KOMO(scene(), 2.0, 2, 2, False)
    komo.addControlObjective([], 0, 1e-1)
    komo.addControlObjective([], 2, 1e0)
    komo.addObjective([1.0], ry.FS.positionDiff, ["l_gripper", "box"], ry.OT.eq, [1e1])
    komo.addObjective([1.0], ry.FS.scalarProductZZ, ["l_gripper", "box"], ry.OT.ineq, [-1.0], [0.9])
    komo.addModeSwitch([1.0, 2.0], ry.SY.stable, ["l_gripper", "box"], True)
    komo.addObjective([2.0], ry.FS.positionDiff, ["box", "target"], ry.OT.eq, np.eye(3)[:2] * 10)
    komo.addModeSwitch([2.0, -1.0], ry.SY.stableOn, ["table", "box"], False)
    komo.addObjective([2.0], ry.FS.qItself, [], ry.OT.sos, [0.1], order=1)
    komo.addQuaternionNorms()
    return komo


def assert_same_solve(a: ry.SolverReturn, b: ry.SolverReturn) -> None:
    np.testing.assert_array_equal(b.x, a.x)
    np.testing.assert_array_equal(b.dual, a.dual)
    assert (b.f, b.sos, b.eq, b.ineq, b.feasible, b.done, b.evals) == (a.f, a.sos, a.eq, a.ineq, a.feasible, a.done, a.evals)


def test_komo_rebuilds_the_same_problem() -> None:
    komo = pick_and_place()
    k2 = roundtrip(komo)
    assert type(k2) is type(komo)
    assert k2.getT() == komo.getT()
    assert k2.getFeatureNames() == komo.getFeatureNames()
    assert k2.info_objectiveNames() == komo.info_objectiveNames()
    np.testing.assert_array_equal(k2.nlp().getBounds(), komo.nlp().getBounds())
    x = np.concatenate(komo.getPath_qAll()) + 0.01
    for k in (komo, k2):
        k.__dict__["ev"] = k.nlp().evaluate(x)
    np.testing.assert_array_equal(k2.__dict__["ev"][0], komo.__dict__["ev"][0])
    np.testing.assert_array_equal(k2.__dict__["ev"][1], komo.__dict__["ev"][1])
    # the same seed gives the same solve
    ry.rnd_seed(7)
    r1 = ry.NLP_Solver(komo.nlp(), verbose=0).solve()
    ry.rnd_seed(7)
    r2 = ry.NLP_Solver(k2.nlp(), verbose=0).solve()
    assert_same_solve(r1, r2)
    np.testing.assert_array_equal(k2.getPath(), komo.getPath())


def test_komo_after_a_solve_keeps_path_and_draws() -> None:
    komo = pick_and_place()
    ry.rnd_seed(3)
    ry.NLP_Solver(komo.nlp(), verbose=0).solve()
    k2 = roundtrip(komo)
    np.testing.assert_array_equal(k2.getPath(), komo.getPath())
    np.testing.assert_array_equal(np.concatenate(k2.getPath_qAll()), np.concatenate(komo.getPath_qAll()))
    np.testing.assert_array_equal(k2.getPathFrames(), komo.getPathFrames())
    assert k2.report() == komo.report()
    # the next solves continue from the same path with the same (next) noise
    ry.rnd_seed(4)
    r1 = ry.NLP_Solver(komo.nlp(), verbose=0).solve()
    ry.rnd_seed(4)
    r2 = ry.NLP_Solver(k2.nlp(), verbose=0).solve()
    assert_same_solve(r1, r2)


def test_komo_keeps_clear_rigid_switch_and_moved_objects() -> None:
    C = scene()
    komo = ry.KOMO(C, 2.0, 3, 1, True)
    komo.addObjective([1.0], ry.FS.positionDiff, ["l_gripper", "box"], ry.OT.eq, [1e1])
    komo.clearObjectives()
    komo.addObjective([], ry.FS.accumulatedCollisions, [], ry.OT.eq)
    komo.addControlObjective([], 1, 1.0)
    komo.addRigidSwitch(1.0, ["l_gripper", "box"])
    komo.addObjective([2.0], ry.FS.positionDiff, ["box", "target"], ry.OT.eq, [1e1])
    C.getFrame("target").setPosition([0.3, -0.1, 0.9])
    komo.updateRootObjects(C)
    komo.initWithConstant(C.getJointState() + 0.05)
    k2 = roundtrip(komo)
    assert k2.info_objectiveNames() == komo.info_objectiveNames()
    np.testing.assert_array_equal(k2.getPathFrames(), komo.getPathFrames())
    x = np.concatenate(komo.getPath_qAll())
    for i in (0, 1):
        np.testing.assert_array_equal(k2.nlp().evaluate(x)[i], komo.nlp().evaluate(x)[i])
    assert k2.report(specs=True)["specs"] == komo.report(specs=True)["specs"]


def test_komo_keeps_frame_dofs() -> None:
    komo = ry.KOMO(scene(), 2.0, 2, 1, False)
    komo.addFrameDof("obj_trans", "table", ry.JT.transXY, False, "box")
    komo.addFrameDof("free", "", ry.JT.free, True, None, komo.getFrame("target", 0.0))
    komo.addObjective([1.0], ry.FS.positionDiff, ["obj_trans", "target"], ry.OT.eq, [1e1])
    komo.addControlObjective([], 1, 1.0)
    k2 = roundtrip(komo)
    assert k2.getFeatureNames() == komo.getFeatureNames()
    x = komo.nlp().getInitializationSample() + 0.02
    for i in (0, 1):
        np.testing.assert_array_equal(k2.nlp().evaluate(x)[i], komo.nlp().evaluate(x)[i])
    np.testing.assert_array_equal(k2.getPathFrames(), komo.getPathFrames())


def test_komo_without_a_problem() -> None:
    k = roundtrip(ry.KOMO())
    with pytest.raises(ry.RyError, match="setTiming"):
        k.getT()
    k = ry.KOMO()
    k.setTiming(2.0, 5, 3.0, 2)
    k2 = roundtrip(k)
    k2.setConfig(scene(), False)
    assert k2.getT() == 10
    np.testing.assert_allclose(k2.getPathTau(), 0.6)
    # the tutorial's order: the configuration first, the timing later
    k = ry.KOMO()
    k.setConfig(scene(), False)
    k2 = roundtrip(k)
    k2.setTiming(1.0, 3, 1.0, 1)
    assert k2.getT() == 3
    assert k2.getFrameState(0).shape == (scene().getFrameDimension(), 7)


def _solve_in_worker(blob: bytes) -> bytes:
    komo = pickle.loads(blob)
    ry.rnd_seed(11)
    ret = ry.NLP_Solver(komo.nlp(), verbose=0).solve()
    return pickle.dumps((ret, komo))


def test_komo_crosses_a_process_boundary() -> None:
    komo = pick_and_place()
    with multiprocessing.get_context("spawn").Pool(1) as pool:
        ret, solved = pickle.loads(pool.apply(_solve_in_worker, (pickle.dumps(komo),)))
    ry.rnd_seed(11)
    local = ry.NLP_Solver(komo.nlp(), verbose=0).solve()
    assert isinstance(ret, ry.SolverReturn)
    assert_same_solve(local, ret)
    np.testing.assert_array_equal(solved.getPath(), komo.getPath())


def test_solver_return_keeps_every_field() -> None:
    komo = pick_and_place()
    r = ry.NLP_Solver(komo.nlp(), verbose=0).solve()
    r2 = roundtrip(r)
    assert_same_solve(r, r2)
    assert r2.time == r.time
    assert str(r2) == str(r)
    assert r2.dict() == r.dict()
    empty = roundtrip(ry.SolverReturn())
    assert (empty.evals, empty.feasible, empty.x.shape) == (0, False, (0,))


def test_bspline_roundtrip() -> None:
    b = ry.BSpline()
    pts = np.random.default_rng(2).normal(size=(6, 3))
    b.set(3, pts, np.linspace(0.0, 2.0, 6), startVel=np.ones(3))
    b2 = roundtrip(b)
    t = np.linspace(-0.5, 2.5, 31)
    for d in range(3):
        np.testing.assert_array_equal(b2.eval(t, d), b.eval(t, d))
    np.testing.assert_array_equal(b2.getKnots(), b.getKnots())
    np.testing.assert_array_equal(b2.getCtrlPoints(), b.getCtrlPoints())
    assert b2.degree == b.degree
    # knots only (after setKnots), and empty
    k = ry.BSpline()
    k.setKnots(2, np.linspace(0, 1, 4))
    k2 = roundtrip(k)
    np.testing.assert_array_equal(k2.getKnots(), k.getKnots())
    k2.setCtrlPoints(np.eye(4)[:, :2])
    assert roundtrip(ry.BSpline()).getKnots().shape == (0,)


@pytest.mark.parametrize(
    "obj, state, message",
    [
        (ry.Config(), {"format": 99}, "format 99"),
        (ry.Config(), [1, 2], "not a dict"),
        (ry.Config(), {"format": 1, "g": "a: { shape: box, size: [1 1 1] }"}, "no 'names'"),
        (ry.BSpline(), {"format": 1, "degree": 3, "knots": [0, 0.5, 0.2], "ctrlPoints": [], "dim": 0}, "non-decreasing"),
        (ry.BSpline(), {"format": 1, "degree": 3, "knots": [0, 0, 1, 1], "ctrlPoints": [1.0, 2.0], "dim": 1}, "do not fit"),
        (ry.BSpline(), {"format": 1, "degree": 10**9, "knots": [0.0, 1.0], "ctrlPoints": [], "dim": 0}, "highest supported degree"),
        (ry.SolverReturn(), {"format": 1}, "no 'stopReason'"),
        (ry.KOMO(), {"format": 1, "setTiming": None, "setConfig": None, "build": "x"}, "'build' has the wrong type"),
    ],
)
def test_bad_states_raise(obj: Any, state: Any, message: str) -> None:
    with pytest.raises(ry.RyError, match=message):
        obj.__setstate__(state)


def test_config_state_that_does_not_fit_raises() -> None:
    C = scene()
    state = C.__reduce__()[2]
    state["names"] = state["names"][:-1]
    with pytest.raises(ry.RyError, match="differ"):
        ry.Config().__setstate__(state)
    state = C.__reduce__()[2]
    state["q"][state["names"].index("l_panda_joint2")] = [1.0, 2.0]
    with pytest.raises(ry.RyError, match="l_panda_joint2"):
        ry.Config().__setstate__(state)
