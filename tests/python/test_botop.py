"""BotOp in simulation and BSpline: tracking, timing, gripper, grasp, cameras.

BotOp runs kinematic here (`engine="kinematic"`: exact tracking, attaching grasps);
the physics BotOp is tested in test_physics.py.

Reference numbers were recorded from robotic 0.4.2 (`ry.BotOp(C, False)` under xvfb-run):
get_qHome() = [0, -.5, 0, -2, 0, 2, -.5]; moveTo(qHome + .2 e2) -> getTimeToEnd() = 1.0957
(1.5420 for .4, 2.1865 for .8, .7750 with timeCost=2: the rule T = sqrt(6|dq|/timeCost));
a second moveTo appends (2.1914 in total); BSpline().set(3, [[0],[1],[2]], [0,1,2]) has
knots [0,0,0,0,1,2,2,2,2] and eval([0,.5,1,1.5,2]) = [0,.3125,1,1.6875,2]; with points
[0,1,3,2] at [0,1,2,4]: eval = [0,.3125,1,1.71528,2.22222,2.27778,2], first derivative
at .5 and 2 = 1.125, .66667; move(path, [1.]) with K = 2, 3, 5 waypoints lasts 2, 1.5,
1.25; degree 2 knots [0,0,0,.5,1.5,3,4,4,4]; the wrist camera's
fxycxy = [322.2, 322.2, 320, 180] and its global point cloud is the camera frame's pose
applied to the depthImage2PointCloud points.

Everything runs in accelerated time (timeScale=1.0, engine="kinematic") except the timing test, which needs a
few milliseconds of real time.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import robotic_rs as ry

FAST = 100.0


def panda_single() -> ry.Config:
    C = ry.Config()
    C.addFile(ry.raiPath("scenarios/pandaSingle.g"))
    return C


def test_bspline_matches_robotic():
    b = ry.BSpline()
    b.set(3, np.array([[0.0], [1.0], [2.0]]), np.array([0.0, 1.0, 2.0]))
    np.testing.assert_allclose(b.getKnots(), [0, 0, 0, 0, 1, 2, 2, 2, 2])
    np.testing.assert_allclose(b.getCtrlPoints().ravel(), [0, 0, 1, 2, 2])
    np.testing.assert_allclose(b.eval(np.array([0.0, 0.5, 1.0, 1.5, 2.0])).ravel(), [0, 0.3125, 1, 1.6875, 2], atol=1e-12)
    b.set(3, np.array([[0.0], [1.0], [3.0], [2.0]]), np.array([0.0, 1.0, 2.0, 4.0]))
    np.testing.assert_allclose(
        b.eval(np.array([0.0, 0.5, 1.0, 1.5, 2.0, 3.0, 4.0])).ravel(),
        [0, 0.3125, 1, 1.7152777777777777, 2.2222222222222223, 2.2777777777777777, 2],
        atol=1e-12,
    )
    np.testing.assert_allclose(b.eval(np.array([0.5, 2.0]), 1).ravel(), [1.125, 0.6666666666666666], atol=1e-12)
    b.set(2, np.array([[0.0], [1.0], [3.0], [2.0]]), np.array([0.0, 1.0, 2.0, 4.0]))
    np.testing.assert_allclose(b.getKnots(), [0, 0, 0, 0.5, 1.5, 3, 4, 4, 4])


def test_bspline_derivative_matches_finite_difference():
    b = ry.BSpline().set(3, np.array([[0.0, 1.0], [1.0, -1.0], [3.0, 0.5], [2.0, 2.0]]), np.array([0.0, 1.0, 2.0, 4.0]))
    t = np.array([0.3, 1.4, 2.7, 3.6])
    h = 1e-6
    fd = (b.eval(t + h) - b.eval(t - h)) / (2 * h)
    np.testing.assert_allclose(b.eval(t, 1), fd, atol=1e-6)
    fd2 = (b.eval(t + h, 1) - b.eval(t - h, 1)) / (2 * h)
    np.testing.assert_allclose(b.eval(t, 2), fd2, atol=1e-5)


def test_qhome_and_timing_rule():
    C = panda_single()
    bot = ry.BotOp(C, useRealRobot=False, timeScale=1.0, engine="kinematic")
    q0 = bot.get_qHome()
    np.testing.assert_allclose(q0, [0, -0.5, 0, -2, 0, 2, -0.5], atol=1e-12)
    q1 = q0.copy()
    q1[1] += 0.2
    bot.moveTo(q1, timeCost=1.0, overwrite=False)
    T = bot.getTimeToEnd()
    assert abs(T - 1.0957) < 0.01
    bot.moveTo(q0)  # appended: the same distance again
    T2 = bot.getTimeToEnd()
    assert abs(T2 - 2.1914) < 0.01
    bot.hold()
    assert bot.getTimeToEnd() <= 0
    # a single time T for K waypoints: robotic 0.4.2 reports 2, 1.5, 1.25 for K = 2, 3, 5
    for K, expected in ((2, 2.0), (3, 1.5), (5, 1.25)):
        path = np.array([q0 + 0.05 * (k + 1) * np.eye(7)[0] for k in range(K)])
        bot.move(path, [1.0], overwrite=True)
        assert abs(bot.getTimeToEnd() - expected) < 0.01
        bot.hold()


def test_moveto_tracks_and_time_to_end_decreases():
    C = panda_single()
    bot = ry.BotOp(C, useRealRobot=False, timeScale=FAST, engine="kinematic")
    q1 = bot.get_qHome()
    q1[1] += 0.4
    q1[3] += 0.2
    bot.moveTo(q1, timeCost=1.0)
    ends = []
    while bot.getTimeToEnd() > 0:
        bot.sync(C, 0.1)
        ends.append(bot.getTimeToEnd())
    assert len(ends) >= 3
    assert all(b < a for a, b in zip(ends, ends[1:]))
    assert ends[-1] <= 0
    bot.sync(C, 0.0)
    assert np.abs(C.getJointState() - q1).max() < 1e-3
    assert np.abs(bot.get_q() - q1).max() < 1e-3
    assert np.abs(bot.get_qDot()).max() == 0.0


def test_move_path_tracks_waypoints_and_home():
    C = panda_single()
    bot = ry.BotOp(C, useRealRobot=False, timeScale=FAST, engine="kinematic")
    q0 = bot.get_qHome()
    path = np.array([q0 + d * np.array([0.1, 0.2, 0, 0.1, 0, 0, 0.3]) for d in (1.0, 2.0, 3.0)])
    bot.move(path, [0.5, 1.0, 1.5], overwrite=False)
    assert bot.getTimeToEnd() <= 1.5 and bot.getTimeToEnd() > 1.0
    mids = []
    while bot.getTimeToEnd() > 0:
        bot.sync(C, 0.1)
        mids.append(C.getJointState()[6])
    # joint 7 rises monotonically from .5 below... to the last waypoint
    assert all(b >= a - 1e-12 for a, b in zip(mids, mids[1:]))
    bot.wait(C, forKeyPressed=True, forTimeToEnd=True)
    assert np.abs(C.getJointState() - path[-1]).max() < 1e-3
    bot.home(C)
    assert np.abs(C.getJointState() - q0).max() < 1e-3


def test_overwrite_blends_from_current_velocity():
    C = panda_single()
    bot = ry.BotOp(C, useRealRobot=False, timeScale=FAST, engine="kinematic")
    q1 = bot.get_qHome()
    q1[0] += 0.5
    bot.moveTo(q1)
    bot.sync(C, 0.3)
    v_before = bot.get_qDot()[0]
    q2 = q1.copy()
    q2[0] += 0.2
    bot.moveTo(q2, overwrite=True)
    # the new reference starts with the velocity the robot had (no jump)
    assert abs(bot.get_qDot()[0] - v_before) < 0.2 * abs(v_before) + 0.05
    bot.wait(C, forKeyPressed=False, forTimeToEnd=True)
    assert np.abs(C.getJointState() - q2).max() < 1e-3


def test_time_scale_from_environment(monkeypatch):
    monkeypatch.setenv("RY_BOTOP_TIME_SCALE", "50")
    bot = ry.BotOp(panda_single(), False)
    assert bot._scale == 50.0
    monkeypatch.setenv("RY_BOTOP_TIME_SCALE", "-1")
    with pytest.raises(ValueError):
        ry.BotOp(panda_single(), False)


def test_gripper_width_reaches_target():
    C = panda_single()
    bot = ry.BotOp(C, useRealRobot=False, timeScale=FAST, engine="kinematic")
    assert abs(bot.getGripperPos(ry._left) - 0.08) < 1e-12  # finger joint q = .04 in the model
    bot.gripperMove(ry._left, width=0.02, speed=0.2)
    assert not bot.gripperDone(ry._left)
    bot.wait(C, forKeyPressed=False, forTimeToEnd=False, forGripper=True)
    assert bot.gripperDone(ry._left)
    assert abs(bot.getGripperPos(ry._left) - 0.02) < 1e-12
    assert abs(C.getFrame("l_panda_finger_joint1").getJointState()[0] - 0.01) < 1e-12
    bot.gripperClose(ry._left)
    while not bot.gripperDone(ry._left):
        bot.sync(C, 0.01)
    assert bot.getGripperPos(ry._left) == 0.0
    with pytest.raises(RuntimeError):
        bot.gripperMove(ry._right)


def test_grasp_moves_object_and_release_leaves_it():
    C = panda_single()
    center = C.getFrame("l_gripper").getPosition()
    C.addFrame("box").setShape(ry.ST.ssBox, [0.04, 0.04, 0.04, 0.005]).setPosition(center).setColor([1, 0.5, 0])
    bot = ry.BotOp(C, useRealRobot=False, timeScale=FAST, engine="kinematic")
    bot.gripperCloseGrasp(ry._left, "box")
    bot.wait(C, forKeyPressed=False, forTimeToEnd=False, forGripper=True)
    assert abs(bot.getGripperPos(ry._left) - 0.04) < 1e-12
    rel0 = np.asarray(C.getFrame("box").getPosition()) - np.asarray(C.getFrame("l_gripper").getPosition())
    q1 = bot.get_qHome()
    q1[0] += 0.5
    bot.moveTo(q1)
    bot.wait(C, forKeyPressed=False, forTimeToEnd=True)
    box = np.asarray(C.getFrame("box").getPosition())
    grip = np.asarray(C.getFrame("l_gripper").getPosition())
    assert np.linalg.norm(box - np.asarray(center)) > 0.1  # it moved
    np.testing.assert_allclose(box - grip, rel0, atol=1e-9)  # with the gripper
    bot.gripperMove(ry._left, width=0.075)
    bot.home(C)
    # left behind: dropped straight down onto the table (top at z = .65, the box is .04 high)
    np.testing.assert_allclose(C.getFrame("box").getPosition()[:2], box[:2], atol=1e-9)
    assert abs(C.getFrame("box").getPosition()[2] - 0.67) < 1e-5
    assert np.linalg.norm(np.asarray(C.getFrame("l_gripper").getPosition()) - box) > 0.1


def test_gripper_close_grasps_nearest_object():
    C = panda_single()
    center = C.getFrame("l_gripper").getPosition()
    C.addFrame("cube").setShape(ry.ST.box, [0.03, 0.05, 0.05]).setPosition(center)
    bot = ry.BotOp(C, useRealRobot=False, timeScale=FAST, engine="kinematic")
    bot.gripperClose(ry._left)
    bot.wait(C, forKeyPressed=False, forTimeToEnd=False, forGripper=True)
    assert abs(bot.getGripperPos(ry._left) - 0.03) < 1e-12
    q1 = bot.get_qHome()
    q1[1] += 0.3
    bot.moveTo(q1)
    bot.wait(C, forKeyPressed=False, forTimeToEnd=True)
    assert np.linalg.norm(np.asarray(C.getFrame("cube").getPosition()) - np.asarray(center)) > 0.05


def test_camera_images_and_point_clouds():
    C = panda_single()
    bot = ry.BotOp(C, useRealRobot=False, timeScale=FAST, engine="kinematic")
    np.testing.assert_allclose(bot.getCameraFxycxy("cameraWrist"), [322.2, 322.2, 320, 180], atol=1e-3)
    rgb, depth, world = bot.getImageDepthPcl("cameraTop", globalCoordinates=True)
    assert rgb.shape == (360, 640, 3) and rgb.dtype == np.uint8
    assert depth.shape == (360, 640) and world.shape == (360, 640, 3)
    # the optical axis leaves z=1.8 at 30 deg from the vertical and meets the table top z=.65
    assert abs(depth[180, 320] - 1.15 / math.cos(math.radians(30))) < 0.01
    assert abs(world[180, 320, 2] - 0.65) < 0.005
    # the wrist camera at home: world points recorded from robotic 0.4.2
    rgb, depth, world = bot.getImageDepthPcl("cameraWrist", globalCoordinates=True)
    assert rgb.shape == (360, 640, 3) and depth.shape == (360, 640)
    np.testing.assert_allclose(world[180, 320], [-0.08424363, 0.67835543, 0.65035351], atol=5e-3)
    np.testing.assert_allclose(world[10, 10], [1.78149187, 3.42179845, 1.16995433e-03], atol=2e-2)
    local = ry.depthImage2PointCloud(depth, bot.getCameraFxycxy("cameraWrist"))
    f = C.getFrame("cameraWrist")
    np.testing.assert_allclose(local @ np.asarray(f.getRotationMatrix()).T + f.getPosition(), world, atol=1e-9)


def test_tutorial_calls_run():
    C = panda_single()
    bot = ry.BotOp(C, useRealRobot=False, timeScale=FAST, engine="kinematic")
    bot.home(C)
    q = bot.get_qHome()
    q[1] += 0.2
    bot.moveTo(q, timeCost=1.0, overwrite=False)
    assert isinstance(bot.sync(C, waitTime=0.1), int)
    assert bot.wait(C, forKeyPressed=True, forTimeToEnd=True) == 0
    assert bot.getKeyPressed() == 0
    bot.gripperMove(ry._left, width=0.075, speed=0.2)
    while not bot.gripperDone(ry._left):
        bot.sync(C)
    bot.hold()
    bot.stop(C)
    assert bot.getTimeToEnd() <= 0
    bot.home(C)
    assert np.abs(C.getJointState() - bot.get_qHome()).max() < 1e-3


def test_simulation_spline_and_control_modes():
    # robotic 0.4.2, kinematic engine: a 1 s spline to qHome + .2 e2 is half way at .5 s and
    # there at 1.1 s; C is the simulated configuration; velocity mode integrates u·tau
    C = panda_single()
    S = ry.Simulation(C, ry.SimulationEngine.kinematic, 0)
    q0 = S.get_q()
    q1 = q0.copy()
    q1[1] += 0.2
    S.setSplineRef(q1.reshape(1, -1), [1.0])
    assert abs(S.getTimeToSplineEnd() - 1.0) < 1e-12
    for _ in range(50):
        S.step([], 0.01, ry.ControlMode.spline)
    assert abs(S.get_t() - 0.5) < 1e-9
    assert abs(S.get_q()[1] - (-0.4)) < 1e-9
    assert abs(C.getJointState()[1] - (-0.4)) < 1e-9
    for _ in range(60):
        S.step([], 0.01, ry.ControlMode.spline)
    np.testing.assert_allclose(S.get_q(), q1, atol=1e-12)
    assert S.get_qDot()[1] == 0.0
    S.step(np.ones(7) * 0.1, 0.1, ry.ControlMode.velocity)
    np.testing.assert_allclose(S.get_q() - q1, 0.01, atol=1e-12)
    S.step(q0, 0.1, ry.ControlMode.position)
    np.testing.assert_allclose(S.get_q(), q0, atol=1e-12)
    S.resetTime(5.0)
    assert S.get_t() == 5.0
    S.setSplineRef(q0.reshape(1, -1), [1.0])
    S.step([], 0.5, ry.ControlMode.spline)
    S.setSplineRef(np.array([q1, q0]), [1.0, 2.0], append=True)
    assert abs(S.getTimeToSplineEnd() - 2.5) < 1e-9


def test_simulation_gripper_grasp_and_release():
    # robotic 0.4.2: getGripperWidth reports the finger joint (.04 open; .01 after moveGripper(.02))
    C = panda_single()
    center = C.getFrame("l_gripper").getPosition()
    C.addFrame("box").setShape(ry.ST.ssBox, [0.04, 0.04, 0.04, 0.005]).setPosition(center)
    S = ry.Simulation(C, ry.SimulationEngine.kinematic, 0)
    assert abs(S.getGripperWidth("l_gripper") - 0.04) < 1e-12
    S.moveGripper("l_gripper", 0.0, 0.2)  # closing on the box stops at its width
    for _ in range(30):
        S.step([], 0.01, ry.ControlMode.none)
    assert S.gripperIsDone("l_gripper")
    assert abs(S.getGripperWidth("l_gripper") - 0.02) < 1e-12
    q1 = S.get_q()
    q1[0] += 0.5
    S.setSplineRef(q1.reshape(1, -1), [1.0])
    for _ in range(110):
        S.step([], 0.01, ry.ControlMode.spline)
    moved = np.asarray(C.getFrame("box").getPosition())
    assert np.linalg.norm(moved - np.asarray(center)) > 0.1
    S.moveGripper("l_gripper", 0.08, 0.2)
    S.setSplineRef(S.get_q().reshape(1, -1) - 0.5 * np.eye(7)[0], [1.0])
    for _ in range(110):
        S.step([], 0.01, ry.ControlMode.spline)
    np.testing.assert_allclose(C.getFrame("box").getPosition(), moved, atol=1e-9)
