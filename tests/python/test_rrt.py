"""RRT_PathFinder on the ext_rrt tutorial's two scenes (the bar on a planar joint passing a
bar obstacle; the two Pandas over the table with an IK goal), checked by what a path must
be: from the start to the goal, consecutive rows at most the step size apart, and no
penetration when the straight segments between the rows are re-checked ten times denser
than the planner checked them. robotic's paths come from its own random numbers, so they
are compared by these properties, not entry by entry; the benchmark compares times and
success rates side by side.
"""

from __future__ import annotations

import numpy as np
import pytest
import robotic_rs as ry

TOL = 1e-4  # RAI's collisionTolerance


def toy() -> ry.Config:
    C = ry.Config()
    C.addFrame("base").setPosition([0, 0, 0.5])
    C.addFrame("ego", "base").setJoint(ry.JT.transXYPhi, [-1.0, -1.0, -3.0, 1.0, 1.0, 3.0]).setRelativePosition(
        [0.2, 0.0, 0.0]
    ).setShape(ry.ST.ssBox, size=[0.05, 0.3, 0.05, 0.01]).setContact(1)
    C.addFrame("obstacle").setPosition([0.0, 0.0, 0.5]).setShape(ry.ST.ssBox, size=[0.05, 0.3, 0.05, 0.01]).setContact(1)
    return C


def pandas_goal() -> tuple[ry.Config, np.ndarray, np.ndarray]:
    """The tutorial's second scene and its IK goal (each gripper at the other side's ball)."""
    C = ry.Config()
    C.addFile(ry.raiPath("scenarios/pandasTable.g"))
    C.addFrame("boxR", "table").setRelativePosition([0.15, 0, 0.1]).setShape(ry.ST.sphere, size=[0.03])
    C.addFrame("boxL", "table").setRelativePosition([-0.15, 0, 0.1]).setShape(ry.ST.sphere, size=[0.03])
    q0 = C.getJointState()
    komo = ry.KOMO()
    komo.setConfig(C, True)
    komo.setTiming(1.0, 1, 5.0, 0)
    komo.addControlObjective([], 0, 1e-0)
    komo.addObjective([], ry.FS.accumulatedCollisions, [], ry.OT.eq)
    komo.addObjective([], ry.FS.jointLimits, [], ry.OT.ineq)
    komo.addObjective([], ry.FS.positionDiff, ["r_gripper", "boxL"], ry.OT.eq, [1e1])
    komo.addObjective([], ry.FS.positionDiff, ["l_gripper", "boxR"], ry.OT.eq, [1e1])
    ret = ry.NLP_Solver().setProblem(komo.nlp()).setOptions(stopTolerance=1e-2, verbose=0).solve()
    assert ret.feasible, ret
    return C, q0, komo.getPath()[0]


def assert_good_path(C: ry.Config, path: np.ndarray, q0: np.ndarray, qT: np.ndarray, stepsize: float) -> None:
    assert path.ndim == 2 and path.shape[1] == len(q0) and path.shape[0] >= 2
    np.testing.assert_allclose(path[0], q0, atol=1e-12)
    np.testing.assert_allclose(path[-1], qT, atol=1e-12)
    steps = np.linalg.norm(np.diff(path, axis=0), axis=1)
    assert steps.max() <= stepsize + 1e-9
    # Ten times denser than the planner's stepsize/10.
    for a, b in zip(path[:-1], path[1:]):
        n = max(1, int(np.ceil(np.linalg.norm(b - a) / (stepsize / 100))))
        for s in np.linspace(0.0, 1.0, n + 1):
            C.setJointState((1 - s) * a + s * b)
            C.computeCollisions()
            assert C.coll_totalViolation() < TOL, C.getCollisions(0)


def test_toy_bar_passes_the_obstacle_as_in_the_tutorial() -> None:
    C = toy()
    q0, qT = [-0.2, 0, 0], [0.2, 0, 0]
    ry.params_clear()
    ry.params_add({"rrt/stepsize": 0.1, "rrt/verbose": 0})
    try:
        rrt = ry.RRT_PathFinder()
        rrt.setProblem(C)
        rrt.setStartGoal([q0], [qT])
        ret = rrt.solve()
    finally:
        ry.params_clear()
    assert ret.feasible and ret.done and ret.evals > 0
    assert f"x-dim: [{ret.x.shape[0]}, 3]" in str(ret)
    assert_good_path(toy(), ret.x, np.array(q0), np.array(qT), 0.1)
    # The bar must turn to pass: the path is much longer than the straight 0.4.
    assert np.linalg.norm(np.diff(ret.x, axis=0), axis=1).sum() > 0.6


def test_two_pandas_reach_across_the_table() -> None:
    C, q0, qT = pandas_goal()
    rrt = ry.RRT_PathFinder()
    rrt.setProblem(C)
    rrt.setStartGoal([q0], [qT])
    ret = rrt.solve(verbose=0)
    assert ret.feasible, ret
    assert_good_path(C, ret.x, q0, qT, 0.1)
    # The resampled path keeps its ends (BotOp.moveAutoTimed gets such rows).
    r = rrt.get_resampledPath(20)
    assert r.shape == (20, 14)
    np.testing.assert_allclose(r[0], q0)
    np.testing.assert_allclose(r[-1], qT)


