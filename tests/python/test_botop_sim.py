"""The native simulation behind BotOp and Simulation (crate ry_sim): state round trips,
tracking in the control thread, grasp and drop, reactive overwriting, thread shutdown,
and the BSpline operations.

BotOp runs kinematic here (`engine="kinematic"`: exact tracking, attaching grasps);
the physics BotOp is tested in test_physics.py.

Reference numbers recorded from robotic 0.4.2: `getState()` (physx engine; its kinematic
engine aborts the process on getState) returns a `SimulationState` with `time`, `q` (n),
`qDot` (n), `freePos` (F × 7) and `freeVel` (F × 2 × 3), and `setState` restores time and
q and stops the spline reference (`getTimeToSplineEnd()` = 0 after it); for
BSpline().set(3, [0, 1, 1.5], [0, 1, 1.5]).append([3, 2], [1, 2]) the knots are
[0 0 0 0 1 1.5 1.5 2.5 3.5 3.5 3.5 3.5] (inside=True: one 1.5), overwriteSmooth([2, 0],
[.5, 1], .5) of [0, 1, 3] at [0, 1, 2] gives control points [.34375 .5625 2 0 0], and
getBmatrix([0, .5]) of [0, 1, 3, 2] at [0, 1, 2, 4] has the rows [1 0 0 0 0 0] and
[.125 .59375 .265625 .015625 0 0].

Everything runs in accelerated time except the velocity-continuity test, which runs at
real time for 0.3 s so that most overwrites happen within one 1 ms control step.
"""

from __future__ import annotations

import gc
import os
import time

import numpy as np
import pytest
import robotic_rs as ry

FAST = 100.0


def panda_single() -> ry.Config:
    C = ry.Config()
    C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
    return C


def test_simulation_state_round_trip():
    C = panda_single()
    center = C.getFrame("l_gripper").getPosition()
    C.addFrame("box").setShape(ry.ST.ssBox, [0.04, 0.04, 0.04, 0.005]).setPosition(center)
    S = ry.Simulation(C, ry.SimulationEngine.kinematic, 0)
    assert [f.name for f in S.getFreeFrames()] == ["box"]
    s0 = S.getState()
    assert isinstance(s0, ry.SimulationState)
    assert s0.time == 0.0 and s0.q.shape == (7,) and s0.qDot.shape == (7,)
    assert s0.freePos.shape == (1, 7) and s0.freeVel.shape == (1, 2, 3)
    np.testing.assert_allclose(s0.freePos[0, :3], center, atol=1e-12)
    S.moveGripper("l_gripper", 0.0, 0.5)
    q1 = S.get_q()
    q1[0] += 0.5
    S.setSplineRef(q1.reshape(1, -1), [1.0])
    for _ in range(30):
        S.step([], 0.01, ry.ControlMode.spline)
    s1 = S.getState()
    assert abs(s1.time - 0.3) < 1e-12
    # the box is held and turns with the arm about the base's z axis
    assert abs(s1.freeVel[0, 1, 2]) > 0.1
    assert np.linalg.norm(s1.freePos[0, :3] - center) > 1e-3
    for _ in range(50):
        S.step([], 0.01, ry.ControlMode.spline)
    assert np.abs(S.get_q() - s1.q).max() > 0.01
    S.setState(s1)
    s2 = S.getState()
    assert s2.time == s1.time
    np.testing.assert_array_equal(s2.q, s1.q)
    np.testing.assert_array_equal(s2.qDot, s1.qDot)
    np.testing.assert_allclose(s2.freePos, s1.freePos, atol=1e-12)
    np.testing.assert_array_equal(s2.freeVel, s1.freeVel)
    np.testing.assert_array_equal(C.getJointState(), s1.q)
    np.testing.assert_allclose(C.getFrame("box").getPosition(), s1.freePos[0, :3], atol=1e-12)
    # as robotic: the reference stops at the restored state
    assert S.getTimeToSplineEnd() == 0.0
    S.step([], 0.1, ry.ControlMode.spline)
    np.testing.assert_array_equal(S.get_q(), s1.q)
    # a state built by hand
    s = ry.SimulationState()
    assert s.time == 0.0 and s.q.size == 0
    s.time = 2.0
    s.q = s0.q
    s.qDot = np.zeros(7)
    s.freePos = s0.freePos
    S.setState(s)
    assert S.get_t() == 2.0
    np.testing.assert_allclose(C.getFrame("box").getPosition(), center, atol=1e-12)
    assert "time: 2" in str(s)
    s.q = np.zeros(3)
    with pytest.raises(ValueError):
        S.setState(s)


