"""Skeleton: the plans of manipulation.json (their KOMO problems match robotic's there)
solved, checked by what the plan asks for, and the symbols robotic_rs cannot pose."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest
import robotic_rs as ry

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "reference"))
import manipulation_problems as P  # noqa: E402


def test_touch_plan_picks_the_box_and_puts_it_on_the_target() -> None:
    C = P.table_box(ry)
    S = P._plan_touch(ry)
    assert S.getMaxPhase() == 2.0
    komo = S.getKomo_waypoints(C, 1e-1, 1e-2, 1e1)
    ret = ry.NLP_Solver(komo.nlp(), verbose=-1).solve()
    assert ret.feasible, ret
    X = komo.getPathFrames()
    names = C.getFrameNames()
    box, grip, target = names.index("box"), names.index("l_gripper"), names.index("target")
    # touch at phase 1: the box did not jump, and the gripper touches it
    np.testing.assert_allclose(X[0, box, :3], C.getFrame("box").getPosition(), atol=1e-3)
    K = komo.getConfig(0)
    d, _ = K.eval(ry.FS.negDistance, ["l_gripper", "box"])
    assert abs(d[0]) < 1e-3
    # poseEq at phase 2: the box is at the target pose, and it rests there (stableOn)
    np.testing.assert_allclose(X[1, box, :3], X[1, target, :3], atol=1e-3)
    assert abs(abs(X[1, box, 3:] @ X[1, target, 3:]) - 1) < 1e-3
    _ = grip


def test_path_and_final_slice_problems_are_posed() -> None:
    C = P.table_box(ry)
    S = P._plan_top(ry)
    path = S.getKomo_path(C, 10, 1e-1, 1e-1, 1e-2, 1e1)
    assert path.getT() == 21  # the plan ends at 2.1 (downUp)
    final = S.getKomo_finalSlice(C, 1e-1, 1e-2, 1e1)
    assert final.getT() == 2
    # finalSlice keeps the modes and what happens at the plan's end, shifted to [0, 2].
    assert not any("LinAngVel/acc" in n for n in final.getFeatureNames())


def test_two_waypoint_problem_is_the_sub_problem() -> None:
    C = P.table_box(ry)
    S = P._plan_touch(ry)
    komo = S.getKomo_waypoints(C, 1e-1, 1e-2, 1e1)
    assert ry.NLP_Solver(komo.nlp(), verbose=-1).solve().feasible
    D, q1, q2 = S.getTwoWaypointProblem(1, komo)
    np.testing.assert_allclose(q1, komo.getPath()[0])
    np.testing.assert_allclose(q2, komo.getPath()[1])
    assert D.getJointDimension() == 7


def test_unsupported_symbols_and_bad_entries_raise() -> None:
    C = P.table_box(ry)
    for sym in (ry.SY.contact, ry.SY.push, ry.SY.magic, ry.SY.bounce):
        S = ry.Skeleton()
        S.addEntry([1.0], sym, ["l_gripper", "box"])
        with pytest.raises(ValueError, match=sym.name):
            S.getKomo_waypoints(C, 1e-1, 1e-2, 1e1)
    S = ry.Skeleton()
    S.addEntry([1.0, 2.0], ry.SY.dynamic, ["world", "box"])
    with pytest.raises(ValueError, match="physics"):
        S.getKomo_waypoints(C, 1e-1, 1e-2, 1e1)
    with pytest.raises(ValueError, match="triples"):
        ry.Skeleton().add([[1.0], ry.SY.touch])
    with pytest.raises(ValueError, match="SY"):
        ry.Skeleton().addEntry([1.0], 99, ["a", "b"])
    with pytest.raises(ValueError, match="parent, object"):
        ry.Skeleton().addEntry([1.0, 2.0], ry.SY.stable, ["box"])
    with pytest.raises(ValueError, match="0, 1 or 2"):
        ry.Skeleton().addEntry([1.0, 2.0, 3.0], ry.SY.touch, ["a", "b"])
    with pytest.raises(ValueError, match="pairs"):
        ry.Skeleton().addExplicitCollisions(["a"])