def test_same_seed_same_path_other_seed_other_path() -> None:
    C = toy()
    paths = []
    for seed in (3, 3, 4):
        ry.rnd_seed(seed)
        rrt = ry.RRT_PathFinder()
        rrt.setProblem(C)
        rrt.setStartGoal([[-0.2, 0, 0]], [[0.2, 0, 0]])
        paths.append(rrt.solve(verbose=0).x)
    ry.rnd_seed(0)
    np.testing.assert_array_equal(paths[0], paths[1])
    assert paths[0].shape != paths[2].shape or not np.array_equal(paths[0], paths[2])


def test_options_and_explicit_pairs() -> None:
    C = toy()
    C.addFrame("far").setPosition([3.0, 0.0, 0.5])
    rrt = ry.RRT_PathFinder()
    rrt.setProblem(C)
    assert rrt.setOptions(stepsize=0.05, maxIters=2000) is rrt
    rrt.setStartGoal([[-0.2, 0, 0]], [[0.2, 0, 0]])
    ret = rrt.solve(verbose=0)
    assert ret.feasible
    assert np.linalg.norm(np.diff(ret.x, axis=0), axis=1).max() <= 0.05 + 1e-9
    # Only the bar against a far point: the straight line is the path.
    rrt.setExplicitCollisionPairs(["ego", "far"])
    ret = rrt.solve(verbose=0)
    assert ret.evals == 0
    np.testing.assert_allclose(np.linalg.norm(np.diff(ret.x, axis=0), axis=1).sum(), 0.4)


def test_an_enclosed_goal_is_reported_infeasible() -> None:
    C = ry.Config()
    C.addFrame("base").setPosition([0, 0, 0.5])
    C.addFrame("ego", "base").setJoint(ry.JT.transXY, [-1, -1, 1, 1]).setShape(ry.ST.sphere, [0.05]).setContact(1)
    for name, pos, size in [
        ("w1", [0.2, 0, 0.5], [0.02, 0.44, 0.2, 0.005]),
        ("w2", [-0.2, 0, 0.5], [0.02, 0.44, 0.2, 0.005]),
        ("w3", [0, 0.2, 0.5], [0.44, 0.02, 0.2, 0.005]),
        ("w4", [0, -0.2, 0.5], [0.44, 0.02, 0.2, 0.005]),
    ]:
        C.addFrame(name).setPosition(pos).setShape(ry.ST.ssBox, size).setContact(1)
    rrt = ry.RRT_PathFinder()
    rrt.setProblem(C)
    rrt.setOptions(maxIters=200)
    rrt.setStartGoal([[0, 0]], [[0.6, 0.6]])
    ret = rrt.solve(verbose=0)
    assert not ret.feasible and ret.evals == 200
    assert ret.x.shape[0] == 0
    with pytest.raises(ValueError, match="no path"):
        rrt.get_resampledPath(10)


def test_bad_input_raises_clearly() -> None:
    rrt = ry.RRT_PathFinder()
    with pytest.raises(RuntimeError, match="setProblem"):
        rrt.solve()
    with pytest.raises(RuntimeError, match="setProblem"):
        rrt.setExplicitCollisionPairs(["a", "b"])
    rrt.setProblem(toy())
    with pytest.raises(RuntimeError, match="setStartGoal"):
        rrt.solve()
    with pytest.raises(ValueError, match="3"):
        rrt.setStartGoal([[0.0, 0.0]], [[0.2, 0, 0]])
    with pytest.raises(ValueError, match="one joint vector"):
        rrt.setStartGoal([[0.0, 0, 0], [0.1, 0, 0]], [[0.2, 0, 0]])
    with pytest.raises(ValueError, match="non-finite"):
        rrt.setStartGoal([[np.nan, 0, 0]], [[0.2, 0, 0]])
    with pytest.raises(ValueError, match="stepsize"):
        rrt.setOptions(stepsize=0.0)
    with pytest.raises(ValueError, match="pairs"):
        rrt.setExplicitCollisionPairs(["ego"])
    with pytest.raises(ry.FrameNotFoundError):
        rrt.setExplicitCollisionPairs(["ego", "nope"])
    # A joint without limits cannot be sampled.
    C = ry.Config()
    C.addFrame("base")
    C.addFrame("ego", "base").setJoint(ry.JT.transX).setShape(ry.ST.sphere, [0.05]).setContact(1)
    C.addFrame("wall").setPosition([0.5, 0, 0]).setShape(ry.ST.box, [0.1, 1, 1]).setContact(1)
    rrt = ry.RRT_PathFinder()
    rrt.setProblem(C)
    rrt.setStartGoal([[0.0]], [[1.0]])
    with pytest.raises(ValueError, match="limits"):
        rrt.solve(verbose=0)