def test_simulation_frame_velocities_and_push_config():
    C = panda_single()
    C.addFrame("obj").setShape(ry.ST.box, [0.1, 0.1, 0.1]).setPosition([0.5, 0.5, 0.7])
    S = ry.Simulation(C, ry.SimulationEngine.kinematic, 0)
    S.step([], 0.01, ry.ControlMode.none)
    np.testing.assert_array_equal(S.get_frameVelocities(), np.zeros((1, 2, 3)))
    q = C.getJointState()
    q[2] += 0.1
    C.setJointState(q)
    S.pushConfigToSim()
    np.testing.assert_array_equal(S.get_q(), q)
    S.step([], 0.5, ry.ControlMode.spline)
    np.testing.assert_array_equal(S.get_q(), q)
    S.multi_step(0.1, 0.01)
    assert abs(S.get_t() - 0.61) < 1e-9


def test_move_and_move_to_track_and_time_to_end_reaches_zero():
    C = panda_single()
    bot = ry.BotOp(C, useRealRobot=False, timeScale=FAST, engine="kinematic")
    q0 = bot.get_qHome()
    path = np.array([q0 + s * np.array([0.3, -0.2, 0.1, 0.2, 0.0, -0.1, 0.4]) for s in (0.3, 0.7, 1.0)])
    bot.move(path, [0.4, 0.8, 1.2])
    q2 = q0 + np.array([-0.2, 0.1, 0.0, 0.1, 0.2, 0.0, 0.0])
    bot.moveTo(q2, 1.0)  # appended
    # One reading per step: the loop ends on the value it recorded (reading the clock-driven
    # time to end twice let the last recorded value be a moment before the end).
    ends = [bot.getTimeToEnd()]
    while ends[-1] > 0:
        bot.sync(C, 0.05)
        ends.append(bot.getTimeToEnd())
    assert all(b < a for a, b in zip(ends, ends[1:]))
    assert ends[-1] <= 0
    bot.sync(C, 0.0)
    assert np.abs(C.getJointState() - q2).max() < 1e-3
    assert np.abs(bot.get_q() - q2).max() < 1e-3
    np.testing.assert_array_equal(bot.get_qDot(), np.zeros(7))
    # after the end the time to end keeps falling (≤ 0: done)
    t = bot.getTimeToEnd()
    bot.sync(C, 0.1)
    assert bot.getTimeToEnd() < t <= 0
    bot.moveAutoTimed(q2 + np.linspace(0, 1, 20)[:, None] * (q0 - q2)[None, :], 1.0, 1.0)
    assert bot.getTimeToEnd() > 0
    bot.wait(C, forKeyPressed=False, forTimeToEnd=True)
    assert np.abs(C.getJointState() - q0).max() < 1e-3


def test_release_drops_the_object_onto_the_table_and_back_into_view():
    C = panda_single()
    center = C.getFrame("l_gripper").getPosition()
    C.addFrame("cube").setShape(ry.ST.ssBox, [0.05, 0.05, 0.05, 0.005]).setPosition(center).setColor([0, 0, 1])
    bot = ry.BotOp(C, useRealRobot=False, timeScale=FAST, engine="kinematic")
    bot.gripperClose(ry._left)
    bot.wait(C, forKeyPressed=False, forTimeToEnd=False, forGripper=True)
    q1 = bot.get_qHome()
    q1[0] -= 0.4
    bot.moveTo(q1)
    bot.wait(C, forKeyPressed=False, forTimeToEnd=True)
    held = np.asarray(C.getFrame("cube").getPosition())
    assert np.linalg.norm(held - center) > 0.1
    bot.gripperMove(ry._left, 0.08)
    bot.sync(C, 0.0)
    dropped = np.asarray(C.getFrame("cube").getPosition())
    np.testing.assert_allclose(dropped[:2], held[:2], atol=1e-9)
    assert abs(dropped[2] - (0.65 + 0.025)) < 1e-5
    # the top camera sees it there
    rgb, depth, pts = bot.getImageDepthPcl("cameraTop", globalCoordinates=True)
    blue = (rgb[..., 2] > 150) & (rgb[..., 0] < 80) & (rgb[..., 1] < 80)
    assert blue.sum() > 20
    np.testing.assert_allclose(pts[blue].mean(axis=0)[:2], dropped[:2], atol=0.02)
    # it stays when the robot goes home
    bot.home(C)
    np.testing.assert_allclose(C.getFrame("cube").getPosition(), dropped, atol=1e-12)


def test_reactive_move_to_overwrite_blends_velocity_continuously():
    C = panda_single()
    bot = ry.BotOp(C, useRealRobot=False, timeScale=1.0, engine="kinematic")
    q0 = bot.get_qHome()
    exact = 0
    for k in range(30):
        bot.sync(C, 0.01)
        target = q0 + 0.3 * np.array([np.sin(0.3 * k), np.cos(0.2 * k), 0, 0.5, 0, 0, 0])
        t0 = bot.get_t()
        v0 = bot.get_qDot()
        bot.moveTo(target, timeCost=2.0, overwrite=True)
        v1 = bot.get_qDot()
        t1 = bot.get_t()
        if t1 == t0:
            # the new reference starts with the velocity the robot had at this step
            exact += 1
            assert np.abs(v1 - v0).max() < 1e-9
        else:
            assert np.abs(v1 - v0).max() <= 20.0 * (t1 - t0) + 1e-9
    assert exact >= 1
    assert np.abs(bot.get_qDot()).max() > 0.0  # it was moving


@pytest.mark.skipif(not os.path.isdir("/proc/self/task"), reason="counts threads in /proc")
def test_control_threads_end_with_their_botop():
    def threads() -> int:
        return len(os.listdir("/proc/self/task"))

    def settled() -> int:
        # Threads of earlier tests (the viewer's, BotOps collected late) may still be
        # ending: count once the number has held for 0.2 s (5 s at most).
        n, since, t_end = threads(), time.monotonic(), time.monotonic() + 5.0
        while time.monotonic() < t_end and time.monotonic() - since < 0.2:
            time.sleep(0.01)
            if threads() != n:
                n, since = threads(), time.monotonic()
        return n

    before = settled()
    bots = [ry.BotOp(panda_single(), useRealRobot=False, timeScale=FAST, engine="kinematic") for _ in range(4)]
    assert threads() == before + 4
    for b in bots:
        b.moveTo(b.get_qHome() + 0.1)
    del bots, b
    gc.collect()
    # <=: a thread of an earlier test may still end meanwhile; the four control threads
    # ending is what keeps the count from staying at before + 4.
    assert settled() <= before


def test_bspline_operations_match_robotic():
    b = ry.BSpline().set(3, np.array([0.0, 1.0, 1.5]), np.array([0.0, 1.0, 1.5]))
    b.append(np.array([[3.0], [2.0]]), np.array([1.0, 2.0]))
    np.testing.assert_allclose(b.getKnots(), [0, 0, 0, 0, 1, 1.5, 1.5, 2.5, 3.5, 3.5, 3.5, 3.5])
    b = ry.BSpline().set(3, np.array([0.0, 1.0, 1.5]), np.array([0.0, 1.0, 1.5]))
    b.append(np.array([[3.0], [2.0]]), np.array([1.0, 2.0]), True)
    np.testing.assert_allclose(b.getKnots(), [0, 0, 0, 0, 1, 1.5, 2.5, 3.5, 3.5, 3.5, 3.5])
    b = ry.BSpline().set(3, np.array([[0.0], [1.0], [3.0]]), np.array([0.0, 1.0, 2.0]))
    b.overwriteSmooth(np.array([[2.0], [0.0]]), np.array([0.5, 1.0]), 0.5)
    np.testing.assert_allclose(b.getCtrlPoints().ravel(), [0.34375, 0.5625, 2, 0, 0])
    b = ry.BSpline().set(3, np.array([[0.0], [1.0], [3.0], [2.0]]), np.array([0.0, 1.0, 2.0, 4.0]))
    np.testing.assert_allclose(b.getBmatrix([0.0, 0.5]), [[1, 0, 0, 0, 0, 0], [0.125, 0.59375, 0.265625, 0.015625, 0, 0]], atol=1e-12)
    B = b.getBmatrix(np.linspace(0, 4, 9))
    np.testing.assert_allclose(B @ b.getCtrlPoints(), b.eval(np.linspace(0, 4, 9)), atol=1e-12)
    p = b.eval3(0.5)
    assert p.shape == (3, 1)
    np.testing.assert_allclose(p.ravel(), [0.3125, 1.125, 1.5], atol=1e-12)
    assert b.eval(0.5).shape == (1,)
    assert b.degree == 3 and b.begin() == 0.0 and b.end() == 4.0
    with pytest.raises(ValueError):
        ry.BSpline().eval([0.0])
    with pytest.raises(ValueError):
        ry.BSpline().set(3, np.array([0.0, 1.0]), np.array([1.0, 0.0]))
